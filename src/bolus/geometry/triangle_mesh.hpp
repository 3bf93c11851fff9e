// TriangleMesh: an indexed triangle surface in metres (walls, teeth, a tongue).
// Vertices are welded (a shared edge uses the same two vertex indices in both triangles), so the
// topology (open edges, orientation, closedness) can be read from the indices alone.
// Orientation: corners (v0, v1, v2) wind counter-clockwise seen from the side the normal points
// to (right-hand rule), normal = (v1 - v0) x (v2 - v0) / |...|.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"

namespace bolus {

struct TriangleMesh {
    std::string name;
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

// The three corner positions of triangle t.
std::array<Vec3, 3> triangle_corners(const TriangleMesh& mesh, std::size_t t);

// (v1 - v0) x (v2 - v0): twice the area times the unit normal.
Vec3 triangle_area_vector(const TriangleMesh& mesh, std::size_t t);

// Unit normal by the right-hand rule; the zero vector for a degenerate triangle.
Vec3 triangle_normal(const TriangleMesh& mesh, std::size_t t);

double triangle_area(const TriangleMesh& mesh, std::size_t t);

// Longest of the three edges of triangle t.
double longest_edge(const TriangleMesh& mesh, std::size_t t);

double total_area(const TriangleMesh& mesh);

// Bounding box of the vertices; a zero box at the origin for an empty mesh.
Box bounding_box(const TriangleMesh& mesh);

// Reverses every triangle's winding (swaps v1 and v2), flipping all normals.
void flip_orientation(TriangleMesh& mesh);

// x -> scale * x + translate for every vertex (a unit conversion then a placement).
void transform(TriangleMesh& mesh, double scale, Vec3 translate);

// Appends `other` to `mesh`, offsetting its vertex indices (no welding).
void append_mesh(TriangleMesh& mesh, const TriangleMesh& other);

}  // namespace bolus
