// Points spread over a triangle surface (wall and boundary particles), about `spacing` apart.
//
// A sample is a triangle and barycentric coordinates, not a position: when the mesh deforms
// (a tongue), its samples move with it. Point = b0 v0 + b1 v1 + b2 v2 with b0 = 1 - b1 - b2.
//
// Rule: triangle t is cut into n^2 congruent sub-triangles (similar to t) by the regular
// barycentric grid of n segments per edge, and each sub-triangle contributes its centroid.
// The point of a triangle farthest from its centroid is a vertex, at 2/3 of the longest median
// m_max = 1/2 sqrt(2 b^2 + 2 c^2 - a^2) (a the shortest edge), so with
//   n = ceil((2/3) m_max / (cover * spacing)),  cover = sqrt(3)/2,
// every point of the surface lies within 0.87 spacing of a sample. On a near-equilateral
// triangle that is n = ceil(edge / (1.5 spacing)) and neighbouring samples (centroids of
// adjacent sub-triangles of edge h, h / sqrt(3) apart) are about 0.87 spacing apart; a sliver
// gets fewer samples than its longest edge alone would ask for.
//  - every triangle, however small, has at least one sample (its centroid, n = 1);
//  - no sample sits on an edge, so neighbouring triangles never duplicate one;
//  - each sample stands for area / n^2 of its triangle, exactly, also after an affine
//    deformation of the triangle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

struct SurfaceSample {
    std::uint32_t triangle = 0;
    double b1 = 0, b2 = 0;  // barycentric weights of corners 1 and 2
};

// Largest distance from any surface point to its nearest sample, in units of the spacing.
inline constexpr double sampling_cover_factor = 0.8660254037844386;  // sqrt(3) / 2

// 2/3 of the longest median: the largest distance from a point of triangle t to its centroid.
double centroid_cover_radius(const TriangleMesh& mesh, std::size_t t);

// Grid segments per edge for triangle t (see the rule above), at least 1.
int sampling_subdivisions(const TriangleMesh& mesh, std::size_t t, double spacing);

// Deterministic samples, grouped by triangle in triangle order. Throws InputError when spacing
// is not positive or would give more than 2^31 samples.
std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, double spacing);

Vec3 sample_position(const TriangleMesh& mesh, const SurfaceSample& sample);

// The surface area each sample stands for: its triangle's current area divided by the number
// of samples on that triangle (recompute after the mesh deforms).
std::vector<double> sample_areas(const TriangleMesh& mesh, std::span<const SurfaceSample> samples);

// Unit normal of the sample's triangle (right-hand rule).
Vec3 sample_normal(const TriangleMesh& mesh, const SurfaceSample& sample);

}  // namespace bolus
