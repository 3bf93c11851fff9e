// The paper's jaw and tongue motions: the bite closes by the gape at a constant rate, the
// chewing cycle starts open and meets at half periods, velocities are the time derivatives of
// positions, and the tongue keys stay at rest before the stroke starts.
#include <gtest/gtest.h>

#include <numbers>

#include "bolus/motion/mouth_motions.hpp"
#include "bolus/motion/rigid_motion.hpp"
#include "bolus/motion/skinning.hpp"

using namespace bolus;
constexpr double deg = std::numbers::pi / 180;

namespace {
// Central difference of the motion of the material point at rest position x0.
Vec3 finite_difference(const RigidMotion& m, const Vec3& x0, double t) {
    const double e = 1e-6;
    return (m.pose(t + e).apply(x0) - m.pose(t - e).apply(x0)) / (2 * e);
}
}  // namespace

TEST(MouthMotions, BiteClosesByTheGapeAtAConstantRate) {
    const Vec3 hinge{0, -0.0866, 0.025};
    const Vec3 incisor{0, 0, -0.0002};
    const RigidMotion bite(bite_motion(hinge, {1, 0, 0}, -1, 8 * deg, 0.8));
    // Open at t = 0 (about 14 mm lower at the incisors), closed at 0.8 s, then held.
    const Vec3 open = bite.pose(0).apply(incisor);
    EXPECT_LT(open.z, incisor.z - 0.010);
    EXPECT_LT(norm(bite.pose(0.8).apply(incisor) - incisor), 1e-15);
    EXPECT_LT(norm(bite.pose(1.0).apply(incisor) - incisor), 1e-15);
    const Vec3 half = bite.pose(0.4).apply(incisor);
    EXPECT_NEAR(half.z, incisor.z + 0.5 * (open.z - incisor.z), 0.03 * (incisor.z - open.z));
    for (double t : {0.1, 0.37, 0.79}) {
        const Vec3 x = bite.pose(t).apply(incisor);
        EXPECT_LT(norm(bite.velocity_of(x, t) - finite_difference(bite, incisor, t)), 1e-8);
    }
}

TEST(MouthMotions, ChewingStartsOpenAndMeetsAtHalfPeriods) {
    const RigidMotion chew(chewing_motion(ChewingCycle{}));
    const Vec3 molar{0.02, -0.03, 0};
    const Vec3 start = chew.pose(0).apply(molar) - molar;
    EXPECT_NEAR(start.z, -8e-3, 1e-15);
    EXPECT_NEAR(start.y, 3e-3, 1e-15);  // 180 degrees to the vertical: forward when open
    EXPECT_NEAR(start.x, 1e-3, 1e-15);
    for (double t : {0.5, 1.5, 2.5}) EXPECT_LT(norm(chew.pose(t).apply(molar) - molar), 1e-12) << t;
    for (double t : {0.1, 0.6, 2.2}) {
        const Vec3 x = chew.pose(t).apply(molar);
        EXPECT_LT(norm(chew.velocity_of(x, t) - finite_difference(chew, molar, t)), 1e-8);
    }
}

TEST(MouthMotions, ChewingWithAStopGapClosesThatFarShort) {
    ChewingCycle cycle;
    cycle.stop_gap = 1e-3;
    const RigidMotion chew(chewing_motion(cycle));
    const Vec3 molar{0.02, -0.03, 0};
    EXPECT_NEAR((chew.pose(0).apply(molar) - molar).z, -9e-3, 1e-15);
    for (double t : {0.5, 1.5}) {
        const Vec3 d = chew.pose(t).apply(molar) - molar;
        EXPECT_NEAR(d.z, -1e-3, 1e-15) << t;
        EXPECT_NEAR(d.x, 0, 1e-15) << t;
    }
}

TEST(MouthMotions, TongueStirHoldsTheRestPoseUntilItStarts) {
    const auto angles = tongue_stir_angles(0.3, 1.2);
    ASSERT_EQ(angles.size(), 4u);
    SkinConfig c;
    for (int k = 0; k < 4; ++k) c.joints.push_back({0, -0.04 + 0.01 * k, -0.01});
    c.tip = {0, 0.0, -0.01};
    c.angles = angles;
    const std::vector<Vec3> rest{{0, -0.001, -0.01}, {0.002, -0.02, -0.008}};
    const SkinnedMotion skin(c, rest);
    EXPECT_TRUE(skin.moving());
    std::vector<Vec3> x(2), v(2);
    skin.deform(0.2, rest, x, v);
    for (int i = 0; i < 2; ++i) EXPECT_LT(norm(x[i] - rest[i]), 1e-15);
    // During the stroke the tip leaves its rest position: down and to the left first.
    skin.deform(0.3 + 0.15 * 1.2, rest, x, v);
    EXPECT_LT(x[0].z, rest[0].z - 1e-3);
    EXPECT_LT(x[0].x, rest[0].x - 1e-3);
}
