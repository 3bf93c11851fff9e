// The solid validation cases of `bolus validate solid`, at their quick size. The slow or
// failing ones are DISABLED_ (run them with --gtest_also_run_disabled_tests, or
// `bolus validate solid`); docs/validation.md gives the measured values.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

#include "bolus/core/mat3.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/physics/solid/elastic.hpp"
#include "bolus/validation/validation.hpp"
#include "validation_expect.hpp"

using namespace bolus;

using test_validation::expect_passes;

TEST(ValidationHelpers, UniaxialCompressionReferenceIsTheElasticLawIntegrated) {
    // The squeeze's reference curve against eqs. 7-10 integrated in time with the code's own
    // functions: the length falls at a constant nominal rate, and each step takes the lateral
    // strain rate that leaves the sides free (sigma_rr = 0, by bisection), the density by
    // continuity.
    const double K = 3.15e6, G = 1.17e6, rho0 = 1200;
    const double E = 9 * K * G / (3 * K + G);
    EXPECT_NEAR(uniaxial_compression_stress(K, G, 1e-6) / (E * 1e-6), 1, 1e-5);
    const double c = solid_sound_speed(K, rho0);
    double lz = 1, lr = 1, rho = rho0;
    SymTensor3 S{};
    const int steps = 20000;
    const double final_strain = 0.03, de = final_strain / steps;  // dt = 1
    auto after = [&](double Dz, double Dr) {  // S and rho after one step at rates Dz, Dr
        Mat3 grad{};
        grad(0, 0) = grad(1, 1) = Dr;
        grad(2, 2) = Dz;
        return std::pair{S + jaumann_stress_rate(S, grad, G), rho * (1 - (Dz + 2 * Dr))};
    };
    for (int k = 0; k < steps; ++k) {
        const double Dz = -de / lz;
        // sigma_rr rises with Dr: compressive at Dr = 0, tensile at Dr = -Dz.
        double compressive = 0, tensile = -Dz;
        for (int it = 0; it < 100; ++it) {
            const double mid = 0.5 * (compressive + tensile);
            const auto [S1, rho1] = after(Dz, mid);
            (S1.xx - solid_pressure(rho1, rho0, c) > 0 ? tensile : compressive) = mid;
        }
        const double Dr = 0.5 * (compressive + tensile);
        std::tie(S, rho) = after(Dz, Dr);
        lz += lz * Dz;
        lr += lr * Dr;
    }
    const double nominal = -(S.zz - solid_pressure(rho, rho0, c)) * lr * lr;
    EXPECT_NEAR(1 - lz, final_strain, 1e-12);
    EXPECT_NEAR(nominal / uniaxial_compression_stress(K, G, final_strain), 1, 1e-5);
    // And it stiffens: 4.9 % over 1-3 % strain for this gel (the squeeze case's detail).
    const double secant =
        (uniaxial_compression_stress(K, G, 0.03) - uniaxial_compression_stress(K, G, 0.01)) /
        (0.02 * E);
    EXPECT_GT(secant, 1.04);
    EXPECT_LT(secant, 1.06);
}

// Known failure, kept visible: the slope between the end layers is 7.5 % below the elastic law's
// exact one over 1-3 % strain (3.1 % below E A0 / L0, which it passed against until 2026-12-20;
// E A0 / L0 is the exact curve's slope at zero strain, and it steepens by 4.9 % over that range).
// The free faces are soft (docs/validation.md).
TEST(ValidationSolid, DISABLED_ElasticSqueezeSlope) {
    expect_passes(elastic_squeeze_case(CaseSize::quick));
}

// In total Lagrangian form the squeezed elastic cylinder's slope is within 5 % of the elastic
// law's exact one (2.3 % below measured, its middle half 1.2 % above; docs/validation.md).
TEST(ValidationSolid, ElasticSqueezeSlopeInTotalLagrangianForm) {
    expect_passes(elastic_squeeze_case(CaseSize::quick, true));
}

TEST(ValidationSolid, BrittleBar) {
    for (const CaseResult& r : brittle_bar_cases(CaseSize::quick)) expect_passes(r);
}

// Known failure, kept visible: the plate's period is 22-23 % above the plane-strain
// thin-plate value (the SPH plate is too soft in bending: its free faces transmit less stress
// than they carry), 13 % with solid_numerics.shepard_stress; see docs/validation.md.
// Wall friction (beyond the paper): a gel block slides down a 30 degree slope at g sin
// frictionless and at g (sin - mu cos) with mu 0.3, each within 5 %, and mu 0.3 holds it on 10.
TEST(ValidationSolid, SlidingBlockFollowsCoulombsLaw) {
    for (const CaseResult& r : friction_cases(CaseSize::quick)) expect_passes(r);
}

TEST(ValidationSolid, DISABLED_OscillatingPlate) {
    for (const CaseResult& r : plate_cases(CaseSize::quick)) expect_passes(r);
}

// Known failure, kept visible: at Gray's artificial stress 0.3 the rings tear (the tensile
// instability) and lose energy.
TEST(ValidationSolid, DISABLED_RubberRings) {
    for (const CaseResult& r : rings_cases(CaseSize::quick)) expect_passes(r);
}

// At an artificial stress of 0.6 the rings should rebound whole: two pieces of half the
// particles each, each ring closed, momentum kept to round-off.
// Known failure, kept visible: the count is 2 or 3 by round-off (docs/validation.md), and on
// 2026-12-19, at 2 pieces, one ring was cut open (a 55-degree empty sector).
TEST(ValidationSolid, DISABLED_RubberRingsReboundWholeAtArtificialStress06) {
    const RingsResult r = validate_rubber_rings(CaseSize::quick, 0.6);
    EXPECT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_EQ(r.fragments, 2u);
    EXPECT_NEAR(r.largest_fraction, 0.5, 0.01);
    EXPECT_EQ(r.open_sector, 0.0);  // a ring cut once is still one piece
    EXPECT_LT(r.momentum_error, 1e-12);
    EXPECT_LT(r.left_velocity, -10);  // moving apart after the rebound
    EXPECT_GT(r.right_velocity, 10);
}

// With the bonds in total Lagrangian form (solid_numerics.total_lagrangian, beyond the paper)
// there is no tensile instability: the rings rebound as two closed rings, momentum to
// round-off, and kinetic + elastic energy + the artificial viscosity's heat within 2 %
// (1.32 % measured, docs/validation.md).
TEST(ValidationSolid, RubberRingsReboundWholeInTotalLagrangianForm) {
    const RingsResult r = validate_rubber_rings(CaseSize::quick, 0.0, true);
    EXPECT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_EQ(r.fragments, 2u);
    EXPECT_NEAR(r.largest_fraction, 0.5, 0.01);
    EXPECT_EQ(r.open_sector, 0.0);
    EXPECT_LT(r.momentum_error, 1e-12);
    EXPECT_LT(r.worst_energy_error, 0.02);
    EXPECT_LT(r.left_velocity, -10);
    EXPECT_GT(r.right_velocity, 10);
}

namespace {

// The plate stays in one piece, swings through at least two half periods, and its period is
// within `tolerance` (a fraction) of the thin-plate value.
void expect_plate_period_within(const PlateResult& p, double tolerance) {
    EXPECT_EQ(p.fragments, 1u);
    EXPECT_GE(p.half_periods, 2);
    EXPECT_LT(std::abs(p.period / p.theory_period - 1), tolerance)
        << "period " << p.period << " s, thin-plate " << p.theory_period << " s";
}

}  // namespace

// In total Lagrangian form, with the deformation gradient fitted to second order, the plate's
// period at V_f = 0.05 is within 10 % of the thin-plate value (5.35 % long measured,
// docs/validation.md; at V_f = 0.01 5.6 % at this size, against 5 %: the next test).
TEST(ValidationSolid, OscillatingPlateInTotalLagrangianForm) {
    expect_plate_period_within(validate_oscillating_plate(CaseSize::quick, 0.05, false, true),
                               0.10);
}

// At small amplitude (V_f = 0.01) the period must be within 5 %. At the quick size (H / dx = 6)
// it is 5.6 % long: the lattice's second moment and the clamp's edge, spread over the kernel,
// each take a share that falls with dx (docs/validation.md, "The plate's error budget"). At the
// full size (H / dx = 10, 6,240 particles, 154,504 steps, about an hour on one thread) it is
// 3.1 % long.
TEST(ValidationSolid, OscillatingPlateAtSmallAmplitudeInTotalLagrangianFormFullSize) {
    expect_plate_period_within(validate_oscillating_plate(CaseSize::full, 0.01, false, true), 0.05);
}

// In total Lagrangian form the squeezed plastic cylinder carries sigma_y A0 L0 / L to within
// 5 % from 3 to 30 % height reduction (2.8 % measured, docs/validation.md).
TEST(ValidationSolid, PlasticSqueezeInTotalLagrangianForm) {
    expect_passes(plastic_squeeze_case(CaseSize::quick, false, true));
}

// Known failure, kept visible: the force falls up to 15 % below sigma_y A0 L0 / L (8 % with
// solid_numerics.shepard_stress; docs/validation.md, "Why free surfaces are soft").
TEST(ValidationSolid, DISABLED_PlasticSqueeze) {
    expect_passes(plastic_squeeze_case(CaseSize::quick));
}

// The rings' wholeness measure: a ring (radii 3 and 4 cm, dx 2 mm) has no empty sector about its
// centre; with the particles of a 40-degree wedge moved across to the far side (a cut ring
// opened) it has one of about 40 degrees. Seconds, in the default suite.
TEST(ValidationHelpers, OpenSectorIsZeroForARingAndSeesAnOpenedOne) {
    SceneConfig s;
    s.name = "ring";
    s.spacing = 2e-3;
    s.gravity = {0, 0, 0};
    s.domain_min = {-0.1, -0.1, 0};
    s.domain_max = {0.1, 0.1, 0.012};
    s.periodic = {false, false, true};
    SolidMaterial rubber;
    rubber.name = "rubber";
    rubber.bulk_modulus = 1e6;
    rubber.shear_modulus = 2e5;
    s.materials.push_back(rubber);
    SolidConfig ring;
    ring.name = "ring";
    ring.material = "rubber";
    ring.region.kind = ShapeConfig::Kind::cylinder;
    ring.region.center = {0, 0, 0.006};
    ring.region.radius = 0.04;
    ring.region.inner_radius = 0.03;
    ring.region.length = 0.012;
    s.solids.push_back(ring);
    Simulation sim(s);
    EXPECT_EQ(open_sector(sim, 0), 0.0);
    auto x = sim.particles()[sim.fields().position];
    for (Vec3& p : x)
        if (std::abs(std::atan2(p.y, p.x)) < 20.0 * std::numbers::pi / 180) p.x = -p.x;
    EXPECT_NEAR(open_sector(sim, 0), 40, 10);
}
