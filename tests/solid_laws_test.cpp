// The solid material laws as pure functions: the symmetric tensor and its eigen-decomposition,
// elasticity (Jaumann rate), von Mises radial return, Grady-Kipp damage, the explicit flaw
// table, artificial stress and Monaghan's artificial viscosity. Each test checks against an
// independent computation (full 3x3 products, closed forms, hand-computed values).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <set>
#include <vector>

#include "bolus/core/mat3.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/core/vec3.hpp"
#include "bolus/kernels/cubic_spline.hpp"
#include "bolus/physics/solid/artificial_stress.hpp"
#include "bolus/physics/solid/artificial_viscosity.hpp"
#include "bolus/physics/solid/damage.hpp"
#include "bolus/physics/solid/elastic.hpp"
#include "bolus/physics/solid/flaws.hpp"
#include "bolus/physics/solid/gradient_correction.hpp"
#include "bolus/physics/solid/plasticity.hpp"
#include "bolus/physics/solid/torque_free_stress.hpp"
#include "bolus/physics/wall_friction.hpp"

using namespace bolus;

namespace {

SymTensor3 random_tensor(std::mt19937_64& rng, double scale = 1.0) {
    std::uniform_real_distribution<double> u(-1, 1);
    return {scale * u(rng), scale * u(rng), scale * u(rng),
            scale * u(rng), scale * u(rng), scale * u(rng)};
}

// Frobenius norm sqrt(T:T).
double frob(const SymTensor3& t) {
    return std::sqrt(double_dot(t));
}

double max_abs_diff(const SymTensor3& a, const SymTensor3& b) {
    return std::max({std::abs(a.xx - b.xx), std::abs(a.yy - b.yy), std::abs(a.zz - b.zz),
                     std::abs(a.xy - b.xy), std::abs(a.xz - b.xz), std::abs(a.yz - b.yz)});
}

double max_abs_diff(const Mat3& a, const Mat3& b) {
    double d = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) d = std::max(d, std::abs(a(i, j) - b(i, j)));
    return d;
}

// A full matrix as a SymTensor3, checking that it is symmetric.
SymTensor3 as_sym(const Mat3& m) {
    EXPECT_NEAR(m(0, 1), m(1, 0), 1e-12 * (1 + std::abs(m(0, 1))));
    EXPECT_NEAR(m(0, 2), m(2, 0), 1e-12 * (1 + std::abs(m(0, 2))));
    EXPECT_NEAR(m(1, 2), m(2, 1), 1e-12 * (1 + std::abs(m(1, 2))));
    return symmetric_part(m);
}

// R T R^T with full 3x3 products.
SymTensor3 rotate(const Mat3& r, const SymTensor3& t) {
    return as_sym(r * to_mat3(t) * transpose(r));
}

// Plain triple loop A B, independent of Mat3's operator*.
Mat3 matmul(const Mat3& a, const Mat3& b) {
    Mat3 c;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            double s = 0;
            for (int k = 0; k < 3; ++k) s += a(i, k) * b(k, j);
            c(i, j) = s;
        }
    return c;
}

// sum_ij A_ij B_ij over the full matrices.
double contract(const Mat3& a, const Mat3& b) {
    double s = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) s += a(i, j) * b(i, j);
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// SymTensor3

// deviator() is trace free and differs from T by an isotropic part; double_dot equals the sum of
// squares of the full matrix; T.v agrees with the full matrix product.
TEST(SymTensor3, DeviatorDoubleDotAndProduct) {
    std::mt19937_64 rng(11);
    for (int n = 0; n < 100; ++n) {
        const SymTensor3 t = random_tensor(rng, 3.0);
        const SymTensor3 d = deviator(t);
        EXPECT_NEAR(trace(d), 0, 1e-14);
        const SymTensor3 iso = t - d;
        EXPECT_NEAR(iso.xx, trace(t) / 3, 1e-14);
        EXPECT_NEAR(iso.yy, trace(t) / 3, 1e-14);
        EXPECT_NEAR(iso.zz, trace(t) / 3, 1e-14);
        EXPECT_EQ(iso.xy, 0.0);
        EXPECT_EQ(iso.xz, 0.0);
        EXPECT_EQ(iso.yz, 0.0);
        const Mat3 m = to_mat3(t);
        EXPECT_NEAR(double_dot(t), contract(m, m), 1e-13);
        const Vec3 v{0.3, -1.2, 2.5};
        const Vec3 a = t * v, b = m * v;
        EXPECT_NEAR(a.x, b.x, 1e-14);
        EXPECT_NEAR(a.y, b.y, 1e-14);
        EXPECT_NEAR(a.z, b.z, 1e-14);
    }
}

// principal(): random symmetric tensors (fixed seed, several magnitudes) are reconstructed by
// from_principal to 1e-12 relative; values ascend; the axes are orthonormal eigenvectors; and
// the Gershgorin bound is never below the largest eigenvalue.
TEST(SymTensor3, PrincipalReconstructsRandomTensors) {
    std::mt19937_64 rng(20240611);
    const double scales[] = {1e-6, 1.0, 1e3, 1e9};
    for (const double scale : scales) {
        for (int n = 0; n < 500; ++n) {
            const SymTensor3 t = random_tensor(rng, scale);
            const double norm_t = frob(t);
            const Principal p = principal(t);
            EXPECT_LE(p.value[0], p.value[1]);
            EXPECT_LE(p.value[1], p.value[2]);
            const SymTensor3 back = from_principal(p.value, p.axis);
            EXPECT_LE(frob(back - t), 1e-12 * norm_t) << "scale " << scale << " n " << n;
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j)
                    EXPECT_NEAR(dot(p.axis[i], p.axis[j]), i == j ? 1.0 : 0.0, 1e-12);
                // T n_k = lambda_k n_k.
                EXPECT_LE(norm(t * p.axis[i] - p.value[i] * p.axis[i]), 1e-12 * norm_t);
            }
            // Eigenvalues sum to the trace (an invariant not taken from the decomposition).
            EXPECT_NEAR(p.value[0] + p.value[1] + p.value[2], trace(t), 1e-12 * norm_t);
            EXPECT_GE(largest_eigenvalue_bound(t), p.value[2]);
        }
    }
}

// principal() of a rotated diagonal tensor returns the diagonal values, and degenerate tensors
// (repeated eigenvalues) still reconstruct.
TEST(SymTensor3, PrincipalOfRotatedDiagonalAndDegenerate) {
    const Mat3 r = rotation_about_axis(normalized(Vec3{1, 2, -0.5}), 0.7);
    const SymTensor3 d{-2.0, 5.0, 1.5, 0, 0, 0};
    const SymTensor3 t = rotate(r, d);
    const Principal p = principal(t);
    EXPECT_NEAR(p.value[0], -2.0, 1e-12);
    EXPECT_NEAR(p.value[1], 1.5, 1e-12);
    EXPECT_NEAR(p.value[2], 5.0, 1e-12);
    // The axis of 5.0 is R e_y (up to sign).
    const Vec3 ey = r * Vec3{0, 1, 0};
    EXPECT_NEAR(std::abs(dot(p.axis[2], ey)), 1.0, 1e-12);

    const SymTensor3 degenerate[] = {SymTensor3::diagonal(3.0), SymTensor3{1, 1, 2, 0, 0, 0},
                                     rotate(r, SymTensor3{4, 4, -1, 0, 0, 0}), SymTensor3{}};
    for (const SymTensor3& s : degenerate) {
        const Principal q = principal(s);
        EXPECT_LE(frob(from_principal(q.value, q.axis) - s), 1e-12 * (1 + frob(s)));
        EXPECT_GE(largest_eigenvalue_bound(s), q.value[2] - 1e-12 * (1 + frob(s)));
    }
}

// positive_part() (from the principal values and a spectral projector, no axes) against the
// tensile part built from principal()'s axes: random tensors of every sign pattern and several
// magnitudes, and the cases where the projector's values nearly coincide or the positive part
// is tiny: uniaxial tension (two zero values), two equal positive values, a double root on
// either side of zero, a positive value 1e-9 of the tensor's size, and values a round-off
// apart. Random tensors within 1e-11 of the tensor's size; where two values nearly coincide the
// closed form's angle loses half its digits, and a pair on either side of zero (uniaxial tension)
// is then split by about 1e-8 of the size, which the positive part inherits: 1e-7 there.
// The principal values' cos(acos(x) / 3) without the trigonometric calls: within 1e-14 of
// them over [-1, 1], the ends (two roots meeting at x = -1) included.
TEST(SymTensor3, CosThirdAcosMatchesTheTrigonometricForm) {
    double worst = 0;
    for (int k = 0; k <= 200000; ++k) {
        const double x = -1 + 2.0 * k / 200000;
        worst = std::max(worst, std::abs(cos_third_acos(x) - std::cos(std::acos(x) / 3)));
    }
    EXPECT_LT(worst, 1e-14);
    EXPECT_DOUBLE_EQ(cos_third_acos(-1), 0.5);
    EXPECT_DOUBLE_EQ(cos_third_acos(1), 1.0);
}

TEST(SymTensor3, PositivePartMatchesThePrincipalFrame) {
    auto reference = [](const SymTensor3& t) {
        Principal p = principal(t);
        for (double& v : p.value) v = std::max(v, 0.0);
        return from_principal(p.value, p.axis);
    };
    auto check = [&](const SymTensor3& t, double tolerance, const char* what) {
        const SymTensor3 got = positive_part(t), want = reference(t);
        EXPECT_LE(frob(got - want), tolerance * frob(t)) << what;
        const auto values = principal_values(t);
        const Principal p = principal(t);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(values[k], p.value[2 - k], tolerance * frob(t)) << what;
    };
    std::mt19937_64 rng(7);
    for (const double scale : {1e-6, 1.0, 1e9})
        for (int n = 0; n < 2000; ++n) check(random_tensor(rng, scale), 1e-11, "random");
    const Mat3 r = rotation_about_axis(normalized(Vec3{0.3, -1, 2}), 1.1);
    const double eps = 1e-16;
    const SymTensor3 cases[][1] = {{rotate(r, SymTensor3{2, 0, 0, 0, 0, 0})},
                                   {rotate(r, SymTensor3{2, 2, -1, 0, 0, 0})},
                                   {rotate(r, SymTensor3{3, -1, -1, 0, 0, 0})},
                                   {rotate(r, SymTensor3{1, 1, -3, 0, 0, 0})},
                                   {rotate(r, SymTensor3{1e-9, -1, -2, 0, 0, 0})},
                                   {rotate(r, SymTensor3{1e-9, 1e-9, -2, 0, 0, 0})},
                                   {rotate(r, SymTensor3{1, 1 + eps, -1, 0, 0, 0})},
                                   {rotate(r, SymTensor3{1, -1, -1 - eps, 0, 0, 0})},
                                   {rotate(r, SymTensor3{5, 3, 1, 0, 0, 0})},
                                   {rotate(r, SymTensor3{-5, -3, -1, 0, 0, 0})},
                                   {SymTensor3{0, 0, 0, 1, 0, 0}},
                                   {SymTensor3::diagonal(2.0)},
                                   {SymTensor3{}}};
    for (const auto& c : cases) check(c[0], 1e-7, "special");
    EXPECT_EQ(positive_part(SymTensor3{}), SymTensor3{});
}

// ---------------------------------------------------------------------------------------------
// Elasticity

// Eqs. 7-9 and the energy density against hand values.
TEST(Elastic, ReferenceValues) {
    EXPECT_NEAR(solid_sound_speed(4e6, 1000), std::sqrt(4000.0), 1e-12);
    EXPECT_NEAR(solid_pressure(1010, 1000, 20), 400 * 10.0, 1e-9);
    EXPECT_NEAR(solid_pressure(990, 1000, 20), -400 * 10.0, 1e-9);
    const SymTensor3 S{1, -2, 1, 0.5, -0.25, 3};
    const SymTensor3 sigma = total_stress(7.0, S);
    EXPECT_EQ(sigma, (SymTensor3{1 - 7.0, -2 - 7.0, 1 - 7.0, 0.5, -0.25, 3}));
    const double SS = 1 + 4 + 1 + 2 * (0.25 + 0.0625 + 9);
    EXPECT_NEAR(elastic_energy_density(7.0, S, 100, 50), 49.0 / 200 + SS / 200, 1e-14);
}

// Jaumann rate under a pure rigid rotation (spin about z): dS/dt = W S - S W computed with
// independent full 3x3 products; it is trace free and leaves S:S unchanged to first order
// (S:dS/dt = 0, contracted by hand).
TEST(Elastic, JaumannRigidSpinAboutZ) {
    const double w = 2.5;
    Mat3 grad_v;  // v = (0, 0, w) x x = (-w y, w x, 0)
    grad_v(0, 1) = -w;
    grad_v(1, 0) = w;
    const Mat3 W = grad_v;  // antisymmetric: the spin is the whole gradient
    const SymTensor3 S{3.0, -1.0, -2.0, 0.7, -0.4, 1.3};
    const SymTensor3 rate = jaumann_stress_rate(S, grad_v, 1e6);
    const Mat3 s = to_mat3(S);
    const Mat3 expected = matmul(W, s) - matmul(s, W);
    EXPECT_LE(max_abs_diff(to_mat3(rate), expected), 1e-12);
    // Hand values: (WS - SW)_xx = -2 w S_xy, _yy = 2 w S_xy, _xy = w (S_xx - S_yy),
    // _xz = -w S_yz, _yz = w S_xz, _zz = 0.
    EXPECT_NEAR(rate.xx, -2 * w * 0.7, 1e-12);
    EXPECT_NEAR(rate.yy, 2 * w * 0.7, 1e-12);
    EXPECT_NEAR(rate.zz, 0.0, 1e-12);
    EXPECT_NEAR(rate.xy, w * (3.0 - -1.0), 1e-12);
    EXPECT_NEAR(rate.xz, -w * 1.3, 1e-12);
    EXPECT_NEAR(rate.yz, w * -0.4, 1e-12);
    EXPECT_NEAR(trace(rate), 0.0, 1e-12);
    EXPECT_NEAR(contract(s, to_mat3(rate)), 0.0, 1e-12);
}

// The same for random antisymmetric velocity gradients (arbitrary spin axes).
TEST(Elastic, JaumannRandomRigidRotation) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int n = 0; n < 100; ++n) {
        const Vec3 om{u(rng), u(rng), u(rng)};
        Mat3 W;  // [omega]_x
        W(0, 1) = -om.z, W(0, 2) = om.y, W(1, 0) = om.z;
        W(1, 2) = -om.x, W(2, 0) = -om.y, W(2, 1) = om.x;
        const SymTensor3 S = random_tensor(rng, 10.0);
        const SymTensor3 rate = jaumann_stress_rate(S, W, 123.0);
        const Mat3 s = to_mat3(S);
        EXPECT_LE(max_abs_diff(to_mat3(rate), matmul(W, s) - matmul(s, W)), 1e-12);
        EXPECT_NEAR(trace(rate), 0.0, 1e-12);
        EXPECT_NEAR(contract(s, to_mat3(rate)), 0.0, 1e-11);
    }
}

// Integrating the Jaumann rate (RK4) over a finite rigid rotation co-rotates the stress:
// S(t) = R(t) S0 R(t)^T, which fixes the sign convention of the rotation terms.
TEST(Elastic, JaumannIntegratesToCoRotation) {
    const double w = 1.0, t_end = std::numbers::pi / 2;
    Mat3 grad_v;
    grad_v(0, 1) = -w;
    grad_v(1, 0) = w;
    const SymTensor3 S0{3.0, -1.0, -2.0, 0.7, -0.4, 1.3};
    SymTensor3 S = S0;
    const int steps = 2000;
    const double dt = t_end / steps;
    for (int k = 0; k < steps; ++k) {
        const SymTensor3 k1 = jaumann_stress_rate(S, grad_v, 1.0);
        const SymTensor3 k2 = jaumann_stress_rate(S + 0.5 * dt * k1, grad_v, 1.0);
        const SymTensor3 k3 = jaumann_stress_rate(S + 0.5 * dt * k2, grad_v, 1.0);
        const SymTensor3 k4 = jaumann_stress_rate(S + dt * k3, grad_v, 1.0);
        S += (dt / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    const SymTensor3 expected = rotate(rotation_about_axis({0, 0, 1}, w * t_end), S0);
    EXPECT_LE(max_abs_diff(S, expected), 1e-10);
    // A 90 degree turn about z swaps xx and yy.
    EXPECT_NEAR(S.xx, S0.yy, 1e-10);
    EXPECT_NEAR(S.yy, S0.xx, 1e-10);
}

// Pure uniaxial strain rate (no spin): dS/dt = 2 G dev(eps_dot), whatever S is.
TEST(Elastic, JaumannUniaxialStrainRate) {
    const double G = 3e5, e = 0.02;
    Mat3 grad_v;
    grad_v(0, 0) = e;
    for (const SymTensor3& S : {SymTensor3{}, SymTensor3{3.0, -1.0, -2.0, 0.7, -0.4, 1.3}}) {
        const SymTensor3 rate = jaumann_stress_rate(S, grad_v, G);
        EXPECT_NEAR(rate.xx, 2 * G * (2 * e / 3), 1e-9);
        EXPECT_NEAR(rate.yy, 2 * G * (-e / 3), 1e-9);
        EXPECT_NEAR(rate.zz, 2 * G * (-e / 3), 1e-9);
        EXPECT_NEAR(rate.xy, 0.0, 1e-12);
        EXPECT_NEAR(rate.xz, 0.0, 1e-12);
        EXPECT_NEAR(rate.yz, 0.0, 1e-12);
    }
    // Pure volumetric strain rate produces no deviatoric stress rate.
    const SymTensor3 iso = jaumann_stress_rate({}, Mat3::identity(), G);
    EXPECT_LE(frob(iso), 1e-9);
}

// A general gradient: 2 G dev(sym(L)) + W S - S W with W = (L - L^T)/2.
TEST(Elastic, JaumannGeneralGradient) {
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-1, 1);
    const double G = 50.0;
    for (int n = 0; n < 50; ++n) {
        Mat3 L;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) L(i, j) = u(rng);
        const SymTensor3 S = random_tensor(rng, 5.0);
        const Mat3 W = 0.5 * (L - transpose(L)), D = 0.5 * (L + transpose(L));
        const double trD = D(0, 0) + D(1, 1) + D(2, 2);
        Mat3 expected = 2 * G * (D - (trD / 3) * Mat3::identity());
        expected += matmul(W, to_mat3(S)) - matmul(to_mat3(S), W);
        EXPECT_LE(max_abs_diff(to_mat3(jaumann_stress_rate(S, L, G)), expected), 1e-11);
    }
}

// ---------------------------------------------------------------------------------------------
// Plasticity

// A trial stress above yield returns exactly to the hardened yield surface along its own
// direction; d eps_p = (vm - Y)/(3G + H); Y grows by H d eps_p; and the consistency condition
// vm_trial - 3G d eps_p = Y + H d eps_p holds.
TEST(Plasticity, RadialReturnAboveYield) {
    std::mt19937_64 rng(5);
    const double G = 1e6, Y0 = 2e3;
    for (const double H : {0.0, 1e5, 2e6}) {
        for (int n = 0; n < 100; ++n) {
            const SymTensor3 trial = deviator(random_tensor(rng, 1e4));
            const double vm = std::sqrt(1.5 * double_dot(trial));
            EXPECT_NEAR(von_mises(trial), vm, 1e-12 * vm);
            if (vm <= Y0 * 1.01) continue;
            const RadialReturn r = radial_return(trial, Y0, G, H);
            const double dep = (vm - Y0) / (3 * G + H);
            EXPECT_NEAR(r.plastic_strain_increment, dep, 1e-12 * dep);
            EXPECT_GT(r.plastic_strain_increment, 0.0);
            EXPECT_NEAR(r.yield_stress, Y0 + H * dep, 1e-12 * Y0);
            if (H == 0) {
                EXPECT_EQ(r.yield_stress, Y0);
            } else {
                EXPECT_GT(r.yield_stress, Y0);
            }
            EXPECT_NEAR(von_mises(r.stress), r.yield_stress, 1e-12 * r.yield_stress);
            // Proportional to the trial: result = (Y/vm) trial componentwise.
            const double c = r.yield_stress / vm;
            EXPECT_LE(max_abs_diff(r.stress, c * trial), 1e-12 * frob(trial));
            EXPECT_NEAR(trace(r.stress), 0.0, 1e-9);
            // Consistency (Wilkins): the elastic predictor minus the plastic corrector.
            EXPECT_NEAR(vm - 3 * G * r.plastic_strain_increment,
                        Y0 + H * r.plastic_strain_increment, 1e-12 * vm);
        }
    }
}

// At or below yield the stress, yield stress and increment are returned unchanged.
TEST(Plasticity, RadialReturnBelowYield) {
    const SymTensor3 trial{1.0, -0.5, -0.5, 0.2, 0.0, -0.1};
    const double vm = von_mises(trial);
    // Hand value: S:S = 1 + 0.25 + 0.25 + 2 (0.04 + 0.01) = 1.6, vm = sqrt(2.4).
    EXPECT_NEAR(vm, std::sqrt(2.4), 1e-14);
    for (const double Y : {vm * 1.5, vm}) {
        const RadialReturn r = radial_return(trial, Y, 1e6, 1e5);
        EXPECT_EQ(r.stress, trial);
        EXPECT_EQ(r.plastic_strain_increment, 0.0);
        EXPECT_EQ(r.yield_stress, Y);
    }
    // Just above yield a (tiny) return happens.
    const RadialReturn r = radial_return(trial, vm * 0.999, 1e6, 0);
    EXPECT_GT(r.plastic_strain_increment, 0.0);
    EXPECT_LT(von_mises(r.stress), vm);
}

TEST(Plasticity, DuctileDamageIsThePlasticStrainOverTheStrainAtFracture) {
    EXPECT_EQ(ductile_damage(0.0, 2.0), 0.0);
    EXPECT_DOUBLE_EQ(ductile_damage(0.5, 2.0), 0.25);
    EXPECT_DOUBLE_EQ(ductile_damage(1.5, 2.0), 0.75);
    EXPECT_EQ(ductile_damage(2.0, 2.0), 1.0);  // torn: the bond breaks at D = 1
    EXPECT_EQ(ductile_damage(7.0, 2.0), 1.0);  // and the damage stays capped
}

// ---------------------------------------------------------------------------------------------
// Damage

// eq. 20 against the hand value for k = 1e26, m = 9, Cg = 45; eq. 21; eq. 22 = (V k)^(-1/m).
TEST(Damage, ReferenceValues) {
    const double alpha = grady_kipp_alpha(45.0, 1e26, 9.0);
    const double hand = 8 * std::numbers::pi * 45.0 * 45.0 * 45.0 * 1e26 / (10.0 * 11.0 * 12.0);
    EXPECT_NEAR(alpha, hand, 1e-12 * hand);
    EXPECT_NEAR(alpha, 1.7350159e29, 1e-6 * 1.7350159e29);  // 8 pi 91125 1e26 / 1320
    EXPECT_NEAR(effective_tensile_strain(3e6, 4e8, 1.5e8), 3e6 / (4e8 + 2e8), 1e-18);
    const double V = 1e-9, k = 1e26, m = 9;
    EXPECT_NEAR(damage_threshold(V, k, m), std::pow(V * k, -1.0 / m), 1e-15);
    EXPECT_NEAR(std::pow(damage_threshold(V, k, m), m) * V * k, 1.0, 1e-12);
    EXPECT_NEAR(damage_threshold(1e-9, 1e27, 1.0), 1e-18, 1e-30);
}

// At a constant strain rate eps = eps_dot t with no cap (active = total = 1), integrating
// d(D^{1/3})/dt = (m + 3)/3 alpha^{1/3} eps^{m/3} gives D^{1/3} = alpha^{1/3} eps_dot^{m/3}
// t^{(m+3)/3}, i.e. D = alpha eps^m t^3. grow_damage stepped many times (strain at each step's
// midpoint) reproduces it to 1e-3 relative.
TEST(Damage, GrowthMatchesClosedFormAtConstantStrainRate) {
    const double m = 9, eps_dot = 100.0, t_end = 1e-4;  // eps(t_end) = 1e-2
    // alpha with D(t_end) = 0.5.
    const double alpha = 0.5 / (std::pow(eps_dot * t_end, m) * t_end * t_end * t_end);
    const int steps = 100000;
    const double dt = t_end / steps;
    double D = 0;
    for (int i = 0; i < steps; ++i) {
        const double eps_mid = eps_dot * (i + 0.5) * dt;
        const double next = grow_damage(D, eps_mid, alpha, m, 1, 1, dt);
        EXPECT_GE(next, D);
        D = next;
        if ((i + 1) % 10000 == 0) {
            const double t = (i + 1) * dt, eps = eps_dot * t;
            const double closed = alpha * std::pow(eps, m) * t * t * t;
            EXPECT_NEAR(D, closed, 1e-3 * closed) << "t " << t;
        }
    }
    EXPECT_NEAR(D, 0.5, 5e-4);
    // The rate itself: d(D^{1/3})/dt of the closed form.
    const double eps = 3e-3;
    EXPECT_NEAR(damage_growth_rate(eps, alpha, m),
                (m + 3) / 3 * std::cbrt(alpha) * std::pow(eps, m / 3),
                1e-12 * damage_growth_rate(eps, alpha, m));
}

// D never exceeds active/total (nor 1), never decreases, and zero/negative strain or no active
// flaws give no growth.
TEST(Damage, CapMonotonicityAndNoGrowth) {
    const double alpha = 1e30, m = 9;
    // Huge step: capped at 3/10.
    EXPECT_DOUBLE_EQ(grow_damage(0.0, 1e-2, alpha, m, 3, 10, 1.0), 0.3);
    EXPECT_LE(grow_damage(0.0, 1e-2, alpha, m, 3, 10, 1.0), 0.3);
    EXPECT_EQ(grow_damage(0.0, 1e-2, alpha, m, 10, 10, 1.0), 1.0);
    EXPECT_EQ(grow_damage(0.0, 1e-2, alpha, m, 20, 10, 1.0), 1.0);  // cap never above 1
    // Repeated small steps approach and stay at the cap.
    double D = 0;
    for (int i = 0; i < 10000; ++i) {
        const double next = grow_damage(D, 1e-2, alpha, m, 2, 5, 1e-8);
        EXPECT_GE(next, D);
        EXPECT_LE(next, 0.4);
        D = next;
    }
    EXPECT_DOUBLE_EQ(D, 0.4);
    // Already above the cap (fewer active flaws now): damage does not heal.
    EXPECT_EQ(grow_damage(0.5, 1e-2, alpha, m, 1, 10, 1e-6), 0.5);
    // No growth for zero / negative strain or no active flaws. (With zero strain the
    // cbrt-then-cube round trip may move D by an ulp, so compare to 4 ulps, and check that
    // many such steps do not ratchet it up.)
    EXPECT_DOUBLE_EQ(grow_damage(0.2, 0.0, alpha, m, 5, 10, 1e-3), 0.2);
    EXPECT_DOUBLE_EQ(grow_damage(0.2, -1e-2, alpha, m, 5, 10, 1e-3), 0.2);
    double idle = 0.2;
    for (int i = 0; i < 100000; ++i)
        idle = grow_damage(idle, i % 2 ? 0.0 : -1e-3, alpha, m, 5, 10, 1e-3);
    EXPECT_DOUBLE_EQ(idle, 0.2);
    EXPECT_EQ(grow_damage(0.2, 1e-2, alpha, m, 0, 10, 1e-3), 0.2);
    EXPECT_EQ(grow_damage(0.0, 1e-2, alpha, m, 0, 0, 1e-3), 0.0);
    EXPECT_EQ(damage_growth_rate(0.0, alpha, m), 0.0);
    EXPECT_EQ(damage_growth_rate(-1.0, alpha, m), 0.0);
    // Positive strain, uncapped small step: D^{1/3} grows by exactly dt * rate.
    const double dt = 1e-9, eps = 1e-3;
    const double root = std::cbrt(0.001) + dt * damage_growth_rate(eps, alpha, m);
    EXPECT_NEAR(grow_damage(0.001, eps, alpha, m, 10, 10, dt), root * root * root, 1e-15);
    EXPECT_GT(grow_damage(0.001, eps, alpha, m, 10, 10, dt), 0.001);
}

// damaged_stress: tensile principal values scale by 1 - D, compressive ones are kept (checked
// through principal() of the result); D = 0 returns the input; D = 1 zeroes a purely tensile
// tensor; a purely compressive tensor is unchanged.
// flaws = "threshold": one flaw at eq. 22's threshold for the particle's own volume, active at
// and above it; damage then grows uncapped to 1, where an explicit 1 of 10 active caps it.
TEST(Damage, TheParticleThresholdIsEq22AndLeavesDamageUncapped) {
    const double V = 8e-12, k = 1e26, m = 9;
    const double threshold = std::pow(V * k, -1 / m);
    EXPECT_NEAR(threshold, 0.022085, 1e-6);  // (8e14)^(-1/9)
    EXPECT_EQ(threshold_flaws(0.99 * threshold, V, k, m).active, 0);
    EXPECT_EQ(threshold_flaws(threshold, V, k, m).active, 1);
    EXPECT_EQ(threshold_flaws(1.01 * threshold, V, k, m).total, 1);
    // Fewer flaws, a higher threshold: (8e10)^(-1/9) at k = 1e22.
    EXPECT_NEAR(threshold_flaws(0.05, V, 1e22, m).active, 0, 0);
    EXPECT_EQ(threshold_flaws(0.07, V, 1e22, m).active, 1);
    const double alpha = grady_kipp_alpha(45, k, m), strain = 2 * threshold;
    const ThresholdFlaws f = threshold_flaws(strain, V, k, m);
    double D = 0, capped = 0;
    for (int step = 0; step < 100000 && D < 1; ++step) {
        D = grow_damage(D, strain, alpha, m, f.active, f.total, 1e-6);
        capped = grow_damage(capped, strain, alpha, m, 1, 10, 1e-6);
    }
    EXPECT_EQ(D, 1.0);
    EXPECT_NEAR(capped, 0.1, 1e-12);
}

TEST(Damage, DamagedStressScalesTensilePart) {
    std::mt19937_64 rng(3);
    int mixed = 0;
    for (int n = 0; n < 300; ++n) {
        const SymTensor3 sigma = random_tensor(rng, 1e6);
        EXPECT_EQ(damaged_stress(sigma, 0.0), sigma);
        const Principal p = principal(sigma);
        if (p.value[0] < 0 && p.value[2] > 0) ++mixed;
        const double D = 0.3 + 0.6 * (n % 3) / 2.0;  // 0.3, 0.6, 0.9
        const Principal q = principal(damaged_stress(sigma, D));
        for (int k = 0; k < 3; ++k) {
            const double expected = p.value[k] > 0 ? (1 - D) * p.value[k] : p.value[k];
            EXPECT_NEAR(q.value[k], expected, 1e-9 * 1e6) << n << " " << k;
        }
        // Compressive part kept exactly in the frame: trace of the compressive part.
        double neg = 0;
        for (double v : p.value)
            if (v < 0) neg += v;
        double neg_q = 0;
        for (double v : q.value)
            if (v < 0) neg_q += v;
        EXPECT_NEAR(neg, neg_q, 1e-9 * 1e6);
    }
    EXPECT_GT(mixed, 50);  // the random set exercises mixed-sign tensors

    // Purely tensile (positive definite, with shear) and D = 1: zero.
    const Mat3 r = rotation_about_axis(normalized(Vec3{0.3, -1, 2}), 1.1);
    const SymTensor3 tensile = rotate(r, SymTensor3{1e6, 2e6, 5e5, 0, 0, 0});
    EXPECT_LE(frob(damaged_stress(tensile, 1.0)), 1e-9 * 1e6);
    // Half damage halves a purely tensile tensor.
    EXPECT_LE(max_abs_diff(damaged_stress(tensile, 0.5), 0.5 * tensile), 1e-9 * 1e6);
    // Purely compressive: unchanged, even with D = 1.
    const SymTensor3 comp = rotate(r, SymTensor3{-1e6, -2e6, -5e5, 0, 0, 0});
    EXPECT_LE(max_abs_diff(damaged_stress(comp, 1.0), comp), 1e-9 * 1e6);
    // Mixed, in a rotated frame: R diag(s1, s2, s3) R^T -> R diag((1-D) s1, s2, (1-D) s3) R^T.
    const SymTensor3 mixed_t = rotate(r, SymTensor3{4e5, -3e5, 1e5, 0, 0, 0});
    const SymTensor3 expected = rotate(r, SymTensor3{0.25 * 4e5, -3e5, 0.25 * 1e5, 0, 0, 0});
    EXPECT_LE(max_abs_diff(damaged_stress(mixed_t, 0.75), expected), 1e-9 * 1e6);
}

// ---------------------------------------------------------------------------------------------
// Flaws

namespace {

std::vector<std::vector<double>> table_contents(const FlawTable& t, std::uint32_t n) {
    std::vector<std::vector<double>> r(n);
    for (std::uint32_t id = 0; id < n; ++id) {
        const auto s = t.of(id);
        r[id].assign(s.begin(), s.end());
    }
    return r;
}

}  // namespace

// A group of N = 1000 ids (5 .. 1004 of 1010 particles) gets round(N ln N) flaws plus one for
// each particle left empty; every flaw index j = 1 .. size() appears exactly once (threshold
// (j/(kV))^(1/m)); every particle has >= 1 flaw, sorted; the weakest is (1/(kV))^(1/m); ids not
// in the group (inside or beyond particle_count) have empty spans; active() counts thresholds
// <= eps.
TEST(Flaws, GroupInvariants) {
    const std::uint32_t N = 1000, first = 5, count = 1010;
    const double V = 2e-6, k = 1e20, m = 6;
    std::vector<std::uint32_t> ids(N);
    for (std::uint32_t i = 0; i < N; ++i) ids[i] = first + i;
    FlawTable t;
    t.add_group(ids, V, k, m, 42);
    t.finish(count);

    const auto drawn = static_cast<std::size_t>(std::round(N * std::log(double(N))));
    EXPECT_EQ(drawn, 6908u);
    std::size_t empty_filled = 0, sum = 0;
    std::set<long long> indices;
    double weakest = INFINITY;
    for (const std::uint32_t id : ids) {
        const auto s = t.of(id);
        ASSERT_GE(s.size(), 1u) << id;
        EXPECT_EQ(t.total(id), static_cast<int>(s.size()));
        EXPECT_TRUE(std::is_sorted(s.begin(), s.end())) << id;
        sum += s.size();
        bool has_late = false;
        for (const double th : s) {
            weakest = std::min(weakest, th);
            const double j = std::pow(th, m) * k * V;
            const long long jr = std::llround(j);
            EXPECT_NEAR(j, double(jr), 1e-6 * j);
            EXPECT_TRUE(indices.insert(jr).second) << "duplicate flaw index " << jr;
            if (jr > static_cast<long long>(drawn)) has_late = true;
        }
        if (has_late) {
            ++empty_filled;
            EXPECT_EQ(s.size(), 1u) << "a late threshold goes only to a particle left empty";
        }
    }
    EXPECT_EQ(sum, t.size());
    EXPECT_EQ(t.size(), drawn + empty_filled);
    EXPECT_LE(empty_filled, 20u);  // expected about N e^{-ln N} = 1
    ASSERT_FALSE(indices.empty());
    EXPECT_EQ(*indices.begin(), 1);
    EXPECT_EQ(*indices.rbegin(), static_cast<long long>(t.size()));
    EXPECT_EQ(indices.size(), t.size());
    EXPECT_NEAR(weakest, std::pow(1 / (k * V), 1 / m), 1e-12 * weakest);
    EXPECT_NEAR(weakest, damage_threshold(V, k, m), 1e-12 * weakest);

    // Ids outside the group.
    for (const std::uint32_t id : {0u, 4u, 1005u, 1009u, 1010u, 5000u}) {
        EXPECT_TRUE(t.of(id).empty()) << id;
        EXPECT_EQ(t.total(id), 0);
        EXPECT_EQ(t.active(id, 1e30), 0);
    }

    // active(id, eps) = number of thresholds <= eps, at, between and around the thresholds.
    for (const std::uint32_t id : {first, first + 17, first + 500, first + N - 1}) {
        const auto s = t.of(id);
        std::vector<double> probes{0.0, s.front() * 0.999, 1e30};
        for (const double th : s) probes.push_back(th), probes.push_back(th * 1.0001);
        for (const double eps : probes) {
            const int expected = static_cast<int>(
                std::count_if(s.begin(), s.end(), [&](double th) { return th <= eps; }));
            EXPECT_EQ(t.active(id, eps), expected) << id << " " << eps;
        }
        EXPECT_EQ(t.active(id, s.front()),
                  1 + static_cast<int>(std::count(s.begin() + 1, s.end(), s.front())));
        EXPECT_EQ(t.active(id, 1e30), t.total(id));
    }
}

// Small groups, where particles are certainly left empty by the N ln N draw: N = 2 draws
// round(2 ln 2) = 1 flaw, so the other particle gets the next threshold (j = 2); N = 1 gets one
// flaw (at least one is drawn). Every particle ends with >= 1 flaw.
TEST(Flaws, SmallGroupsFillEmptyParticles) {
    const double V = 1e-6, k = 1e22, m = 9;
    auto th = [&](double j) { return std::pow(j / (k * V), 1 / m); };
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
        const std::uint32_t ids[] = {3, 4};
        FlawTable t;
        t.add_group(ids, V, k, m, seed);
        t.finish(6);
        EXPECT_EQ(t.size(), 2u);
        ASSERT_EQ(t.total(3), 1);
        ASSERT_EQ(t.total(4), 1);
        const double lo = std::min(t.of(3)[0], t.of(4)[0]), hi = std::max(t.of(3)[0], t.of(4)[0]);
        EXPECT_NEAR(lo, th(1), 1e-12 * lo);
        EXPECT_NEAR(hi, th(2), 1e-12 * hi);
        EXPECT_TRUE(t.of(5).empty());
    }
    const std::uint32_t one[] = {0};
    FlawTable u;
    u.add_group(one, V, k, m, 9);
    u.finish(1);
    ASSERT_EQ(u.total(0), 1);
    EXPECT_NEAR(u.of(0)[0], th(1), 1e-12 * th(1));
    // N = 10: round(10 ln 10) = 23 flaws; each particle >= 1; total = 23 + the empty ones.
    std::vector<std::uint32_t> ten(10);
    for (std::uint32_t i = 0; i < 10; ++i) ten[i] = i;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
        FlawTable w;
        w.add_group(ten, V, k, m, seed);
        w.finish(10);
        std::size_t late = 0;
        for (const std::uint32_t id : ten) {
            ASSERT_GE(w.total(id), 1) << seed << " " << id;
            if (w.of(id).back() > th(23.5)) {
                ++late;
                EXPECT_EQ(w.total(id), 1);
            }
        }
        EXPECT_EQ(w.size(), 23 + late);
    }
}

// Same seed: identical tables; another seed: a different table with the same flaw count
// statistics; two groups do not share ids.
TEST(Flaws, SeedReproducibilityAndGroups) {
    const std::uint32_t N = 1000;
    std::vector<std::uint32_t> ids(N);
    for (std::uint32_t i = 0; i < N; ++i) ids[i] = i;
    auto build = [&](std::uint64_t seed) {
        FlawTable t;
        t.add_group(ids, 1e-6, 1e22, 9, seed);
        t.finish(N);
        return t;
    };
    const FlawTable a = build(1), b = build(1), c = build(2);
    EXPECT_EQ(table_contents(a, N), table_contents(b, N));
    EXPECT_NE(table_contents(a, N), table_contents(c, N));

    // Two groups (even and odd ids) with different materials, one finish.
    std::vector<std::uint32_t> even, odd;
    for (std::uint32_t i = 0; i < 2 * N; ++i) (i % 2 ? odd : even).push_back(i);
    FlawTable g;
    g.add_group(even, 1e-6, 1e22, 9, 7);
    g.add_group(odd, 2e-6, 1e21, 6, 8);
    g.finish(2 * N + 3);
    std::size_t sum = 0;
    for (std::uint32_t i = 0; i < 2 * N; ++i) {
        ASSERT_GE(g.total(i), 1);
        sum += g.of(i).size();
    }
    EXPECT_EQ(sum, g.size());
    double weakest_even = INFINITY, weakest_odd = INFINITY;
    for (std::uint32_t i = 0; i < 2 * N; ++i)
        (i % 2 ? weakest_odd : weakest_even) =
            std::min(i % 2 ? weakest_odd : weakest_even, g.of(i)[0]);
    EXPECT_NEAR(weakest_even, std::pow(1 / (1e22 * 1e-6), 1.0 / 9), 1e-12);
    EXPECT_NEAR(weakest_odd, std::pow(1 / (1e21 * 2e-6), 1.0 / 6), 1e-12);
    for (std::uint32_t id = 2 * N; id < 2 * N + 5; ++id) EXPECT_TRUE(g.of(id).empty());
    // A group's flaws depend only on its own ids/parameters/seed: the even group alone is the
    // same as within the two-group table.
    FlawTable e;
    e.add_group(even, 1e-6, 1e22, 9, 7);
    e.finish(2 * N);
    for (const std::uint32_t id : even) {
        const auto x = e.of(id), y = g.of(id);
        ASSERT_EQ(x.size(), y.size());
        EXPECT_TRUE(std::equal(x.begin(), x.end(), y.begin()));
    }
}

// Fewer flaws only stretch the strain scale (docs/paper-reproduction.md, "Why fewer flaws do not
// give more damage in this model"): with the same seed, the flaw table at k / f is the table at k
// with every threshold times f^(1/m), and eq. 19 driven by the same history in units of the
// thresholds, eps(t) = s(t) (k V)^(-1/m), grows the same damage for every k, because alpha is
// proportional to k (eq. 20).
TEST(Damage, FewerFlawsOnlyStretchTheStrainScale) {
    const std::uint32_t N = 400;
    std::vector<std::uint32_t> ids(N);
    for (std::uint32_t i = 0; i < N; ++i) ids[i] = i;
    const double V = 2.7e-7, m = 9, C_g = 45;
    const double k_many = 1e26, k_few = 1e22;
    FlawTable many, few;
    many.add_group(ids, V, k_many, m, 3);
    few.add_group(ids, V, k_few, m, 3);
    many.finish(N);
    few.finish(N);
    const double stretch = std::pow(k_many / k_few, 1 / m);  // 2.78
    for (std::uint32_t i = 0; i < N; ++i) {
        const auto a = many.of(i), b = few.of(i);
        ASSERT_EQ(a.size(), b.size());
        for (std::size_t q = 0; q < a.size(); ++q) EXPECT_NEAR(b[q], stretch * a[q], 1e-12 * b[q]);
    }
    // The same loading history in the flaws' units, s(t) rising to 5 over 10 microseconds, on
    // the particle with the most flaws: the damage grows the same, through its cap and past it.
    std::uint32_t busy = 0;
    for (std::uint32_t i = 0; i < N; ++i)
        if (many.total(i) > many.total(busy)) busy = i;
    const double scale_many = std::pow(k_many * V, -1 / m), scale_few = std::pow(k_few * V, -1 / m);
    const double alpha_many = grady_kipp_alpha(C_g, k_many, m),
                 alpha_few = grady_kipp_alpha(C_g, k_few, m);
    double D_many = 0, D_few = 0;
    const int steps = 20000;
    const double dt = 1e-5 / steps;
    for (int n = 0; n < steps; ++n) {
        const double s = 5.0 * (n + 0.5) / steps;
        const double eps_many = s * scale_many, eps_few = s * scale_few;
        D_many = grow_damage(D_many, eps_many, alpha_many, m, many.active(busy, eps_many),
                             many.total(busy), dt);
        D_few = grow_damage(D_few, eps_few, alpha_few, m, few.active(busy, eps_few),
                            few.total(busy), dt);
        ASSERT_EQ(many.active(busy, eps_many), few.active(busy, eps_few)) << "s " << s;
        EXPECT_NEAR(D_few, D_many, 1e-9) << "s " << s;
    }
    EXPECT_GT(D_many, 0.5);  // the history does break the particle
}

// ---------------------------------------------------------------------------------------------
// Artificial stress and viscosity

// A purely compressive tensor (negative definite, with shear so that the Gershgorin bound is
// positive and the eigen path runs) gives zero; so does a zero coefficient.
TEST(ArtificialStress, CompressiveGivesZero) {
    const SymTensor3 comp{-1, -1, -3, 0.8, 0.3, 0.3};  // largest eigenvalue about -0.14
    ASSERT_GT(largest_eigenvalue_bound(comp), 0);
    EXPECT_LT(principal(comp).value[2], 0);
    EXPECT_LE(frob(artificial_stress(comp, 0.3)), 1e-15);
    EXPECT_EQ(artificial_stress(SymTensor3{-1, -2, -3, 0, 0, 0}, 0.3), SymTensor3{});
    EXPECT_EQ(artificial_stress(SymTensor3{1, 2, 3, 0.1, 0, 0}, 0.0), SymTensor3{});
}

// diag(s1 > 0, s2 < 0, s3 > 0) gives diag(-eps s1, 0, -eps s3), and in rotated frames
// R diag(...) R^T gives R diag(-eps s1, 0, -eps s3) R^T.
TEST(ArtificialStress, TensilePrincipalPart) {
    const double eps = 0.3, s1 = 2.0, s2 = -5.0, s3 = 0.7;
    const SymTensor3 d{s1, s2, s3, 0, 0, 0};
    const SymTensor3 expected_d{-eps * s1, 0, -eps * s3, 0, 0, 0};
    EXPECT_LE(max_abs_diff(artificial_stress(d, eps), expected_d), 1e-14);
    const Vec3 axes[] = {
        {0, 0, 1}, {1, 0, 0}, normalized(Vec3{1, 1, 1}), normalized(Vec3{-0.3, 2, 0.8})};
    for (const Vec3& axis : axes) {
        for (const double angle : {0.3, 1.0, 2.5}) {
            const Mat3 r = rotation_about_axis(axis, angle);
            const SymTensor3 t = rotate(r, d);
            EXPECT_LE(max_abs_diff(artificial_stress(t, eps), rotate(r, expected_d)), 1e-13)
                << angle;
        }
    }
}

// f_ab^n: 1 at r = dx, (w/w_dx)^n otherwise.
TEST(ArtificialStress, Factor) {
    for (const double w_dx : {1.0, 49.0, 3.7e5})
        EXPECT_DOUBLE_EQ(artificial_stress_factor(w_dx, 1 / w_dx, 4), 1.0);
    EXPECT_DOUBLE_EQ(artificial_stress_factor(0.5, 1.0, 4), 0.0625);
    EXPECT_DOUBLE_EQ(artificial_stress_factor(3.0, 0.5, 3), 3.375);
    EXPECT_EQ(artificial_stress_factor(0.0, 2.0, 4), 0.0);
}

// Pi_ab is zero for separating (v.r >= 0) and positive for approaching pairs, with the hand value
// (-alpha c mu + beta mu^2) / rho, mu = h v.r / (r^2 + eta^2).
TEST(ArtificialViscosity, SignAndValue) {
    const ArtificialViscosity p{1.0, 2.0};
    EXPECT_EQ(monaghan_viscosity(0.0, 1e-4, 1e-8, 0.01, 50, 1000, p), 0.0);
    EXPECT_EQ(monaghan_viscosity(1e-3, 1e-4, 1e-8, 0.01, 50, 1000, p), 0.0);
    for (const double vr : {-1e-9, -1e-5, -1e-3, -1.0}) {
        const double pi = monaghan_viscosity(vr, 1e-4, 1e-8, 0.01, 50, 1000, p);
        EXPECT_GT(pi, 0.0) << vr;
        const double mu = 0.01 * vr / (1e-4 + 1e-8);
        EXPECT_NEAR(pi, (-1.0 * 50 * mu + 2.0 * mu * mu) / 1000, 1e-12 * pi);
    }
    // Larger approach speed, larger Pi.
    EXPECT_GT(monaghan_viscosity(-2e-3, 1e-4, 1e-8, 0.01, 50, 1000, p),
              monaghan_viscosity(-1e-3, 1e-4, 1e-8, 0.01, 50, 1000, p));
    // The beta term alone is still positive.
    EXPECT_GT(monaghan_viscosity(-1e-3, 1e-4, 1e-8, 0.01, 50, 1000, ArtificialViscosity{0.0, 2.0}),
              0.0);
}

namespace {
// A cube of 8^3 particles on a lattice (dx = 1, h = 1.3, cubic spline, unit volumes) and, for
// every particle, the sums G = -sum_b V_b v_ab (x) grad W and M = sum_b V_b x_ba (x) grad W of
// the velocity field v(x) = A x.
struct LatticeSums {
    std::vector<Mat3> G;
    std::vector<SymTensor3> M;
};
LatticeSums lattice_sums(const Mat3& A) {
    const CubicSpline kernel(1.3);
    std::vector<Vec3> x;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k) x.push_back({double(i), double(j), double(k)});
    LatticeSums s;
    for (const Vec3& xa : x) {
        Mat3 G{};
        SymTensor3 M{};
        for (const Vec3& xb : x) {
            const Vec3 r = xa - xb;
            const double d = norm(r);
            if (d == 0 || d >= kernel.support()) continue;
            const double F = kernel.gradient_factor(d);  // grad_a W = r F
            const Vec3 vab = A * xa - A * xb;
            for (int p = 0; p < 3; ++p)
                for (int q = 0; q < 3; ++q) G(p, q) -= vab[p] * r[q] * F;
            M += -F * SymTensor3{r.x * r.x, r.y * r.y, r.z * r.z, r.x * r.y, r.x * r.z, r.y * r.z};
        }
        s.G.push_back(G);
        s.M.push_back(M);
    }
    return s;
}
double max_abs(const Mat3& a) {
    double m = 0;
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q) m = std::max(m, std::abs(a(p, q)));
    return m;
}
}  // namespace

// Wherever every principal value of M is above the floor the correction is exact for a linear
// field, at the block's faces, edges and corners too; that includes particles whose det M is
// below 0.05, which a determinant test would have left uncorrected.
TEST(GradientCorrection, ExactForLinearFieldsWhereverMIsWellPosed) {
    const Mat3 A{{{0.3, -1.2, 0.5}, {0.7, -0.1, 0.9}, {-0.4, 0.8, 0.2}}};
    const LatticeSums s = lattice_sums(A);
    int exact = 0, small_det = 0;
    for (std::size_t a = 0; a < s.G.size(); ++a) {
        const Principal p = principal(s.M[a]);
        if (p.value[0] <= gradient_correction_floor) continue;
        EXPECT_LT(max_abs(corrected_gradient(s.G[a], s.M[a]) - A), 1e-7) << "particle " << a;
        ++exact;
        const Mat3 m = to_mat3(s.M[a]);
        const double det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
                           m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
                           m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
        small_det += det < 0.05;
    }
    EXPECT_GT(exact, 400);  // the interior (216) and most of the surface
    EXPECT_GT(small_det, 0);
}

// A rigid rotation v = omega x x reads as strain in the plain sums at the block's corners;
// corrected, the strain rate is gone everywhere and the spin is kept.
TEST(GradientCorrection, RigidRotationReadsAsNoStrain) {
    const Mat3 Omega{{{0, -2, 1}, {2, 0, -0.5}, {-1, 0.5, 0}}};  // v = Omega x
    const LatticeSums s = lattice_sums(Omega);
    double worst_plain = 0, worst_corrected = 0;
    for (std::size_t a = 0; a < s.G.size(); ++a) {
        const Mat3 L = corrected_gradient(s.G[a], s.M[a]);
        worst_plain = std::max(worst_plain, max_abs(0.5 * (s.G[a] + transpose(s.G[a]))));
        worst_corrected = std::max(worst_corrected, max_abs(0.5 * (L + transpose(L))));
        EXPECT_LT(max_abs(0.5 * (L - transpose(L)) - Omega), 1e-7);
    }
    EXPECT_GT(worst_plain, 0.2);
    EXPECT_LT(worst_corrected, 1e-7);
}

// A single layer of particles: M has no z part (a principal value of 0, under the floor). The
// in-plane columns of the gradient are still exact, the out-of-plane one stays 0 and nothing
// is amplified.
TEST(GradientCorrection, SheetKeepsItsInPlaneGradientExact) {
    const CubicSpline kernel(1.3);
    const Mat3 A{{{0.3, -1.2, 0.5}, {0.7, -0.1, 0.9}, {-0.4, 0.8, 0.2}}};
    const Vec3 xa{3, 4, 0};
    Mat3 G{};
    SymTensor3 M{};
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) {
            const Vec3 r = xa - Vec3{double(i), double(j), 0};
            const double d = norm(r);
            if (d == 0 || d >= kernel.support()) continue;
            const double F = kernel.gradient_factor(d);
            const Vec3 vab = A * r;
            for (int p = 0; p < 3; ++p)
                for (int q = 0; q < 3; ++q) G(p, q) -= vab[p] * r[q] * F;
            M += -F * SymTensor3{r.x * r.x, r.y * r.y, 0, r.x * r.y, 0, 0};
        }
    const Mat3 L = corrected_gradient(G, M);
    for (int p = 0; p < 3; ++p) {
        EXPECT_NEAR(L(p, 0), A(p, 0), 1e-7);
        EXPECT_NEAR(L(p, 1), A(p, 1), 1e-7);
        EXPECT_EQ(L(p, 2), 0.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Torque-free stress forces (physics/solid/torque_free_stress.hpp)

namespace {

// A particle's pairs: offsets r_b and weights w_b = m_b F_ab (< 0, as the kernel's F).
struct Partners {
    std::vector<Vec3> r;
    std::vector<double> w;
    SymTensor3 moment() const {
        SymTensor3 B;
        for (std::size_t b = 0; b < r.size(); ++b)
            B += w[b] * SymTensor3{r[b].x * r[b].x, r[b].y * r[b].y, r[b].z * r[b].z,
                                   r[b].x * r[b].y, r[b].x * r[b].z, r[b].y * r[b].z};
        return B;
    }
    // sum_b w_b r_b x (S r_b + k x r_b): the torque of the pair forces from one particle's
    // stress S and antisymmetric part k, summed pair by pair.
    Vec3 torque(const SymTensor3& S, const Vec3& k) const {
        Vec3 t;
        for (std::size_t b = 0; b < r.size(); ++b)
            t += w[b] * cross(r[b], S * r[b] + cross(k, r[b]));
        return t;
    }
};

// Partners to one side of the particle, as at a free surface.
Partners one_sided_partners(std::mt19937_64& rng, int count) {
    std::uniform_real_distribution<double> u(-1, 1), weight(-2, -0.5);
    Partners p;
    for (int b = 0; b < count; ++b) {
        p.r.push_back({u(rng), u(rng), 0.5 * (u(rng) + 1)});
        p.w.push_back(weight(rng));
    }
    return p;
}

}  // namespace

// stress_torque(S, B) is the pair-by-pair sum of w r x (S r); with k from torque_free_rotation
// the pairs' torque is zero, for any stress and any one-sided neighbourhood.
TEST(TorqueFreeStress, CancelsTheTorqueOfAParticlesPairs) {
    std::mt19937_64 rng(7);
    for (int trial = 0; trial < 50; ++trial) {
        const Partners p = one_sided_partners(rng, 3 + trial % 20);
        const SymTensor3 S = random_tensor(rng, 1e4);
        const SymTensor3 B = p.moment();
        const Vec3 direct = p.torque(S, {});
        const Vec3 t = stress_torque(S, B);
        EXPECT_LT(norm(t - direct), 1e-12 * norm(direct));
        EXPECT_GT(norm(direct), 1e-3 * frob(S) * std::abs(trace(B)));  // a real torque to cancel
        const Vec3 k = torque_free_rotation(B, t);
        EXPECT_LT(norm(p.torque(S, k)), 1e-12 * norm(direct)) << "trial " << trial;
    }
}

// Inside a body (an isotropic moment) the stress puts no torque on its pairs and k is zero; a
// particle whose partners lie on one line, where B - tr(B) I is singular, still gets a k that
// cancels its torque (which is then normal to the line), and one without partners gets none.
TEST(TorqueFreeStress, IsotropicCollinearAndEmptyNeighbourhoods) {
    std::mt19937_64 rng(11);
    const SymTensor3 S = random_tensor(rng, 1e4);
    const SymTensor3 isotropic = SymTensor3::diagonal(-3.0);
    EXPECT_LT(norm(stress_torque(S, isotropic)), 1e-10);
    EXPECT_LT(norm(torque_free_rotation(isotropic, stress_torque(S, isotropic))), 1e-14);

    Partners line;
    const Vec3 axis = normalized(Vec3{1, 2, -0.5});
    for (const double s : {-2.0, -1.0, 0.5, 1.5}) {
        line.r.push_back(s * axis);
        line.w.push_back(-1.0);
    }
    const Vec3 t = stress_torque(S, line.moment());
    EXPECT_GT(norm(t), 1.0);
    const Vec3 k = torque_free_rotation(line.moment(), t);
    EXPECT_LT(norm(line.torque(S, k)), 1e-8 * norm(t));  // the closed-form eigen-solver

    EXPECT_EQ(norm(torque_free_rotation(SymTensor3{}, Vec3{})), 0.0);
}

TEST(WallFriction, CoulombWhileSlidingADragBelowTheCreepSpeed) {
    // Sliding fast: mu N against the motion, whatever the speed.
    const double mu = 0.3, push = 50, dt = 1e-5;
    const Vec3 fast = wall_friction_acceleration({0.2, -0.1, 0}, push, mu, dt);
    EXPECT_NEAR(norm(fast), mu * push, 1e-12);
    EXPECT_NEAR(dot(fast, Vec3{0.2, -0.1, 0}) / (norm(fast) * norm(Vec3{0.2, -0.1, 0})), -1, 1e-14);
    // Slower than 2 dt mu N (3e-4 m/s here): a drag that takes half the velocity per step.
    const Vec3 slow{1e-4, 0, 0};
    const Vec3 a = wall_friction_acceleration(slow, push, mu, dt);
    EXPECT_NEAR(a.x, -0.5 * slow.x / dt, 1e-12);
    EXPECT_LT(norm(a), mu * push);
    // Continuous at the creep speed, and nothing without a push, a coefficient, motion or a step.
    const Vec3 edge{2 * dt * mu * push, 0, 0};
    EXPECT_NEAR(wall_friction_acceleration(edge, push, mu, dt).x, -mu * push, 1e-12);
    EXPECT_EQ(norm(wall_friction_acceleration(slow, 0, mu, dt)), 0);
    EXPECT_EQ(norm(wall_friction_acceleration(slow, push, 0, dt)), 0);
    EXPECT_EQ(norm(wall_friction_acceleration({}, push, mu, dt)), 0);
    EXPECT_EQ(norm(wall_friction_acceleration(slow, push, mu, 0)), 0);
    // The tangential part leaves nothing along the push.
    const Vec3 n = normalized(Vec3{0, 1, 1});
    EXPECT_NEAR(dot(tangential_part({1, 2, 3}, n), n), 0, 1e-15);
}
