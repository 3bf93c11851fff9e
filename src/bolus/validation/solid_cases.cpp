// The solid validation cases (../shared/validation/README.md): Gray et al.'s oscillating plate
// and colliding rubber rings, elastic and elastic-perfectly plastic cylinders squeezed between
// mesh platens, and a brittle bar pulled apart.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>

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

// The mean of a vector field (position, velocity) over one body's particles; zero for none.
Vec3 body_mean(const Simulation& sim, std::span<const Vec3> field, int body) {
    const auto b = sim.particles()[sim.fields().body];
    Vec3 sum{};
    std::size_t n = 0;
    for (std::size_t i = 0; i < field.size(); ++i)
        if (b[i] == body) {
            sum += field[i];
            ++n;
        }
    return n ? sum / static_cast<double>(n) : sum;
}

Vec3 body_velocity(const Simulation& sim, int body) {
    return body_mean(sim, sim.particles()[sim.fields().velocity], body);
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

// The jelly-bean gel of MODEL.md's experiment 2, elastic: K 3.15 MPa, G 1.17 MPa, rho 1200.
SolidMaterial jelly_bean_gel() {
    SolidMaterial gel;
    gel.name = "gel";
    gel.density = 1200;
    gel.bulk_modulus = 3.15e6;
    gel.shear_modulus = 1.17e6;
    return gel;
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

double uniaxial_compression_stress(double bulk_modulus, double shear_modulus, double strain) {
    const double K = bulk_modulus, G = shear_modulus;
    const double ez = std::log(1 - strain);  // ln lambda_z
    // S_rr - P = (2 G / 3) (er - ez) - K (exp(-(ez + 2 er)) - 1), rising in er: Newton from the
    // small-strain er = -nu ez.
    const double nu = (3 * K - 2 * G) / (6 * K + 2 * G);
    double er = -nu * ez;
    for (int it = 0; it < 50; ++it) {
        const double inverse_J = std::exp(-(ez + 2 * er));
        const double f = (2 * G / 3) * (er - ez) - K * (inverse_J - 1);
        const double step = f / (2 * G / 3 + 2 * K * inverse_J);
        er -= step;
        if (std::abs(step) < 1e-15) break;
    }
    const double P = K * (std::exp(-(ez + 2 * er)) - 1);
    return 3 * P * std::exp(2 * er);
}

CompressionResult validate_compression(CaseSize size, bool plastic, bool shepard_stress,
                                       bool total_lagrangian) {
    const double dx = size == CaseSize::quick ? 0.5e-3 : 0.25e-3;
    const double radius = 6e-3, length = 12e-3;
    SolidMaterial gel = jelly_bean_gel();
    if (plastic) gel.yield_stress = 55.2e3;  // the bean's Y
    const double E = gel.youngs_modulus(), A0 = pi * radius * radius;
    // Slow against the bar's wave transit (4 L0 / c_bar = 0.9 ms): 1 % strain per 3 ms elastic.
    const double speed = plastic ? 0.1 : 0.04;
    const double final_strain = plastic ? 0.32 : 0.03;
    SceneConfig s;
    s.name = plastic ? "plastic-compression" : "elastic-compression";
    s.source_file = "validation:" + s.name;
    s.shepard_stress = shepard_stress;
    s.total_lagrangian = total_lagrangian;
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

    // The end layers, by particle id (the store is sorted spatially: slot i is not id i).
    const auto x0 = sim.particles()[sim.fields().position];
    const auto id0 = sim.particles()[sim.fields().id];
    std::vector<char> bottom(x0.size(), 0), top(x0.size(), 0);
    // And the layers a quarter of the length in from each end: a gauge clear of the platens.
    std::vector<char> inner_bottom(x0.size(), 0), inner_top(x0.size(), 0);
    const double z_quarter = (std::floor(0.25 * length / dx) + 0.5) * dx;  // a layer's centre
    for (std::size_t i = 0; i < x0.size(); ++i) {
        bottom[id0[i]] = x0[i].z < dx;
        top[id0[i]] = x0[i].z > length - dx;
        inner_bottom[id0[i]] = std::abs(x0[i].z - z_quarter) < 0.25 * dx;
        inner_top[id0[i]] = std::abs(x0[i].z - (length - z_quarter)) < 0.25 * dx;
    }
    const double gauge0 = mean_z(sim, top) - mean_z(sim, bottom);
    const double inner_gauge0 = mean_z(sim, inner_top) - mean_z(sim, inner_bottom);
    CompressionResult r;
    r.spacing = dx;
    r.yield_stress = gel.yield_stress;
    r.bulk_modulus = gel.bulk_modulus;
    r.shear_modulus = gel.shear_modulus;
    r.youngs_modulus = E;
    r.area = A0;
    r.length = length;
    r.inner_gauge = inner_gauge0;
    // Samples of (platen travel, extensometer shortening, force on the ram).
    const double t_end = final_strain * length / speed;
    const int samples = plastic ? 64 : 30;
    for (int k = 1; k <= samples; ++k) {
        while (sim.time() < t_end * k / samples) sim.step();
        CompressionResult::Sample q;
        q.travel = speed * sim.time();
        q.shortening = gauge0 - (mean_z(sim, top) - mean_z(sim, bottom));
        q.inner_shortening = inner_gauge0 - (mean_z(sim, inner_top) - mean_z(sim, inner_bottom));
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
    }
    r.max_plastic_strain = 0;
    if (plastic)
        for (double e : sim.particles()[sim.fields().plastic_strain])
            r.max_plastic_strain = std::max(r.max_plastic_strain, e);
    return r;
}

double open_sector(const Simulation& sim, int body) {
    const auto x = sim.particles()[sim.fields().position];
    const auto b = sim.particles()[sim.fields().body];
    const Vec3 c = body_mean(sim, x, body);  // no particles: every bin empty, 360
    constexpr int bins = 72;
    std::vector<char> filled(bins, 0);
    for (std::size_t i = 0; i < x.size(); ++i)
        if (b[i] == body) {
            const double a = std::atan2(x[i].y - c.y, x[i].x - c.x);  // [-pi, pi]
            filled[std::clamp(static_cast<int>((a + pi) / (2 * pi) * bins), 0, bins - 1)] = 1;
        }
    int widest = 0, run = 0;
    for (int k = 0; k < 2 * bins; ++k) {  // twice round, for a gap across the seam
        run = filled[k % bins] ? 0 : run + 1;
        widest = std::max(widest, std::min(run, bins));
    }
    return widest * 360.0 / bins;
}

// Gray, Monaghan & Swift (2001), sec. 5.2: two rubber rings (radii 3 and 4 cm, centres 10 cm
// apart, rho 1010, c0 852 m/s, G = 0.22 rho c0^2) meet at 0.059 c0 each. In plane strain: a
// slab periodic along z, six layers thick (wider than two supports, so no particle meets its
// own image twice).
RingsResult validate_rubber_rings(CaseSize size, double artificial_stress, bool total_lagrangian) {
    const double dx = size == CaseSize::quick ? 1e-3 : 0.5e-3;
    const double rho = 1010, c0 = 852, speed = 0.059 * c0;
    SceneConfig s;
    s.name = "rubber-rings";
    s.source_file = "validation:rubber-rings";
    s.spacing = dx;
    s.gravity = {0, 0, 0};
    s.max_speed = speed;
    const double depth = 6 * dx;
    s.domain_min = {-0.4, -0.4, 0};
    s.domain_max = {0.4, 0.4, depth};
    s.periodic = {false, false, true};
    s.artificial_stress.coefficient = artificial_stress;
    s.total_lagrangian = total_lagrangian;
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
    // Gray et al. (2001) keep the artificial viscosity's heat as thermal energy: the energy that
    // must be conserved is the kinetic, the elastic and that heat.
    auto energy = [&] {
        return sim.kinetic_energy() + sim.elastic_energy() + sim.artificial_viscosity_heat();
    };
    const double e0 = energy();
    double p_scale = 0;
    {
        const auto v = sim.particles()[sim.fields().velocity];
        const auto m = sim.particles()[sim.fields().mass];
        for (std::size_t i = 0; i < v.size(); ++i) p_scale += m[i] * norm(v[i]);
    }
    // Contact after (2 cm) / (2 * 50 m/s) = 0.2 ms. The rings are still closing at 1.4 ms (4 m/s
    // each, measured) and move apart from about 2 ms (9 m/s each at 2.4 ms), so the case runs
    // past the rebound.
    const double t_end = 2.5e-3;
    double worst_momentum = 0;
    while (sim.time() < t_end) {
        try {
            sim.step();
        } catch (const NumericalError& e) {  // without artificial stress the rings may blow up
            r.failure = e.what();
            break;
        }
        worst_momentum = std::max(worst_momentum, norm(sim.momentum()) / p_scale);
        if (sim.step_count() % 200 == 0)
            r.worst_energy_error = std::max(r.worst_energy_error, std::abs(energy() - e0) / e0);
    }
    const double e1 = energy();
    r.worst_energy_error = std::max(r.worst_energy_error, std::abs(e1 - e0) / e0);
    r.final_energy_error = (e1 - e0) / e0;
    r.heat_fraction = sim.artificial_viscosity_heat() / e0;
    r.final_mechanical_error = r.final_energy_error - r.heat_fraction;
    r.momentum_error = worst_momentum;
    const auto fragments = sim.update_derived_fields();
    r.fragments = fragments.count;
    r.largest_fraction = fragments.largest_fraction;
    r.open_sector = std::max(open_sector(sim, 0), open_sector(sim, 1));
    r.left_velocity = body_velocity(sim, 0).x;
    r.right_velocity = body_velocity(sim, 1).x;
    r.particles = sim.particles().size();
    r.steps = sim.step_count();
    return r;
}

}  // namespace bolus

namespace bolus {

SceneConfig pulled_bar_scene(const SolidMaterial& material, double dx, double length, double side,
                             double grip, double speed) {
    SceneConfig s;
    s.name = "pulled-bar";
    s.source_file = "validation:pulled-bar";
    s.spacing = dx;
    s.gravity = {0, 0, 0};
    s.max_speed = speed;
    s.domain_min = {-0.2, -0.2, -0.2};
    s.domain_max = {0.2, 0.2, 0.2};
    s.materials.push_back(material);
    SolidConfig bar;
    bar.name = "bar";
    bar.material = material.name;
    bar.region.kind = ShapeConfig::Kind::box;
    bar.region.min = {-0.5 * length - grip, -0.5 * side, -0.5 * side};
    bar.region.max = {0.5 * length + grip, 0.5 * side, 0.5 * side};
    for (int end : {-1, 1}) {
        ClampConfig c;
        c.region.kind = ShapeConfig::Kind::box;
        c.region.min = {end < 0 ? -length : 0.5 * length, -side, -side};
        c.region.max = {end < 0 ? -0.5 * length : length, side, side};
        c.velocity = {end * speed, 0, 0};
        bar.clamps.push_back(c);
    }
    s.solids.push_back(bar);
    return s;
}

// A brittle bar (the hoop candy's material, MODEL.md experiment 4: K 12.5 MPa, G 5.8 MPa,
// m 9, C_g 45 m/s) pulled apart by two grips at 0.05 m/s each (strain rate 5 /s).
BrittleBarResult validate_brittle_bar(CaseSize size, double flaw_density, std::uint64_t seed,
                                      bool total_lagrangian) {
    const double dx = size == CaseSize::quick ? 0.5e-3 : 0.25e-3;
    const double length = 20e-3, side = 4e-3, grip = 3e-3, speed = 0.05;
    SolidMaterial candy;
    candy.name = "candy";
    candy.density = 1200;
    candy.bulk_modulus = 12.5e6;
    candy.shear_modulus = 5.8e6;
    candy.flaw_density = flaw_density;
    candy.weibull_modulus = 9;
    candy.crack_speed = 45;
    SceneConfig s = pulled_bar_scene(candy, dx, length, side, grip, speed);
    s.name = "brittle-bar";
    s.source_file = "validation:brittle-bar";
    s.solids[0].seed = seed;
    s.total_lagrangian = total_lagrangian;
    Simulation sim(s);
    BrittleBarResult r;
    const double area = side * side;
    // Until the grips have opened 4 % of the length (beyond the strain of the weakest flaws of
    // every k tried), or 0.3 ms after the load fell below a tenth of its peak (broken).
    const double t_end = 0.04 * length / (2 * speed);
    while (sim.time() < t_end) {
        sim.step();
        const double load = -sim.clamps()[1].force.x;  // the bar pulls the right grip back
        if (load > r.peak_load) {
            r.peak_load = load;
            r.peak_time = sim.time();
        }
        if (load < 0.1 * r.peak_load && sim.time() > r.peak_time + 3e-4) break;
    }
    r.peak_stress = r.peak_load / area;
    const auto fragments = sim.update_derived_fields();
    r.fragments = fragments.count;
    const auto damage = sim.particles()[sim.fields().damage];
    const auto x = sim.particles()[sim.fields().position];
    double sum = 0;
    for (std::size_t i = 0; i < damage.size(); ++i) {
        r.max_damage = std::max(r.max_damage, damage[i]);
        sum += damage[i];
        if (damage[i] >= 1) r.crack_x.push_back(x[i].x);
    }
    r.mean_damage = sum / static_cast<double>(damage.size());
    r.particles = sim.particles().size();
    r.steps = sim.step_count();
    return r;
}

}  // namespace bolus

namespace bolus {

// Gray et al. (2001), sec. 5.1: a plate (L 0.2 m, H 0.02 m, rho 1000, E 2 MPa, nu 0.3975)
// clamped at one end, started in its first bending mode (kL = 1.875) with the tip at V_f c0.
// Plane strain (a slab periodic along z), so the thin-plate period uses E / (1 - nu^2).
PlateResult validate_oscillating_plate(CaseSize size, double vf, bool shepard_stress,
                                       bool total_lagrangian) {
    const double L = 0.2, H = 0.02, rho = 1000, E = 2e6, nu = 0.3975;
    const double dx = H / (size == CaseSize::quick ? 6 : 10);
    SolidMaterial m;
    m.name = "plate";
    m.density = rho;
    m.bulk_modulus = E / (3 * (1 - 2 * nu));
    m.shear_modulus = E / (2 * (1 + nu));
    const double c0 = m.sound_speed();
    SceneConfig s;
    s.name = "oscillating-plate";
    s.source_file = "validation:oscillating-plate";
    s.shepard_stress = shepard_stress;
    s.total_lagrangian = total_lagrangian;
    s.total_lagrangian = total_lagrangian;
    s.spacing = dx;
    s.gravity = {0, 0, 0};
    s.max_speed = vf * c0;
    const double depth = 6 * dx;
    s.domain_min = {-0.1, -0.2, 0};
    s.domain_max = {0.4, 0.2, depth};
    s.periodic = {false, false, true};
    s.materials.push_back(m);
    SolidConfig plate;
    plate.name = "plate";
    plate.material = "plate";
    plate.region.kind = ShapeConfig::Kind::box;
    plate.region.min = {-4 * dx, -0.5 * H, 0};
    plate.region.max = {L, 0.5 * H, depth};
    ClampConfig clamp;
    clamp.region.kind = ShapeConfig::Kind::box;
    clamp.region.min = {-5 * dx, -H, -1};
    clamp.region.max = {0, H, 1};
    plate.clamps.push_back(clamp);
    s.solids.push_back(plate);
    Simulation sim(s);

    const double kL = 1.875, k = kL / L;
    auto mode = [&](double x) {
        return (std::cos(kL) + std::cosh(kL)) * (std::cosh(k * x) - std::cos(k * x)) +
               (std::sin(kL) - std::sinh(kL)) * (std::sinh(k * x) - std::sin(k * x));
    };
    const auto x0 = sim.particles()[sim.fields().position];
    const auto v0 = sim.particles()[sim.fields().velocity];
    const auto id0 = sim.particles()[sim.fields().id];
    std::vector<char> tip(x0.size(), 0);
    for (std::size_t i = 0; i < x0.size(); ++i) {
        if (x0[i].x > 0) v0[i].y = vf * c0 * mode(x0[i].x) / mode(L);
        tip[id0[i]] = x0[i].x > L - 1.5 * dx;
    }
    PlateResult r;
    const double omega = std::sqrt(E * H * H * std::pow(k, 4) / (12 * rho * (1 - nu * nu)));
    r.theory_period = 2 * pi / omega;
    // The tip's mean y; its zero crossings (two a period) give the period.
    auto tip_y = [&] {
        const auto x = sim.particles()[sim.fields().position];
        const auto id = sim.particles()[sim.fields().id];
        double y = 0;
        int n = 0;
        for (std::size_t i = 0; i < x.size(); ++i)
            if (tip[id[i]]) {
                y += x[i].y;
                ++n;
            }
        return y / n;
    };
    double previous = 0, first = -1, last = -1;
    int crossings = 0;
    const double t_end = 2.2 * r.theory_period * 1.3;
    while (sim.time() < t_end) {
        sim.step();
        const double y = tip_y();
        r.max_amplitude = std::max(r.max_amplitude, std::abs(y));
        if ((previous > 0 && y <= 0) || (previous < 0 && y >= 0)) {
            if (first < 0)
                first = sim.time();
            else {
                ++crossings;
                last = sim.time();
            }
        }
        previous = y;
    }
    r.period = crossings > 0 ? 2 * (last - first) / crossings : 0;
    r.half_periods = crossings;
    const auto fragments = sim.update_derived_fields();
    r.fragments = fragments.count;
    r.particles = sim.particles().size();
    r.steps = sim.step_count();
    return r;
}

namespace {

CaseResult relative(std::string name, std::string quantity, double measured, double reference,
                    double tolerance_percent, std::string detail) {
    const double error =
        reference != 0 ? 100 * std::abs(measured - reference) / std::abs(reference) : 1e300;
    return {std::move(name), std::move(quantity), error, tolerance_percent, "%", std::move(detail)};
}

// The least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace

std::vector<CaseResult> plate_cases(CaseSize size) {
    // The paper's form at both amplitudes, at V_f = 0.05 the two options beyond the paper that
    // answer the plate's softness (docs/validation.md, "Why free surfaces are soft"), and the
    // total Lagrangian form at V_f = 0.01 too (5.6 % long at the quick size, 3.1 % at the full:
    // docs/validation.md, "The plate's error budget").
    struct Variant {
        double vf;
        bool shepard_stress, total_lagrangian;
    };
    std::vector<CaseResult> out;
    for (const Variant v :
         {Variant{0.05, false, false}, Variant{0.01, false, false}, Variant{0.05, true, false},
          Variant{0.05, false, true}, Variant{0.01, false, true}}) {
        const PlateResult p =
            validate_oscillating_plate(size, v.vf, v.shepard_stress, v.total_lagrangian);
        const char* option = v.shepard_stress     ? "with shepard_stress: "
                             : v.total_lagrangian ? "with total_lagrangian: "
                                                  : "";
        out.push_back(relative(
            "plate", fmt::format("{}period at V_f = {} vs thin-plate theory", option, v.vf),
            p.period, p.theory_period, v.vf > 0.02 ? 10 : 5,
            fmt::format("period {:.4f} s over {} half periods, theory {:.4f} s (E/(1-nu^2)); tip "
                        "amplitude {:.1f} mm; {} fragment(s); {} particles, {} steps",
                        p.period, p.half_periods, p.theory_period, 1e3 * p.max_amplitude,
                        p.fragments, p.particles, p.steps)));
    }
    return out;
}

std::vector<CaseResult> rings_cases(CaseSize size) {
    std::vector<CaseResult> out;
    {
        const RingsResult with = validate_rubber_rings(size, 0.3);
        const RingsResult without = validate_rubber_rings(size, 0.0);
        out.push_back({"rings", "pieces after rebound, artificial stress 0.3 (2 wanted)",
                       std::abs(static_cast<double>(with.fragments) - 2), 0, "pieces",
                       fmt::format("{} fragments, largest {:.2f} of the volume; mean x velocity "
                                   "{:.1f} / {:.1f} m/s (started +-50.3); {} particles, {} steps",
                                   with.fragments, with.largest_fraction, with.left_velocity,
                                   with.right_velocity, with.particles, with.steps)});
        out.push_back({"rings", "rings whole: widest empty sector about a ring's centre",
                       with.open_sector, 0, "degrees",
                       "a ring cut once is still one fragment, but it opens; 5-degree bins"});
        out.push_back({"rings", "momentum drift |sum m v| / sum m|v0|", with.momentum_error, 1e-12,
                       "", "the pair forces are antisymmetric: round-off only"});
        out.push_back(
            {"rings", "energy change (kinetic + elastic + artificial-viscosity heat)",
             100 * with.worst_energy_error, 2, "%",
             fmt::format("final {:+.2f} %, worst {:.2f} %; the heat is {:.1f} % of the energy at "
                         "t = 0 (kinetic + elastic alone: {:+.1f} %)",
                         100 * with.final_energy_error, 100 * with.worst_energy_error,
                         100 * with.heat_fraction, 100 * with.final_mechanical_error)});
        // Gray's 0.3 does not hold off the tensile instability here (docs/validation.md, "Bars
        // pulled in tension"). At 0.6 the rings rebound whole, but whether one then parts in two
        // turns on round-off (docs/validation.md). Reported beside, not instead.
        // A variant's pieces, with how whole, how fast and how well it kept its energy.
        auto pieces = [](std::string quantity, const RingsResult& r) -> CaseResult {
            return {
                "rings",
                std::move(quantity),
                std::abs(static_cast<double>(r.fragments) - 2),
                0,
                "pieces",
                fmt::format("{} fragments, largest {:.2f}, widest empty sector {:.0f} degrees; "
                            "mean x velocity {:.1f} / {:.1f} m/s; energy change with the heat "
                            "{:+.1f} % (worst {:.1f} %), without {:+.1f} %; {} steps",
                            r.fragments, r.largest_fraction, r.open_sector, r.left_velocity,
                            r.right_velocity, 100 * r.final_energy_error,
                            100 * r.worst_energy_error, 100 * r.final_mechanical_error, r.steps)};
        };
        out.push_back(pieces("pieces after rebound, artificial stress 0.6 (2 wanted)",
                             validate_rubber_rings(size, 0.6)));
        // The bonds in total Lagrangian form (beyond the paper): no tensile instability to hold
        // off, so no artificial stress.
        const RingsResult total = validate_rubber_rings(size, 0.0, true);
        out.push_back(pieces("with total_lagrangian: pieces after rebound (2 wanted)", total));
        out.push_back({"rings", "with total_lagrangian: energy change (kinetic + elastic + heat)",
                       100 * total.worst_energy_error, 2, "%",
                       fmt::format("final {:+.2f} %; the heat is {:.1f} % of the energy at t = 0",
                                   100 * total.final_energy_error, 100 * total.heat_fraction)});
        const bool differs = !without.failure.empty() || without.fragments != with.fragments;
        out.push_back({"rings", "artificial stress matters: pieces without it differ",
                       differs ? 0.0 : 1.0, 0, "",
                       without.failure.empty()
                           ? fmt::format("without artificial stress: {} fragments, largest {:.2f}",
                                         without.fragments, without.largest_fraction)
                           : "without artificial stress the run failed: " +
                                 without.failure.substr(0, without.failure.find('\n'))});
    }
    return out;
}

CaseResult elastic_squeeze_case(CaseSize size, bool total_lagrangian) {
    const CompressionResult c = validate_compression(size, false, false, total_lagrangian);
    // The slope over the last two thirds of the loading (1-3 % strain), once the start-up wave
    // has passed, against the slope of the law's exact curve over the same strains. E A0 / L0 is
    // that curve's slope at zero strain only: over 1-3 % it is 4.9 % steeper (the area grows,
    // the log strain and 1 / J), and comparing with E A0 / L0 would take that for an error.
    const double gauge = c.length - c.spacing;  // between the end layers' centres
    auto law = [&](double strain) {             // the exact force at a nominal strain
        return c.area * uniaxial_compression_stress(c.bulk_modulus, c.shear_modulus, strain);
    };
    std::vector<double> shortening, inner, travel, force, exact, exact_inner;
    for (std::size_t k = c.samples.size() / 3; k < c.samples.size(); ++k) {
        const CompressionResult::Sample& q = c.samples[k];
        shortening.push_back(q.shortening);
        inner.push_back(q.inner_shortening);
        travel.push_back(q.travel);
        force.push_back(q.force);
        exact.push_back(law(q.shortening / gauge));
        exact_inner.push_back(law(q.inner_shortening / c.inner_gauge));
    }
    const double k_linear = c.youngs_modulus * c.area / gauge;
    const double k = slope(shortening, force), k_exact = slope(shortening, exact);
    // The middle half alone, away from the contact's own compliance at the ends.
    const double inner_ratio = slope(inner, force) / slope(inner, exact_inner);
    return relative(
        "elastic-squeeze",
        fmt::format("{}force / shortening slope vs the elastic law's exact one",
                    total_lagrangian ? "with total_lagrangian: " : ""),
        k, k_exact, 5,
        fmt::format("slope {:.4g} N/m against {:.4g} N/m (shortening between the end layers, "
                    "1-3 % strain), which is {:.4f} of E A0 / L0 ({:.4g} N/m, the slope at zero "
                    "strain); ours {:.4f} of E A0 / L0; against the platen travel {:.4f} (penalty "
                    "contact in series); the middle half alone {:.4f} of the exact slope; {} "
                    "particles, {} steps",
                    k, k_exact, k_exact / k_linear, k_linear, k / k_linear,
                    slope(travel, force) / k_linear, inner_ratio, c.particles, c.steps));
}

CaseResult plastic_squeeze_case(CaseSize size, bool shepard_stress, bool total_lagrangian) {
    const CompressionResult c = validate_compression(size, true, shepard_stress, total_lagrangian);
    double worst = 0, at = 0;
    for (const auto& q : c.samples) {
        const double reduction = q.travel / c.length;
        if (reduction < 0.03 || reduction > 0.30) continue;  // past yield, to 30 %
        const double ref = c.yield_stress * c.area * c.length / (c.length - q.travel);
        const double e = 100 * std::abs(q.force - ref) / ref;
        if (e > worst) {
            worst = e;
            at = reduction;
        }
    }
    return {"plastic-squeeze",
            shepard_stress     ? "with shepard_stress: force vs sigma_y A0 L0 / L, 3-30 %"
            : total_lagrangian ? "with total_lagrangian: force vs sigma_y A0 L0 / L, 3-30 %"
                               : "force vs sigma_y A0 L0 / L, 3-30 % reduction",
            worst,
            5,
            "%",
            fmt::format("worst at {:.0f} % height reduction; max plastic strain {:.2f}; {} "
                        "particles, {} steps",
                        100 * at, c.max_plastic_strain, c.particles, c.steps)};
}

std::vector<CaseResult> brittle_bar_cases(CaseSize size) {
    std::vector<CaseResult> out;
    {
        std::vector<double> mean_load;
        std::string loads;
        std::size_t min_fragments = 1000;
        for (double k : {1e24, 1e26, 1e28}) {
            double sum = 0;
            for (std::uint64_t seed : {1, 2, 3}) {
                const BrittleBarResult b = validate_brittle_bar(size, k, seed);
                sum += b.peak_load;
                if (k >= 1e26) min_fragments = std::min(min_fragments, b.fragments);
            }
            mean_load.push_back(sum / 3);
            loads += fmt::format("k {:.0e}: {:.2f} N  ", k, sum / 3);
        }
        const bool falls = mean_load[0] > mean_load[1] && mean_load[1] > mean_load[2];
        out.push_back({"brittle-bar", "failure load falls as flaw density k rises",
                       falls ? 0.0 : 1.0, 0, "", "mean peak load over seeds 1-3: " + loads});
        out.push_back(
            {"brittle-bar", "fewest pieces at k >= 1e26 (at least 2 wanted)",
             min_fragments >= 2 ? 0.0 : 1.0, 0, "",
             fmt::format("fewest fragments over k 1e26, 1e28 and three seeds: {}", min_fragments)});
        const BrittleBarResult a = validate_brittle_bar(size, 1e26, 7);
        const BrittleBarResult b = validate_brittle_bar(size, 1e26, 7);
        const bool same = a.peak_load == b.peak_load && a.mean_damage == b.mean_damage &&
                          a.fragments == b.fragments;
        out.push_back({"brittle-bar", "same seed, same result (bitwise)", same ? 0.0 : 1.0, 0, "",
                       fmt::format("peak {:.6g} / {:.6g} N, mean damage {:.6g} / {:.6g}",
                                   a.peak_load, b.peak_load, a.mean_damage, b.mean_damage)});
    }
    return out;
}

SlidingBlockResult validate_sliding_block(CaseSize size, double friction, double angle_deg,
                                          WallViscosity wall_viscosity) {
    const double dx = size == CaseSize::quick ? 1e-3 : 0.5e-3;
    const double g = 9.81, angle = angle_deg * pi / 180;
    // The jelly-bean gel on a flat mesh floor; gravity tilted by the angle instead of the floor,
    // so that the slide runs along x.
    SolidMaterial gel = jelly_bean_gel();
    gel.wall_friction = friction;
    SceneConfig s;
    s.name = "sliding-block";
    s.source_file = "validation:sliding-block";
    s.spacing = dx;
    s.wall_viscosity = wall_viscosity != WallViscosity::off;
    s.wall_viscosity_normal = wall_viscosity == WallViscosity::normal;
    s.gravity = {g * std::sin(angle), 0, -g * std::cos(angle)};
    s.max_speed = 0.5;
    s.domain_min = {-0.02, -0.02, -0.01};
    s.domain_max = {0.06, 0.02, 0.02};
    s.materials.push_back(gel);
    SolidConfig block;
    block.name = "block";
    block.material = "gel";
    block.region.kind = ShapeConfig::Kind::box;
    block.region.min = {-4e-3, -4e-3, 0};
    block.region.max = {4e-3, 4e-3, 4e-3};
    s.solids.push_back(block);
    s.walls.push_back(platen("floor", {-0.015, -0.01, -4 * dx}, {0.05, 0.01, 0}, 0));
    Simulation sim(s);

    // The block's mean velocity along the slope from t0 on, once the drop onto the penalty has
    // rung down; its slope is the acceleration.
    constexpr double t0 = 0.02, t_end = 0.1;
    constexpr int samples = 40;
    std::vector<double> t, v;
    double x0 = 0;
    for (int k = 0; k <= samples; ++k) {
        const double at = t0 + (t_end - t0) * k / samples;
        while (sim.time() < at) sim.step();
        t.push_back(sim.time());
        v.push_back(body_velocity(sim, 0).x);
        const double x = body_mean(sim, sim.particles()[sim.fields().position], 0).x;
        if (k == 0) x0 = x;
        if (k == samples) {
            SlidingBlockResult r;
            r.acceleration = slope(t, v);
            r.coulomb_acceleration =
                std::max(g * (std::sin(angle) - friction * std::cos(angle)), 0.0);
            r.displacement = x - x0;
            r.free_displacement = 0.5 * g * std::sin(angle) * (t.back() - t0) * (t.back() - t0);
            r.particles = sim.particles().size();
            r.steps = sim.step_count();
            return r;
        }
    }
    return {};
}

std::vector<CaseResult> friction_cases(CaseSize size) {
    std::vector<CaseResult> out;
    auto option = [](WallViscosity v) {
        return v == WallViscosity::off ? "without the wall viscosity"
                                       : "with the wall viscosity on the normal";
    };
    auto slide = [&](double mu, double angle, WallViscosity v) {
        const SlidingBlockResult r = validate_sliding_block(size, mu, angle, v);
        out.push_back(relative(
            "sliding-block",
            fmt::format("{}, acceleration at mu {} on a {} degree slope vs g (sin - mu cos)",
                        option(v), mu, angle),
            r.acceleration, r.coulomb_acceleration, 5,
            fmt::format("{:.4f} m/s^2 against {:.4f}; {} particles, {} steps", r.acceleration,
                        r.coulomb_acceleration, r.particles, r.steps)));
    };
    // The creep against a frictionless slide over the same time, in per cent.
    auto held = [&](std::string quantity, double mu, double angle, WallViscosity v) {
        const SlidingBlockResult r = validate_sliding_block(size, mu, angle, v);
        out.push_back({"sliding-block", std::move(quantity),
                       100 * std::abs(r.displacement) / r.free_displacement, 2, "%",
                       fmt::format("moved {:.2f} um in 0.08 s, frictionless {:.2f} mm; "
                                   "acceleration {:.4f} m/s^2; {} particles, {} steps",
                                   1e6 * r.displacement, 1e3 * r.free_displacement, r.acceleration,
                                   r.particles, r.steps)});
    };
    for (const WallViscosity v : {WallViscosity::off, WallViscosity::normal}) {
        slide(0, 30, v);    // frictionless
        slide(0.3, 30, v);  // tan 30 = 0.58 > 0.3: slides at g (sin - 0.3 cos)
        held(fmt::format("{}, held at mu 0.3 on a 10 degree slope (tan 10 < 0.3): its slide "
                         "against a frictionless one",
                         option(v)),
             0.3, 10, v);
    }
    // The paper's solid-wall pairs in eq. 6's viscous sum: Pi acts on every sample the particle
    // moves towards, ahead of it as well as below, so it is a no-slip drag (the paper's intent).
    held(
        "with the paper's wall viscosity and mu 0, held on a 30 degree slope (no-slip): its "
        "slide against a frictionless one",
        0, 30, WallViscosity::paper);
    return out;
}

std::vector<CaseResult> validate_solids(CaseSize size) {
    std::vector<CaseResult> out;
    for (auto&& group :
         {guarded_cases("plate", [&] { return plate_cases(size); }),
          guarded_cases("rubber rings", [&] { return rings_cases(size); }),
          guarded_cases("elastic squeeze",
                        [&] {
                            return std::vector<CaseResult>{elastic_squeeze_case(size),
                                                           elastic_squeeze_case(size, true)};
                        }),
          guarded_cases("plastic squeeze",
                        [&] {
                            return std::vector<CaseResult>{plastic_squeeze_case(size, false),
                                                           plastic_squeeze_case(size, true),
                                                           plastic_squeeze_case(size, false, true)};
                        }),
          guarded_cases("brittle bar", [&] { return brittle_bar_cases(size); }),
          guarded_cases("sliding block", [&] { return friction_cases(size); })})
        out.insert(out.end(), group.begin(), group.end());
    return out;
}

}  // namespace bolus
