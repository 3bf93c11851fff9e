// RigidMotion: the pose is a proper rotation about the pivot plus a translation, and
// velocity_of() is the time derivative of the moving material point (against a central finite
// difference of pose(t).apply(x0)) for a combined rotation and translation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bolus/core/error.hpp"
#include "bolus/motion/rigid_motion.hpp"

using namespace bolus;

namespace {

ProfileConfig sinusoid(double value, double amplitude, double period, double phase) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::sinusoid;
    c.value = value;
    c.amplitude = amplitude;
    c.period = period;
    c.phase = phase;
    return c;
}

ProfileConfig ramp(double value, double rate, double start, double end) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::ramp;
    c.value = value;
    c.rate = rate;
    c.start_time = start;
    c.end_time = end;
    return c;
}

ProfileConfig keyframes(std::vector<double> t, std::vector<double> f) {
    ProfileConfig c;
    c.kind = ProfileConfig::Kind::keyframes;
    c.key_times = std::move(t);
    c.key_values = std::move(f);
    return c;
}

// A jaw-like motion: opening about a tilted axis through a condyle, with protrusion and lift.
MotionConfig combined_motion() {
    MotionConfig m;
    m.pivot = {0.01, -0.02, 0.03};
    m.axis = {0.3, 2.0, -0.5};  // not unit: the motion normalises it
    m.angle = sinusoid(0.1, 0.25, 0.9, 0.4);
    m.translation[0] = ramp(0.0, 0.02, 0.1, 1.2);
    m.translation[1] = keyframes({0.0, 0.3, 0.7, 1.5}, {0.0, 0.004, -0.002, 0.001});
    m.translation[2] = sinusoid(0.0, 0.003, 0.6, -0.7);
    return m;
}

void expect_near(const Vec3& a, const Vec3& b, double tol, double t) {
    EXPECT_NEAR(a.x, b.x, tol) << "t = " << t;
    EXPECT_NEAR(a.y, b.y, tol) << "t = " << t;
    EXPECT_NEAR(a.z, b.z, tol) << "t = " << t;
}

double det(const Mat3& r) {
    return r(0, 0) * (r(1, 1) * r(2, 2) - r(1, 2) * r(2, 1)) -
           r(0, 1) * (r(1, 0) * r(2, 2) - r(1, 2) * r(2, 0)) +
           r(0, 2) * (r(1, 0) * r(2, 1) - r(1, 1) * r(2, 0));
}

}  // namespace

TEST(MotionRigid, VelocityOfIsTheDerivativeOfThePose) {
    const RigidMotion motion(combined_motion());
    const Vec3 points[] = {{0.0, 0.0, 0.0}, {0.05, 0.01, -0.02}, {-0.03, 0.04, 0.06}};
    const double e = 1e-6;
    for (double t = 0.0037; t < 2.0; t += 0.0413) {
        for (const Vec3& x0 : points) {
            const Vec3 fd = (motion.pose(t + e).apply(x0) - motion.pose(t - e).apply(x0)) / (2 * e);
            const Vec3 v = motion.velocity_of(motion.pose(t).apply(x0), t);
            expect_near(v, fd, 1e-6 * norm(v) + 1e-10, t);
        }
    }
}

TEST(MotionRigid, RotatedDirectionsFollowTheAngularVelocity) {
    // d(R n)/dt = omega x (R n) for a direction n.
    const RigidMotion motion(combined_motion());
    const Vec3 n = normalized(Vec3{1, -2, 0.5});
    const double e = 1e-6;
    for (double t = 0.011; t < 2.0; t += 0.097) {
        const Vec3 fd = (motion.pose(t + e).rotate(n) - motion.pose(t - e).rotate(n)) / (2 * e);
        expect_near(cross(motion.angular_velocity(t), motion.pose(t).rotate(n)), fd, 1e-9, t);
    }
}

TEST(MotionRigid, PoseIsAProperRotation) {
    const RigidMotion motion(combined_motion());
    for (double t = 0.0; t < 2.0; t += 0.05) {
        const Mat3 r = motion.pose(t).rotation;
        const Mat3 rrt = r * transpose(r);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) EXPECT_NEAR(rrt(i, j), i == j ? 1.0 : 0.0, 1e-14);
        EXPECT_NEAR(det(r), 1.0, 1e-14);
        // The axis is fixed by the rotation.
        expect_near(r * motion.axis(), motion.axis(), 1e-14, t);
    }
}

TEST(MotionRigid, AxisIsNormalisedAndOmegaIsAxisTimesRate) {
    const MotionConfig config = combined_motion();
    const RigidMotion motion(config);
    EXPECT_NEAR(norm(motion.axis()), 1.0, 1e-15);
    const Profile angle(config.angle);
    const double t = 0.37;
    expect_near(motion.angular_velocity(t), normalized(config.axis) * angle.rate(t), 1e-15, t);
    const Vec3 d{Profile(config.translation[0]).rate(t), Profile(config.translation[1]).rate(t),
                 Profile(config.translation[2]).rate(t)};
    expect_near(motion.translational_velocity(t), d, 1e-15, t);
}

TEST(MotionRigid, PivotAndTranslationAreApplied) {
    MotionConfig m;
    m.pivot = {1, 0, 0};
    m.axis = {0, 0, 1};
    m.angle.value = std::numbers::pi / 2;  // constant quarter turn
    m.translation[2].value = 0.5;
    const RigidMotion motion(m);
    EXPECT_FALSE(motion.moving());
    const Pose pose = motion.pose(3.0);
    expect_near(pose.apply({2, 0, 0}), {1, 1, 0.5}, 1e-15, 3.0);
    expect_near(pose.apply(m.pivot), {1, 0, 0.5}, 1e-15, 3.0);
    expect_near(pose.rotate({1, 0, 0}), {0, 1, 0}, 1e-15, 3.0);
    expect_near(motion.velocity_of({5, 5, 5}, 3.0), {0, 0, 0}, 0.0, 3.0);
}

TEST(MotionRigid, ZeroAxisIsAnInputErrorOnlyWhenTheBodyRotates) {
    MotionConfig m;
    m.axis = {0, 0, 0};
    m.translation[0] = ramp(0, 1, 0, 1);
    EXPECT_NO_THROW(RigidMotion{m});  // never rotates: the axis does not matter
    m.angle = sinusoid(0, 0.1, 1, 0);
    EXPECT_THROW(RigidMotion{m}, InputError);
    m.angle = ProfileConfig{};
    m.angle.value = 0.2;
    EXPECT_THROW(RigidMotion{m}, InputError);  // a fixed non-zero turn about no axis
}

TEST(MotionRigid, MovingWhenAnyProfileIsNotConstant) {
    MotionConfig m;
    EXPECT_FALSE(m.moving());
    EXPECT_FALSE(RigidMotion(m).moving());
    EXPECT_FALSE(RigidMotion().moving());
    m.translation[1] = ramp(0, 0.1, 0, 1);
    EXPECT_TRUE(m.moving());
    EXPECT_TRUE(RigidMotion(m).moving());
    m.translation[1] = ProfileConfig{};
    m.angle = sinusoid(0, 0.1, 1, 0);
    EXPECT_TRUE(m.moving());
    EXPECT_TRUE(RigidMotion(m).moving());
}
