// The simulation loop: checkpoint round trip (bitwise identical continuation), failure
// reports, and wall motion bookkeeping.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "test_files.hpp"

#include "bolus/core/error.hpp"
#include "bolus/output/checkpoint.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"
#include "bolus/validation/validation.hpp"

using namespace bolus;

namespace {

SceneConfig small_tank_with_paddle() {
    SceneConfig s;
    s.name = "test";
    s.source_file = "test";
    s.spacing = 0.01;
    s.max_speed = 2;
    s.domain_min = {-0.1, -0.1, -0.1};
    s.domain_max = {0.3, 0.2, 0.4};
    FluidConfig f;
    f.name = "water";
    f.region.kind = ShapeConfig::Kind::box;
    f.region.min = {0, 0, 0};
    f.region.max = {0.1, 0.1, 0.1};
    s.fluids.push_back(f);
    WallConfig tank;
    tank.name = "tank";
    tank.box_min = {0, 0, 0};
    tank.box_max = {0.2, 0.1, 0.2};
    tank.box_open_faces = {"+z"};
    tank.flip_normals = true;
    s.walls.push_back(tank);
    WallConfig paddle;
    paddle.name = "paddle";
    paddle.box_min = {0.14, 0, 0.02};
    paddle.box_max = {0.17, 0.1, 0.15};
    paddle.motion.translation[0].kind = ProfileConfig::Kind::sinusoid;
    paddle.motion.translation[0].amplitude = 0.01;
    paddle.motion.translation[0].period = 0.2;
    s.walls.push_back(paddle);
    return s;
}

bool same_bits(const ParticleStore& a, const ParticleStore& b) {
    if (a.size() != b.size() || a.fields().size() != b.fields().size()) return false;
    for (std::size_t f = 0; f < a.fields().size(); ++f) {
        const bool same = std::visit(
            [&](const auto& col) {
                using V = std::decay_t<decltype(col)>;
                const auto& other = std::get<V>(b.fields()[f].data);
                return std::memcmp(col.data(), other.data(),
                                   col.size() * sizeof(typename V::value_type)) == 0;
            },
            a.fields()[f].data);
        if (!same && a.fields()[f].info.checkpoint) return false;
    }
    return true;
}

}  // namespace

TEST(Simulation, ResumedRunIsBitwiseIdentical) {
    const auto dir = std::filesystem::temp_directory_path() / "bolus_sim_resume_test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "ckpt.bin";

    Simulation uninterrupted(small_tank_with_paddle());
    for (int k = 0; k < 40; ++k) uninterrupted.step();
    save_checkpoint(file, uninterrupted.particles(), uninterrupted.checkpoint_state());
    uninterrupted.request_rebuild();
    for (int k = 0; k < 60; ++k) uninterrupted.step();

    Simulation resumed(small_tank_with_paddle());
    resumed.restore(load_checkpoint(file, resumed.particles()));
    for (int k = 0; k < 60; ++k) resumed.step();

    EXPECT_EQ(resumed.step_count(), uninterrupted.step_count());
    EXPECT_EQ(resumed.time(), uninterrupted.time());
    EXPECT_TRUE(same_bits(resumed.particles(), uninterrupted.particles()));
    for (std::size_t b = 0; b < 2; ++b) {
        EXPECT_EQ(resumed.wall_force()[b], uninterrupted.wall_force()[b]);
    }
    std::filesystem::remove_all(dir);
}

TEST(Simulation, ReportsParticleLeavingTheDomain) {
    SceneConfig s = small_tank_with_paddle();
    s.walls.clear();  // nothing holds the water: it falls out of the domain
    s.gravity = {0, 0, -200};
    Simulation sim(s);
    try {
        for (int k = 0; k < 100000; ++k) sim.step();
        FAIL() << "expected a NumericalError";
    } catch (const NumericalError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("left the domain"), std::string::npos) << msg;
        EXPECT_NE(msg.find("body 'water'"), std::string::npos) << msg;
        EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
        EXPECT_NE(msg.find("likely cause"), std::string::npos) << msg;
    }
}

TEST(Simulation, WallSamplesFollowTheirBody) {
    Simulation sim(small_tank_with_paddle());
    for (int k = 0; k < 20; ++k) sim.step();
    // Steps move only the vertices near particles; sync_walls moves the rest (for output).
    sim.sync_walls();
    const auto& walls = sim.walls();
    const auto& s = walls.samples();
    const auto& paddle = walls.bodies()[1];
    ASSERT_TRUE(paddle.moving());
    const Pose pose = paddle.motion->pose(sim.time());
    // Every vertex is at its pose, and its velocity is the motion's.
    for (std::size_t v = 0; v < paddle.vertices.size(); ++v) {
        EXPECT_LT(norm(paddle.vertices[v] - pose.apply(paddle.rest_mesh.vertices[v])), 1e-12);
    }
    // Active samples (near particles) sit on the moving paddle's surface at the half step.
    std::size_t checked = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s.body[k] != 1) continue;
        const double x = s.position[k].x;
        EXPECT_GT(x, 0.14 - 0.011);
        EXPECT_LT(x, 0.17 + 0.011);
        ++checked;
    }
    EXPECT_GT(checked, 0u);
    EXPECT_GT(sim.neighbour_rebuilds(), 0u);
}

namespace {
// Runs to 0.015 s, in which body 0 flies out of the domain: every one of its particles is
// removed and counted, and only body 1's stay.
void expect_body_zero_removed(Simulation& sim) {
    const std::size_t start = sim.particles().size();
    std::size_t leaving = 0;
    for (const std::int32_t b : sim.particles()[sim.fields().body]) leaving += b == 0;
    while (sim.time() < 0.015) sim.step();
    EXPECT_EQ(sim.removed_particles(), leaving);
    EXPECT_EQ(sim.particles().size(), start - leaving);
    for (const std::int32_t b : sim.particles()[sim.fields().body]) EXPECT_EQ(b, 1);
}
}  // namespace

using test_files::escape_scene;

TEST(Simulation, SolidParticlesThatLeaveTheDomainAreRemovedNotAFailure) {
    Simulation sim(load_scene_text(escape_scene, "escape.toml", "."));
    expect_body_zero_removed(sim);
}

// The count of removed particles is part of the checkpoint: a run resumed after some left
// reports the same total as one that was never stopped.
TEST(Simulation, ResumedRunKeepsItsCountOfRemovedParticles) {
    const auto file = std::filesystem::temp_directory_path() / "bolus_sim_removed_ckpt.bin";
    Simulation first(load_scene_text(escape_scene, "escape.toml", "."));
    while (first.removed_particles() == 0) first.step();
    while (first.time() < 0.009) first.step();
    const std::size_t removed_before = first.removed_particles();
    save_checkpoint(file, first.particles(), first.checkpoint_state());
    first.request_rebuild();
    while (first.time() < 0.015) first.step();

    Simulation resumed(load_scene_text(escape_scene, "escape.toml", "."));
    resumed.restore(load_checkpoint(file, resumed.particles()));
    EXPECT_EQ(resumed.removed_particles(), removed_before);
    while (resumed.time() < 0.015) resumed.step();
    EXPECT_EQ(resumed.removed_particles(), first.removed_particles());
    EXPECT_EQ(resumed.particles().size(), first.particles().size());
    std::filesystem::remove(file);
}

// A drop thrown out of the domain: with remove_escaped_fluid its particles are removed and
// counted, and the rest of the fluid runs on; without, the first one out stops the run as a leak.
// A lone particle thrown at a drop from 17.5 mm (a torn particle thrown across the mouth): while
// nothing is within its reach it may travel further than the skin between list builds, so the
// lists are built about a fifth as often as the skin alone allows, and it still meets the drop
// as it does with the lists built every step (skin 0).
TEST(Simulation, AStrayParticleTravelsFurtherBetweenListBuildsAndStillMeetsTheDrop) {
    const std::string text = R"(
[scene]
name = "stray"
[simulation]
spacing = 0.001
max_speed = 2
gravity = [0, 0, 0]
domain_min = [-0.02, -0.02, -0.02]
domain_max = [0.02, 0.02, 0.02]
SKIN
[[fluid]]
name = "stray"
initial_velocity = [-2, 0, 0]
region = { shape = "box", min = [0.0152, 0.0002, 0.0002], max = [0.0158, 0.0008, 0.0008] }
[[fluid]]
name = "drop"
region = { shape = "sphere", center = [-0.0045, 0.0005, 0.0005], radius = 0.0025 }
)";
    const auto scene = [&](const std::string& skin) {
        std::string t = text;
        t.replace(t.find("SKIN"), 4, skin);
        return load_scene_text(t, "stray.toml", ".");
    };
    Simulation sim(scene(""));
    Simulation every_step(scene("skin = 0"));
    const auto stray_of = [](const Simulation& s) {
        const auto body = s.particles()[s.fields().body];
        for (std::size_t i = 0; i < body.size(); ++i)
            if (body[i] == 0) return i;
        return body.size();
    };
    ASSERT_EQ(std::count(sim.particles()[sim.fields().body].begin(),
                         sim.particles()[sim.fields().body].end(), 0),
              1);
    // In flight: 13.6 mm to go before the drop is within its reach (the list radius plus the
    // stray margin, 3.9 mm), 65 um a step.
    std::size_t steps = 0;
    while (sim.time() < 0.006) {
        sim.step();
        ++steps;
    }
    const std::size_t in_flight = sim.neighbour_rebuilds();
    // The skin alone (0.26 mm, 65 um a step) would build every second step; the stray margin
    // (four skins) lets it go ten.
    EXPECT_LT(static_cast<double>(in_flight), static_cast<double>(steps) / 6) << steps;
    EXPECT_GT(in_flight, 3u);

    // Then in step with the other run, through the hit and the rebound.
    while (every_step.time() < sim.time()) every_step.step();
    ASSERT_EQ(every_step.time(), sim.time());
    while (sim.time() < 0.012) {
        sim.step();
        every_step.step();
    }
    ASSERT_NEAR(every_step.time(), sim.time(), 1e-12);
    const Vec3 v = sim.particles()[sim.fields().velocity][stray_of(sim)];
    const Vec3 v_every = every_step.particles()[every_step.fields().velocity][stray_of(every_step)];
    // It has bounced off the drop (-2 m/s before, +1.39 after), as with the lists built every
    // step: the same to 1e-4 m/s (the runs sort their particles at different steps, and the
    // hit magnifies the round-off).
    EXPECT_GT(v.x, 1.0);
    EXPECT_NEAR(norm(v - v_every), 0, 1e-4);
}

TEST(Simulation, FluidThatLeavesTheDomainIsRemovedOnlyWhenAsked) {
    const std::string text = R"(
[scene]
name = "drip"
[simulation]
spacing = 0.001
max_speed = 2
gravity = [0, 0, 0]
domain_min = [-0.01, -0.01, -0.01]
domain_max = [0.01, 0.01, 0.01]
REMOVE
[[fluid]]
name = "drop"
initial_velocity = [1, 0, 0]
region = { shape = "sphere", center = [0.0, 0, 0], radius = 0.002 }
[[fluid]]
name = "pool"
region = { shape = "sphere", center = [-0.006, 0, 0], radius = 0.002 }
)";
    const auto scene = [&](bool remove) {
        std::string t = text;
        t.replace(t.find("REMOVE"), 6, remove ? "remove_escaped_fluid = true" : "");
        return load_scene_text(t, "drip.toml", ".");
    };
    Simulation sim(scene(true));
    expect_body_zero_removed(sim);

    Simulation strict(scene(false));
    EXPECT_THROW(while (strict.time() < 0.015) strict.step(), NumericalError);
}

namespace {
// Two gel blocks side by side (their facing layers one spacing apart, as one lattice) moving
// apart at 0.5 m/s each. Returns the lowest pressure any particle reaches over 20 steps.
double lowest_pressure_of_parting_blocks(bool tension_free_separation) {
    const std::string text = fmt::format(R"(
[scene]
name = "parting"
[simulation]
spacing = 0.001
gravity = [0, 0, 0]
domain_min = [-0.05, -0.05, -0.05]
domain_max = [0.05, 0.05, 0.05]
[solid_numerics]
tension_free_separation = {}
[[material]]
name = "gel"
bulk_modulus = 1e5
shear_modulus = 1e4
[[solid]]
name = "left"
material = "gel"
initial_velocity = [-0.5, 0, 0]
region = {{ shape = "box", min = [-0.004, -0.003, -0.003], max = [0, 0.003, 0.003] }}
[[solid]]
name = "right"
material = "gel"
initial_velocity = [0.5, 0, 0]
region = {{ shape = "box", min = [0, -0.003, -0.003], max = [0.004, 0.003, 0.003] }}
)",
                                         tension_free_separation);
    Simulation sim(load_scene_text(text, "parting.toml", "."));
    double lowest = 0;
    for (int k = 0; k < 20; ++k) {
        sim.step();
        for (const double p : sim.particles()[sim.fields().pressure]) lowest = std::min(lowest, p);
    }
    return lowest;
}
}  // namespace

// Two bodies that move apart do not pull on each other (issue 3, part 5): the opening gap
// relieves compression but leaves no tension. Eq. 1 over every pair (the paper's literal
// form) puts the facing layers in tension as they part.
// A hardening gel bar (the jelly bean's K, G and Y, H = 10 Y) pulled by two grips to 6.5 %
// strain. With a strain at fracture of 0.1 it tears and lets go (two halves, the load gone);
// without one it is still whole and near its peak load. (Pulled further, the plain bar parts
// too, at 10-12 % strain: SPH's tensile instability, docs/validation.md.)
TEST(Simulation, PlasticBarTearsWhereItsPlasticStrainReachesTheStrainAtFracture) {
    struct Pulled {
        Simulation::FragmentReport fragments;
        double max_damage = 0, peak_load = 0, last_load = 0;
    };
    auto pull = [](double failure_strain) {
        const double dx = 0.5e-3, length = 12e-3, side = 3e-3, grip = 2e-3, speed = 0.1;
        SolidMaterial gel;
        gel.name = "gel";
        gel.density = 1200;
        gel.bulk_modulus = 3.15e6;
        gel.shear_modulus = 1.17e6;
        gel.yield_stress = 55.2e3;
        gel.hardening = 552e3;
        gel.failure_strain = failure_strain;
        Simulation sim(pulled_bar_scene(gel, dx, length, side, grip, speed));
        Pulled r;
        while (sim.time() < 0.065 * length / (2 * speed)) {
            sim.step();
            r.last_load = -sim.clamps()[1].force.x;  // the bar pulls the right grip back
            r.peak_load = std::max(r.peak_load, r.last_load);
        }
        r.fragments = sim.update_derived_fields();
        for (const double d : sim.particles()[sim.fields().damage])
            r.max_damage = std::max(r.max_damage, d);
        return r;
    };
    const Pulled torn = pull(0.1);
    EXPECT_GE(torn.fragments.count, 2u);
    EXPECT_LT(torn.fragments.largest_fraction, 0.75);  // parted across, not a chip off a grip
    EXPECT_EQ(torn.max_damage, 1.0);
    EXPECT_LT(std::abs(torn.last_load), 0.1 * torn.peak_load);
    const Pulled whole = pull(std::numeric_limits<double>::infinity());
    EXPECT_EQ(whole.fragments.count, 1u);
    EXPECT_EQ(whole.max_damage, 0.0);
    EXPECT_GT(whole.last_load, 0.8 * whole.peak_load);
    EXPECT_GT(whole.peak_load, 0.9 * torn.peak_load);  // the same bar until it tears
}

TEST(Simulation, PartingBodiesPutNeitherInTension) {
    const double with_rule = lowest_pressure_of_parting_blocks(true);
    const double without = lowest_pressure_of_parting_blocks(false);
    EXPECT_GE(with_rule, -1e-9);
    EXPECT_LT(without, -100.0);  // Pa: K = 1e5 Pa, a density drop of 0.1 % is -100 Pa
}

// Where the viscosity dominates the time step (2 xi mu / (h rho) >> c), eq. 5 alone gave
// lambda dt = 0.8 for the viscous term's checkerboard mode, beyond the predictor-corrector's
// bound of 2/3, and the mode grew from round-off by about 15 % a step until the lattice broke up
// (physics/time_step.hpp). A periodic block of a very viscous fluid, nudged by a small random
// velocity, must lose kinetic energy step after step.
TEST(Simulation, ViscousFluidAtItsOwnTimeStepDecaysInsteadOfGrowing) {
    SceneConfig s;
    s.name = "viscous-block";
    s.source_file = "test";
    s.spacing = 1e-3;
    s.gravity = {0, 0, 0};
    s.max_speed = 0.01;  // c = 0.1 m/s against 2 xi mu / (h rho) = 7.6 m/s
    s.domain_min = {0, 0, 0};
    s.domain_max = {0.008, 0.008, 0.008};
    s.periodic = {true, true, true};
    FluidConfig f;
    f.name = "syrup";
    f.viscosity = 1.0;
    f.hydrostatic_start = false;
    f.region.kind = ShapeConfig::Kind::box;
    f.region.min = s.domain_min;
    f.region.max = s.domain_max;
    s.fluids.push_back(f);
    Simulation sim(s);
    auto v = sim.particles()[sim.fields().velocity];
    ASSERT_EQ(v.size(), 512u);
    std::uint64_t state = 12345;  // a fixed pseudo-random nudge, 1 mm/s at most
    for (Vec3& vi : v)
        for (int a = 0; a < 3; ++a) {
            state = state * 6364136223846793005ull + 1442695040888963407ull;
            vi[a] = 1e-3 * (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5);
        }
    Vec3 mean{};  // without a drift, which no viscosity removes
    for (const Vec3& vi : v) mean += vi / static_cast<double>(v.size());
    for (Vec3& vi : v) vi -= mean;
    auto kinetic = [&] {
        double e = 0;
        for (const Vec3& vi : sim.particles()[sim.fields().velocity]) e += norm2(vi);
        return e;
    };
    const double start = kinetic();
    for (int k = 0; k < 300; ++k) sim.step();
    EXPECT_LT(kinetic(), 1e-3 * start);
    const auto rho = sim.particles()[sim.fields().density];
    const auto [lo, hi] = std::minmax_element(rho.begin(), rho.end());
    EXPECT_LT(*hi - *lo, 1.0);  // kg/m^3: the lattice held
}

namespace {
// A gel jelly bean (elastic, 0.9 mm spacing: 527 particles) floating free, its particles given
// an incompatible stress (an eigenstrain: part of it stays as residual stress once the body has
// relaxed, as in a bean the teeth let go). Returns the body's angular momentum about its centre
// and its kinetic energy after 0.03 s, and its elastic energy then.
struct FreeBody {
    double angular_momentum, kinetic_energy, elastic_energy;
};
FreeBody free_stressed_bean(bool torque_free) {
    const std::string text = fmt::format(R"(
[scene]
name = "free-bean"
[simulation]
spacing = 0.9e-3
gravity = [0, 0, 0]
domain_min = [-0.05, -0.05, -0.05]
domain_max = [0.05, 0.05, 0.05]
[solid_numerics]
torque_free_stress = {}
[[material]]
name = "gel"
bulk_modulus = 2.1e6
shear_modulus = 0.969e6
density = 1200
[[solid]]
name = "bean"
material = "gel"
region = {{ shape = "food", food = "jelly-bean", rotate = [20, 35, 10] }}
)",
                                         torque_free);
    Simulation sim(load_scene_text(text, "free-bean.toml", "."));
    ParticleStore& store = sim.particles();
    const auto x = store[sim.fields().position];
    const auto S = store[sim.fields().deviatoric_stress];
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double a = 15e3 * std::sin(x[i].x / 2e-3);
        const double b = 15e3 * std::cos(x[i].y / 3e-3 + x[i].z / 2e-3);
        Mat3 s;
        s(0, 1) = s(1, 0) = a;
        s(1, 2) = s(2, 1) = 0.5 * b;
        s(0, 0) = b, s(1, 1) = -0.5 * b, s(2, 2) = -0.5 * b;
        S[i] = s;
    }
    while (sim.time() < 0.03) sim.step();
    const auto xs = store[sim.fields().position];
    const auto v = store[sim.fields().velocity];
    const auto m = store[sim.fields().mass];
    Vec3 centre, L;
    double mass = 0;
    for (std::size_t i = 0; i < xs.size(); ++i) centre += m[i] * xs[i], mass += m[i];
    centre = (1 / mass) * centre;
    for (std::size_t i = 0; i < xs.size(); ++i) L += m[i] * cross(xs[i] - centre, v[i]);
    return {norm(L), sim.kinetic_energy(), sim.elastic_energy()};
}
}  // namespace

// With the corrected velocity gradient (the default) eq. 6's non-central pair forces let a free
// body that holds residual stress spin itself up: its angular momentum grows steadily from
// nothing, and its kinetic energy passes the elastic energy left in it (docs/validation.md, "A
// free body's spin"). With torque_free_stress the pairs conserve angular momentum to round-off
// and the body comes to rest. The round-off is the bond pass's single precision: 1.5e-14 kg m^2/s
// at 0.03 s (in double precision the pass left 1.7e-23), a millionth of the plain form's.
TEST(Simulation, AFreeStressedBodyDoesNotSpinItselfUpWithTorqueFreeStress) {
    const FreeBody plain = free_stressed_bean(false);
    const FreeBody fixed = free_stressed_bean(true);
    EXPECT_GT(plain.angular_momentum, 1e-8);  // kg m^2/s: 0.1 rad/s would be about 1e-12
    EXPECT_GT(plain.kinetic_energy, 0.1 * plain.elastic_energy);
    EXPECT_LT(fixed.angular_momentum, 1e-4 * plain.angular_momentum);
    EXPECT_LT(fixed.kinetic_energy, 1e-3 * fixed.elastic_energy);
    EXPECT_GT(fixed.elastic_energy, 0.0);  // it does hold residual stress
}
