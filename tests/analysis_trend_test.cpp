// The least-squares line, R^2 and spread of a measure across a sweep's variants.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "bolus/analysis/trend.hpp"

using namespace bolus;

TEST(Trend, PointsOnALineFitItExactly) {
    const std::vector<double> x{27.6e3, 55.2e3, 82.8e3, 110.4e3};
    std::vector<double> y;
    for (double v : x) y.push_back(0.124 + 1.136e-5 * v);
    const auto fit = fit_line(x, y);
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->slope, 1.136e-5, 1e-15);
    EXPECT_NEAR(fit->intercept, 0.124, 1e-12);
    EXPECT_NEAR(fit->r_squared, 1.0, 1e-12);
    EXPECT_EQ(fit->points, 4u);
}

TEST(Trend, ScatteredPointsGiveTheTextbookLineAndRSquared) {
    // x = 1..5, y = 2, 4, 5, 4, 5: slope 0.6, intercept 2.2, R^2 = 3.6 / 6 = 0.6.
    const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 4, 5, 4, 5};
    const auto fit = fit_line(x, y);
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->slope, 0.6, 1e-12);
    EXPECT_NEAR(fit->intercept, 2.2, 1e-12);
    EXPECT_NEAR(fit->r_squared, 0.6, 1e-12);
}

TEST(Trend, NonFinitePointsAreLeftOutAndTooFewGiveNoLine) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> x{1, 2, 3, 4}, y{1, nan, 3, 5};
    const auto fit = fit_line(x, y);
    ASSERT_TRUE(fit);
    EXPECT_EQ(fit->points, 3u);
    EXPECT_FALSE(fit_line(std::vector<double>{1, 2, 3}, std::vector<double>{1, nan, 3}));
    EXPECT_FALSE(fit_line(std::vector<double>{2, 2, 2}, std::vector<double>{1, 2, 3}));
    EXPECT_TRUE(std::isnan(fit_line(x, std::vector<double>{7, 7, 7, 7})->r_squared));
}

TEST(Trend, SpreadIsTheRangeOverTheMeanMagnitude) {
    // The paper's K range: under 4 % means (max - min) / mean < 0.04.
    EXPECT_NEAR(relative_spread(std::vector<double>{0.737, 0.782, 0.814}),
                (0.814 - 0.737) / ((0.737 + 0.782 + 0.814) / 3), 1e-12);
    EXPECT_NEAR(relative_spread(std::vector<double>{-1, -3}), 1.0, 1e-12);
    EXPECT_TRUE(std::isnan(relative_spread(std::vector<double>{5})));
}
