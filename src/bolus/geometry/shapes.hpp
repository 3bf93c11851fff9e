// Solid primitives for initial particle blocks and walls, all in metres, and triangle meshes of
// them for walls and tests.
// contains() is strict (a point on the surface is outside), so fills of two touching shapes
// never share a particle.
// Volumes: box (product of sides), sphere 4/3 pi r^3, cylinder pi (r^2 - r_inner^2) L, ellipsoid
// 4/3 pi a b c, torus 2 pi^2 R r^2 (Pappus).
#pragma once

#include <span>
#include <string>
#include <variant>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

struct Sphere {
    Vec3 center;
    double radius = 0;
};

// A solid right circular cylinder; `center` is the middle of its axis, `axis` its direction
// (any length, not zero), `length` the distance between the two caps. With inner_radius > 0
// it is a tube (a ring), hollow within inner_radius of the axis.
struct Cylinder {
    Vec3 center;
    Vec3 axis{0, 0, 1};
    double radius = 0, length = 0;
    double inner_radius = 0;
};

// Axis-aligned ellipsoid with semi-axes radii.x, radii.y, radii.z.
struct Ellipsoid {
    Vec3 center;
    Vec3 radii;
};

// A ring torus: the tube of radius minor_radius around the circle of radius major_radius about
// `axis` through `center`. Needs 0 < minor_radius < major_radius.
struct Torus {
    Vec3 center;
    Vec3 axis{0, 0, 1};
    double major_radius = 0, minor_radius = 0;
};

using Shape = std::variant<Box, Sphere, Cylinder, Ellipsoid, Torus>;

// Throws InputError with a clear message for a negative or zero size, min > max, a zero axis
// or a non-finite value.
void validate_shape(const Shape& shape);

// Strictly inside (validates the shape first).
bool contains(const Shape& shape, Vec3 p);

// Tight axis-aligned bounding box.
Box bounding_box(const Shape& shape);

double volume(const Shape& shape);

// "box", "sphere", ... for messages.
std::string shape_kind(const Shape& shape);

// Meshes. All are welded and consistently oriented.

// The six faces of [min, max] as two triangles each, leaving out the faces named in open_faces
// ("-x", "+x", "-y", "+y", "-z", "+z"; anything else throws InputError). Normals point out of the
// box unless normals_inward (a container's walls face the fluid inside).
TriangleMesh make_box_mesh(Vec3 min, Vec3 max, std::span<const std::string> open_faces = {},
                           bool normals_inward = false);

// Icosphere: an icosahedron whose triangles are split in four `subdivisions` times
// (20 * 4^subdivisions triangles), vertices projected onto the sphere; normals outward.
TriangleMesh make_sphere_mesh(Vec3 center, double radius, int subdivisions);

// Closed cylinder: `segments` around the axis, capped by fans; normals outward.
TriangleMesh make_cylinder_mesh(const Cylinder& cylinder, int segments);

// Closed torus: major_segments around the axis times minor_segments around the tube; normals
// outward.
TriangleMesh make_torus_mesh(const Torus& torus, int major_segments, int minor_segments);

}  // namespace bolus
