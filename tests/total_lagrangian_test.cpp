// Total Lagrangian solids (physics/solid/total_lagrangian.hpp, physics/total_lagrangian_rates.hpp):
// the corrected deformation gradient is exact for any affine motion on every particle, corners
// included; the bond forces conserve momentum and vanish for a rigid motion of a stress-free
// body, and hold a uniform uniaxial stress and a pure bending stress in equilibrium; the hourglass
// force vanishes for an affine motion and pulls a displaced particle back; and a run with the
// option keeps a stretched bar whole where the paper's form tears it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "bolus/core/mat3.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/physics/solid/total_lagrangian.hpp"
#include "bolus/physics/total_lagrangian_rates.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/sim/runner.hpp"
#include "bolus/sim/simulation.hpp"
#include "test_files.hpp"

using namespace bolus;

namespace {

double max_difference(const Mat3& a, const Mat3& b) {
    double d = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d = std::max(d, std::abs(a(i, j) - b(i, j)));
    return d;
}

// A block of n^3 particles of a gel on a cubic lattice, stress-free, as views over its own
// arrays.
struct Block {
    std::vector<Vec3> X, x, v;
    std::vector<double> rho, p, m, rho0, damage;
    std::vector<Mat3> S;
    std::vector<std::int32_t> material, id, body;
    double dx = 1e-3, h = 1.3e-3;

    explicit Block(int n) {
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) X.push_back(dx * Vec3{i + 0.5, j + 0.5, k + 0.5});
        const std::size_t N = X.size();
        x = X;
        v.assign(N, Vec3{});
        rho.assign(N, 1000);
        p.assign(N, 0);
        m.assign(N, 1000 * dx * dx * dx);
        rho0.assign(N, 1000);
        damage.assign(N, 0);
        S.assign(N, Mat3{});
        material.assign(N, 0);
        body.assign(N, 0);
        for (std::size_t a = 0; a < N; ++a) id.push_back(static_cast<std::int32_t>(a));
    }
    TotalLagrangianView view() const {
        return {x, v, X, rho, p, m, rho0, damage, S, material, id, body, {{3e6, 50.0}}};
    }
};

Mat3 some_matrix(double a, double b, double c) {
    Mat3 A;
    A(0, 0) = 1 + a, A(0, 1) = 0.2 * b, A(0, 2) = -0.1;
    A(1, 0) = -0.3 * c, A(1, 1) = 0.9, A(1, 2) = 0.05 * a;
    A(2, 0) = 0.1, A(2, 1) = 0.15, A(2, 2) = 1.1 - c;
    return A;
}

}  // namespace

TEST(TotalLagrangian, DeformationAndVelocityGradientsAreExactForAnAffineMotion) {
    Block b(6);
    const Mat3 A = some_matrix(0.2, 0.5, 0.3), G = some_matrix(-0.4, 1.0, 0.7);
    const Vec3 shift{0.01, -0.02, 0.005};
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        b.x[a] = A * b.X[a] + shift;
        b.v[a] = G * b.x[a];
    }
    TotalLagrangianRates tl;
    tl.build_bonds(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    EXPECT_GT(tl.bond_count(), 20u * b.X.size() / 2);
    tl.evaluate(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    double worst_F = 0, worst_L = 0;
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        worst_F = std::max(worst_F, max_difference(tl.deformation_gradient()[a], A));
        worst_L = std::max(worst_L, max_difference(tl.velocity_gradient()[a], G));
    }
    // Corners and edges too: the correction makes the fit exact wherever a particle has
    // neighbours in three independent directions.
    EXPECT_LT(worst_F, 1e-12);
    EXPECT_LT(worst_L, 1e-12);
}

TEST(TotalLagrangian, TheDeformationGradientIsExactForAQuadraticMotionUpToTheFaces) {
    // Bending: x = X + u with u_x = a X_x Z, u_z = -a X_x^2 / 2 (Z = X_z - the block's middle),
    // a quadratic field whose gradient varies across the block. The quadratic fit reads it
    // exactly at every particle, faces, edges and corners too; the linear fit would read the
    // face layers' strain short (tested by the bending-stiffness figures of docs/validation.md).
    Block b(6);
    const double a = 40.0, middle = 3e-3;  // 1/m: a strain of 0.12 at the faces
    auto exact = [&](const Vec3& X) {
        Mat3 F = Mat3::identity();
        F(0, 0) += a * (X.z - middle);
        F(0, 2) += a * X.x;
        F(2, 0) -= a * X.x;
        return F;
    };
    for (std::size_t k = 0; k < b.X.size(); ++k) {
        const Vec3& X = b.X[k];
        b.x[k] = X + Vec3{a * X.x * (X.z - middle), 0, -0.5 * a * X.x * X.x};
        b.v[k] = b.x[k] - X;  // the same field as a velocity: dF/dt = F - I
    }
    TotalLagrangianRates tl;
    tl.build_bonds(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    tl.evaluate(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    double worst_F = 0, worst_L = 0;
    for (std::size_t k = 0; k < b.X.size(); ++k) {
        const Mat3 F = exact(b.X[k]);
        worst_F = std::max(worst_F, max_difference(tl.deformation_gradient()[k], F));
        worst_L = std::max(worst_L, max_difference(tl.velocity_gradient()[k],
                                                   (F - Mat3::identity()) * inverse(F)));
    }
    EXPECT_LT(worst_F, 1e-10);
    EXPECT_LT(worst_L, 1e-10);
}

TEST(TotalLagrangian, BondForcesConserveMomentumAndARigidMotionOfAStressFreeBodyHasNone) {
    Block b(5);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    // A rigid rotation and translation, moving rigidly: no strain, no stress, no force.
    const Mat3 R = rotation_about_axis(Vec3{1, 2, 3} / std::sqrt(14.0), 0.7);
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        b.x[a] = R * b.X[a] + Vec3{0.003, 0, 0};
        b.v[a] = Vec3{0.1, 0.2, 0.3};
    }
    TotalLagrangianRates tl;
    tl.build_bonds(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    tl.evaluate(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    for (const Vec3& acc : tl.acceleration()) EXPECT_LT(norm(acc), 1e-3);  // E / (rho dx) = 3e6
    // Random stresses and velocities: the pair forces still cancel.
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        b.p[a] = 1e3 * u(rng);
        Mat3 s;
        s(0, 0) = u(rng), s(1, 1) = u(rng), s(0, 1) = s(1, 0) = u(rng);
        s(2, 2) = -s(0, 0) - s(1, 1);
        b.S[a] = 1e3 * s;
        b.v[a] = Vec3{u(rng), u(rng), u(rng)};
        b.x[a] = b.X[a] + 1e-5 * Vec3{u(rng), u(rng), u(rng)};
    }
    tl.evaluate(b.view(), {KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}});
    Vec3 total{}, scale{};
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        total += b.m[a] * tl.acceleration()[a];
        scale += b.m[a] * Vec3{std::abs(tl.acceleration()[a].x), std::abs(tl.acceleration()[a].y),
                               std::abs(tl.acceleration()[a].z)};
    }
    EXPECT_LT(norm(total), 1e-12 * norm(scale));
    EXPECT_GT(tl.heating(), 0);  // approaching bonds lose energy to the artificial viscosity
}

// A block in uniform uniaxial stress (sigma_zz only, the strain of it): the bond forces vanish
// inside, leave the side faces free of traction, and on each end face add up to sigma_zz times
// the face's area. That load is not all on the end layer: the first four layers take 1.40,
// -0.31, -0.09 and -0.005 of it (a penalty wall, which pushes the end layer alone, therefore
// strains the first gap less than the rest: docs/validation.md).
TEST(TotalLagrangian, UniformUniaxialStressIsInEquilibriumInsideAndFreeOnTheSides) {
    const int n = 10;
    Block b(n);
    const double e = 1e-4, nu = 0.3, szz = -1e3;
    for (std::size_t a = 0; a < b.X.size(); ++a)
        b.x[a] = Vec3{b.X[a].x * (1 + nu * e), b.X[a].y * (1 + nu * e), b.X[a].z * (1 - e)};
    Mat3 S{};  // the deviator of diag(0, 0, szz), with p = -szz / 3
    S(0, 0) = S(1, 1) = -szz / 3;
    S(2, 2) = 2 * szz / 3;
    b.S.assign(b.X.size(), S);
    b.p.assign(b.X.size(), -szz / 3);
    const TotalLagrangianSettings settings{KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}};
    TotalLagrangianRates tl;
    tl.build_bonds(b.view(), settings);
    tl.evaluate(b.view(), settings);
    const double face = std::abs(szz) * b.dx * b.dx;  // the traction on one particle's face
    double worst_side = 0, worst_inside = 0, bottom = 0;
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        const Vec3 f = b.m[a] * tl.acceleration()[a];
        const int k = static_cast<int>(b.X[a].z / b.dx);
        worst_side = std::max({worst_side, std::abs(f.x), std::abs(f.y)});
        if (k >= 4 && k < n - 4) worst_inside = std::max(worst_inside, norm(f));
        if (k < 4) bottom += f.z;
    }
    EXPECT_LT(worst_side, 1e-9 * face);
    EXPECT_LT(worst_inside, 1e-9 * face);
    // sigma_zz on the face's area now, (1 + nu e)^2 n^2 dx^2.
    const double area = n * n * b.dx * b.dx * (1 + nu * e) * (1 + nu * e);
    EXPECT_NEAR(bottom / (szz * area), 1.0, 1e-9);
}

// Pure bending at rest, sigma_xx linear through the depth: the bond forces vanish everywhere but
// within four layers of the two faces that carry the moment, the free faces included (a linear
// stress is divided exactly, on the surface too).
TEST(TotalLagrangian, APureBendingStressIsInEquilibriumAwayFromItsEnds) {
    const int n = 10;
    Block b(n);
    const double yc = 0.5 * n * b.dx, gradient = 1e6;  // Pa / m
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        const double sxx = gradient * (b.X[a].y - yc);
        b.p[a] = -sxx / 3;
        Mat3 S{};
        S(0, 0) = 2 * sxx / 3;
        S(1, 1) = S(2, 2) = -sxx / 3;
        b.S[a] = S;
    }
    const TotalLagrangianSettings settings{KernelKind::cubic_spline, b.h, {}, 0.1, PeriodicBox{}};
    TotalLagrangianRates tl;
    tl.build_bonds(b.view(), settings);
    tl.evaluate(b.view(), settings);
    const double scale = gradient * b.dx * b.dx * b.dx;  // the stress gradient times a volume
    double worst = 0, at_ends = 0;
    for (std::size_t a = 0; a < b.X.size(); ++a) {
        const double f = norm(b.m[a] * tl.acceleration()[a]);
        const int i = static_cast<int>(b.X[a].x / b.dx);
        if (i >= 4 && i < n - 4)
            worst = std::max(worst, f);
        else
            at_ends = std::max(at_ends, f);
    }
    EXPECT_LT(worst, 1e-9 * scale);
    EXPECT_GT(at_ends, 1.0 * scale);  // the moment's load on the end faces
}

namespace {

// The strain energy sum_a V_a psi(F_a) of Gray's plate (L 0.2 m, H 0.02 m, E 2 MPa, nu 0.3975,
// plane strain, clamped over 4 layers at x < 0) bent into its first Euler-Bernoulli mode at a
// small amplitude, against the continuum's E' I / 2 int w''^2 dx; and the same sum with each
// particle's exact F (what the lattice's quadrature alone gives). psi is linear elasticity.
struct PlateEnergy {
    double discrete, quadrature;  // both as fractions of the continuum's
};

PlateEnergy bent_plate_energy(int layers) {
    const double L = 0.2, H = 0.02, E = 2e6, nu = 0.3975, dx = H / layers, depth = 6 * dx;
    const double G = E / (2 * (1 + nu)), lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
    const int clamp = 4, columns = static_cast<int>(std::lround(L / dx)) + clamp;
    const double kL = 1.875, k = kL / L, A = std::cos(kL) + std::cosh(kL),
                 B = std::sin(kL) - std::sinh(kL);
    auto w = [&](double x) {  // the mode and its first two derivatives, zero in the clamp
        return x <= 0 ? 0
                      : A * (std::cosh(k * x) - std::cos(k * x)) +
                            B * (std::sinh(k * x) - std::sin(k * x));
    };
    auto w1 = [&](double x) {
        return x <= 0 ? 0
                      : k * (A * (std::sinh(k * x) + std::sin(k * x)) +
                             B * (std::cosh(k * x) - std::cos(k * x)));
    };
    auto w2 = [&](double x) {
        return x <= 0 ? 0
                      : k * k *
                            (A * (std::cosh(k * x) + std::cos(k * x)) +
                             B * (std::sinh(k * x) + std::sin(k * x)));
    };
    // Plane sections, with the Poisson contraction that leaves sigma_yy = 0 in plane strain.
    const double amplitude = 1e-6, poisson = nu / (1 - nu);
    auto displacement = [&](const Vec3& X) {
        return amplitude * Vec3{-X.y * w1(X.x), w(X.x) + 0.5 * poisson * X.y * X.y * w2(X.x), 0};
    };
    auto exact_F = [&](const Vec3& X) {
        Mat3 F = Mat3::identity();
        F(0, 0) -= amplitude * X.y * w2(X.x);
        F(1, 1) += amplitude * poisson * X.y * w2(X.x);
        return F;  // (the shear term, of order y^2 w''', is left out: it is 1e-3 of these)
    };
    auto psi = [&](const Mat3& F) {
        const SymTensor3 e = symmetric_part(F - Mat3::identity());
        return 0.5 * lambda * trace(e) * trace(e) + G * double_dot(e);
    };
    std::vector<Vec3> X;
    for (int i = 0; i < columns; ++i)
        for (int j = 0; j < layers; ++j)
            for (int l = 0; l < 6; ++l)
                X.push_back({(i - clamp + 0.5) * dx, (j + 0.5) * dx - 0.5 * H, (l + 0.5) * dx});
    const std::size_t n = X.size();
    std::vector<Vec3> x(n), v(n, Vec3{});
    for (std::size_t a = 0; a < n; ++a) x[a] = X[a] + displacement(X[a]);
    std::vector<double> rho(n, 1000), p(n, 0), m(n, 1000 * dx * dx * dx), rho0(n, 1000),
        damage(n, 0);
    std::vector<Mat3> S(n, Mat3{});
    std::vector<std::int32_t> material(n, 0), id(n), body(n, 0);
    for (std::size_t a = 0; a < n; ++a) id[a] = static_cast<std::int32_t>(a);
    TotalLagrangianView view{X, v, X, rho, p, m, rho0, damage, S, material, id, body, {{E, 57}}};
    const TotalLagrangianSettings settings{
        KernelKind::cubic_spline,
        1.3 * dx,
        {},
        0.1,
        PeriodicBox{{-1, -1, 0}, {1, 1, depth}, {false, false, true}}};
    TotalLagrangianRates tl;
    tl.build_bonds(view, settings);
    view.position = x;
    tl.evaluate(view, settings);
    double discrete = 0, quadrature = 0;
    for (std::size_t a = 0; a < n; ++a) {
        discrete += dx * dx * dx * psi(tl.deformation_gradient()[a]);
        quadrature += dx * dx * dx * psi(exact_F(X[a]));
    }
    double w2_squared = 0;  // int_0^L w''^2 dx, by the midpoint rule
    const int steps = 100000;
    for (int i = 0; i < steps; ++i)
        w2_squared += std::pow(w2((i + 0.5) * L / steps), 2) * L / steps;
    const double continuum =
        0.5 * E / (1 - nu * nu) * H * H * H / 12 * depth * w2_squared * amplitude * amplitude;
    return {discrete / continuum, quadrature / continuum};
}

}  // namespace

TEST(TotalLagrangian, ABentPlatesEnergyConvergesToTheContinuumsWithTheLatticesQuadrature) {
    // The static half of the plate's period (docs/validation.md, "The plate's error budget"): a
    // lattice of H / dx layers holds sum y_k^2 dx = (1 - (dx / H)^2) of the section's H^3 / 12,
    // and next to the clamp the fit spreads the root's curvature over the kernel's width.
    // Measured 2026-12-20: 0.9491 of the continuum (quadrature 0.9721) at 6 layers, 0.9820
    // (0.9900) at 10. Half the period's error at 6 layers is here (2.6 % of 5.6 %).
    const PlateEnergy six = bent_plate_energy(6), ten = bent_plate_energy(10);
    EXPECT_NEAR(six.quadrature, 1 - 1.0 / 36, 1e-3);
    EXPECT_NEAR(ten.quadrature, 1 - 1.0 / 100, 1e-3);
    EXPECT_GT(six.discrete, 0.945);
    EXPECT_LT(six.discrete, six.quadrature);
    EXPECT_GT(ten.discrete, 0.979);
    EXPECT_LT(ten.discrete, ten.quadrature);
    // What the fit loses besides the quadrature falls by more than half from 6 to 10 layers.
    EXPECT_LT(ten.quadrature - ten.discrete, 0.5 * (six.quadrature - six.discrete));
}

TEST(TotalLagrangian, HourglassForceVanishesForAnAffineMotionAndPullsAStretchedBondBack) {
    const Mat3 A = some_matrix(0.1, 0.3, 0.2);
    const Vec3 X_ab{1e-3, 0.5e-3, 0};
    const double constant = hourglass_constant(0.1, 1e-9, 1e-9, 1e8, X_ab);
    const Vec3 f0 = hourglass_force(A, A, X_ab, A * X_ab, 3e6, 3e6, constant);
    EXPECT_LT(norm(f0), 1e-20);
    // b is farther from a than both gradients predict: a is pulled towards b (against x_ab).
    const Vec3 x_ab = 1.1 * (A * X_ab);
    const Vec3 f = hourglass_force(A, A, X_ab, x_ab, 3e6, 3e6, constant);
    EXPECT_LT(dot(f, x_ab), 0);
}

TEST(TotalLagrangian, FirstPiolaKirchhoffOfAUniaxialStretch) {
    // Stretched by lambda along x with a true tension s: the force per reference area along x is
    // s times the current over the reference cross-section (1 here: no lateral contraction).
    Mat3 F = Mat3::identity();
    F(0, 0) = 1.2;
    const Mat3 P = first_piola_kirchhoff(SymTensor3{5.0, 0, 0, 0, 0, 0}, F);
    EXPECT_NEAR(P(0, 0), 5.0, 1e-12);
    EXPECT_NEAR(P(1, 1), 0.0, 1e-12);
    // Under shear F = I + gamma e_x e_y, P = J sigma F^-T.
    Mat3 Fs = Mat3::identity();
    Fs(0, 1) = 0.3;
    const SymTensor3 sigma{1, 2, 3, 0.5, 0, 0};
    const Mat3 Ps = first_piola_kirchhoff(sigma, Fs);
    const Mat3 back = Ps * transpose(Fs);  // = J sigma, J = 1
    EXPECT_LT(max_difference(back, to_mat3(sigma)), 1e-12);
}

TEST(TotalLagrangian, APulledBarStaysWholeWhereThePapersFormTearsIt) {
    // A gel bar 24 x 4 x 4 spacings, its two end blocks pulled apart at 0.3 c: by 25 % strain the
    // paper's form (artificial stress 0.3) has parted; the total Lagrangian bar is one piece.
    auto pull = [](bool total_lagrangian) {
        const double dx = 0.5e-3;
        SolidMaterial gel;
        gel.name = "gel";
        gel.density = 1000;
        gel.bulk_modulus = 1e6;
        gel.shear_modulus = 0.5e6;
        SceneConfig s;
        s.name = "pull";
        s.source_file = "test:pull";
        s.spacing = dx;
        s.gravity = {0, 0, 0};
        s.max_speed = 1;
        s.domain_min = {-0.05, -0.05, -0.05};
        s.domain_max = {0.05, 0.05, 0.05};
        s.materials.push_back(gel);
        s.total_lagrangian = total_lagrangian;
        SolidConfig bar;
        bar.name = "bar";
        bar.material = "gel";
        bar.region.kind = ShapeConfig::Kind::box;
        bar.region.min = {0, 0, 0};
        bar.region.max = {24 * dx, 4 * dx, 4 * dx};
        const double speed = 0.05 * gel.sound_speed();
        for (int end = 0; end < 2; ++end) {
            ClampConfig grip;
            grip.region.kind = ShapeConfig::Kind::box;
            grip.region.min = {end ? 21 * dx : -dx, -dx, -dx};
            grip.region.max = {end ? 25 * dx : 3 * dx, 5 * dx, 5 * dx};
            grip.velocity = {end ? speed : -speed, 0, 0};
            bar.clamps.push_back(grip);
        }
        s.solids.push_back(bar);
        Simulation sim(s);
        const double t_end = 0.25 * 24 * dx / (2 * speed);
        while (sim.time() < t_end) sim.step();
        return sim.update_derived_fields().count;
    };
    EXPECT_EQ(pull(true), 1u);
    EXPECT_GE(pull(false), 2u);
}

TEST(TotalLagrangian, AResumedRunMatchesAnUninterruptedOneBitwise) {
    // The bonds are rebuilt from the checkpointed reference positions, in id order: the resumed
    // run sums them as the uninterrupted one did.
    const std::vector<std::string> set = {
        "simulation.spacing=0.001", "solid_numerics.total_lagrangian=true",
        "output.checkpoint_every_steps=20", "simulation.output_interval=0.0002"};
    const SceneSource source = read_scene_source("gummy-squeeze", set);
    const std::filesystem::path whole_dir = test_files::fresh_dir("tl_whole");
    const std::filesystem::path part_dir = test_files::fresh_dir("tl_part");
    std::filesystem::remove_all(whole_dir);
    std::filesystem::remove_all(part_dir);
    RunOptions whole;
    whole.out_dir = whole_dir;
    whole.quiet = true;
    whole.stop_after_steps = 60;
    run_scene(source, whole);
    RunOptions part = whole;
    part.out_dir = part_dir;
    part.stop_after_steps = 30;  // stopped after the checkpoint at step 20
    run_scene(source, part);
    RunOptions rest;
    rest.quiet = true;
    rest.stop_after_steps = 40;  // 20 + 40 = 60 steps in all
    resume_run(part_dir, rest);
    EXPECT_EQ(test_files::read_file(whole_dir / "probes.csv"),
              test_files::read_file(part_dir / "probes.csv"));
    std::filesystem::remove_all(whole_dir);
    std::filesystem::remove_all(part_dir);
}
