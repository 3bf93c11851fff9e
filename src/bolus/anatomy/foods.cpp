#include "bolus/anatomy/foods.hpp"

#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "bolus/core/error.hpp"
#include "bolus/geometry/fill.hpp"
#include "bolus/geometry/implicit_shapes.hpp"
#include "bolus/geometry/implicit_surface.hpp"

namespace bolus {
namespace {

constexpr double mm = 1e-3;
constexpr std::array<std::string_view, 3> names = {"jelly-bean", "jelly-baby", "hoop-candy"};

struct PaperBody {
    std::int64_t particles;
    double spacing;  // m
    double volume;   // m^3
};

// MODEL.md, experiments 2-5.
PaperBody paper_body(FoodShape shape) {
    switch (shape) {
        case FoodShape::jelly_bean:
            return {28'000, 0.24 * mm, 387 * mm * mm * mm};
        case FoodShape::jelly_baby:
            return {35'500, 0.30 * mm, 958 * mm * mm * mm};
        case FoodShape::hoop_candy:
            return {33'700, 0.20 * mm, 270 * mm * mm * mm};
    }
    throw InputError("unknown food shape");
}

// A food at its nominal size (the proportions; make_food rescales it): the implicit solid
// (< 0 inside) and a box that holds it with a margin.
struct FoodModel {
    ImplicitFunction f;
    Box box;
};

// Jelly bean: no published shape; proportions are a choice after commercial beans (about
// 2 x 1.2 x 1 cm for the large ones): an ellipsoid 16 x 10 x 8 (semi-axes 8, 5, 4 mm) whose
// long axis is bent onto an arc of radius 20 mm about a z axis through (0, 20 mm, 0), with a
// shallow groove carved into the concave (+y) side. Everything is evaluated in the arc's
// coordinates (arc length u along the mid-line, inward offset v, z), a near-isometry for
// |v| << 20 mm, so the sign (all the mesher needs) is exact and the distance close. The
// mid-line's sagitta over the bean is 1.6 mm: a slight banana curve. Bending an ellipsoid
// alone leaves its concave side convex (its width falls off faster than the arc rises), so
// the kidney's indentation is the groove: an ellipsoid of semi-axes (7, 2.5, 20) mm along
// (u, v, z), nearly a cylinder over the bean's thickness, sunk 1 mm into the middle of the +y
// side and removed with a 1 mm blend.
// At 387 mm^3 the +y outline dips about 0.4 mm over the middle 6 mm.
FoodModel jelly_bean_model() {
    constexpr double bend = 20 * mm;  // mid-line radius
    constexpr Vec3 semi{8 * mm, 5 * mm, 4 * mm};
    constexpr Vec3 groove{7 * mm, 2.5 * mm, 20 * mm};
    constexpr double groove_depth = 1.0 * mm, blend = 1 * mm;
    FoodModel model;
    model.f = [=](const Vec3& p) {
        const double dx = p.x, dy = bend - p.y;  // from the centre of curvature
        const Vec3 q{bend * std::atan2(dx, dy), bend - std::hypot(dx, dy), p.z};
        const double bean = sdf::ellipsoid(q, {0, 0, 0}, semi);
        const double cut = sdf::ellipsoid(q, {0, semi.y + groove.y - groove_depth, 0}, groove);
        return sdf::smooth_subtraction(bean, cut, blend);
    };
    model.box = {{-9 * mm, -6 * mm, -4.5 * mm}, {9 * mm, 8 * mm, 4.5 * mm}};
    return model;
}

// Jelly baby: no published shape; the figure is a choice after the classic sweet, lying on its
// back (the thickness along z), head at +x, 30 mm tall at the nominal size:
//   head  ellipsoid at x = 11 mm, semi-axes (4.0, 4.2, 4.2) mm: x from 7 to 15 mm
//   body  ellipsoid at x = 1.5 mm, semi-axes (6.5, 4.0, 5.0) mm: x from -5 to 8 mm; the two
//         overlap little, so the figure has a neck (about 4.5 mm wide before the blend)
//   arms  capsules of radius 1.5 mm from the shoulders (6.5, +-3.4, 0) mm to the hands
//         (-0.5, +-4.4, 0) mm, lying along the body's sides
//   legs  capsules of radius 2.3 mm from the hips (-3.5, +-1.9, 0) mm to the feet
//         (-12.7, +-3.2, 0) mm, apart at the feet (a groove of about 1.8 mm) and merged at the
//         hips
// joined by a smooth union of blend 1 mm, then flattened to 0.66 of its thickness (z), so that
// at the paper's volume it is about 7 mm thick and fits between the molars opened 8 mm at the
// start of the chewing cycle (the paper sees no force for the first 0.1 s, when the gap is
// 7.2 mm). Height : width : thickness = 30 : 11.8 : 6.6.
FoodModel jelly_baby_model() {
    FoodModel model;
    model.f = [](const Vec3& q) {
        constexpr double flatten = 0.66;
        const Vec3 p{q.x, q.y, q.z / flatten};  // exact sign, distance scaled by at most 1/0.66
        constexpr double blend = 1 * mm;
        const double head = sdf::ellipsoid(p, {11 * mm, 0, 0}, {4.0 * mm, 4.2 * mm, 4.2 * mm});
        const double body = sdf::ellipsoid(p, {1.5 * mm, 0, 0}, {6.5 * mm, 4.0 * mm, 5.0 * mm});
        double f = sdf::smooth_union(head, body, blend);
        for (const double side : {-1.0, 1.0}) {
            const double arm = sdf::capsule(p, {6.5 * mm, side * 3.4 * mm, 0},
                                            {-0.5 * mm, side * 4.4 * mm, 0}, 1.5 * mm);
            const double leg = sdf::capsule(p, {-3.5 * mm, side * 1.9 * mm, 0},
                                            {-12.7 * mm, side * 3.2 * mm, 0}, 2.3 * mm);
            f = sdf::smooth_union(sdf::smooth_union(f, arm, blend), leg, blend);
        }
        return f;
    };
    model.box = {{-16 * mm, -7 * mm, -6 * mm}, {16 * mm, 7 * mm, 6 * mm}};
    return model;
}

// Hoop candy: an exact ring torus about z (circular cross-section). The real ring sweets
// (Life Savers, Polo) are about 19 mm across and 6-7 mm thick with a flatter, rounded-
// rectangle section (not measured here); at the paper's 270 mm^3 the sweet must be smaller,
// and the ratio R / r = 2.4 is a choice, not a measurement: outer diameter 6.8 r, hole 2.8 r
// (0.41 of the outer diameter), thickness 2 r. Nominal r = 3 mm, R = 7.2 mm.
FoodModel hoop_candy_model() {
    constexpr double minor = 3 * mm, major = 2.4 * minor;
    FoodModel model;
    model.f = [](const Vec3& p) { return sdf::torus(p, {0, 0, 0}, {0, 0, 1}, major, minor); };
    const double reach = major + minor + 1 * mm;
    model.box = {{-reach, -reach, -minor - 1 * mm}, {reach, reach, minor + 1 * mm}};
    return model;
}

FoodModel food_model(FoodShape shape) {
    switch (shape) {
        case FoodShape::jelly_bean:
            return jelly_bean_model();
        case FoodShape::jelly_baby:
            return jelly_baby_model();
        case FoodShape::hoop_candy:
            return hoop_candy_model();
    }
    throw InputError("unknown food shape");
}

void translate(TriangleMesh& mesh, const Vec3& by) {
    for (Vec3& v : mesh.vertices) v += by;
}

}  // namespace

std::string food_name(FoodShape shape) {
    return std::string(names.at(static_cast<std::size_t>(shape)));
}

FoodShape parse_food(std::string_view name) {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (name == names[i]) return static_cast<FoodShape>(i);
    throw InputError(fmt::format("unknown food '{}' (valid: {})", name, fmt::join(names, ", ")));
}

double paper_volume(FoodShape shape) {
    return paper_body(shape).volume;
}
double paper_spacing(FoodShape shape) {
    return paper_body(shape).spacing;
}
std::int64_t paper_particle_count(FoodShape shape) {
    return paper_body(shape).particles;
}

TriangleMesh make_food(const FoodSpec& spec) {
    const std::string name = food_name(spec.shape);
    if (!(spec.volume >= 0) || !std::isfinite(spec.volume))
        throw InputError(fmt::format("food {}: volume {} m^3 must be positive", name, spec.volume));
    if (!(spec.mesh_cell >= 0) || !std::isfinite(spec.mesh_cell))
        throw InputError(
            fmt::format("food {}: mesh cell {} m must be positive", name, spec.mesh_cell));
    const double volume = spec.volume > 0 ? spec.volume : paper_volume(spec.shape);
    const double size = std::cbrt(volume);
    const double cell = spec.mesh_cell > 0 ? spec.mesh_cell : size / 60;
    if (cell > size / 8)
        throw InputError(fmt::format(
            "food {}: mesh cell {} m is too coarse for {} m^3 (at most volume^(1/3) / 8 = {} m)",
            name, cell, volume, size / 8));

    // The nominal model's volume from a coarse mesh gives the scale s; the solid s * f(p / s)
    // is then meshed at the requested cell, and a last exact rescaling (a fraction of a
    // percent) hits the volume.
    const FoodModel model = food_model(spec.shape);
    const Vec3 box = box_size(model.box);
    const double coarse_cell = std::min({box.x, box.y, box.z}) / 30;
    const double nominal_volume =
        enclosed_volume(mesh_implicit(model.f, model.box, coarse_cell, name));
    const double s = std::cbrt(volume / nominal_volume);
    const auto scaled = [&model, s](const Vec3& p) { return s * model.f(p / s); };
    TriangleMesh mesh =
        mesh_implicit(scaled, Box{s * model.box.min, s * model.box.max}, cell, name);
    translate(mesh, -volume_centroid(mesh));
    scale_to_volume(mesh, volume, {0, 0, 0});
    return mesh;
}

FoodInfo food_info(const TriangleMesh& food) {
    return {food.name, bounding_box(food), enclosed_volume(food)};
}

Vec3 volume_centroid(const TriangleMesh& mesh) {
    double six_v = 0;
    Vec3 moment{0, 0, 0};  // sum of 6 V_t times (v0 + v1 + v2) (the tetrahedron's centroid x 4)
    for (const auto& t : mesh.triangles) {
        const Vec3& a = mesh.vertices[t[0]];
        const Vec3& b = mesh.vertices[t[1]];
        const Vec3& c = mesh.vertices[t[2]];
        const double w = dot(a, cross(b, c));
        six_v += w;
        moment += w * (a + b + c);
    }
    if (!(six_v > 0))
        throw InputError(
            fmt::format("mesh '{}' encloses no positive volume, so it has no centroid", mesh.name));
    return moment / (4 * six_v);
}

double fill_volume_error(const TriangleMesh& mesh, double dx) {
    const double volume = enclosed_volume(mesh);
    const double filled = static_cast<double>(fill_lattice(mesh, dx).size()) * dx * dx * dx;
    return (filled - volume) / volume;
}

}  // namespace bolus
