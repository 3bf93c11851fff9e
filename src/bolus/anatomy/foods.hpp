// The paper's three model foods as closed triangle meshes (Harrison, Cleary et al. 2014, the
// jelly bean of experiment 2, the jelly baby of 3, the hoop candy of 4 and 5; see
// shared/reference/MODEL.md): signed-distance solids (geometry/implicit_shapes.hpp) meshed by
// marching tetrahedra (geometry/implicit_surface.hpp), so every food is closed, welded,
// 2-manifold and outward. The paper prints no sizes, only particle counts and spacings, whose
// product N dx^3 gives the volumes below; the proportions are ours (stated per food in
// foods.cpp) and the volume fixes the size.
//
// The food's own frame (metres): the centroid of the enclosed volume at the origin, the long
// axis along x, the thickness along z (the food lies flat on the xy plane), the width along y.
//   jelly bean  a kidney: an ellipsoid of proportions 16 : 10 : 8 (x : y : z) bent about z so
//               that its mid-line is an arc of radius 20 (same units) curving towards +y,
//               with a shallow groove along the middle of the concave side, which faces +y.
//               13.5 x 7.9 x 6.7 mm at 387 mm^3.
//   jelly baby  the figure lying on its back, head at +x, feet at -x: a head, a body, two
//               arms along the body and two legs apart at the feet, smoothly joined. Height
//               2.5 x the width across the arms, thickness 0.22 of the height:
//               31.2 x 12.3 x 6.9 mm at 958 mm^3 (flattened to fit the opened molars).
//   hoop candy  an exact ring torus (circular cross-section, not a rounded rectangle) about
//               the z axis, major radius R = 2.4 r: outer diameter 12.2 mm, hole 5.0 mm,
//               thickness 3.6 mm at 270 mm^3.
// Meshed at the default cell (volume^(1/3) / 60) a food has 170-230 thousand triangles and
// takes about 0.1 s.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "bolus/geometry/box.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

enum class FoodShape { jelly_bean, jelly_baby, hoop_candy };

inline constexpr std::array<FoodShape, 3> food_shapes = {
    FoodShape::jelly_bean, FoodShape::jelly_baby, FoodShape::hoop_candy};

// "jelly-bean", "jelly-baby", "hoop-candy" (the scene-file spelling).
std::string food_name(FoodShape shape);

// The shape called `name`. Throws InputError listing the valid names for any other.
FoodShape parse_food(std::string_view name);

// The paper's body (MODEL.md, the experiments table): particle count N at spacing dx, and the
// volume N dx^3 rounded as MODEL.md gives it.
//   jelly bean  28,000 at 0.24 mm, 387 mm^3
//   jelly baby  35,500 at 0.30 mm, 958 mm^3
//   hoop candy  33,700 at 0.20 mm, 270 mm^3
double paper_volume(FoodShape shape);   // m^3
double paper_spacing(FoodShape shape);  // m
std::int64_t paper_particle_count(FoodShape shape);

struct FoodSpec {
    FoodShape shape = FoodShape::jelly_bean;
    double volume = 0;     // m^3; 0 (the default) means paper_volume(shape)
    double mesh_cell = 0;  // m, the marching-tetrahedra cell; 0 (the default) means
                           // volume^(1/3) / 60 (about 0.12-0.16 mm for the paper's foods)
};

// The food's closed, outward, manifold mesh, named food_name(shape), in its own frame (see the
// top of this file), enclosing exactly (to rounding) the spec's volume.
// Throws InputError for a negative or non-finite volume or mesh_cell, or a mesh_cell coarser
// than volume^(1/3) / 8 (too coarse to resolve the shape).
TriangleMesh make_food(const FoodSpec& spec);

// What a caller needs to place and report a food.
struct FoodInfo {
    std::string name;
    Box bounds;     // m, of the vertices
    double volume;  // m^3, enclosed
};

FoodInfo food_info(const TriangleMesh& food);

// Centroid of the volume enclosed by a closed, outward mesh (divergence theorem: the sum over
// triangles of the tetrahedra (0, v0, v1, v2), each at its centroid). Throws InputError when
// the mesh encloses no positive volume.
Vec3 volume_centroid(const TriangleMesh& mesh);

// (N dx^3 - V) / V: N the lattice fill's particle count at spacing dx (geometry/fill.hpp), V
// the mesh's enclosed volume. Throws what fill_lattice throws (an open mesh, dx <= 0).
double fill_volume_error(const TriangleMesh& mesh, double dx);

}  // namespace bolus
