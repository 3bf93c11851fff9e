// Primitive shapes: containment, bounding boxes, volumes, validation, and their meshes
// (closed, outward, volume converging to the shape's).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "bolus/core/error.hpp"
#include "bolus/geometry/mesh_report.hpp"
#include "bolus/geometry/shapes.hpp"

using namespace bolus;
constexpr double pi = std::numbers::pi;

TEST(Shapes, ContainsIsStrict) {
    const Shape box = Box{{0, 0, 0}, {1, 1, 1}};
    EXPECT_TRUE(contains(box, {0.5, 0.5, 0.5}));
    EXPECT_FALSE(contains(box, {1.0, 0.5, 0.5}));
    const Shape sphere = Sphere{{1, 1, 1}, 0.5};
    EXPECT_TRUE(contains(sphere, {1.4, 1, 1}));
    EXPECT_FALSE(contains(sphere, {1.5, 1, 1}));
}

TEST(Shapes, TiltedCylinderContainsAndBounds) {
    const Cylinder c{{0, 0, 0}, {1, 1, 0}, 0.1, 2.0};
    const Vec3 u = normalized(c.axis);
    EXPECT_TRUE(contains(c, 0.99 * u));
    EXPECT_FALSE(contains(c, 1.01 * u));
    EXPECT_TRUE(contains(c, 0.09 * Vec3{0, 0, 1}));
    EXPECT_FALSE(contains(c, 0.11 * Vec3{0, 0, 1}));
    const Box b = bounding_box(c);
    const double half = std::sqrt(0.5) + 0.1 * std::sqrt(0.5);
    EXPECT_NEAR(b.max.x, half, 1e-12);
    EXPECT_NEAR(b.max.y, half, 1e-12);
    EXPECT_NEAR(b.max.z, 0.1, 1e-12);
    EXPECT_NEAR(b.min.x, -half, 1e-12);
}

TEST(Shapes, TorusAndEllipsoidContain) {
    const Torus t{{0, 0, 0}, {0, 0, 2}, 1.0, 0.25};
    EXPECT_TRUE(contains(t, {1, 0, 0}));
    EXPECT_TRUE(contains(t, {0, -1.2, 0.1}));
    EXPECT_FALSE(contains(t, {0, 0, 0}));
    EXPECT_FALSE(contains(t, {1, 0, 0.3}));
    const Box b = bounding_box(t);
    EXPECT_NEAR(b.max.x, 1.25, 1e-12);
    EXPECT_NEAR(b.max.z, 0.25, 1e-12);
    const Ellipsoid e{{0, 0, 0}, {1, 2, 3}};
    EXPECT_TRUE(contains(e, {0, 1.9, 0}));
    EXPECT_FALSE(contains(e, {0.9, 1.9, 0}));
}

TEST(Shapes, Volumes) {
    EXPECT_NEAR(volume(Box{{0, 0, 0}, {1, 2, 3}}), 6, 1e-12);
    EXPECT_NEAR(volume(Sphere{{0, 0, 0}, 2}), 32 * pi / 3, 1e-12);
    EXPECT_NEAR(volume(Cylinder{{0, 0, 0}, {0, 0, 5}, 1, 3}), 3 * pi, 1e-12);
    EXPECT_NEAR(volume(Ellipsoid{{0, 0, 0}, {1, 2, 3}}), 8 * pi, 1e-12);
    EXPECT_NEAR(volume(Torus{{0, 0, 0}, {0, 1, 0}, 2, 0.5}), pi * pi, 1e-12);
}

TEST(Shapes, InvalidShapesThrowClearMessages) {
    auto message = [](const Shape& s) {
        try {
            volume(s);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(Sphere{{0, 0, 0}, -1}).find("sphere radius must be positive"),
              std::string::npos);
    EXPECT_NE(message(Box{{0, 0, 0}, {1, -1, 1}}).find("box min"), std::string::npos);
    EXPECT_NE(message(Cylinder{{0, 0, 0}, {0, 0, 0}, 1, 1}).find("cylinder axis"),
              std::string::npos);
    EXPECT_NE(message(Torus{{0, 0, 0}, {0, 0, 1}, 1, 2}).find("minor_radius"), std::string::npos);
    EXPECT_NE(message(Ellipsoid{{0, 0, 0}, {1, 0, 1}}).find("ellipsoid radius y"),
              std::string::npos);
    EXPECT_THROW(contains(Sphere{{0, 0, 0}, 0}, {0, 0, 0}), InputError);
    EXPECT_THROW(bounding_box(Cylinder{{0, 0, 0}, {0, 0, 1}, 1, -1}), InputError);
    EXPECT_THROW(make_sphere_mesh({0, 0, 0}, -1, 2), InputError);
    EXPECT_THROW(make_box_mesh({1, 0, 0}, {0, 1, 1}), InputError);
}

TEST(Shapes, BoxMeshFacesAndOrientation) {
    const TriangleMesh closed = make_box_mesh({0, 0, 0}, {1, 2, 3});
    EXPECT_NEAR(signed_volume(closed), 6, 1e-12);
    for (std::size_t t = 0; t < closed.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(closed, t);
        EXPECT_GT(dot(triangle_normal(closed, t), (a + b + c) / 3 - Vec3{0.5, 1, 1.5}), 0);
    }
    const std::vector<std::string> open{"+z", "-x"};
    const TriangleMesh inward = make_box_mesh({0, 0, 0}, {1, 1, 1}, open, true);
    EXPECT_EQ(inward.triangles.size(), 8u);
    for (std::size_t t = 0; t < inward.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(inward, t);
        EXPECT_LT(dot(triangle_normal(inward, t), (a + b + c) / 3 - Vec3{0.5, 0.5, 0.5}), 0);
        EXPECT_FALSE(a.z == 1 && b.z == 1 && c.z == 1) << "the +z face is open";
        EXPECT_FALSE(a.x == 0 && b.x == 0 && c.x == 0) << "the -x face is open";
    }
    const std::vector<std::string> bad{"top"};
    EXPECT_THROW(make_box_mesh({0, 0, 0}, {1, 1, 1}, bad), InputError);
}

TEST(Shapes, MeshesAreClosedOutwardAndConverge) {
    struct Case {
        std::string name;
        TriangleMesh mesh;
        double exact_volume;
        double tolerance;
    };
    const Cylinder cylinder{{1, 2, 3}, {1, -1, 2}, 0.5, 2.0};
    const Torus torus{{0, 0, 1}, {0, 1, 1}, 1.0, 0.3};
    const std::vector<Case> cases = {
        {"sphere", make_sphere_mesh({1, 2, 3}, 0.5, 4), volume(Sphere{{}, 0.5}), 0.005},
        {"cylinder", make_cylinder_mesh(cylinder, 128), volume(cylinder), 0.002},
        {"torus", make_torus_mesh(torus, 128, 64), volume(torus), 0.003},
    };
    for (const Case& c : cases) {
        const MeshReport r = analyse_mesh(c.mesh);
        EXPECT_TRUE(r.closed) << c.name;
        EXPECT_EQ(r.inconsistent_edge_count, 0u) << c.name;
        EXPECT_EQ(r.degenerate_triangle_count, 0u) << c.name;
        ASSERT_TRUE(r.enclosed_volume) << c.name;
        EXPECT_GT(*r.enclosed_volume, 0) << c.name << " is not outward";
        EXPECT_NEAR(*r.enclosed_volume / c.exact_volume, 1.0, c.tolerance) << c.name;
    }
    EXPECT_EQ(make_sphere_mesh({0, 0, 0}, 1, 3).triangles.size(), 20u * 64u);
}

TEST(Shapes, MeshHelpersTransformAndFlip) {
    TriangleMesh box = make_box_mesh({0, 0, 0}, {1, 1, 1});
    transform(box, 0.001, {1, 0, 0});
    const Box b = bounding_box(box);
    EXPECT_NEAR(b.min.x, 1.0, 1e-15);
    EXPECT_NEAR(b.max.x, 1.001, 1e-15);
    EXPECT_NEAR(total_area(box), 6e-6, 1e-18);
    const Vec3 n = triangle_normal(box, 0);
    flip_orientation(box);
    EXPECT_EQ(triangle_normal(box, 0), -n);
    EXPECT_NEAR(norm(n), 1.0, 1e-15);
}
