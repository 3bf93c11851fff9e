// Shared by the validation tests: a case passes, and its figures are printed either way.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>

#include "bolus/validation/validation.hpp"

namespace bolus::test_validation {

inline void expect_passes(const CaseResult& r) {
    EXPECT_TRUE(r.passed()) << r.name << ": " << r.quantity << " = " << r.measured << " " << r.unit
                            << " > tolerance " << r.tolerance << "\n  " << r.detail;
    std::printf("%s: %s = %.4g %s (tolerance %.4g)\n  %s\n", r.name.c_str(), r.quantity.c_str(),
                r.measured, r.unit.c_str(), r.tolerance, r.detail.c_str());
}

}  // namespace bolus::test_validation
