// Profiles: rate() is the exact derivative of value() for every kind (against a central finite
// difference), ramps hold outside their window, keyframes pass through their keys exactly, stay
// monotone between monotone keys and have a continuous velocity, including at the held ends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "bolus/core/error.hpp"
#include "bolus/motion/profile.hpp"

using namespace bolus;

namespace {

// Checks rate(t) against (value(t + e) - value(t - e)) / 2e at every t in `times`.
void expect_rate_is_derivative(const Profile& p, const std::vector<double>& times) {
    for (const double t : times) {
        const double e = 1e-6;
        const double fd = (p.value(t + e) - p.value(t - e)) / (2 * e);
        const double r = p.rate(t);
        EXPECT_NEAR(r, fd, 1e-6 * std::abs(r) + 1e-9) << "t = " << t;
    }
}

std::vector<double> sample_times(double from, double to, double step) {
    std::vector<double> times;
    for (double t = from; t < to; t += step) times.push_back(t);
    return times;
}

ProfileConfig keyframe_config(std::vector<double> times, std::vector<double> values) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::keyframes;
    c.key_times = std::move(times);
    c.key_values = std::move(values);
    return c;
}

}  // namespace

TEST(ProfileConstant, ValueAndZeroRate) {
    ProfileConfig c;
    c.value = 0.25;
    const Profile p(c);
    EXPECT_TRUE(p.is_constant());
    for (double t : {-3.0, 0.0, 1.5, 1e6}) {
        EXPECT_EQ(p.value(t), 0.25);
        EXPECT_EQ(p.rate(t), 0.0);
    }
    EXPECT_EQ(Profile().value(2.0), 0.0);
}

TEST(ProfileRamp, HoldsBeforeAndAfterAndRampsBetween) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::ramp;
    c.value = 0.1;
    c.rate = -0.4;
    c.start_time = 0.5;
    c.end_time = 2.0;
    const Profile p(c);
    EXPECT_FALSE(p.is_constant());
    EXPECT_DOUBLE_EQ(p.value(-1.0), 0.1);
    EXPECT_DOUBLE_EQ(p.value(0.5), 0.1);
    EXPECT_DOUBLE_EQ(p.value(1.0), 0.1 - 0.4 * 0.5);
    EXPECT_DOUBLE_EQ(p.value(2.0), 0.1 - 0.4 * 1.5);
    EXPECT_DOUBLE_EQ(p.value(7.0), 0.1 - 0.4 * 1.5);
    EXPECT_EQ(p.rate(0.2), 0.0);
    EXPECT_EQ(p.rate(1.2), -0.4);
    EXPECT_EQ(p.rate(2.5), 0.0);
    // Away from the two kinks (0.5 and 2.0) rate is the derivative, in the holds too.
    expect_rate_is_derivative(p, sample_times(-1.0 + 0.0071, 3.0, 0.0137));
}

TEST(ProfileRamp, DefaultEndTimeRampsForever) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::ramp;
    c.rate = 2.0;
    const Profile p(c);
    EXPECT_DOUBLE_EQ(p.value(1e3), 2e3);
    EXPECT_EQ(p.rate(1e3), 2.0);
}

TEST(ProfileRamp, EndBeforeStartIsAnInputError) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::ramp;
    c.start_time = 1.0;
    c.end_time = 0.5;
    EXPECT_THROW(Profile{c}, InputError);
}

TEST(ProfileSinusoid, ValueWithPhaseAndDerivative) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::sinusoid;
    c.value = 0.05;
    c.amplitude = 0.2;
    c.period = 0.8;
    c.phase = 1.1;
    const Profile p(c);
    for (double t : {0.0, 0.3, 1.7}) {
        EXPECT_NEAR(p.value(t), 0.05 + 0.2 * std::sin(2 * std::numbers::pi * t / 0.8 + 1.1), 1e-15);
    }
    expect_rate_is_derivative(p, sample_times(-1.0, 3.0, 0.0173));
}

TEST(ProfileSinusoid, NonPositivePeriodIsAnInputError) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::sinusoid;
    c.period = 0;
    EXPECT_THROW(Profile{c}, InputError);
    c.period = -1;
    EXPECT_THROW(Profile{c}, InputError);
}

TEST(KeyframeProfile, PassesThroughTheKeysExactlyAndHoldsTheEnds) {
    const std::vector<double> t = {0.0, 0.1, 0.35, 0.4, 1.0, 1.3};
    const std::vector<double> f = {0.0, 0.3, -0.2, -0.1, 0.5, 0.5};
    const Profile p(keyframe_config(t, f));
    for (std::size_t k = 0; k < t.size(); ++k) EXPECT_EQ(p.value(t[k]), f[k]) << "key " << k;
    EXPECT_EQ(p.value(-5.0), f.front());
    EXPECT_EQ(p.value(9.0), f.back());
    EXPECT_EQ(p.rate(-5.0), 0.0);
    EXPECT_EQ(p.rate(9.0), 0.0);
}

TEST(KeyframeProfile, RateIsTheDerivativeEverywhere) {
    const Profile p(
        keyframe_config({0.0, 0.1, 0.35, 0.4, 1.0, 1.3}, {0.0, 0.3, -0.2, -0.1, 0.5, 0.7}));
    expect_rate_is_derivative(p, sample_times(-0.5 + 0.0031, 2.0, 0.0071));
}

TEST(KeyframeProfile, VelocityIsContinuousAtKeysAndEnds) {
    const std::vector<double> t = {0.0, 0.2, 0.5, 0.6, 1.0};
    const Profile p(keyframe_config(t, {0.0, 0.4, 0.5, 0.2, 1.0}));
    for (const double tk : t) {
        const double e = 1e-9;
        EXPECT_NEAR(p.rate(tk - e), p.rate(tk + e), 1e-6) << "t = " << tk;
    }
}

TEST(KeyframeProfile, MonotoneKeysGiveAMonotoneCurve) {
    // Fritsch-Carlson: no overshoot between monotone keys, even with a sharp step.
    const std::vector<double> t = {0.0, 1.0, 1.1, 2.0, 3.0};
    const std::vector<double> f = {0.0, 0.0, 1.0, 1.0, 1.5};
    const Profile p(keyframe_config(t, f));
    double previous = p.value(0.0);
    for (double s = 0.0; s <= 3.0; s += 0.001) {
        const double v = p.value(s);
        EXPECT_GE(v, previous - 1e-15) << "t = " << s;
        EXPECT_GE(p.rate(s), -1e-12) << "t = " << s;
        EXPECT_LE(v, 1.5);
        previous = v;
    }
    // The flat segments stay exactly flat (zero tangents at a change of slope sign or zero).
    EXPECT_EQ(p.value(0.5), 0.0);
    EXPECT_EQ(p.value(1.5), 1.0);
}

TEST(KeyframeProfile, TwoKeysIsASmoothStep) {
    const Profile p(keyframe_config({1.0, 3.0}, {2.0, 4.0}));
    EXPECT_DOUBLE_EQ(p.value(2.0), 3.0);
    EXPECT_DOUBLE_EQ(p.rate(2.0), 1.5);  // cubic smoothstep, peak rate 3/2 the secant
    expect_rate_is_derivative(p, sample_times(0.0031, 4.0, 0.0173));
}

TEST(KeyframeProfile, BadTablesAreInputErrors) {
    EXPECT_THROW(Profile{keyframe_config({0.0}, {1.0})}, InputError);
    EXPECT_THROW(Profile{keyframe_config({}, {})}, InputError);
    EXPECT_THROW(Profile{keyframe_config({0.0, 1.0}, {1.0})}, InputError);
    EXPECT_THROW(Profile{keyframe_config({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0})}, InputError);
    EXPECT_THROW(Profile{keyframe_config({0.0, 2.0, 1.0}, {1.0, 2.0, 3.0})}, InputError);
}
