// Solid bodies in scene files: materials (either pair of elastic constants), inclusions,
// clamps, probe regions, and the errors a user gets for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "bolus/core/error.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {
namespace {

const std::string base = R"(
[scene]
name = "s"
[simulation]
spacing = 0.001
gravity = [0, 0, 0]
domain_min = [-0.1, -0.1, -0.1]
domain_max = [0.1, 0.1, 0.1]
)";

SceneConfig load(const std::string& text) {
    return load_scene_text(text, "test.toml", "", {});
}

std::string error_of(const std::string& text) {
    try {
        load(text);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(SceneSolid, YoungsModulusAndPoissonRatioGiveKAndG) {
    const SceneConfig c = load(base + R"(
[[material]]
name = "rubber"
youngs_modulus = 2e6
poisson_ratio = 0.3
[[solid]]
material = "rubber"
region = { shape = "box", min = [0, 0, 0], max = [0.005, 0.005, 0.005] }
)");
    ASSERT_EQ(c.materials.size(), 1u);
    EXPECT_NEAR(c.materials[0].bulk_modulus, 2e6 / (3 * 0.4), 1e-6);
    EXPECT_NEAR(c.materials[0].shear_modulus, 2e6 / 2.6, 1e-6);
    EXPECT_NEAR(c.materials[0].youngs_modulus(), 2e6, 1e-6);
    EXPECT_FALSE(c.materials[0].plastic());
    EXPECT_FALSE(c.materials[0].brittle());
    // Default crack speed: 0.4 of the longitudinal wave speed.
    const auto& m = c.materials[0];
    EXPECT_NEAR(m.crack_speed,
                0.4 * std::sqrt((m.bulk_modulus + 4 * m.shear_modulus / 3) / m.density), 1e-12);
}

TEST(SceneSolid, ModuliMustBeExactlyOnePair) {
    const std::string e = error_of(base + R"(
[[material]]
name = "m"
bulk_modulus = 1e6
youngs_modulus = 2e6
)");
    EXPECT_NE(e.find("test.toml:"), std::string::npos) << e;
    EXPECT_NE(e.find("material[0].name"), std::string::npos) << e;
    EXPECT_NE(e.find("exactly one pair"), std::string::npos) << e;
}

TEST(SceneSolid, UnknownMaterialNamesTheChoices) {
    const std::string e = error_of(base + R"(
[[material]]
name = "gummy"
bulk_modulus = 1e6
shear_modulus = 5e5
[[solid]]
material = "gumy"
region = { shape = "sphere", center = [0, 0, 0], radius = 0.003 }
)");
    EXPECT_NE(e.find("solid[0].material"), std::string::npos) << e;
    EXPECT_NE(e.find("did you mean \"gummy\""), std::string::npos) << e;
}

TEST(SceneSolid, FailureStrainNeedsAYieldStress) {
    const std::string elastic = error_of(base + R"(
[[material]]
name = "m"
bulk_modulus = 1e6
shear_modulus = 5e5
failure_strain = 2
)");
    EXPECT_NE(elastic.find("test.toml:"), std::string::npos) << elastic;
    EXPECT_NE(elastic.find("material[0].failure_strain"), std::string::npos) << elastic;
    EXPECT_NE(elastic.find("yield_stress"), std::string::npos) << elastic;
    const std::string negative = error_of(base + R"(
[[material]]
name = "m"
bulk_modulus = 1e6
shear_modulus = 5e5
yield_stress = 5e4
failure_strain = -1
)");
    EXPECT_NE(negative.find("material[0].failure_strain"), std::string::npos) << negative;
    const SceneConfig ok = load(base + R"(
[[material]]
name = "m"
bulk_modulus = 1e6
shear_modulus = 5e5
yield_stress = 5e4
failure_strain = 2
)");
    EXPECT_EQ(ok.materials.at(0).failure_strain, 2.0);
    EXPECT_TRUE(ok.materials.at(0).tears());
}

TEST(SceneSolid, PoissonRatioOutOfRangeIsAnError) {
    const std::string e = error_of(base + R"(
[[material]]
name = "m"
youngs_modulus = 1e6
poisson_ratio = 0.5
)");
    EXPECT_NE(e.find("material[0].poisson_ratio"), std::string::npos) << e;
}

TEST(SceneSolid, InclusionsAndClampsReachTheParticles) {
    SceneConfig c = load(base + R"(
[[material]]
name = "soft"
bulk_modulus = 1e6
shear_modulus = 5e5
[[material]]
name = "hard"
bulk_modulus = 1e7
shear_modulus = 5e6
flaw_density = 1e26
[[solid]]
name = "cube"
material = "soft"
seed = 3
region = { shape = "box", min = [0, 0, 0], max = [0.01, 0.01, 0.01] }
[[solid.inclusion]]
material = "hard"
region = { shape = "sphere", center = [0.005, 0.005, 0.005], radius = 0.003 }
[[solid.clamp]]
region = { shape = "box", min = [-1, -1, -1], max = [1, 1, 0.002] }
velocity = [0, 0, -0.01]
)");
    Simulation sim(c);
    const auto& st = sim.particles();
    const auto& f = sim.fields();
    ASSERT_TRUE(f.material.valid());
    const auto x = st[f.position];
    const auto mat = st[f.material];
    const auto v = st[f.velocity];
    const auto m = st[f.mass];
    std::size_t hard = 0, held = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const bool inside = norm2(x[i] - Vec3{0.005, 0.005, 0.005}) < 0.003 * 0.003;
        EXPECT_EQ(mat[i], inside ? 1 : 0);
        hard += inside;
        if (x[i].z < 0.002) {
            EXPECT_EQ(v[i].z, -0.01);
            ++held;
        }
        EXPECT_NEAR(m[i], 1200.0 * 1e-9, 1e-15);  // both at the default density
    }
    EXPECT_GT(hard, 50u);
    EXPECT_EQ(held, 200u);  // two layers of 10 x 10
    // Only the brittle inclusion has flaws; every one of its particles at least one.
    const auto id = st[f.id];
    for (std::size_t i = 0; i < x.size(); ++i)
        EXPECT_EQ(sim.flaws().of(static_cast<std::uint32_t>(id[i])).empty(), mat[i] == 0);
    ASSERT_EQ(sim.clamps().size(), 1u);
    EXPECT_EQ(sim.clamps()[0].name, "cube_clamp0");
    sim.step();
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (st[f.clamped][i]) {
            EXPECT_EQ(st[f.velocity][i].z, -0.01);
        }
    }
}

// A 5 mm cube of the jelly baby's K 350 kPa variant (G 260 kPa), nothing else.
const std::string gel_cube = R"(
[[material]]
name = "gel"
density = 1200
bulk_modulus = 350e3
shear_modulus = 260e3
[[solid]]
name = "cube"
material = "gel"
region = { shape = "box", min = [0, 0, 0], max = [0.005, 0.005, 0.005] }
)";

TEST(SceneSolid, TheStepResolvesTheLongitudinalWaveNotOnlyTheBulkSoundSpeed) {
    // The jelly baby's K 350 kPa variant (G 260 kPa): eq. 8's c = sqrt(K / rho0) = 17.1 m/s,
    // the longitudinal wave sqrt((K + 4 G / 3) / rho0) = 24.1 m/s. Its chew blew up at
    // 0.5 h / c; without walls or fluid the step is eq. 13's at the faster speed.
    SceneConfig c = load(base + gel_cube);
    Simulation sim(c);
    const double c_p = std::sqrt((350e3 + 4.0 / 3.0 * 260e3) / 1200);
    EXPECT_NEAR(sim.materials()[0].wave_speed(), c_p, 1e-12);
    EXPECT_NEAR(sim.time_step(), c.solid_courant * sim.smoothing_length() / c_p, 1e-15);
    EXPECT_LT(sim.time_step(),
              0.75 * c.solid_courant * sim.smoothing_length() / sim.materials()[0].sound_speed());
}

TEST(SceneSolid, TheListSkinDefaultsByPhase) {
    // Left out, the skin is 0.05 of the support for solids alone and 0.1 with fluid; given, as
    // given.
    const std::string water = R"(
[[fluid]]
name = "water"
region = { shape = "box", min = [0.01, 0, 0], max = [0.015, 0.005, 0.005] }
)";
    const Simulation solid(load(base + gel_cube));
    EXPECT_NEAR(solid.list_skin(), 0.05 * 2 * solid.smoothing_length(), 1e-15);
    const Simulation mixed(load(base + gel_cube + water));
    EXPECT_NEAR(mixed.list_skin(), 0.1 * 2 * mixed.smoothing_length(), 1e-15);
    std::string given = base + gel_cube;
    given.insert(given.find("gravity"), "skin = 0.2\n");
    const Simulation set(load(given));
    EXPECT_NEAR(set.list_skin(), 0.2 * 2 * set.smoothing_length(), 1e-15);
}

TEST(SceneSolid, AnInclusionOrClampBesideTheBodyIsAnError) {
    // A region that takes none of the body's particles would give a run without the core or
    // the grip the scene describes: an error naming the solid and the part.
    const std::string solid = base + R"(
[[material]]
name = "soft"
bulk_modulus = 1e6
shear_modulus = 5e5
[[solid]]
name = "cube"
material = "soft"
region = { shape = "box", min = [0, 0, 0], max = [0.01, 0.01, 0.01] }
)";
    auto message = [](const std::string& text) -> std::string {
        try {
            Simulation sim(load(text));
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    };
    const std::string inclusion = message(solid + R"(
[[solid.inclusion]]
material = "soft"
region = { shape = "sphere", center = [0.05, 0.005, 0.005], radius = 0.003 }
)");
    EXPECT_NE(inclusion.find("solid 'cube': its inclusion 0 holds none of the body's particles"),
              std::string::npos)
        << inclusion;
    EXPECT_NE(inclusion.find("test.toml"), std::string::npos) << inclusion;
    const std::string clamp = message(solid + R"(
[[solid.clamp]]
region = { shape = "box", min = [-1, -1, -1], max = [1, 1, -0.002] }
)");
    EXPECT_NE(clamp.find("solid 'cube': its clamp 0 holds none"), std::string::npos) << clamp;
}

TEST(SceneSolid, ASceneWithoutParticlesIsAnError) {
    const std::string text = base + R"(
[[wall]]
box = { min = [0, 0, 0], max = [0.01, 0.01, 0.01] }
)";
    EXPECT_THROW(Simulation(load(text)), InputError);
}

}  // namespace
}  // namespace bolus
