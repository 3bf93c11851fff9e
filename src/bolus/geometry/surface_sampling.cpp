#include "bolus/geometry/surface_sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "bolus/core/error.hpp"

namespace bolus {

double centroid_cover_radius(const TriangleMesh& mesh, std::size_t t) {
    const auto [a, b, c] = triangle_corners(mesh, t);
    const double ab = norm2(b - a), bc = norm2(c - b), ca = norm2(a - c);
    const double shortest = std::min({ab, bc, ca});
    const double longest_median = 0.5 * std::sqrt(std::max(0.0, 2 * (ab + bc + ca) - 3 * shortest));
    return 2.0 / 3.0 * longest_median;
}

int sampling_subdivisions(const TriangleMesh& mesh, std::size_t t, double spacing) {
    const double segments =
        std::ceil(centroid_cover_radius(mesh, t) / (sampling_cover_factor * spacing));
    return segments >= 1 ? static_cast<int>(segments) : 1;
}

namespace {

// Centroids of the n^2 sub-triangles of the barycentric grid, in (b1, b2) = grid / n:
// "up" triangles (i, j) (i+1, j) (i, j+1) for i + j <= n - 1, centroid (i + 1/3, j + 1/3);
// "down" triangles (i+1, j) (i, j+1) (i+1, j+1) for i + j <= n - 2, centroid (i + 2/3, j + 2/3).
void add_grid_centroids(std::uint32_t triangle, int n, std::vector<SurfaceSample>& samples) {
    const double inv = 1.0 / n;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i + j < n; ++i) {
            samples.push_back({triangle, (i + 1.0 / 3.0) * inv, (j + 1.0 / 3.0) * inv});
            if (i + j + 1 < n)
                samples.push_back({triangle, (i + 2.0 / 3.0) * inv, (j + 2.0 / 3.0) * inv});
        }
}

}  // namespace

std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, double spacing) {
    if (!(spacing > 0) || !std::isfinite(spacing))
        throw InputError(fmt::format("surface sample spacing for mesh {} must be positive, got {}",
                                     mesh.name, spacing));
    std::vector<int> subdivisions(mesh.triangles.size());
    double total = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        subdivisions[t] = sampling_subdivisions(mesh, t, spacing);
        total += static_cast<double>(subdivisions[t]) * subdivisions[t];
    }
    if (total > 2147483648.0)
        throw InputError(fmt::format(
            "sampling mesh {} at spacing {} m would give {:.3g} samples; check the units",
            mesh.name, spacing, total));

    std::vector<SurfaceSample> samples;
    samples.reserve(static_cast<std::size_t>(total));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        add_grid_centroids(static_cast<std::uint32_t>(t), subdivisions[t], samples);
    return samples;
}

Vec3 sample_position(const TriangleMesh& mesh, const SurfaceSample& sample) {
    const auto [v0, v1, v2] = triangle_corners(mesh, sample.triangle);
    return (1 - sample.b1 - sample.b2) * v0 + sample.b1 * v1 + sample.b2 * v2;
}

std::vector<double> sample_areas(const TriangleMesh& mesh, std::span<const SurfaceSample> samples) {
    std::vector<std::uint32_t> per_triangle(mesh.triangles.size(), 0);
    for (const SurfaceSample& s : samples) per_triangle[s.triangle] += 1;
    std::vector<double> areas;
    areas.reserve(samples.size());
    for (const SurfaceSample& s : samples)
        areas.push_back(triangle_area(mesh, s.triangle) / per_triangle[s.triangle]);
    return areas;
}

Vec3 sample_normal(const TriangleMesh& mesh, const SurfaceSample& sample) {
    return triangle_normal(mesh, sample.triangle);
}

}  // namespace bolus
