// Initial particle positions: the nodes of the global cubic lattice (spacing dx, nodes at
// (i + 0.5) dx on every axis, see lattice.hpp) strictly inside a shape or a closed mesh. Each
// particle then stands for a cube of volume dx^3, so a fill holds about volume / dx^3 particles.
#pragma once

#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/shapes.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

// Throws InputError for an invalid shape or dx <= 0.
std::vector<Vec3> fill_lattice(const Shape& shape, double dx);

// Throws InputError naming the mesh when it is not closed, listing up to 10 open (and
// non-manifold) edges by vertex indices and positions, with their counts; or when dx <= 0.
std::vector<Vec3> fill_lattice(const TriangleMesh& mesh, double dx);

// Throws the InputError above when `mesh` has open or non-manifold edges; does nothing
// otherwise.
void require_closed(const TriangleMesh& mesh);

}  // namespace bolus
