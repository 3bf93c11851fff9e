// Is a point inside a closed triangle mesh?
//
// One point: the generalised winding number (Jacobson, Kavan and Sorkine-Hornung 2013, "Robust
// inside-outside segmentation using generalized winding numbers", ACM TOG 32(4)):
//   w(p) = 1/(4 pi) sum_t Omega_t(p),
// with the solid angle of triangle (a, b, c) seen from p (van Oosterom and Strackee 1983,
// IEEE Trans. Biomed. Eng. 30(2)), for a = v0 - p, b = v1 - p, c = v2 - p:
//   tan(Omega/2) = a . (b x c) / (|a||b||c| + (a.b)|c| + (b.c)|a| + (c.a)|b|).
// w is 1 inside and 0 outside a closed, outward-oriented mesh (-1 inside an inward one), and
// degrades gracefully near small holes. Cost O(triangles) per point.
//
// Many lattice points: ray parity along +x, one ray per lattice row (y, z). Each triangle is
// projected onto the yz plane and hands its crossing x to the rows whose (y, z) it covers;
// a point is inside when an odd number of crossings lie below it. A row through an edge or a
// vertex is decided by symbolic perturbation ((y, z) -> (y + eps, z + eps^2)) with every edge
// evaluated in one canonical direction, so each crossing of a closed mesh is counted exactly
// once. Cost O(triangles x rows each covers + points).
#pragma once

#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/lattice.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

// Solid angle (steradians, signed by orientation) of triangle (a, b, c) seen from the origin.
double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c);

double winding_number(const TriangleMesh& mesh, Vec3 p);

// |winding number| > 1/2: inside whichever way the mesh is oriented.
bool inside(const TriangleMesh& mesh, Vec3 p);

// The nodes of `block` inside the closed `mesh` (ray parity), ordered by z, then y, then x.
std::vector<Vec3> lattice_points_inside(const TriangleMesh& mesh, const LatticeBlock& block);

}  // namespace bolus
