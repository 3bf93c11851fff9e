// Marching tetrahedra of implicit solids: closed, outward, welded meshes whose volumes converge
// to the solid's; solids cut by the box are closed by it; bad input is an InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "bolus/core/error.hpp"
#include "bolus/geometry/fill.hpp"
#include "bolus/geometry/implicit_shapes.hpp"
#include "bolus/geometry/implicit_surface.hpp"
#include "bolus/geometry/mesh_edges.hpp"

using namespace bolus;
constexpr double pi = std::numbers::pi;

namespace {
void expect_closed_and_consistent(const TriangleMesh& mesh) {
    for (const MeshEdge& e : mesh_edges(mesh)) {
        ASSERT_FALSE(is_open(e)) << mesh.name << " edge " << e.a << "-" << e.b;
        ASSERT_FALSE(is_non_manifold(e)) << mesh.name;
        ASSERT_FALSE(is_inconsistently_oriented(e)) << mesh.name;
    }
}
}  // namespace

TEST(ImplicitSurface, SphereIsClosedOutwardAndConverges) {
    const Vec3 c{0.001, -0.002, 0.003};
    const double r = 0.005;
    const auto f = [&](const Vec3& p) { return sdf::sphere(p, c, r); };
    const Box box{c - Vec3{0.006, 0.006, 0.006}, c + Vec3{0.006, 0.006, 0.006}};
    const double exact = 4.0 / 3.0 * pi * r * r * r;
    double previous_error = 1;
    for (double cell : {0.001, 0.0005, 0.00025}) {
        const TriangleMesh mesh = mesh_implicit(f, box, cell, "sphere");
        expect_closed_and_consistent(mesh);
        const double error = std::abs(enclosed_volume(mesh) / exact - 1);
        EXPECT_GT(enclosed_volume(mesh), 0);  // outward
        EXPECT_LT(error, previous_error);
        previous_error = error;
    }
    EXPECT_LT(previous_error, 0.01);
}

TEST(ImplicitSurface, SolidCutByTheBoxIsClosedByIt) {
    const auto f = [](const Vec3& p) { return sdf::sphere(p, {0, 0, 0}, 1.0); };
    const TriangleMesh mesh = mesh_implicit(f, Box{{0, -2, -2}, {2, 2, 2}}, 0.1, "half");
    expect_closed_and_consistent(mesh);
    EXPECT_NEAR(enclosed_volume(mesh), 2.0 / 3.0 * pi, 0.05 * 2.0 / 3.0 * pi);
}

TEST(ImplicitSurface, SmoothUnionOfTwoBlobsFillsAsOneSolid) {
    const auto f = [](const Vec3& p) {
        return sdf::smooth_union(sdf::sphere(p, {-0.6, 0, 0}, 0.5),
                                 sdf::ellipsoid(p, {0.6, 0, 0}, {0.6, 0.4, 0.3}), 0.3);
    };
    const TriangleMesh mesh = mesh_implicit(f, Box{{-1.5, -1, -1}, {1.5, 1, 1}}, 0.05, "blobs");
    expect_closed_and_consistent(mesh);
    const double dx = 0.05;
    const auto points = fill_lattice(mesh, dx);
    EXPECT_NEAR(points.size() * dx * dx * dx, enclosed_volume(mesh), 0.03 * enclosed_volume(mesh));
}

TEST(ImplicitSurface, ScaleToVolumeHitsTheTarget) {
    const auto f = [](const Vec3& p) { return sdf::torus(p, {0, 0, 0}, {0, 0, 1}, 1.0, 0.3); };
    TriangleMesh mesh = mesh_implicit(f, Box{{-1.5, -1.5, -0.5}, {1.5, 1.5, 0.5}}, 0.05, "torus");
    expect_closed_and_consistent(mesh);
    scale_to_volume(mesh, 2.0, {0, 0, 0});
    EXPECT_NEAR(enclosed_volume(mesh), 2.0, 1e-12);
}

TEST(ImplicitSurface, BadInputIsAnInputError) {
    const auto f = [](const Vec3& p) { return sdf::sphere(p, {0, 0, 0}, 1.0); };
    EXPECT_THROW(mesh_implicit(f, Box{{-1, -1, -1}, {1, 1, 1}}, 0, "x"), InputError);
    EXPECT_THROW(mesh_implicit(f, Box{{1, -1, -1}, {1, 1, 1}}, 0.1, "x"), InputError);
    const auto nan = [](const Vec3&) { return std::nan(""); };
    EXPECT_THROW(mesh_implicit(nan, Box{{-1, -1, -1}, {1, 1, 1}}, 0.5, "x"), InputError);
    TriangleMesh empty;
    EXPECT_THROW(scale_to_volume(empty, 1.0, {0, 0, 0}), InputError);
}
