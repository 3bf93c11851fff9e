// Closed triangle meshes of implicit solids: teeth, gums, a tongue, foods.
//
// A solid is given by a function f(x) < 0 inside, > 0 outside (a signed distance, or anything
// with the same sign; see implicit_shapes.hpp for the building blocks). mesh_implicit samples f
// on the nodes of a cubic grid over a box and extracts the zero level set by marching
// tetrahedra: every grid cube is split into the six Kuhn tetrahedra along its main diagonal
// (the split is the same in every cube, so neighbouring cubes share their face triangulations),
// and each tetrahedron whose corners change sign contributes one or two triangles with corners
// on its sign-changing edges, linearly interpolated (Doi & Koide 1991, "An efficient method of
// triangulating equi-valued surfaces by using tetrahedral cells", IEICE Trans. E74(1)).
// Unlike marching cubes this has no ambiguous cases, so the result is a closed 2-manifold:
// every surface vertex belongs to one grid edge, shared by all the triangles that cross it
// (welded by construction). Triangles are oriented outward (towards f > 0).
//
// Grid nodes on the box's boundary count as outside, so a solid cut by the box is closed by
// the box's faces. Zero values count as outside. The interpolation is clamped to
// [0.02, 0.98] of each edge, which keeps triangles from collapsing to points (the surface moves
// by at most 2 % of a cell).
#pragma once

#include <functional>
#include <string>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

using ImplicitFunction = std::function<double(const Vec3&)>;

// The surface f = 0 inside `box` at grid spacing `cell`, named `name`.
// Throws InputError for cell <= 0, an empty box, more than 2^31 grid nodes, or a non-finite f.
TriangleMesh mesh_implicit(const ImplicitFunction& f, const Box& box, double cell,
                           std::string name);

// Volume enclosed by a closed, outward-oriented mesh (divergence theorem: sum over triangles of
// v0 . (v1 x v2) / 6). Negative for an inward-oriented one.
double enclosed_volume(const TriangleMesh& mesh);

// Scales `mesh` about `center` so that its enclosed volume becomes `volume` (> 0).
// Throws InputError when the mesh encloses no positive volume.
void scale_to_volume(TriangleMesh& mesh, double volume, const Vec3& center);

}  // namespace bolus
