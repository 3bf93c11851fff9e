// The solid validation cases (../shared/validation/README.md): Gray et al.'s oscillating plate
// and colliding rubber rings, elastic and elastic-perfectly plastic cylinders squeezed between
// mesh platens, and a brittle bar pulled apart.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numbers>

#include "bolus/core/error.hpp"
#include "bolus/sim/simulation.hpp"
#include "bolus/validation/validation.hpp"

namespace bolus {
namespace {

constexpr double pi = std::numbers::pi;

ShapeConfig ring_region(Vec3 center, double outer, double inner, double length) {
    ShapeConfig s;
    s.kind = ShapeConfig::Kind::cylinder;
    s.center = center;
    s.axis = {0, 0, 1};
    s.radius = outer;
    s.inner_radius = inner;
    s.length = length;
    return s;
}

// The mean velocity of one body's particles.
Vec3 body_velocity(const Simulation& sim, int body) {
    const auto v = sim.particles()[sim.fields().velocity];
    const auto b = sim.particles()[sim.fields().body];
    Vec3 sum{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
        if (b[i] == body) {
            sum += v[i];
            ++n;
        }
    return n ? sum / static_cast<double>(n) : sum;
}

WallConfig platen(std::string name, Vec3 min, Vec3 max, double speed) {
    WallConfig w;
    w.name = std::move(name);
    w.source = WallConfig::Source::box;
    w.box_min = min;
    w.box_max = max;
    if (speed != 0) {
        w.motion.translation[2].kind = ProfileConfig::Kind::ramp;
        w.motion.translation[2].rate = -speed;
        w.motion.translation[2].start_time = 0;
    }
    return w;
}

// The mean z of the particles that started within one spacing of z0 (the specimen's ends, as
// an extensometer sees them).
double mean_z(const Simulation& sim, const std::vector<char>& member) {
    const auto x = sim.particles()[sim.fields().position];
    const auto id = sim.particles()[sim.fields().id];
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (member[id[i]]) {
            sum += x[i].z;
            ++n;
        }
    return sum / static_cast<double>(n);
}

}  // namespace

CompressionResult validate_compression(CaseSize size, bool plastic) {
    const double dx = size == CaseSize::quick ? 0.5e-3 : 0.25e-3;
    const double radius = 6e-3, length = 12e-3;
    // A jelly-bean gel (MODEL.md experiment 2): K 3.15 MPa, G 1.17 MPa, rho 1200, Y 55.2 kPa.
    SolidMaterial gel;
    gel.name = "gel";
    gel.density = 1200;
    gel.bulk_modulus = 3.15e6;
    gel.shear_modulus = 1.17e6;
    if (plastic) gel.yield_stress = 55.2e3;
    const double E = gel.youngs_modulus(), A0 = pi * radius * radius;
    // Slow against the bar's wave transit (4 L0 / c_bar = 0.9 ms): 1 % strain per 3 ms elastic.
    const double speed = plastic ? 0.1 : 0.04;
    const double final_strain = plastic ? 0.32 : 0.03;
    SceneConfig s;
    s.name = plastic ? "plastic-compression" : "elastic-compression";
    s.source_file = "validation:" + s.name;
    s.spacing = dx;
    s.gravity = {0, 0, 0};
    s.max_speed = speed;
    s.domain_min = {-0.03, -0.03, -0.01};
    s.domain_max = {0.03, 0.03, 0.03};
    s.materials.push_back(gel);
    SolidConfig specimen;
    specimen.name = "specimen";
    specimen.material = "gel";
    specimen.region.kind = ShapeConfig::Kind::cylinder;
    specimen.region.center = {0, 0, 0.5 * length};
    specimen.region.axis = {0, 0, 1};
    specimen.region.radius = radius;
    specimen.region.length = length;
    s.solids.push_back(specimen);
    // Frictionless mesh platens: their faces at the specimen's ends, dx / 2 from the end layers.
    const double w = 2.5 * radius;
    s.walls.push_back(platen("base", {-w, -w, -4 * dx}, {w, w, 0}, 0));
    s.walls.push_back(platen("ram", {-w, -w, length}, {w, w, length + 4 * dx}, speed));
    Simulation sim(s);

    const auto x0 = sim.particles()[sim.fields().position];
    std::vector<char> bottom(x0.size(), 0), top(x0.size(), 0);
    for (std::size_t i = 0; i < x0.size(); ++i) {
        bottom[i] = x0[i].z < dx;
        top[i] = x0[i].z > length - dx;
    }
    const double gauge0 = mean_z(sim, top) - mean_z(sim, bottom);
    CompressionResult r;
    r.youngs_modulus = E;
    r.area = A0;
    r.length = length;
    // Samples of (platen travel, extensometer shortening, force on the ram).
    const double t_end = final_strain * length / speed;
    const int samples = plastic ? 64 : 30;
    for (int k = 1; k <= samples; ++k) {
        while (sim.time() < t_end * k / samples) sim.step();
        CompressionResult::Sample q;
        q.travel = speed * sim.time();
        q.shortening = gauge0 - (mean_z(sim, top) - mean_z(sim, bottom));
        q.force = sim.wall_force()[1].z;
        r.samples.push_back(q);
    }
    r.particles = sim.particles().size();
    r.steps = sim.step_count();
    {
        // The radius of the middle slice, from its second moment (R^2 / 2 for a full disc).
        const auto x = sim.particles()[sim.fields().position];
        double z_mid = 0.5 * (mean_z(sim, top) + mean_z(sim, bottom)), sum = 0;
        std::size_t n = 0;
        for (const Vec3& p : x)
            if (std::abs(p.z - z_mid) < 0.5 * dx) {
                sum += p.x * p.x + p.y * p.y;
                ++n;
            }
        r.middle_radius = n ? std::sqrt(2 * sum / static_cast<double>(n)) + 0.0 : 0.0;
        if (std::getenv("DEBUG_LAYERS")) {
            const auto ep = sim.particles()[sim.fields().plastic_strain];
            const auto P = sim.particles()[sim.fields().pressure];
            std::vector<double> r2(64, 0), e(64, 0), pr(64, 0), rmax(64, 0);
            std::vector<int> cnt(64, 0);
            for (std::size_t i = 0; i < x.size(); ++i) {
                int k = std::clamp(static_cast<int>(x[i].z / dx), 0, 63);
                r2[k] += x[i].x * x[i].x + x[i].y * x[i].y;
                rmax[k] = std::max(rmax[k], std::sqrt(x[i].x * x[i].x + x[i].y * x[i].y));
                e[k] += ep[i];
                pr[k] += P[i];
                ++cnt[k];
            }
            for (int k = 0; k < 64; ++k)
                if (cnt[k])
                    fmt::print("layer {:2d} n {:4d} R {:.3f} Rmax {:.3f} eps_p {:.3f} p {:.0f}\n", k, cnt[k],
                               1e3 * std::sqrt(2 * r2[k] / cnt[k]), 1e3 * rmax[k], e[k] / cnt[k], pr[k] / cnt[k]);
        }
    }
    r.max_plastic_strain = 0;
    if (plastic)
        for (double e : sim.particles()[sim.fields().plastic_strain])
            r.max_plastic_strain = std::max(r.max_plastic_strain, e);
    return r;
}

// Gray, Monaghan & Swift (2001), sec. 5.2: two rubber rings (radii 3 and 4 cm, centres 10 cm
// apart, rho 1010, c0 852 m/s, G = 0.22 rho c0^2) meet at 0.059 c0 each. In plane strain: a
// slab periodic along z, six layers thick (wider than two supports, so no particle meets its
// own image twice).
RingsResult validate_rubber_rings(CaseSize size, double artificial_stress) {
    const double dx = size == CaseSize::quick ? 1e-3 : 0.5e-3;
    const double rho = 1010, c0 = 852, speed = 0.059 * c0;
    SceneConfig s;
    s.name = "rubber-rings";
    s.source_file = "validation:rubber-rings";
    s.spacing = dx;
    s.gravity = {0, 0, 0};
    s.max_speed = speed;
    const double depth = 6 * dx;
    s.domain_min = {-0.2, -0.1, 0};
    s.domain_max = {0.2, 0.1, depth};
    s.periodic = {false, false, true};
    s.artificial_stress.coefficient = artificial_stress;
    SolidMaterial rubber;
    rubber.name = "rubber";
    rubber.density = rho;
    rubber.bulk_modulus = rho * c0 * c0;
    rubber.shear_modulus = 0.22 * rho * c0 * c0;
    s.materials.push_back(rubber);
    for (int side : {-1, 1}) {
        SolidConfig ring;
        ring.name = side < 0 ? "left" : "right";
        ring.material = "rubber";
        ring.region = ring_region({side * 0.05, 0, 0.5 * depth}, 0.04, 0.03, depth);
        ring.initial_velocity = {-side * speed, 0, 0};
        s.solids.push_back(ring);
    }
    Simulation sim(s);
    RingsResult r;
    const double e0 = sim.kinetic_energy() + sim.elastic_energy();
    double p_scale = 0;
    {
        const auto v = sim.particles()[sim.fields().velocity];
        const auto m = sim.particles()[sim.fields().mass];
        for (std::size_t i = 0; i < v.size(); ++i) p_scale += m[i] * norm(v[i]);
    }
    // Contact after (2 cm) / (2 * 50 m/s) = 0.2 ms; the rings rebound by about 1 ms.
    const double t_end = 1.4e-3;
    double worst_momentum = 0;
    while (sim.time() < t_end) {
        sim.step();
        worst_momentum = std::max(worst_momentum, norm(sim.momentum()) / p_scale);
        if (sim.step_count() % 200 == 0) {
            const double e = sim.kinetic_energy() + sim.elastic_energy();
            r.worst_energy_error = std::max(r.worst_energy_error, std::abs(e - e0) / e0);
        }
    }
    const double e1 = sim.kinetic_energy() + sim.elastic_energy();
    r.worst_energy_error = std::max(r.worst_energy_error, std::abs(e1 - e0) / e0);
    r.final_energy_error = (e1 - e0) / e0;
    r.momentum_error = worst_momentum;
    const auto fragments = sim.update_derived_fields();
    r.fragments = fragments.count;
    r.largest_fraction = fragments.largest_fraction;
    r.left_velocity = body_velocity(sim, 0).x;
    r.right_velocity = body_velocity(sim, 1).x;
    r.particles = sim.particles().size();
    r.steps = sim.step_count();
    return r;
}

}  // namespace bolus
