// Surface sampling: coverage (no gaps, also across shared edges), at least one sample per
// triangle, exact area bookkeeping, determinism, and samples that follow a deforming mesh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "bolus/core/error.hpp"
#include "bolus/geometry/shapes.hpp"
#include "bolus/geometry/surface_sampling.hpp"

using namespace bolus;

namespace {

TriangleMesh single_triangle(Vec3 a, Vec3 b, Vec3 c) {
    TriangleMesh mesh;
    mesh.vertices = {a, b, c};
    mesh.triangles = {{0, 1, 2}};
    return mesh;
}

std::vector<Vec3> positions(const TriangleMesh& mesh, const std::vector<SurfaceSample>& samples) {
    std::vector<Vec3> p;
    for (const SurfaceSample& s : samples) p.push_back(sample_position(mesh, s));
    return p;
}

// Largest distance from a point of a fine barycentric grid over every triangle to its nearest
// sample.
double largest_gap(const TriangleMesh& mesh, const std::vector<Vec3>& samples, int fine) {
    double worst = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(mesh, t);
        for (int i = 0; i <= fine; ++i)
            for (int j = 0; i + j <= fine; ++j) {
                const double b1 = double(i) / fine, b2 = double(j) / fine;
                const Vec3 p = (1 - b1 - b2) * a + b1 * b + b2 * c;
                double nearest = std::numeric_limits<double>::infinity();
                for (const Vec3& s : samples) nearest = std::min(nearest, norm2(s - p));
                worst = std::max(worst, std::sqrt(nearest));
            }
    }
    return worst;
}

double nearest_neighbour_distance(const std::vector<Vec3>& samples, std::size_t i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < samples.size(); ++j)
        if (j != i) nearest = std::min(nearest, norm(samples[j] - samples[i]));
    return nearest;
}

}  // namespace

TEST(Sampling, CoversLargeTrianglesWithoutGaps) {
    const double spacing = 1e-4;
    const std::vector<TriangleMesh> triangles = {
        single_triangle({0, 0, 0}, {20 * spacing, 0, 0}, {10 * spacing, 17.3 * spacing, 0}),
        single_triangle({0, 0, 0}, {20 * spacing, 0, 0}, {0, 20 * spacing, 0}),
        single_triangle({0, 0, 0}, {20 * spacing, 0, 0},
                        {3 * spacing, 1.5 * spacing, 0.2 * spacing}),
    };
    for (const TriangleMesh& mesh : triangles) {
        const auto samples = sample_surface(mesh, spacing);
        const auto points = positions(mesh, samples);
        EXPECT_LE(largest_gap(mesh, points, 200), sampling_cover_factor * spacing * (1 + 1e-12));
        // Neighbours are closer than the spacing, but not absurdly close.
        double widest = 0;
        for (std::size_t i = 0; i < points.size(); ++i)
            widest = std::max(widest, nearest_neighbour_distance(points, i));
        EXPECT_LE(widest, spacing);
    }
    // The equilateral triangle: count close to area / spacing^2.
    const auto samples = sample_surface(triangles[0], spacing);
    const double nominal = triangle_area(triangles[0], 0) / (spacing * spacing);
    EXPECT_GT(samples.size(), nominal);
    EXPECT_LT(samples.size(), 2 * nominal);
}

TEST(Sampling, CoversSharedEdgesWithoutDuplicates) {
    const double spacing = 0.1;
    TriangleMesh square;
    square.vertices = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
    square.triangles = {{0, 1, 2}, {0, 2, 3}};
    const auto points = positions(square, sample_surface(square, spacing));
    EXPECT_LE(largest_gap(square, points, 100), spacing);
    for (std::size_t i = 0; i < points.size(); ++i)
        EXPECT_GT(nearest_neighbour_distance(points, i), 0.3 * spacing);
}

TEST(Sampling, EverySmallTriangleGetsItsCentroid) {
    const TriangleMesh sphere = make_sphere_mesh({0, 0, 0}, 1e-3, 3);  // edges ~0.1 mm
    const auto samples = sample_surface(sphere, 1e-3);
    ASSERT_EQ(samples.size(), sphere.triangles.size());
    for (std::size_t t = 0; t < samples.size(); ++t) {
        EXPECT_EQ(samples[t].triangle, t);
        EXPECT_NEAR(samples[t].b1, 1.0 / 3, 1e-15);
        EXPECT_NEAR(samples[t].b2, 1.0 / 3, 1e-15);
    }
}

TEST(Sampling, AreasSumToTheSurfaceAndSamplesLieInTheirTriangle) {
    const TriangleMesh torus = make_torus_mesh(Torus{{0, 0, 0}, {0, 0, 1}, 0.02, 0.005}, 24, 12);
    const auto samples = sample_surface(torus, 5e-4);
    const auto areas = sample_areas(torus, samples);
    ASSERT_EQ(areas.size(), samples.size());
    double sum = 0;
    for (double a : areas) sum += a;
    EXPECT_NEAR(sum, total_area(torus), 1e-12 * total_area(torus));
    for (const SurfaceSample& s : samples) {
        EXPECT_GT(s.b1, 0);
        EXPECT_GT(s.b2, 0);
        EXPECT_LT(s.b1 + s.b2, 1);
    }
}

TEST(Sampling, IsDeterministic) {
    const TriangleMesh sphere = make_sphere_mesh({0, 0, 0}, 0.01, 2);
    const auto a = sample_surface(sphere, 3e-4);
    const auto b = sample_surface(sphere, 3e-4);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_EQ(a[i].triangle, b[i].triangle);
        EXPECT_EQ(a[i].b1, b[i].b1);
        EXPECT_EQ(a[i].b2, b[i].b2);
    }
}

TEST(Sampling, SamplesFollowTheDeformingMesh) {
    TriangleMesh mesh = single_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    const auto samples = sample_surface(mesh, 0.2);
    const Vec3 before = sample_position(mesh, samples[3]);
    mesh.vertices[2] = {0, 2, 0};  // stretch
    const Vec3 after = sample_position(mesh, samples[3]);
    EXPECT_DOUBLE_EQ(after.x, before.x);
    EXPECT_DOUBLE_EQ(after.y, 2 * before.y);
    EXPECT_NEAR(sample_areas(mesh, samples)[3], 1.0 / samples.size(), 1e-15);
    EXPECT_EQ(sample_normal(mesh, samples[3]), (Vec3{0, 0, 1}));
}

TEST(Sampling, RejectsBadSpacing) {
    const TriangleMesh mesh = single_triangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_THROW(sample_surface(mesh, 0), InputError);
    EXPECT_THROW(sample_surface(mesh, -1), InputError);
    EXPECT_THROW(sample_surface(mesh, 1e-9), InputError);  // 10^17 samples: a unit mistake
}
