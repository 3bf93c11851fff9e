// The fluid validation cases of `bolus validate fluid`, at their quick size.
#include <gtest/gtest.h>

#include "bolus/validation/validation.hpp"

using namespace bolus;

namespace {
void expect_passes(const CaseResult& r) {
    EXPECT_TRUE(r.passed()) << r.name << ": " << r.quantity << " = " << r.measured << " " << r.unit
                            << " > tolerance " << r.tolerance << "\n  " << r.detail;
    std::printf("%s: %s = %.4g %s (tolerance %.4g)\n  %s\n", r.name.c_str(), r.quantity.c_str(),
                r.measured, r.unit.c_str(), r.tolerance, r.detail.c_str());
}
}  // namespace

TEST(ValidationFluid, Hydrostatic) {
    for (const auto& r : validate_hydrostatic(CaseSize::quick)) expect_passes(r);
}

TEST(ValidationFluid, DamBreak) {
    const auto dir = shared_validation_dir();
    if (!std::filesystem::exists(dir / "koshizuka_oka_1996_front.csv"))
        GTEST_SKIP() << "no reference data at " << dir;
    expect_passes(validate_dam_break(CaseSize::quick, dir));
}

TEST(ValidationFluid, Poiseuille) { expect_passes(validate_poiseuille(CaseSize::quick)); }
TEST(ValidationFluid, Couette) { expect_passes(validate_couette(CaseSize::quick)); }
TEST(ValidationFluid, PaddleDoesNotLeak) { expect_passes(validate_paddle_leak(CaseSize::quick)); }
TEST(ValidationFluid, MassConservedExactly) { expect_passes(validate_mass_conservation(CaseSize::quick)); }
