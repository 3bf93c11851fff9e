// The solid validation cases of `bolus validate solid`, at their quick size. The slow or
// failing ones are DISABLED_ (run them with --gtest_also_run_disabled_tests, or
// `bolus validate solid`); docs/validation.md gives the measured values.
#include <gtest/gtest.h>

#include "bolus/validation/validation.hpp"
#include "validation_expect.hpp"

using namespace bolus;

using test_validation::expect_passes;

TEST(ValidationSolid, ElasticSqueezeSlope) {
    expect_passes(elastic_squeeze_case(CaseSize::quick));
}

TEST(ValidationSolid, BrittleBar) {
    for (const CaseResult& r : brittle_bar_cases(CaseSize::quick)) expect_passes(r);
}

// Known failure, kept visible: the plate's period is 22-23 % above the plane-strain
// thin-plate value (the SPH plate is too soft in bending: its free faces transmit less stress
// than they carry), 13 % with solid_numerics.shepard_stress; see docs/validation.md.
TEST(ValidationSolid, DISABLED_OscillatingPlate) {
    for (const CaseResult& r : plate_cases(CaseSize::quick)) expect_passes(r);
}

// Known failure, kept visible: at Gray's artificial stress 0.3 the rings tear (the tensile
// instability) and lose energy.
TEST(ValidationSolid, DISABLED_RubberRings) {
    for (const CaseResult& r : rings_cases(CaseSize::quick)) expect_passes(r);
}

// At an artificial stress of 0.6 the rings rebound whole, two pieces of half the particles
// each, with momentum kept to round-off (their energy still falls by about 40 %).
// Known failure since 2026-12-18, kept visible: at 0.6 the rings rebound whole or one of them
// parts in two halves just after the rebound (2.1-2.25 ms), and a change of round-off decides
// which (2 pieces before the vectorised kernel terms, 3 after; docs/validation.md).
TEST(ValidationSolid, DISABLED_RubberRingsReboundWholeAtArtificialStress06) {
    const RingsResult r = validate_rubber_rings(CaseSize::quick, 0.6);
    EXPECT_TRUE(r.failure.empty()) << r.failure;
    EXPECT_EQ(r.fragments, 2u);
    EXPECT_NEAR(r.largest_fraction, 0.5, 0.01);
    EXPECT_LT(r.momentum_error, 1e-12);
    EXPECT_LT(r.left_velocity, -10);  // moving apart after the rebound
    EXPECT_GT(r.right_velocity, 10);
}

// Known failure, kept visible: the force falls up to 15 % below sigma_y A0 L0 / L (8 % with
// solid_numerics.shepard_stress; docs/validation.md, "Why free surfaces are soft").
TEST(ValidationSolid, DISABLED_PlasticSqueeze) {
    expect_passes(plastic_squeeze_case(CaseSize::quick));
}
