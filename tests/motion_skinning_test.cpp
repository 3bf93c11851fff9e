// Linear blend skinning: identity at rest, weights, a one-joint skin is a rigid rotation, the
// chain composes, velocities are the time derivatives of positions, triangles stay whole, and
// a skinned wall moves its samples in a running scene.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bolus/core/error.hpp"
#include "bolus/geometry/shapes.hpp"
#include "bolus/motion/skinning.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"

using namespace bolus;
constexpr double deg = std::numbers::pi / 180;

namespace {

// A capsule-like bar along +x from 0 to 0.04 m with four joints at 0, 1, 2, 3 cm.
TriangleMesh bar() {
    return make_cylinder_mesh(Cylinder{{0.02, 0, 0}, {1, 0, 0}, 0.004, 0.04}, 24);
}

SkinConfig four_joints() {
    SkinConfig c;
    for (int k = 0; k < 4; ++k) c.joints.push_back({0.01 * k, 0, 0});
    c.tip = {0.04, 0, 0};
    c.angles.resize(4);
    return c;
}

ProfileConfig sinusoid(double amplitude, double period, double phase = 0) {
    ProfileConfig p;
    p.kind = ProfileConfig::Kind::sinusoid;
    p.amplitude = amplitude;
    p.period = period;
    p.phase = phase;
    return p;
}

}  // namespace

TEST(Skinning, WeightsSumToOneAndFollowTheNearestBone) {
    const TriangleMesh mesh = bar();
    const SkinConfig c = four_joints();
    const auto w = bone_weights(c.joints, c.tip, mesh.vertices, 4);
    for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
        double sum = 0;
        for (int k = 0; k < 4; ++k) sum += w[v * 4 + k];
        EXPECT_NEAR(sum, 1, 1e-12);
        // Vertices at the tip end belong mostly to the last bone.
        if (mesh.vertices[v].x > 0.039) {
            EXPECT_GT(w[v * 4 + 3], 0.9);
        }
        if (mesh.vertices[v].x < 0.001) {
            EXPECT_GT(w[v * 4 + 0], 0.9);
        }
    }
}

TEST(Skinning, RestPoseIsTheIdentity) {
    const TriangleMesh mesh = bar();
    const SkinnedMotion skin(four_joints(), mesh.vertices);
    std::vector<Vec3> x(mesh.vertices.size()), v(mesh.vertices.size());
    skin.deform(0.3, mesh.vertices, x, v);
    for (std::size_t i = 0; i < x.size(); ++i) {
        EXPECT_LT(norm(x[i] - mesh.vertices[i]), 1e-15);
        EXPECT_EQ(norm(v[i]), 0);
    }
    EXPECT_FALSE(skin.moving());
}

TEST(Skinning, OneJointIsARigidRotationAboutIt) {
    SkinConfig c;
    c.joints = {{0.01, 0.02, 0}};
    c.tip = {0.05, 0.02, 0};
    c.angles.resize(1);
    c.angles[0][2].value = 30 * deg;  // constant yaw about z
    const TriangleMesh mesh = bar();
    const SkinnedMotion skin(c, mesh.vertices);
    std::vector<Vec3> x(mesh.vertices.size()), v(mesh.vertices.size());
    skin.deform(0, mesh.vertices, x, v);
    const Mat3 R = rotation_about_axis({0, 0, 1}, 30 * deg);
    for (std::size_t i = 0; i < x.size(); ++i) {
        const Vec3 expected = R * (mesh.vertices[i] - c.joints[0]) + c.joints[0];
        EXPECT_LT(norm(x[i] - expected), 1e-15);
    }
}

TEST(Skinning, ChainComposesTheJointRotations) {
    SkinConfig c = four_joints();
    c.angles[0][2].value = 10 * deg;
    c.angles[2][1].value = -20 * deg;
    const TriangleMesh mesh = bar();
    const SkinnedMotion skin(c, mesh.vertices);
    const auto joints = skin.joint_positions(0);
    // Joint 1 turned by joint 0 only; joint 3 by joints 0 and 2.
    const Mat3 R0 = rotation_about_axis({0, 0, 1}, 10 * deg);
    const Mat3 R2 = rotation_about_axis({0, 1, 0}, -20 * deg);
    EXPECT_LT(norm(joints[1] - R0 * c.joints[1]), 1e-15);
    const Vec3 j3_local = R2 * (c.joints[3] - c.joints[2]) + c.joints[2];
    EXPECT_LT(norm(joints[3] - R0 * j3_local), 1e-15);
    // Bone lengths are kept.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(norm(joints[k + 1] - joints[k]), 0.01, 1e-15);
}

TEST(Skinning, VelocitiesAreTheTimeDerivativeOfPositions) {
    SkinConfig c = four_joints();
    c.angles[0][0] = sinusoid(15 * deg, 0.7);
    c.angles[1][2] = sinusoid(25 * deg, 0.5, 0.3);
    c.angles[2][1] = sinusoid(-20 * deg, 0.9, 1.0);
    c.angles[3][2] = sinusoid(30 * deg, 0.4);
    const TriangleMesh mesh = bar();
    const SkinnedMotion skin(c, mesh.vertices);
    EXPECT_TRUE(skin.moving());
    const std::size_t n = mesh.vertices.size();
    std::vector<Vec3> xp(n), xm(n), x(n), v(n), scratch(n);
    const double t = 0.37, e = 1e-6;
    skin.deform(t + e, mesh.vertices, xp, scratch);
    skin.deform(t - e, mesh.vertices, xm, scratch);
    skin.deform(t, mesh.vertices, x, v);
    double worst = 0, largest = 0;
    for (std::size_t i = 0; i < n; ++i) {
        worst = std::max(worst, norm((xp[i] - xm[i]) / (2 * e) - v[i]));
        largest = std::max(largest, norm(v[i]));
    }
    EXPECT_GT(largest, 0.01);
    EXPECT_LT(worst, 1e-6 * largest);
}

TEST(Skinning, ModeratePoseKeepsEveryTriangle) {
    SkinConfig c = four_joints();
    for (int k = 1; k < 4; ++k) c.angles[k][1].value = -20 * deg;  // curl down
    TriangleMesh mesh = bar();
    const SkinnedMotion skin(c, mesh.vertices);
    TriangleMesh posed = mesh;
    std::vector<Vec3> v(mesh.vertices.size());
    skin.deform(0, mesh.vertices, posed.vertices, v);
    ASSERT_EQ(posed.triangles.size(), mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        EXPECT_GT(triangle_area(posed, t), 0.2 * triangle_area(mesh, t));
        EXPECT_GT(dot(triangle_normal(posed, t), triangle_normal(mesh, t)), 0.0);
    }
}

TEST(Skinning, BadSkeletonIsAnInputError) {
    const TriangleMesh mesh = bar();
    SkinConfig c = four_joints();
    c.angles.resize(3);
    EXPECT_THROW(SkinnedMotion(c, mesh.vertices), InputError);
    c = four_joints();
    c.tip = c.joints.back();
    EXPECT_THROW(SkinnedMotion(c, mesh.vertices), InputError);
    EXPECT_THROW(SkinnedMotion(SkinConfig{}, mesh.vertices), InputError);
}

TEST(Skinning, SkinnedWallMovesInAScene) {
    const char* text = R"(
[scene]
name = "skin"
[simulation]
end_time = 0.01
spacing = 0.002
domain_min = [-0.05, -0.05, -0.05]
domain_max = [0.05, 0.05, 0.05]
max_speed = 1
[[fluid]]
name = "drop"
region = { shape = "sphere", center = [0.02, 0, 0.012], radius = 0.004 }
[[wall]]
name = "finger"
[wall.box]
min = [0, -0.004, -0.004]
max = [0.04, 0.004, 0.004]
[wall.skin]
tip = [0.04, 0, 0]
[[wall.skin.joint]]
position = [0, 0, 0]
[[wall.skin.joint]]
position = [0.02, 0, 0]
[wall.skin.joint.angle_y]
type = "ramp"
rate = -100
)";
    SceneConfig scene = load_scene_text(text, "skin.toml", ".");
    ASSERT_TRUE(scene.walls[0].skin.enabled());
    Simulation sim(scene);
    ASSERT_TRUE(sim.walls().bodies()[0].moving());
    for (int i = 0; i < 20; ++i) sim.step();
    // Every vertex at the far end moved; the root's (almost all weight on the fixed root bone)
    // barely.
    double moved_far = 1, moved_root = 0;
    const auto& body = sim.walls().bodies()[0];
    for (std::size_t v = 0; v < body.vertices.size(); ++v) {
        const double d = norm(body.vertices[v] - body.rest_mesh.vertices[v]);
        if (body.rest_mesh.vertices[v].x > 0.039) moved_far = std::min(moved_far, d);
        if (body.rest_mesh.vertices[v].x < 0.001) moved_root = std::max(moved_root, d);
    }
    EXPECT_GT(moved_far, 0);
    EXPECT_LT(moved_root, 0.02 * moved_far);
}

TEST(Skinning, SceneSkinWithoutJointsIsAnError) {
    const char* text = R"(
[scene]
name = "skin"
[simulation]
spacing = 0.002
[[wall]]
name = "finger"
[wall.box]
min = [0, -0.004, -0.004]
max = [0.04, 0.004, 0.004]
[wall.skin]
tip = [0.04, 0, 0]
)";
    try {
        load_scene_text(text, "skin.toml", ".");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("skin.toml"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("joint"), std::string::npos) << e.what();
    }
}
