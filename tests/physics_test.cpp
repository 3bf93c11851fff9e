// Reference values and invariants of the per-pair physics: Tait EOS, the wall penalty, the
// time-step rule, and the pair sums (momentum conservation, rest state).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bolus/integrate/predictor_corrector.hpp"
#include "bolus/physics/fluid_pair.hpp"
#include "bolus/physics/rates.hpp"
#include "bolus/physics/tait.hpp"
#include "bolus/physics/time_step.hpp"
#include "bolus/physics/wall_penalty.hpp"

using namespace bolus;

TEST(Tait, ReferenceValues) {
    const TaitParams p{1000, 20, 7};
    EXPECT_DOUBLE_EQ(tait_pressure(1000, p), 0.0);
    // P0 = rho0 c^2 / gamma; at 1 % compression P = P0 (1.01^7 - 1).
    EXPECT_NEAR(tait_pressure(1010, p), 1000 * 400 / 7.0 * (std::pow(1.01, 7) - 1), 1e-9);
    EXPECT_NEAR(tait_density(tait_pressure(1003, p), p), 1003, 1e-9);
    const TaitParams q{1000, 20, 3.5};
    EXPECT_NEAR(tait_pressure(1010, q), 1000 * 400 / 3.5 * (std::pow(1.01, 3.5) - 1), 1e-9);
}

TEST(WallPenalty, ShapeAndRange) {
    const PenaltyParams p{2.0, 0.01, 12, 4};
    EXPECT_EQ(penalty_acceleration(0.01, p), 0.0);
    EXPECT_EQ(penalty_acceleration(0.02, p), 0.0);
    // Repulsive and growing as the particle closes in; capped (finite) behind the wall.
    double last = 0;
    for (double d = 0.0099; d > 0.0076; d -= 0.0002) {
        const double a = penalty_acceleration(d, p);
        EXPECT_GT(a, last);
        last = a;
    }
    const double at_half = penalty_acceleration(0.005, p);
    const double ratio = 1 / 0.75;
    EXPECT_NEAR(at_half, 2.0 / 0.0075 * (std::pow(ratio, 12) - std::pow(ratio, 4)), 1e-6 * at_half);
    EXPECT_EQ(penalty_acceleration(0.007, p), at_half);
    EXPECT_EQ(penalty_acceleration(-0.002, p), at_half);
    EXPECT_EQ(penalty_acceleration(-0.006, p), 0.0);  // beyond r0 / 2 behind: another side
}

TEST(WallPenalty, PotentialIsTheIntegralOfTheForce) {
    // -dPhi/dd = R everywhere in range (the cap included), by central differences, and the
    // combined evaluation agrees with the separate ones.
    const PenaltyParams p{2.0, 0.01, 12, 4};
    for (double d = -0.0045; d < 0.0099; d += 0.00031) {
        const double e = 1e-7;
        const double dphi = (penalty_potential(d + e, p) - penalty_potential(d - e, p)) / (2 * e);
        EXPECT_NEAR(-dphi, penalty_acceleration(d, p), 1e-5 * penalty_acceleration(0.0075, p)) << d;
        const PenaltyValue v = penalty_value(d, p);
        EXPECT_NEAR(v.acceleration, penalty_acceleration(d, p), 1e-9 * std::abs(v.acceleration));
        EXPECT_NEAR(v.potential, penalty_potential(d, p), 1e-9 * std::abs(v.potential) + 1e-15);
    }
    EXPECT_EQ(int_pow(1.5, 12), std::pow(1.5, 12));
}

TEST(WallPenalty, StiffnessIsTheSlopeOfTheForce) {
    // -dR/dd by central differences between the cap and r0; 0 where R is held or out of range;
    // at r0 it is the spring of the fixed time-step limit, D (p1 - p2) / r0^2.
    const PenaltyParams p{2.0, 0.01, 12, 4};
    for (double d = 0.0076; d < 0.0099; d += 0.00013) {
        const double e = 1e-8;
        const double slope =
            (penalty_acceleration(d - e, p) - penalty_acceleration(d + e, p)) / (2 * e);
        EXPECT_NEAR(penalty_value(d, p).stiffness, slope, 1e-5 * slope) << d;
    }
    EXPECT_NEAR(penalty_value(0.01 - 1e-12, p).stiffness, 2.0 * 8 / (0.01 * 0.01), 1e-3);
    EXPECT_EQ(penalty_value(0.007, p).stiffness, 0.0);
    EXPECT_EQ(penalty_value(-0.002, p).stiffness, 0.0);
    EXPECT_EQ(penalty_value(0.011, p).stiffness, 0.0);
    // 29 times stiffer at 0.81 r0 than at r0: why a pinched particle needs its own step.
    EXPECT_GT(penalty_value(0.0081, p).stiffness, 25 * 2.0 * 8 / (0.01 * 0.01));
}

TEST(WallPenalty, TangentialWeightSumsToOneOverAPlane) {
    // Samples on a square grid of spacing ds, each standing for ds^2: the weights sum to ~1.
    for (double ds : {0.3, 0.5, 0.8}) {
        double sum = 0;
        for (int i = -20; i <= 20; ++i)
            for (int j = -20; j <= 20; ++j)
                sum += ds * ds *
                       tangential_weight_density(std::hypot(i * ds + 0.1, j * ds - 0.05), 1.0);
        EXPECT_NEAR(sum, 1.0, 0.01) << "ds = " << ds;
    }
}

TEST(WallPenalty, TangentialKernelMatchesTheFunctions) {
    const TangentialKernel k(0.7);
    for (double t = 0; t < 1.5; t += 0.037) {
        EXPECT_NEAR(k.at(t).first, tangential_weight_density(t, 0.7), 1e-12);
        EXPECT_NEAR(k.at(t).second, tangential_weight_slope(t, 0.7), 1e-12);
        const double e = 1e-6;
        if (t <= e || std::abs(t - 0.7) <= e) continue;
        const double fd =
            (tangential_weight_density(t + e, 0.7) - tangential_weight_density(t - e, 0.7)) /
            (2 * e);
        EXPECT_NEAR(k.at(t).second, fd, 1e-6);
    }
}

TEST(TimeStep, ViscousLimitOfEq5) {
    // Inviscid: 0.5 h / c; very viscous (mu 1 Pa s, rho 1000 kg/m^3): 0.5 h / (2 xi nu / h).
    EXPECT_DOUBLE_EQ(viscous_courant_step(0.01, 10, 4.963, 0, 0.5), 0.5 * 0.01 / 10);
    EXPECT_NEAR(viscous_courant_step(0.01, 0, 4.963, 1.0 / 1000, 0.5),
                0.5 * 0.01 / (2 * 4.963 * 1.0 / (0.01 * 1000)), 1e-15);
    EXPECT_NEAR(force_step(0.01, 100), 0.25 * 0.01, 1e-15);
    // The viscous diffusion limit h^2 / (8 xi nu), half of eq. 5's viscous limit.
    EXPECT_NEAR(viscous_diffusion_step(0.01, 4.963, 1.0 / 1000), 0.01 * 0.01 * 1000 / (8 * 4.963),
                1e-15);
    EXPECT_EQ(viscous_diffusion_step(0.01, 4.963, 0), std::numeric_limits<double>::infinity());
}

// The predictor-corrector damps v' = -lambda v stably only for lambda dt < 2/3, the bound the
// viscous diffusion limit keeps a margin from (physics/time_step.hpp).
TEST(TimeStep, PredictorCorrectorDampsDecayBelowTwoThirds) {
    auto amplitude_after = [](double lambda_dt) {
        std::vector<Vec3> x{{0, 0, 0}}, v{{1, 0, 0}}, a{{-lambda_dt, 0, 0}}, a_prev = a;
        std::vector<double> rho{1}, d{0}, d_prev{0};
        std::vector<Vec3> xh(1), vh(1);
        std::vector<double> rhoh(1);
        for (int step = 0; step < 400; ++step) {
            const IntegratorState s{x, v, rho, a, d, a_prev, d_prev};
            predict_half_step(s, HalfStep{xh, vh, rhoh}, 1.0);
            a_prev = a;
            a[0] = -lambda_dt * vh[0];  // the rate at the half step, dt = 1
            correct_full_step(IntegratorState{x, v, rho, a, d, a_prev, d_prev}, 1.0, {});
        }
        return std::abs(v[0].x);
    };
    EXPECT_LT(amplitude_after(0.45), 1e-6);  // the limit's lambda dt
    EXPECT_LT(amplitude_after(0.64), 1e-1);
    EXPECT_GT(amplitude_after(0.70), 1e3);  // eq. 5's 0.80 is beyond it
}

namespace {

struct Cloud {
    std::vector<Vec3> x, v;
    std::vector<double> rho, p, m, mu, rho0;
};

Cloud random_cloud(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    Cloud c;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8 && c.x.size() < n; ++k) {
                c.x.push_back(Vec3{double(i), double(j), double(k)} * 0.01 +
                              Vec3{u(rng), u(rng), u(rng)} * 0.002);
                c.v.push_back(Vec3{u(rng), u(rng), u(rng)});
                c.rho.push_back(1000 + 10 * u(rng));
                c.p.push_back(1000 * u(rng));
                c.m.push_back(1e-3 * (1 + 0.1 * u(rng)));
                c.mu.push_back(0.01 * (1.5 + u(rng)));
                c.rho0.push_back(1000);
            }
    return c;
}

// A cubic lattice of 8 x 8 x 8 particles 0.01 m apart, at rest, rho 1000, no pressure.
Cloud lattice_cloud() {
    Cloud c = random_cloud(512, 8);
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        c.x[i] = Vec3{double(i / 64), double((i / 8) % 8), double(i % 8)} * 0.01;
        c.v[i] = {0, 0, 0};
        c.p[i] = 0;
        c.rho[i] = 1000;
        c.m[i] = 1e-3;
    }
    return c;
}
constexpr std::size_t lattice_centre = 3 * 64 + 3 * 8 + 3;

// The half neighbour lists of a cloud (support 2h) and empty wall lists.
struct CloudLists {
    NeighbourLists pairs, wall_pairs;
};
CloudLists lists_without_walls(const std::vector<Vec3>& x, double h) {
    const PeriodicBox box;
    CellGrid grid, empty_grid;
    grid.build(x, 2 * h, box);
    empty_grid.build({}, 1.0, box);
    CloudLists l;
    l.pairs.build(x, grid, 2 * h, box, true);
    l.wall_pairs.build_cross(x, {}, {}, empty_grid, 2 * h, box);
    return l;
}

// The rates of a cloud with no walls: {acceleration, density rate}.
std::pair<std::vector<Vec3>, std::vector<double>> rates_without_walls(const Cloud& c,
                                                                      const RateSettings& s) {
    const CloudLists l = lists_without_walls(c.x, s.h);
    std::vector<Vec3> a(c.x.size()), drift(s.xsph > 0 ? c.x.size() : 0);
    std::vector<double> drho(c.x.size());
    Rates r{a, drho, drift, {}, {}, {}, {}, {}};
    RateWorkspace work;
    evaluate_rates({c.x, c.v, c.rho, c.p, c.m, c.mu, c.rho0}, SolidView{}, l.pairs, WallView{},
                   l.wall_pairs, s, r, work);
    return {a, drho};
}

// The rates of a cloud of one solid body with no walls, its pressures and deviatoric stresses
// given: the acceleration, density rate and dS / dt.
struct SolidRates {
    std::vector<Vec3> a;
    std::vector<double> drho;
    std::vector<Mat3> dS;
    std::vector<Vec3> drift;  // the XSPH drift
    double heating = 0;       // Rates::artificial_viscosity_heating
};
SolidRates solid_rates_without_walls(const Cloud& c, const std::vector<double>& pressure,
                                     const std::vector<Mat3>& deviatoric, double shear_modulus,
                                     const RateSettings& s,
                                     const std::vector<std::int32_t>& bodies = {}) {
    const std::size_t n = c.x.size();
    const std::vector<std::int32_t> material(n, 0);
    const std::vector<std::int32_t> body =
        bodies.empty() ? std::vector<std::int32_t>(n, 0) : bodies;
    const std::vector<double> damage(n, 0.0);
    const SolidView sv{material, body, deviatoric, damage, {{50.0, shear_modulus}}, {}, {}};
    const CloudLists l = lists_without_walls(c.x, s.h);
    SolidRates out{std::vector<Vec3>(n), std::vector<double>(n), std::vector<Mat3>(n),
                   std::vector<Vec3>(n)};
    Rates r{out.a, out.drho, out.drift, out.dS, {}, {}, {}, {}};
    RateWorkspace work;
    evaluate_rates({c.x, c.v, c.rho, pressure, c.m, c.mu, c.rho0}, sv, l.pairs, WallView{},
                   l.wall_pairs, s, r, work);
    out.heating = r.artificial_viscosity_heating;
    return out;
}

// The settings of the solid tests on the lattice block: h = 1.3 dx, no gravity and no artificial
// stress.
RateSettings lattice_solid_settings() {
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.sound_speed = 10;
    s.gravity = {0, 0, 0};
    s.artificial_stress.coefficient = 0;
    return s;
}
}  // namespace

TEST(Rates, ParticlePairsConserveMomentum) {
    // Without walls and gravity the pair forces are antisymmetric: sum m_a a_a = 0.
    Cloud c = random_cloud(512, 7);
    const PeriodicBox box;
    CellGrid grid;
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.sound_speed = 10;
    s.gravity = {0, 0, 0};
    s.box = box;
    grid.build(c.x, 2 * s.h, box);
    NeighbourLists pairs, wall_pairs;
    pairs.build(c.x, grid, 2 * s.h, box, true);
    CellGrid empty_grid;
    empty_grid.build({}, 1.0, box);
    wall_pairs.build_cross(c.x, {}, {}, empty_grid, 2 * s.h, box);
    std::vector<Vec3> a(c.x.size());
    std::vector<double> drho(c.x.size());
    Rates r{a, drho, {}, {}, {}, {}, {}, {}};
    RateWorkspace work;
    const ParticleView view{c.x, c.v, c.rho, c.p, c.m, c.mu, c.rho0};
    for (KernelKind k : {KernelKind::cubic_spline, KernelKind::wendland_c2}) {
        s.kernel = k;
        evaluate_rates(view, SolidView{}, pairs, WallView{}, wall_pairs, s, r, work);
        Vec3 total{}, scale{};
        for (std::size_t i = 0; i < a.size(); ++i) {
            total += c.m[i] * a[i];
            scale += Vec3{std::abs(c.m[i] * a[i].x), std::abs(c.m[i] * a[i].y),
                          std::abs(c.m[i] * a[i].z)};
        }
        EXPECT_LT(norm(total), 1e-12 * norm(scale)) << kernel_name(k);
        EXPECT_GT(norm(scale), 0);
    }
}

TEST(Rates, VectorisedFluidPairsMatchThePairAtATimeLoop) {
    // The plain fluid runs its pairs in vectorised blocks; with XSPH on (which only adds a drift)
    // the same pairs run one at a time. The accelerations and density rates must agree to
    // round-off (the two loops may contract multiply-adds differently), with and without the
    // fluid artificial viscosity, for both kernels, and with particles of different viscosities
    // (the harmonic mean of eq. 2).
    const Cloud c = random_cloud(512, 11);
    for (KernelKind k : {KernelKind::cubic_spline, KernelKind::wendland_c2})
        for (double alpha : {0.0, 0.05}) {
            RateSettings s;
            s.kernel = k;
            s.h = 0.013;
            s.spacing = 0.01;
            s.sound_speed = 10;
            s.fluid_alpha = alpha;
            const auto [a_blocked, drho_blocked] = rates_without_walls(c, s);
            s.xsph = 0.5;
            const auto [a_scalar, drho_scalar] = rates_without_walls(c, s);
            double a_scale = 0, drho_scale = 0;
            for (std::size_t i = 0; i < c.x.size(); ++i) {
                a_scale = std::max(a_scale, norm(a_scalar[i]));
                drho_scale = std::max(drho_scale, std::abs(drho_scalar[i]));
            }
            double a_worst = 0, drho_worst = 0;
            for (std::size_t i = 0; i < c.x.size(); ++i) {
                a_worst = std::max(a_worst, norm(a_blocked[i] - a_scalar[i]) / a_scale);
                drho_worst =
                    std::max(drho_worst, std::abs(drho_blocked[i] - drho_scalar[i]) / drho_scale);
            }
            EXPECT_LT(a_worst, 1e-13) << kernel_name(k) << ", alpha " << alpha;
            EXPECT_LT(drho_worst, 1e-13) << kernel_name(k) << ", alpha " << alpha;
            EXPECT_GT(norm(a_blocked[lattice_centre]), 0);
        }
}

TEST(Rates, ShepardStressLetsAFreeSurfacedBlockTransmitItsStress) {
    // A cubic lattice block (8 x 8 x 8, h = 1.3 dx) of one solid body at rest under a uniform
    // uniaxial stress sigma_zz = -s: the force the upper half feels from the lower half, the sum
    // of m_a a_a over the upper half (its internal pairs cancel), should be sigma_zz times the
    // cross-section, 64 dx^2. The plain pair sum misses the partners beyond the four free side
    // faces and transmits about a quarter of a spacing less along every edge (12 % less here);
    // with shepard_stress the face layers' pairs are scaled by their Shepard sums and the block
    // transmits all but 2 % (its four edges, whose scale is capped below their 1 / S; 0.998
    // uncapped).
    Cloud c = lattice_cloud();
    const std::size_t n = c.x.size();
    const double s0 = 1e4, dx = 0.01;
    const std::vector<double> pressure(n, s0 / 3);
    std::vector<Mat3> deviatoric(n);
    for (Mat3& S : deviatoric) {
        S(0, 0) = S(1, 1) = s0 / 3;
        S(2, 2) = -2 * s0 / 3;
    }
    auto transmitted = [&](bool shepard) {
        RateSettings s;
        s.h = 0.013;
        s.spacing = dx;
        s.sound_speed = 10;
        s.gravity = {0, 0, 0};
        s.artificial_stress.coefficient = 0;
        s.shepard_stress = shepard;
        const SolidRates r = solid_rates_without_walls(c, pressure, deviatoric, 1e6, s);
        double force = 0;
        for (std::size_t i = 0; i < n; ++i)
            if (c.x[i].z > 3.5 * dx) force += c.m[i] * r.a[i].z;
        return force / (s0 * 64 * dx * dx);  // pushed up by the compressed half below
    };
    const double plain = transmitted(false), shepard = transmitted(true);
    EXPECT_NEAR(plain, 0.88, 0.02);
    EXPECT_NEAR(shepard, 0.982, 0.01);
}

// The power of a solid's stress forces, sum_a m_a v_a . a_a, must be minus the rate of its elastic
// energy, sum_a m_a (P_a / rho_a^2 d rho_a / dt + S_a : D_a / rho_a), for the pair sums to
// neither make nor destroy energy (with S_a : D_a = S_a : dS_a / dt / (2 G), the Jaumann rate's
// spin part being orthogonal to S). A lattice block with free faces, random velocities, pressures
// and deviatoric stresses, no artificial viscosity or stress: the paper's plain sums (eqs. 1, 6,
// 11-12) balance to round-off; the M^{-1}-corrected gradient, the default, does not, by about
// 1 % of the terms here (docs/validation.md, "Work-conjugate Shepard sums, tried").
TEST(Rates, PlainSolidSumsAreWorkConjugateAndTheCorrectedGradientIsNot) {
    Cloud c = lattice_cloud();
    const std::size_t n = c.x.size();
    const double G = 1e6;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> pressure(n);
    std::vector<Mat3> deviatoric(n);
    for (std::size_t i = 0; i < n; ++i) {
        c.v[i] = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
        pressure[i] = 1e4 * u(rng);
        Mat3 S;
        for (int a = 0; a < 3; ++a)
            for (int b = a; b < 3; ++b) S(a, b) = S(b, a) = 1e4 * u(rng);
        const double mean = (S(0, 0) + S(1, 1) + S(2, 2)) / 3;
        for (int a = 0; a < 3; ++a) S(a, a) -= mean;
        deviatoric[i] = S;
    }
    auto imbalance = [&](bool corrected) {
        RateSettings s = lattice_solid_settings();
        s.artificial_viscosity = {0.0, 0.0};
        s.gradient_correction = corrected;
        const SolidRates r = solid_rates_without_walls(c, pressure, deviatoric, G, s);
        double kinetic = 0, elastic = 0, scale = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double rho = c.rho[i];
            kinetic += c.m[i] * dot(c.v[i], r.a[i]);
            double s_ds = 0;
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) s_ds += deviatoric[i](x, y) * r.dS[i](x, y);
            const double e =
                c.m[i] * (pressure[i] / (rho * rho) * r.drho[i] + s_ds / (2 * G * rho));
            elastic += e;
            scale += std::abs(e);
        }
        return std::abs(kinetic + elastic) / scale;
    };
    EXPECT_LT(imbalance(false), 1e-12);
    EXPECT_GT(imbalance(true), 1e-3);
}

// With no stress and no pressure, Monaghan's artificial viscosity is the only force on a solid,
// and the heat it reports must be exactly what it takes out of the motion: the artificial
// viscosity heating equals minus the power sum_a m_a v_a . a_a, and is positive. A lattice block
// with random velocities (some pairs closing, some opening).
TEST(Rates, ArtificialViscosityHeatingIsThePowerItTakesFromTheMotion) {
    Cloud c = lattice_cloud();
    const std::size_t n = c.x.size();
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < n; ++i) c.v[i] = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
    const std::vector<double> pressure(n, 0.0);
    const std::vector<Mat3> deviatoric(n);
    RateSettings s = lattice_solid_settings();
    s.artificial_viscosity = {1.0, 2.0};
    const SolidRates r = solid_rates_without_walls(c, pressure, deviatoric, 1e6, s);
    double power = 0;
    for (std::size_t i = 0; i < n; ++i) power += c.m[i] * dot(c.v[i], r.a[i]);
    EXPECT_GT(r.heating, 0);
    EXPECT_NEAR(r.heating, -power, 1e-12 * r.heating);
    s.artificial_viscosity = {0.0, 0.0};
    EXPECT_EQ(solid_rates_without_walls(c, pressure, deviatoric, 1e6, s).heating, 0.0);
}

// The solids' XSPH (solid_numerics.xsph) moves a particle towards its body's local mean velocity:
// no drift in a uniform motion; with random velocities a drift whose mass-weighted sum is zero
// (antisymmetric pairs), each particle's pointing with its neighbourhood's mean relative velocity;
// none between two bodies (a lattice split in two bodies at its middle plane, moving apart).
TEST(Rates, SolidXsphSmoothsWithinABodyOnly) {
    Cloud c = lattice_cloud();
    const std::size_t n = c.x.size();
    RateSettings s = lattice_solid_settings();
    s.solid_xsph = 0.5;
    const std::vector<double> pressure(n, 0.0);
    const std::vector<Mat3> deviatoric(n);
    for (Vec3& v : c.v) v = {0.3, -0.2, 0.1};
    double worst = 0;
    for (const Vec3& d : solid_rates_without_walls(c, pressure, deviatoric, 1e6, s).drift)
        worst = std::max(worst, norm(d));
    EXPECT_LT(worst, 1e-15);

    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-1, 1);
    for (Vec3& v : c.v) v = {u(rng), u(rng), u(rng)};
    const SolidRates r = solid_rates_without_walls(c, pressure, deviatoric, 1e6, s);
    Vec3 total{};
    double scale = 0;
    for (std::size_t i = 0; i < n; ++i) {
        total += c.m[i] * r.drift[i];
        scale += c.m[i] * norm(r.drift[i]);
    }
    EXPECT_GT(scale, 0);
    EXPECT_LT(norm(total), 1e-12 * scale);

    // Two bodies, the halves z < 3.5 dx and above, moving apart along z: no drift across.
    std::vector<std::int32_t> body(n);
    for (std::size_t i = 0; i < n; ++i) {
        body[i] = c.x[i].z > 0.035 ? 1 : 0;
        c.v[i] = {0, 0, body[i] ? 0.1 : -0.1};
    }
    worst = 0;
    for (const Vec3& d : solid_rates_without_walls(c, pressure, deviatoric, 1e6, s, body).drift)
        worst = std::max(worst, norm(d));
    EXPECT_LT(worst, 1e-15);
    body.assign(n, 0);  // one body: the plane's neighbours drift towards each other
    const SolidRates one = solid_rates_without_walls(c, pressure, deviatoric, 1e6, s, body);
    EXPECT_GT(one.drift[lattice_centre].z, 0);
}

TEST(Rates, UniformMotionHasNoViscousForceOrCompression) {
    // A lattice moving as a rigid translation at uniform pressure: no density change, and the
    // interior feels no force (the pressure sum over a full symmetric shell cancels).
    Cloud c = lattice_cloud();
    for (std::size_t i = 0; i < c.x.size(); ++i) {
        c.v[i] = {0.3, -0.2, 0.1};
        c.p[i] = 500;
    }
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.gravity = {0, 0, -9.81};
    const auto [a, drho] = rates_without_walls(c, s);
    EXPECT_NEAR(drho[lattice_centre], 0, 1e-9);
    EXPECT_NEAR(a[lattice_centre].x, 0, 1e-9);
    EXPECT_NEAR(a[lattice_centre].z, -9.81, 1e-9);
}

TEST(Rates, DensityDiffusionSmoothsADensityBump) {
    // One particle of a lattice at rest 1 % denser, pressures zero: with delta-SPH on, it loses
    // density and its neighbours gain it; the total sum m_a / rho_a d rho_a / dt is zero.
    Cloud c = lattice_cloud();
    const std::size_t centre = lattice_centre;
    c.rho[centre] = 1010;
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.sound_speed = 10;
    s.gravity = {0, 0, 0};
    s.density_diffusion = 0.1;
    const auto [a, drho] = rates_without_walls(c, s);
    EXPECT_LT(drho[centre], 0);
    EXPECT_GT(drho[centre + 1], 0);
    EXPECT_GT(drho[centre + 64], 0);
    double total = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) total += c.m[i] / c.rho[i] * drho[i];
    EXPECT_NEAR(total, 0, 1e-9 * std::abs(drho[centre]) * 1e-3);
}

TEST(Rates, DensityDiffusionLeavesTheHydrostaticGradientAlone) {
    // A lattice block at rest, its density hydrostatic under gravity, rho = rho0 + rho0 g (H - z)
    // / c^2 (Tait's slope at rest), pressures zero. Eq. 1 gives no change; the diffusion would
    // flatten the gradient where the kernel is cut off (the block's faces), but its hydrostatic
    // part (Fourtakas et al. 2019) leaves this density as it is, to round-off.
    Cloud c = lattice_cloud();
    const double g = 9.81, sound = 10, top = 0.07;
    for (std::size_t i = 0; i < c.x.size(); ++i)
        c.rho[i] = 1000 + 1000 * g * (top - c.x[i].z) / (sound * sound);
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.sound_speed = sound;
    s.density_diffusion = 0.1;
    auto largest_rate = [&](Vec3 gravity) {
        s.gravity = gravity;
        const auto [a, drho] = rates_without_walls(c, s);
        double largest = 0;
        for (const double d : drho) largest = std::max(largest, std::abs(d));
        return largest;
    };
    const double without_gravity = largest_rate({0, 0, 0}),
                 under_gravity = largest_rate({0, 0, -g});
    EXPECT_GT(without_gravity, 1e-3);  // kg / (m^3 s): the faces' gradient diffuses
    EXPECT_LT(under_gravity, 1e-10 * without_gravity);
}

// The torque a wall body reports is sum_k (x_k - p) x F_k over its samples k, F_k the reaction
// at sample k. The pair pass sums it as x_i x F - sum_k r_ik x F_k per particle, with only the
// penalty's F_k off the line r_ik. Checked against the samples one at a time (the wall pairs
// add up sample by sample): a few viscous particles above a patch of a moving wall, placed off
// centre so that the tangential parts of the penalty do not cancel.
TEST(Rates, WallTorqueIsTheSumOfTheSamplesMomentsAboutTheTorquePoint) {
    const double dx = 0.01;
    Cloud c = random_cloud(4, 11);
    c.x = {
        {0.012, 0.017, 0.004}, {0.031, 0.009, 0.0045}, {0.024, 0.033, 0.012}, {0.005, 0.04, 0.02}};
    c.v = {{0.2, -0.1, -0.3}, {-0.1, 0.05, -0.2}, {0.0, 0.3, 0.1}, {0.1, 0.1, -0.1}};
    std::vector<Vec3> sample_x, sample_v, sample_n;
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b) {
            sample_x.push_back({a * dx, b * dx, 0});
            sample_v.push_back({0.05, 0.02, 0});
            sample_n.push_back({0, 0, 1});
        }
    const std::vector<Vec3> vertices{{-1, -1, 0}, {2, -1, 0}, {-1, 2, 0}};
    const std::vector<std::array<std::uint32_t, 3>> triangles{{0, 1, 2}};
    RateSettings s;
    s.h = 1.3 * dx;
    s.spacing = dx;
    s.sound_speed = 10;
    s.gravity = {0, 0, 0};
    s.penalty = {0.02 * 100, 0.5 * dx};
    const Vec3 torque_point{0.3, -0.2, 0.1};
    // The reaction force and torque of the wall made of samples [first, first + count).
    auto reaction = [&](std::size_t first, std::size_t count) {
        const std::vector<double> area(count, dx * dx), clearance(count, 1.0);
        const std::vector<std::uint32_t> body(count, 0), triangle(count, 0);
        WallView w;
        w.position = std::span<const Vec3>(sample_x).subspan(first, count);
        w.velocity = std::span<const Vec3>(sample_v).subspan(first, count);
        w.normal = std::span<const Vec3>(sample_n).subspan(first, count);
        w.area = area;
        w.edge_clearance = clearance;
        w.body = body;
        w.triangle = triangle;
        w.vertices = {vertices};
        w.triangles = {triangles};
        w.body_count = 1;
        w.torque_points = {torque_point};
        const CloudLists none = lists_without_walls(c.x, s.h);
        CellGrid wall_grid;
        std::vector<std::uint32_t> ids(count);
        for (std::size_t k = 0; k < count; ++k) ids[k] = static_cast<std::uint32_t>(k);
        wall_grid.build(w.position, 2.2 * s.h, PeriodicBox{});
        NeighbourLists wall_pairs;
        wall_pairs.build_cross(c.x, w.position, ids, wall_grid, 2.2 * s.h, PeriodicBox{});
        std::vector<Vec3> a(c.x.size());
        std::vector<double> drho(c.x.size());
        Rates r{a, drho, {}, {}, {}, {}, {}, {}};
        RateWorkspace work;
        evaluate_rates({c.x, c.v, c.rho, c.p, c.m, c.mu, c.rho0}, SolidView{}, none.pairs, w,
                       wall_pairs, s, r, work);
        return std::pair{r.wall_force[0], r.wall_torque[0]};
    };
    const auto [force, torque] = reaction(0, sample_x.size());
    Vec3 expected{};
    for (std::size_t k = 0; k < sample_x.size(); ++k)
        expected += cross(sample_x[k] - torque_point, reaction(k, 1).first);
    ASSERT_GT(norm(force), 0);
    EXPECT_LT(norm(torque - expected), 1e-12 * norm(expected));
}

TEST(Rates, FluidArtificialViscosityActsOnApproachingPairsOnly) {
    // An inviscid lattice at rest and without pressure, its centre particle moving along +x:
    // without the option nothing acts; with Monaghan's alpha the centre is slowed, the particle
    // ahead (approaching) is pushed on, the one behind (receding) feels nothing, and the pair
    // forces stay antisymmetric.
    Cloud c = lattice_cloud();
    for (double& mu : c.mu) mu = 0;
    const std::size_t centre = lattice_centre, ahead = centre + 64, behind = centre - 64;
    c.v[centre] = {0.1, 0, 0};
    RateSettings s;
    s.h = 0.013;
    s.spacing = 0.01;
    s.sound_speed = 10;
    s.gravity = {0, 0, 0};
    const auto [a_off, drho_off] = rates_without_walls(c, s);
    EXPECT_EQ(a_off[centre].x, 0);
    s.fluid_alpha = 0.1;
    const auto [a, drho] = rates_without_walls(c, s);
    EXPECT_LT(a[centre].x, 0);
    EXPECT_GT(a[ahead].x, 0);
    EXPECT_EQ(a[behind].x, 0);
    EXPECT_EQ(drho, drho_off);  // continuity is untouched
    Vec3 total{};
    for (std::size_t i = 0; i < a.size(); ++i) total += c.m[i] * a[i];
    EXPECT_LT(norm(total), 1e-12 * c.m[centre] * std::abs(a[centre].x));
}

// The bonds apart (physics/bonded_pairs.hpp: the pairs within each solid body from full lists,
// sixteen or eight at a time, from each side) against the half-list pass that takes every pair
// once: the same rates to the bond pass's single-precision round-off (measured 3.4e-7 of the
// largest rate, 1e-7 of the heating; a dropped or wrong term is off by percents). A jittered cloud
// of three solid bodies of two materials (two sound speeds) and some fluid, random pressures and
// deviatoric stresses (so that some particles are tensile and carry Gray's R), some particles
// broken (D = 1, their pairs only push) and some damaged, under every option the bond pass carries,
// for both kernels.
TEST(Rates, BondsApartMatchTheHalfListPass) {
    const Cloud c = random_cloud(512, 17);
    const std::size_t n = c.x.size();
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::int32_t> material(n), body(n), group(n);
    std::vector<double> pressure(n), damage(n);
    std::vector<Mat3> deviatoric(n);
    for (std::size_t i = 0; i < n; ++i) {
        body[i] = static_cast<std::int32_t>(c.x[i].x < 0.03 ? 0 : c.x[i].x < 0.05 ? 1 : 2);
        material[i] = c.x[i].y > 0.06 ? -1 : body[i] == 2 ? 1 : 0;  // y > 0.06: fluid
        group[i] = material[i] >= 0 ? body[i] : -1;
        pressure[i] = 1e4 * u(rng);
        damage[i] = u(rng) > 0.9 ? 1.0 : u(rng) > 0.5 ? 0.5 : 0.0;
        Mat3 S;
        for (int a = 0; a < 3; ++a)
            for (int b = a; b < 3; ++b) S(a, b) = S(b, a) = material[i] >= 0 ? 3e4 * u(rng) : 0;
        const double mean = (S(0, 0) + S(1, 1) + S(2, 2)) / 3;
        for (int a = 0; a < 3; ++a) S(a, a) -= mean;
        deviatoric[i] = S;
    }
    const SolidView sv{material, body, deviatoric, damage, {{50.0, 1e6}, {80.0, 2e6}}, {}, {}};
    const CloudLists l = lists_without_walls(c.x, 0.013);
    NeighbourLists within, across;
    NeighbourLists::split_by_group(l.pairs, group, within, across);
    ASSERT_GT(within.pair_count(), across.pair_count());
    ASSERT_GT(across.pair_count(), 0u);

    struct Option {
        const char* name;
        void (*set)(RateSettings&);
    };
    const Option options[] = {
        {"plain", [](RateSettings&) {}},
        {"gradient correction off", [](RateSettings& s) { s.gradient_correction = false; }},
        {"shepard stress", [](RateSettings& s) { s.shepard_stress = true; }},
        {"torque-free stress", [](RateSettings& s) { s.torque_free_stress = true; }},
        {"smoothed artificial stress",
         [](RateSettings& s) { s.artificial_stress.smoothed = true; }},
        {"tension-free separation", [](RateSettings& s) { s.tension_free_separation = true; }},
        {"smoothed artificial stress, Shepard and torque-free stress together",
         [](RateSettings& s) {
             s.artificial_stress.smoothed = true;
             s.shepard_stress = true;
             s.torque_free_stress = true;
         }},
    };
    for (KernelKind k : {KernelKind::cubic_spline, KernelKind::wendland_c2})
        for (const Option& option : options) {
            RateSettings s = lattice_solid_settings();
            s.kernel = k;
            s.artificial_stress.coefficient = 0.3;
            s.gradient_correction = true;
            option.set(s);
            ASSERT_TRUE(bonds_apart(s) || !native_lanes);  // the pass is right either way
            auto evaluate = [&](SplitPairs split) {
                SolidRates out{std::vector<Vec3>(n), std::vector<double>(n), std::vector<Mat3>(n),
                               std::vector<Vec3>(n)};
                Rates r{out.a, out.drho, out.drift, out.dS, {}, {}, {}, {}};
                RateWorkspace work;
                evaluate_rates({c.x, c.v, c.rho, pressure, c.m, c.mu, c.rho0}, sv, l.pairs,
                               WallView{}, l.wall_pairs, s, r, work, split);
                out.heating = r.artificial_viscosity_heating;
                return out;
            };
            const SolidRates half = evaluate({});
            const SolidRates apart = evaluate({&within, &across});
            double a_scale = 0, drho_scale = 0, dS_scale = 0;
            for (std::size_t i = 0; i < n; ++i) {
                a_scale = std::max(a_scale, norm(half.a[i]));
                drho_scale = std::max(drho_scale, std::abs(half.drho[i]));
                for (int x = 0; x < 3; ++x)
                    for (int y = 0; y < 3; ++y)
                        dS_scale = std::max(dS_scale, std::abs(half.dS[i](x, y)));
            }
            double a_worst = 0, drho_worst = 0, dS_worst = 0;
            for (std::size_t i = 0; i < n; ++i) {
                a_worst = std::max(a_worst, norm(apart.a[i] - half.a[i]) / a_scale);
                drho_worst =
                    std::max(drho_worst, std::abs(apart.drho[i] - half.drho[i]) / drho_scale);
                for (int x = 0; x < 3; ++x)
                    for (int y = 0; y < 3; ++y)
                        dS_worst = std::max(
                            dS_worst, std::abs(apart.dS[i](x, y) - half.dS[i](x, y)) / dS_scale);
            }
            const std::string what = std::string(kernel_name(k)) + ", " + option.name;
            constexpr double single = 2e-6;  // about 30 float roundings
            EXPECT_LT(a_worst, single) << what;
            EXPECT_LT(drho_worst, single) << what;
            EXPECT_LT(dS_worst, single) << what;
            EXPECT_NEAR(apart.heating, half.heating, single * std::abs(half.heating)) << what;
            EXPECT_GT(half.heating, 0) << what;
            EXPECT_GT(a_scale, 0) << what;
        }
}
