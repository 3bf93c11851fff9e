// The scene file, declared once. Defaults come from the default-constructed structs of
// scene_config.hpp, so the file format and the C++ defaults cannot disagree. Angles are degrees in
// the file and radians in ProfileConfig; everything else is SI.
#include "bolus/scene/scene_schema.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "bolus/anatomy/foods.hpp"
#include "bolus/anatomy/mouth.hpp"
#include "bolus/core/error.hpp"
#include "bolus/motion/profile.hpp"

namespace bolus {

namespace {

namespace s = schema;
using s::Param;
using s::Table;

constexpr double radians_per_degree = std::numbers::pi / 180.0;

// String enums of the file and their C++ values, listed once for declaration and conversion.
constexpr std::pair<const char*, KernelKind> kernel_kinds[] = {
    {"cubic-spline", KernelKind::cubic_spline},
    {"wendland-c2", KernelKind::wendland_c2},
};
constexpr std::pair<const char*, ProfileConfig::Kind> profile_kinds[] = {
    {"constant", ProfileConfig::Kind::constant},
    {"ramp", ProfileConfig::Kind::ramp},
    {"sinusoid", ProfileConfig::Kind::sinusoid},
    {"keyframes", ProfileConfig::Kind::keyframes},
};
constexpr std::pair<const char*, ShapeConfig::Kind> shape_kinds[] = {
    {"box", ShapeConfig::Kind::box},           {"sphere", ShapeConfig::Kind::sphere},
    {"cylinder", ShapeConfig::Kind::cylinder}, {"ellipsoid", ShapeConfig::Kind::ellipsoid},
    {"torus", ShapeConfig::Kind::torus},       {"mesh", ShapeConfig::Kind::mesh},
    {"food", ShapeConfig::Kind::food},
};
constexpr std::pair<const char*, double> mesh_units[] = {{"m", 1.0}, {"mm", 1e-3}};
constexpr const char* box_faces[] = {"-x", "+x", "-y", "+y", "-z", "+z"};
constexpr char axis_names[] = {'x', 'y', 'z'};

template <class Pairs>
std::vector<std::string> names_of(const Pairs& pairs) {
    std::vector<std::string> out;
    for (const auto& [name, value] : pairs) out.emplace_back(name);
    return out;
}

template <class Pairs>
auto value_of(const Pairs& pairs, std::string_view name) {
    for (const auto& [n, value] : pairs)
        if (name == n) return value;
    throw std::logic_error(fmt::format("scene schema: `{}` has no C++ value", name));
}

template <class Pairs, class V>
std::string name_of(const Pairs& pairs, V value) {
    for (const auto& [n, v] : pairs)
        if (v == value) return n;
    throw std::logic_error("scene schema: a C++ value has no name");
}

// ---- declarations --------------------------------------------------------------------------

// A time profile of one scalar in `unit` ("deg" or "m").
std::shared_ptr<const Table> profile_table(const std::string& unit) {
    const ProfileConfig d;
    const double to_file = unit == "deg" ? 1.0 / radians_per_degree : 1.0;
    const std::string rate_unit = unit + "/s";
    Table t;
    t.doc = fmt::format("A time profile of one value in {}.", unit);
    t.tag_key = "type";
    t.tag_doc = "The form of the profile.";
    for (const auto& [name, kind] : profile_kinds) {
        s::Variant v;
        v.name = name;
        switch (kind) {
            case ProfileConfig::Kind::constant:
                v.doc = "A fixed value.";
                v.params.push_back(s::number("value")
                                       .with_default(d.value * to_file)
                                       .with_unit(unit)
                                       .describe("The value at all times."));
                break;
            case ProfileConfig::Kind::ramp:
                v.doc =
                    "Holds `value` until `start_time`, changes at `rate` until `end_time`, then "
                    "holds.";
                v.params.push_back(s::number("value")
                                       .with_default(d.value * to_file)
                                       .with_unit(unit)
                                       .describe("The value up to `start_time`."));
                v.params.push_back(
                    s::number("rate")
                        .with_default(d.rate * to_file)
                        .with_unit(rate_unit)
                        .describe("The rate of change between `start_time` and `end_time`."));
                v.params.push_back(s::number("start_time")
                                       .with_default(d.start_time)
                                       .with_unit("s")
                                       .describe("When the change starts."));
                v.params.push_back(
                    s::number("end_time")
                        .with_default(d.end_time)
                        .with_unit("s")
                        .describe("When the change stops (must not precede `start_time`)."));
                break;
            case ProfileConfig::Kind::sinusoid:
                v.doc = "`value + amplitude * sin(360 deg * t / period + phase)`.";
                v.params.push_back(s::number("value")
                                       .with_default(d.value * to_file)
                                       .with_unit(unit)
                                       .describe("The mean value about which it oscillates."));
                v.params.push_back(s::number("amplitude")
                                       .with_default(d.amplitude * to_file)
                                       .with_unit(unit)
                                       .describe("The amplitude of the oscillation."));
                v.params.push_back(
                    s::number("period").with_default(d.period).with_unit("s").above(0).describe(
                        "The period of the oscillation."));
                v.params.push_back(s::number("phase")
                                       .with_default(d.phase / radians_per_degree)
                                       .with_unit("deg")
                                       .describe("The phase at t = 0."));
                break;
            case ProfileConfig::Kind::keyframes:
                v.doc = "Values interpolated between the rows of a CSV file of times and values.";
                v.params.push_back(s::string("file").describe(
                    "The CSV file, relative to the scene file's folder."));
                v.params.push_back(s::string("column").describe(
                    fmt::format("The CSV column that holds this profile's values, in {}.", unit)));
                break;
        }
        t.variants.push_back(std::move(v));
    }
    return std::make_shared<const Table>(std::move(t));
}

Table mesh_keys(const std::string& what) {
    const ShapeConfig d;
    Table t;
    t.params.push_back(s::string("file").describe(fmt::format(
        "The {} mesh file (STL, OBJ or PLY), relative to the scene file's folder.", what)));
    t.params.push_back(s::choice("units", names_of(mesh_units))
                           .with_default(std::string("m"))
                           .describe("The length unit of the mesh's coordinates."));
    t.params.push_back(s::vec3("translate")
                           .with_default(d.mesh_translate)
                           .with_unit("m")
                           .describe("Added to every vertex after scaling to metres."));
    return t;
}

Table region_table() {
    const ShapeConfig d;
    Table t;
    t.doc = "A closed region of space, filled with particles on a lattice at the scene's spacing.";
    t.tag_key = "shape";
    t.tag_doc = "The kind of region.";
    auto center = [] {
        return s::vec3("center").with_unit("m").describe("The centre of the shape.");
    };
    auto axis = [&] {
        return s::vec3("axis").with_default(d.axis).with_unit("1").describe(
            "The direction of the shape's axis (need not be of unit length, must not be zero).");
    };
    for (const auto& [name, kind] : shape_kinds) {
        s::Variant v;
        v.name = name;
        switch (kind) {
            case ShapeConfig::Kind::box:
                v.doc = "An axis-aligned box.";
                v.params.push_back(s::vec3("min").with_unit("m").describe("The lowest corner."));
                v.params.push_back(s::vec3("max").with_unit("m").describe(
                    "The highest corner (above `min` on every axis)."));
                break;
            case ShapeConfig::Kind::sphere:
                v.doc = "A ball.";
                v.params.push_back(center());
                v.params.push_back(
                    s::number("radius").with_unit("m").above(0).describe("The radius."));
                break;
            case ShapeConfig::Kind::cylinder:
                v.doc = "A solid circular cylinder.";
                v.params.push_back(center().describe("The midpoint of the cylinder's axis."));
                v.params.push_back(axis());
                v.params.push_back(
                    s::number("radius").with_unit("m").above(0).describe("The radius."));
                v.params.push_back(s::number("length").with_unit("m").above(0).describe(
                    "The length along the axis."));
                v.params.push_back(s::number("inner_radius")
                                       .with_default(0.0)
                                       .with_unit("m")
                                       .at_least(0)
                                       .describe("Hollow within this distance of the axis: a "
                                                 "tube or ring (below `radius`)."));
                break;
            case ShapeConfig::Kind::ellipsoid:
                v.doc = "An axis-aligned ellipsoid.";
                v.params.push_back(center());
                v.params.push_back(s::vec3("radii").with_unit("m").above(0).describe(
                    "The semi-axes along x, y and z."));
                break;
            case ShapeConfig::Kind::torus:
                v.doc = "A solid torus (ring).";
                v.params.push_back(center());
                v.params.push_back(axis().describe("The axis of symmetry (must not be zero)."));
                v.params.push_back(
                    s::number("major_radius")
                        .with_unit("m")
                        .above(0)
                        .describe("The distance from the centre to the tube's centre line."));
                v.params.push_back(s::number("minor_radius")
                                       .with_unit("m")
                                       .above(0)
                                       .describe("The radius of the tube (below `major_radius`)."));
                break;
            case ShapeConfig::Kind::mesh: {
                v.doc = "The inside of a closed triangle mesh.";
                v.params = mesh_keys("closed").params;
                break;
            }
            case ShapeConfig::Kind::food: {
                v.doc =
                    "One of the paper's model foods (a closed mesh sized to its volume), placed "
                    "in the mouth by the teeth it sits on.";
                std::vector<std::string> foods;
                for (FoodShape f : food_shapes) foods.push_back(food_name(f));
                v.params.push_back(s::choice("food", foods).describe("Which food."));
                v.params.push_back(
                    s::choice("site", {"none", "right-central-incisors", "right-first-molars"})
                        .with_default(d.food_site)
                        .describe("Where it sits: between the upper and lower right central "
                                  "incisors, or on the lower right first molar under the upper "
                                  "one, with the jaw as it is at t = 0 (needs [mouth]); "
                                  "\"none\" centres it at `offset`."));
                v.params.push_back(s::vec3("offset")
                                       .with_default(d.food_offset)
                                       .with_unit("m")
                                       .describe("Moves the food from the site (+y forward): "
                                                 "x and y before it is lowered onto the teeth "
                                                 "(it rests on whatever teeth are under it), "
                                                 "z after."));
                v.params.push_back(
                    s::vec3("rotate")
                        .with_default(d.food_rotate_deg)
                        .with_unit("deg")
                        .describe("Turns the food about x, then y, then z before placing it (its "
                                  "own frame: long axis x, thickness z)."));
                v.params.push_back(s::number("volume")
                                       .with_default(d.food_volume)
                                       .with_unit("m^3")
                                       .at_least(0)
                                       .describe("The food's volume; 0 is the paper's."));
                v.params.push_back(
                    s::number("clearance")
                        .with_default(d.food_clearance)
                        .with_unit("m")
                        .describe("The gap left above the lower tooth; negative is one "
                                  "particle spacing."));
                break;
            }
        }
        t.variants.push_back(std::move(v));
    }
    return t;
}

Table fluid_table() {
    const FluidConfig d;
    Table t;
    t.params.push_back(s::string("name").with_default(d.name).describe(
        "The body's name in output files (unique among fluids and walls)."));
    t.params.push_back(
        s::number("density").with_default(d.density).with_unit("kg/m^3").above(0).describe(
            "The rest density rho0."));
    t.params.push_back(s::number("viscosity")
                           .with_default(d.viscosity)
                           .with_unit("Pa s")
                           .at_least(0)
                           .describe("The dynamic viscosity mu."));
    t.params.push_back(s::number("gamma").with_default(d.gamma).with_unit("1").above(0).describe(
        "The exponent of the Tait equation of state."));
    t.params.push_back(s::vec3("initial_velocity")
                           .with_default(d.initial_velocity)
                           .with_unit("m/s")
                           .describe("The velocity of every particle at t = 0."));
    t.params.push_back(
        s::boolean("hydrostatic_start")
            .with_default(d.hydrostatic_start)
            .describe("Start from the hydrostatic density p = rho0 g (H - z) instead of rho0."));
    t.params.push_back(
        s::table("region", region_table()).describe("The region the fluid fills at t = 0."));
    return t;
}

Table motion_table() {
    const MotionConfig d;
    Table t;
    t.doc =
        "x(t) = R(angle(t), axis) (x0 - pivot) + pivot + (translation_x(t), translation_y(t), "
        "translation_z(t)); a profile left out stays 0.";
    t.params.push_back(s::vec3("pivot").with_default(d.pivot).with_unit("m").describe(
        "The point the rotation turns about."));
    t.params.push_back(s::vec3("axis").with_default(d.axis).with_unit("1").describe(
        "The rotation axis (need not be of unit length, must not be zero)."));
    t.params.push_back(s::table("angle", profile_table("deg"))
                           .optional()
                           .describe("The rotation angle about `axis` through `pivot`."));
    const auto translation = profile_table("m");
    for (char axis_name : axis_names)
        t.params.push_back(s::table(fmt::format("translation_{}", axis_name), translation)
                               .optional()
                               .describe(fmt::format("The displacement along {}.", axis_name)));
    return t;
}

Table skin_table() {
    const SkinConfig d;
    Table t;
    t.doc =
        "Linear blend skinning to a chain of spherical joints: joint k turns the chain beyond it "
        "about its rest position by Rz(angle_z) Ry(angle_y) Rx(angle_x) (the scene's axes); "
        "bone k runs from joint k to joint k+1, the last to `tip`.";
    Table joint;
    joint.doc = "One spherical joint, root first.";
    joint.params.push_back(
        s::vec3("position").with_unit("m").describe("The joint centre at the rest pose."));
    const auto angle = profile_table("deg");
    for (char axis_name : axis_names)
        joint.params.push_back(
            s::table(fmt::format("angle_{}", axis_name), angle)
                .optional()
                .describe(fmt::format("The joint's rotation about {}; left out, 0.", axis_name)));
    t.params.push_back(s::table_list("joint", std::move(joint))
                           .describe("The joints, from the root to the tip (at least one)."));
    t.params.push_back(s::vec3("tip").with_unit("m").describe("Where the last bone ends."));
    t.params.push_back(
        s::number("weight_power")
            .with_default(d.weight_power)
            .with_unit("1")
            .above(0)
            .describe("Vertex weights fall as 1 / (distance to the bone)^weight_power."));
    return t;
}

Table wall_table() {
    const WallConfig d;
    Table t;
    t.doc = "Give exactly one of `box` or `mesh`.";
    t.params.push_back(s::string("name").with_default(d.name).describe(
        "The body's name in output files (unique among fluids and walls)."));
    Table box;
    box.params.push_back(s::vec3("min").with_unit("m").describe("The lowest corner."));
    box.params.push_back(
        s::vec3("max").with_unit("m").describe("The highest corner (above `min` on every axis)."));
    box.params.push_back(s::string_list("open", {std::begin(box_faces), std::end(box_faces)})
                             .with_default(d.box_open_faces)
                             .describe("Faces left open, as a tank's open top is `[\"+z\"]`."));
    t.params.push_back(s::table("box", std::move(box))
                           .optional()
                           .describe("A wall made of the faces of an axis-aligned box."));
    t.params.push_back(
        s::table("mesh", mesh_keys("wall")).optional().describe("A wall made of a triangle mesh."));
    t.params.push_back(
        s::boolean("flip_normals")
            .with_default(d.flip_normals)
            .describe("Reverse the surface normals: the fluid side is where they point."));
    t.params.push_back(s::vec3("torque_point")
                           .with_default(d.torque_point)
                           .with_unit("m")
                           .describe("The point the reaction torque on the wall is taken about."));
    t.params.push_back(
        s::vec3("work_point")
            .optional()
            .with_unit("m")
            .describe(
                "A point of the wall (its rest position, before any motion) whose velocity gives "
                "the work the wall does on the particles, W = integral of F . v dt; "
                "left out, no work column."));
    t.params.push_back(
        s::table("motion", motion_table())
            .optional()
            .describe("The wall's prescribed rigid motion; left out, the wall is fixed."));
    t.params.push_back(s::table("skin", skin_table())
                           .optional()
                           .describe("Deforms the wall by skinning to joints (a tongue); with a "
                                     "`motion` too, the skinned wall is then carried by it."));
    return t;
}

constexpr std::pair<const char*, FlawModel> flaw_models[] = {
    {"explicit", FlawModel::explicit_flaws}, {"threshold", FlawModel::particle_threshold}};

constexpr std::pair<const char*, MouthConfig::Jaw> jaw_kinds[] = {
    {"still", MouthConfig::Jaw::still},
    {"bite", MouthConfig::Jaw::bite},
    {"chew", MouthConfig::Jaw::chew},
    {"keyframes", MouthConfig::Jaw::keyframes}};
constexpr std::pair<const char*, MouthConfig::Tongue> tongue_kinds[] = {
    {"still", MouthConfig::Tongue::still}, {"stir", MouthConfig::Tongue::stir}};

Table mouth_table() {
    const MouthConfig d;
    std::vector<std::string> parts;
    for (Part p : kAllParts) parts.push_back(part_name(p));
    Table t;
    t.doc =
        "The procedural adult-male mouth (docs/anatomy.md): each part named in `parts` becomes a "
        "wall; the upper parts are fixed, the lower teeth, lower gum, floor and tongue move "
        "with the jaw about the hinge axis (the jaw joint), their torque taken about it.";
    t.params.push_back(s::string_list("parts", parts)
                           .with_default(parts)
                           .describe("The parts that become walls."));
    t.params.push_back(
        s::string_list("parameters")
            .with_default(std::vector<std::string>{})
            .describe("Overrides of the mouth's dimensions as \"name=value\" in metres and "
                      "degrees (`bolus anatomy` lists them), e.g. \"upper_molar_width=0.05\"."));
    t.params.push_back(s::number("gape")
                           .with_default(d.gape_deg)
                           .with_unit("deg")
                           .at_least(0)
                           .at_most(40)
                           .describe("The jaw's opening at t = 0 for `jaw = \"still\"` or "
                                     "`\"bite\"` (the bite closes it)."));
    t.params.push_back(
        s::choice("jaw", names_of(jaw_kinds))
            .with_default(std::string("still"))
            .describe("The jaw's motion: held open by `gape`, the paper's bite (closing by "
                      "`gape` over `bite_duration`), its chewing cycle, or keyframes from "
                      "`jaw_file`."));
    t.params.push_back(s::number("bite_duration")
                           .with_default(d.bite_duration)
                           .with_unit("s")
                           .above(0)
                           .describe("How long the bite takes to close."));
    t.params.push_back(
        s::boolean("food_moves_with_jaw")
            .with_default(d.food_moves_with_jaw)
            .describe("A food placed at a `site` (on the lower teeth) starts with the jaw's "
                      "velocity there, added to its own: resting on the teeth it moves with "
                      "them, and the closing jaw does not strike it at t = 0 (with gravity off, "
                      "nothing else would keep it on them)."));
    t.params.push_back(s::number("chew_vertical")
                           .with_default(d.chew_vertical)
                           .with_unit("m")
                           .at_least(0)
                           .describe("The chewing cycle's vertical amplitude (the teeth open "
                                     "twice this at the start)."));
    t.params.push_back(s::number("chew_anteroposterior")
                           .with_default(d.chew_anteroposterior)
                           .with_unit("m")
                           .describe("Its antero-posterior amplitude, at 180 degrees to the "
                                     "vertical (opening goes forward)."));
    t.params.push_back(s::number("chew_mediolateral")
                           .with_default(d.chew_mediolateral)
                           .with_unit("m")
                           .describe("Its medio-lateral amplitude, at 180 degrees to the vertical "
                                     "(positive opens towards the subject's right, +x)."));
    t.params.push_back(s::number("chew_period")
                           .with_default(d.chew_period)
                           .with_unit("s")
                           .above(0)
                           .describe("The chewing cycle's period."));
    t.params.push_back(s::number("chew_stop_gap")
                           .with_default(d.chew_stop_gap)
                           .with_unit("m")
                           .at_least(0)
                           .describe("How far short of occlusion the jaw stops at each closure "
                                     "(vertical): 0 brings the teeth together; a food cannot be "
                                     "squeezed thinner than about a particle spacing."));
    t.params.push_back(
        s::string("jaw_file")
            .with_default(std::string())
            .describe("For `jaw = \"keyframes\"`: a CSV (relative to the scene file) with "
                      "columns time (s), opening_deg (about the hinge axis, positive opens), "
                      "x_mm, y_mm, z_mm (the jaw's translation)."));
    t.params.push_back(s::vec3("hinge_point")
                           .optional()
                           .with_unit("m")
                           .describe("A point on the jaw's hinge axis (default: midway between "
                                     "the procedural condyles)."));
    t.params.push_back(s::vec3("hinge_axis")
                           .optional()
                           .with_unit("1")
                           .describe("The hinge axis' direction (default: condyle to condyle, "
                                     "+x)."));
    t.params.push_back(
        s::choice("tongue", names_of(tongue_kinds))
            .with_default(std::string("still"))
            .describe("The tongue at rest, or the paper's stirring motion (skinned to four "
                      "joints)."));
    t.params.push_back(s::number("tongue_start")
                           .with_default(d.tongue_start)
                           .with_unit("s")
                           .at_least(0)
                           .describe("When the tongue starts to stir."));
    t.params.push_back(s::number("tongue_duration")
                           .with_default(d.tongue_duration)
                           .with_unit("s")
                           .above(0)
                           .describe("How long the stirring takes."));
    Table part;
    part.doc = "A part of the mouth replaced by your own mesh (open surfaces are allowed).";
    part.params.push_back(s::choice("name", parts).describe("The part it replaces."));
    part.params.push_back(s::string("file").describe(
        "The mesh file (STL, OBJ or PLY), relative to the scene file's folder."));
    part.params.push_back(s::choice("units", names_of(mesh_units))
                              .with_default(std::string("m"))
                              .describe("The length unit of the mesh's coordinates."));
    part.params.push_back(s::number("scale").with_default(1.0).with_unit("1").above(0).describe(
        "A further factor on the coordinates, after the units."));
    part.params.push_back(s::vec3("rotate")
                              .with_default(Vec3{0, 0, 0})
                              .with_unit("deg")
                              .describe("Turns the mesh about x, then y, then z (through the "
                                        "origin), after scaling."));
    part.params.push_back(s::vec3("translate")
                              .with_default(Vec3{0, 0, 0})
                              .with_unit("m")
                              .describe("Added last, in the mouth's frame (+x right, +y "
                                        "forward, +z up; origin at the upper incisal point)."));
    t.params.push_back(
        s::table_list("part", std::move(part)).describe("Parts replaced by your own meshes."));
    return t;
}

Table material_table() {
    const SolidMaterial d;
    Table t;
    t.doc =
        "A solid material. Give the elastic constants as `bulk_modulus` and `shear_modulus`, or "
        "as `youngs_modulus` and `poisson_ratio`. `yield_stress` makes it elastoplastic, "
        "`flaw_density` brittle.";
    t.params.push_back(s::string("name").describe("The name solids and inclusions refer to."));
    t.params.push_back(
        s::number("density").with_default(d.density).with_unit("kg/m^3").above(0).describe(
            "The rest density rho0."));
    t.params.push_back(
        s::number("bulk_modulus")
            .optional()
            .with_unit("Pa")
            .above(0)
            .describe("The bulk modulus K; the sound speed is sqrt(K / rho0) (eq. 8)."));
    t.params.push_back(s::number("shear_modulus")
                           .optional()
                           .with_unit("Pa")
                           .above(0)
                           .describe("The shear modulus G."));
    t.params.push_back(s::number("youngs_modulus")
                           .optional()
                           .with_unit("Pa")
                           .above(0)
                           .describe("Young's modulus E, instead of K and G."));
    t.params.push_back(s::number("poisson_ratio")
                           .optional()
                           .with_unit("1")
                           .above(-1)
                           .below(0.5)
                           .describe("Poisson's ratio nu, with `youngs_modulus`."));
    t.params.push_back(
        s::number("yield_stress")
            .optional()
            .with_unit("Pa")
            .above(0)
            .describe("The von Mises yield stress sigma_y; left out, the material stays elastic."));
    t.params.push_back(
        s::number("hardening")
            .with_default(d.hardening)
            .with_unit("Pa")
            .at_least(0)
            .describe("The linear hardening modulus H (eq. 16); 0 is perfectly plastic."));
    t.params.push_back(
        s::number("failure_strain")
            .optional()
            .with_unit("1")
            .above(0)
            .describe("The plastic strain eps_f at which the material tears (beyond the paper): "
                      "damage D = eps_p / eps_f removes the tensile stress as the plastic strain "
                      "grows, and a particle parts from its neighbours at D = 1 (Johnson & Cook "
                      "1985 with a constant strain at fracture). Needs `yield_stress`; left out, "
                      "a plastic material never tears."));
    t.params.push_back(
        s::number("flaw_density")
            .optional()
            .with_unit("1/m^3")
            .above(0)
            .describe(
                "The Weibull flaw density k (eq. 20); left out, the material does not fracture."));
    t.params.push_back(s::number("weibull_modulus")
                           .with_default(d.weibull_modulus)
                           .with_unit("1")
                           .above(0)
                           .describe("The Weibull modulus m."));
    t.params.push_back(
        s::choice("flaws", names_of(flaw_models))
            .with_default(std::string("explicit"))
            .describe("Where damage may grow: \"explicit\", Benz & Asphaug's flaws (about N ln "
                      "N over the body, the j-th at (j / (k V))^(1/m)), each particle's damage "
                      "capped at its share of active flaws; or \"threshold\" (beyond the "
                      "default), eq. 22 as the paper prints it: every particle grows damage "
                      "wherever eps exceeds ((m / rho) k)^(-1/m) for its own volume, capped only "
                      "at 1."));
    t.params.push_back(
        s::number("crack_speed")
            .optional()
            .with_unit("m/s")
            .above(0)
            .describe(
                "The crack growth speed C_g (eq. 20); default 0.4 of the longitudinal wave speed "
                "sqrt((K + 4 G / 3) / rho0) (Benz & Asphaug 1994)."));
    t.params.push_back(
        s::number("wall_friction")
            .with_default(d.wall_friction)
            .with_unit("1")
            .at_least(0)
            .at_most(2)
            .describe("The Coulomb friction coefficient mu of the material against every wall "
                      "(beyond the paper, whose food-teeth contact is frictionless): mu times the "
                      "penalty's push opposes sliding, and below a creep speed of 2 dt mu N it "
                      "holds the particle as static friction would (physics/wall_friction.hpp)."));
    return t;
}

Table solid_table() {
    const SolidConfig d;
    Table t;
    t.params.push_back(s::string("name").with_default(d.name).describe(
        "The body's name in output files (unique among bodies)."));
    t.params.push_back(s::string("material").describe("The name of the body's material."));
    t.params.push_back(s::vec3("initial_velocity")
                           .with_default(d.initial_velocity)
                           .with_unit("m/s")
                           .describe("The velocity of every particle at t = 0."));
    t.params.push_back(
        s::vec3("angular_velocity")
            .with_default(d.angular_velocity)
            .with_unit("rad/s")
            .describe("An initial spin omega: v = v0 + omega x (x - rotation_center)."));
    t.params.push_back(s::vec3("rotation_center")
                           .with_default(d.rotation_center)
                           .with_unit("m")
                           .describe("The point the initial spin turns about."));
    t.params.push_back(s::integer("seed")
                           .with_default(static_cast<std::int64_t>(d.seed))
                           .at_least(0)
                           .describe("The seed of the flaw placement (brittle materials)."));
    t.params.push_back(
        s::table("region", region_table()).describe("The region the solid fills at t = 0."));
    Table inclusion;
    inclusion.doc = "A part of the body made of another material.";
    inclusion.params.push_back(s::string("material").describe("The inclusion's material."));
    inclusion.params.push_back(
        s::table("region", region_table()).describe("Where, within the body, it is."));
    t.params.push_back(s::table_list("inclusion", std::move(inclusion))
                           .describe("Parts of another material (later ones win)."));
    Table clamp;
    clamp.doc =
        "Particles held at a constant velocity (a grip); probes.csv reports the force "
        "that holds them.";
    clamp.params.push_back(s::table("region", region_table()).describe("The clamped region."));
    clamp.params.push_back(s::vec3("velocity")
                               .with_default(Vec3{0, 0, 0})
                               .with_unit("m/s")
                               .describe("The velocity the clamped particles move at; 0 holds "
                                         "them fixed."));
    t.params.push_back(s::table_list("clamp", std::move(clamp)).describe("Clamped parts."));
    return t;
}

Table probe_region_table() {
    Table t;
    t.doc = "A box (make it wide to get a slab) over which probes.csv reports solid statistics.";
    t.params.push_back(s::string("name").describe("The region's name, the prefix of its columns."));
    t.params.push_back(s::vec3("min").with_unit("m").describe("The lowest corner."));
    t.params.push_back(s::vec3("max").with_unit("m").describe("The highest corner."));
    t.params.push_back(
        s::string("around")
            .with_default(std::string())
            .describe("A solid's name: `min` and `max` are then offsets from that solid's "
                      "centroid at t = 0 (a section through a food placed at run time)."));
    return t;
}

Table build_scene_schema() {
    const SceneConfig d;
    Table scene;
    scene.params.push_back(s::string("name").describe("The scene's name, used in output files."));
    scene.params.push_back(s::string("description")
                               .with_default(d.description)
                               .describe("A line about what the scene shows."));

    Table sim;
    auto add = [&](Table& t, Param p) { t.params.push_back(std::move(p)); };
    add(sim, s::number("end_time")
                 .with_default(d.end_time)
                 .with_unit("s")
                 .above(0)
                 .describe("The simulated time at which the run stops."));
    add(sim, s::number("output_interval")
                 .with_default(d.output_interval)
                 .with_unit("s")
                 .above(0)
                 .describe("The simulated time between output frames and probe rows."));
    add(sim, s::number("probe_interval")
                 .with_default(d.probe_interval)
                 .with_unit("s")
                 .at_least(0)
                 .describe("Simulated time between rows of probes.csv (forces, statistics); 0 "
                           "writes them with the frames only."));
    add(sim, s::number("spacing").with_default(d.spacing).with_unit("m").above(0).describe(
                 "The particle spacing dx of the initial lattice (times resolution_factor)."));
    add(sim, s::number("resolution_factor")
                 .with_default(1.0)
                 .with_unit("1")
                 .above(0)
                 .describe("Multiplies `spacing`, for quick runs: 2 has twice the spacing, an "
                           "eighth of the particles and about a sixteenth of the cost."));
    add(sim, s::number("h_over_dx")
                 .with_default(d.h_over_dx)
                 .with_unit("1")
                 .at_least(1.0)
                 .at_most(2.5)
                 .describe("The smoothing length h as a multiple of dx."));
    add(sim, s::choice("kernel", names_of(kernel_kinds))
                 .with_default(name_of(kernel_kinds, d.kernel))
                 .describe("The smoothing kernel."));
    add(sim, s::vec3("gravity").with_default(d.gravity).with_unit("m/s^2").describe(
                 "The gravitational acceleration."));
    add(sim,
        s::number("max_speed")
            .with_default(d.max_speed)
            .with_unit("m/s")
            .above(0)
            .describe("The largest flow speed expected, V_max; the sound speed is c = 10 V_max."));
    add(sim, s::number("sound_speed")
                 .optional()
                 .with_unit("m/s")
                 .above(0)
                 .describe("The speed of sound c, when given instead of 10 `max_speed`."));
    add(sim, s::number("cleary_xi")
                 .optional()
                 .with_unit("1")
                 .above(0)
                 .describe("Cleary's constant xi in eq. 2's viscous term. Left out, it is computed "
                           "from the kernel so that the term is exact for a shear flow of the fill "
                           "lattice (5.33 for the cubic spline at h = 1.3 dx; "
                           "physics/viscous_normalisation.hpp); the paper quotes 4.963."));
    add(sim, s::boolean("wall_half_space_viscosity")
                 .with_default(d.wall_half_space_viscosity)
                 .describe("Each wall sample's weight in eq. 2's viscous sum set by the particle's "
                           "normal distance, so that the sheet of samples pulls as the half space "
                           "of fluid behind a no-slip wall would (0.71 at dx / 2); off, each "
                           "sample counts as a particle of volume A dx at the wall."));
    add(sim,
        s::number("courant").with_default(d.courant).with_unit("1").above(0).at_most(1).describe(
            "The Courant factor of the time-step rule."));
    add(sim, s::number("skin").optional().with_unit("1").at_least(0).at_most(1).describe(
                 "The neighbour-list skin as a fraction of the kernel support. Left "
                 "out: 0.1 in a scene with fluid, 0.05 in one of solids alone, whose "
                 "particles move a smaller part of a spacing per step (the faster of "
                 "each, measured: docs/performance.md)."));
    add(sim,
        s::vec3("domain_min")
            .with_default(d.domain_min)
            .with_unit("m")
            .describe("The lowest corner of the domain; a particle leaving it stops the run."));
    add(sim, s::vec3("domain_max")
                 .with_default(d.domain_max)
                 .with_unit("m")
                 .describe("The highest corner of the domain (above `domain_min` on every axis)."));
    add(sim, s::bool3("periodic")
                 .with_default(d.periodic)
                 .describe("Whether the domain is periodic along x, y and z."));
    add(sim, s::vec3("body_force")
                 .with_default(d.body_force)
                 .with_unit("m/s^2")
                 .describe("An extra acceleration on every fluid particle, such as a "
                           "pressure-gradient drive."));
    add(sim, s::number("min_time_step")
                 .with_default(d.min_time_step)
                 .with_unit("s")
                 .above(0)
                 .describe("A time step below this is a collapse and stops the run."));
    add(sim, s::number("density_diffusion")
                 .with_default(d.density_diffusion)
                 .with_unit("1")
                 .at_least(0)
                 .at_most(1)
                 .describe("The delta-SPH density diffusion coefficient (Molteni & Colagrossi "
                           "2009), leaving the hydrostatic density gradient under gravity "
                           "alone (Fourtakas et al. 2019); beyond the paper; 0 is off."));
    add(sim, s::number("settle_time")
                 .with_default(d.settle_time)
                 .with_unit("s")
                 .at_least(0)
                 .describe("Settling phase: before this time velocities relax towards rest with a "
                           "time constant of settle_time / 10 (dynamic relaxation), so the run "
                           "starts from equilibrium; 0 switches it off."));
    add(sim, s::boolean("remove_escaped_fluid")
                 .with_default(d.remove_escaped_fluid)
                 .describe("Fluid particles that leave the domain are removed and counted "
                           "(removed_particles in probes.csv), as solid ones always are: saliva "
                           "that runs out of a mouth without lips. Off, a fluid particle leaving "
                           "the domain stops the run as a leak. Many at once stop it either way."));
    add(sim, s::number("xsph").with_default(d.xsph).with_unit("1").at_least(0).at_most(1).describe(
                 "The XSPH velocity smoothing epsilon (Monaghan 1989); 0 is off."));
    add(sim, s::number("fluid_artificial_viscosity")
                 .with_default(d.fluid_artificial_viscosity)
                 .with_unit("1")
                 .at_least(0)
                 .at_most(2)
                 .describe("Monaghan's artificial viscosity alpha on fluid-fluid pairs "
                           "(Monaghan 1992; beta 0), beyond the paper's physical viscosity: "
                           "0.01-0.1 is usual in weakly compressible SPH; 0 is off."));

    Table penalty;
    penalty.doc = "The wall penalty force (Monaghan 1994): a(d) = D/d [(r0/d)^p1 - (r0/d)^p2] n.";
    add(penalty, s::number("strength")
                     .with_default(d.penalty_strength)
                     .with_unit("1")
                     .above(0)
                     .describe("D as a fraction of c^2."));
    add(penalty, s::number("range")
                     .with_default(d.penalty_range)
                     .with_unit("1")
                     .above(0)
                     .describe("r0 as a fraction of dx."));
    add(penalty, s::integer("p1")
                     .with_default(d.penalty_p1)
                     .at_least(1)
                     .at_most(64)
                     .describe("The repulsive exponent (above `p2`)."));
    add(penalty, s::integer("p2")
                     .with_default(d.penalty_p2)
                     .at_least(1)
                     .at_most(64)
                     .describe("The attractive exponent."));

    Table solid;
    solid.doc = "Numerical terms of the solid model (paper eqs. 6 and 13).";
    add(solid, s::number("artificial_viscosity_alpha")
                   .with_default(d.artificial_viscosity.alpha)
                   .with_unit("1")
                   .at_least(0)
                   .describe("Monaghan's linear artificial viscosity alpha."));
    add(solid, s::number("artificial_viscosity_beta")
                   .with_default(d.artificial_viscosity.beta)
                   .with_unit("1")
                   .at_least(0)
                   .describe("Monaghan's quadratic artificial viscosity beta."));
    add(solid, s::number("artificial_stress")
                   .with_default(d.artificial_stress.coefficient)
                   .with_unit("1")
                   .at_least(0)
                   .at_most(1)
                   .describe("Gray et al.'s artificial stress coefficient epsilon; 0 is off."));
    add(solid, s::integer("artificial_stress_exponent")
                   .with_default(d.artificial_stress.exponent)
                   .at_least(1)
                   .at_most(16)
                   .describe("The exponent n of the artificial stress factor (W(r) / W(dx))^n."));
    add(solid, s::boolean("artificial_stress_smoothed")
                   .with_default(d.artificial_stress.smoothed)
                   .describe("Build each particle's artificial stress R from the kernel-weighted "
                             "mean stress of it and its bonded neighbours, not from its own: at "
                             "the paper's 0.3 Gray's form pumps a particle-scale checkerboard of "
                             "pressure in a resting solid (docs/validation.md); the mean answers "
                             "only the tension the body carries. false is Gray's form."));
    add(solid, s::number("courant")
                   .with_default(d.solid_courant)
                   .with_unit("1")
                   .above(0)
                   .at_most(1)
                   .describe("The factor of eq. 13, dt = courant h / c_p, at the longitudinal "
                             "wave speed c_p = sqrt((K + 4 G / 3) / rho0) of the stiffest "
                             "material."));
    add(solid, s::number("min_density_ratio")
                   .with_default(d.solid_min_density_ratio)
                   .with_unit("1")
                   .at_least(0)
                   .below(1)
                   .describe("Solid densities are kept at or above this fraction of their rest "
                             "density: a particle squeezed out of the closing gap between two "
                             "teeth would otherwise expand without bound (a bite's last "
                             "moments at coarse resolution); 0 is off."));
    add(solid, s::boolean("wall_viscosity")
                   .with_default(d.wall_viscosity)
                   .describe("Include solid-wall pairs in the artificial viscosity sum, as the "
                             "paper includes wall pairs in eq. 6's viscous term for no-slip: it "
                             "damps a food's approach to a tooth (no bouncing off) and drags "
                             "against sliding (a gel block stays on a 30 degree slope). Off, "
                             "the contact is frictionless unless the material sets "
                             "`wall_friction`."));
    add(solid, s::boolean("wall_viscosity_normal")
                   .with_default(d.wall_viscosity_normal)
                   .describe("With `wall_viscosity`, the solid-wall artificial viscosity sees only "
                             "the normal parts of the pair's velocity and separation (beyond the "
                             "paper): it damps a food's approach to a tooth and its rebound, and "
                             "leaves sliding to the material's `wall_friction`."));
    add(solid, s::boolean("gradient_correction")
                   .with_default(d.gradient_correction)
                   .describe("Correct the SPH velocity gradient of eqs. 11-12 so that it is exact "
                             "for linear fields (Randles & Libersky 1996): without it a free "
                             "surface is too soft (a compressed cylinder's stiffness is 0.93 E "
                             "instead of 1.01 E); false gives the paper's plain sums."));
    add(solid, s::boolean("shepard_stress")
                   .with_default(d.shepard_stress)
                   .describe("Scale each bonded pair's stress term by the mean of the two "
                             "particles' inverse Shepard sums 1 / sum_b V_b W_ab (over their "
                             "bonded neighbours and themselves), so that the layers within a "
                             "kernel support of a free surface, whose sums are short of 1, carry "
                             "the stress the interior does (a normalisation in the manner of "
                             "Randles & Libersky 1996). Without it a free surface transmits less "
                             "force than its stress: a plate bends too easily, a squeezed "
                             "cylinder pushes back too weakly. false: eq. 6 as the paper prints "
                             "it."));
    add(solid, s::boolean("torque_free_stress")
                   .with_default(d.torque_free_stress)
                   .describe("Give each solid particle's stress the antisymmetric part that "
                             "cancels the torque its bonded pairs' forces put on its body (eq. 6's "
                             "pair force is not central: at a free surface a particle's own "
                             "stress turns the body), so that the pairs conserve angular "
                             "momentum exactly (physics/solid/torque_free_stress.hpp). With "
                             "gradient_correction a free body holding residual stress (a bean "
                             "the teeth let go) otherwise spins itself up without bound "
                             "(docs/validation.md, \"A free body's spin\"). Costs one more pass "
                             "over the bonded pairs; the torn rubber rings of the validation "
                             "blow up with it (not traced). false: eq. 6 as the paper prints it."));
    add(solid, s::boolean("total_lagrangian")
                   .with_default(d.total_lagrangian)
                   .describe("Bonded pairs in total Lagrangian form (beyond the paper; Bonet & Lok "
                             "1999, physics/solid/total_lagrangian.hpp): the kernel at the bonds "
                             "of t = 0 and a deformation gradient F fitted to second order (exact "
                             "for quadratic motion, as in bending), so that a stretched "
                             "bond keeps its stiffness (no tensile instability: the artificial "
                             "stress is not used) and the stress divergence is the work-conjugate "
                             "of F. The options for the paper's bonded pairs (artificial stress, "
                             "gradient_correction, shepard_stress, xsph) do not act on these "
                             "bonds. For elastic and brittle solids, and plastic ones that stay "
                             "near their starting shape: a solid that flows far from it outgrows "
                             "its bonds, and a body does not touch itself (two of its particles "
                             "that were not bonded at t = 0 pass through each other). Its step is "
                             "shorter, for the lattice's faces and corners: six times the "
                             "steps in the validation squeeze. false: eq. 6 as the paper "
                             "prints it."));
    add(solid, s::number("hourglass")
                   .with_default(d.hourglass)
                   .with_unit("1")
                   .at_least(0)
                   .describe("With total_lagrangian: Ganzenmueller's (2015) hourglass control "
                             "coefficient alpha, which pulls each bond towards the separation its "
                             "particles' deformation gradients predict; 0 is off."));
    add(solid, s::number("xsph")
                   .with_default(d.solid_xsph)
                   .with_unit("1")
                   .at_least(0)
                   .at_most(1)
                   .describe("The XSPH epsilon of the solids (Monaghan 1989), over bonded pairs "
                             "(one body, intact) only: a particle moves with its velocity plus "
                             "epsilon times its neighbourhood's mean relative velocity, which "
                             "keeps particle-scale disorder from growing; Gray et al. (2001) ran "
                             "their solids with 0.5. Momentum is untouched (only positions "
                             "move). Beyond the paper; 0 is off."));
    add(solid, s::boolean("tension_free_separation")
                   .with_default(d.tension_free_separation)
                   .describe("Two solid particles that are not bonded (two bodies, or the two "
                             "sides of a broken bond) and move apart lower each other's density "
                             "(eq. 1) only while it is above rho0: an opening crack or gap "
                             "relieves compression but puts neither side in tension. Without it "
                             "the faces of a crack pull on the intact material behind them as "
                             "they part, and damage runs through a whole candy (the candy "
                             "scenes turn it on). false: eq. 1 over every pair, as the paper "
                             "prints it."));
    add(solid,
        s::integer("fragment_min_particles")
            .with_default(d.fragment_min_particles)
            .at_least(1)
            .at_most(1000000)
            .describe("Connected pieces with fewer particles count as dust, not fragments."));

    Table output;
    add(output,
        s::integer("checkpoint_every_steps")
            .with_default(d.checkpoint_every_steps)
            .at_least(0)
            .at_most(2147483647)
            .describe("Write a checkpoint every this many steps; 0 is never by step count."));
    add(output,
        s::number("checkpoint_every_minutes")
            .with_default(d.checkpoint_every_minutes)
            .with_unit("min")
            .at_least(0)
            .describe(
                "Write a checkpoint every this many minutes of wall time; 0 is never by time."));

    Table root;
    add(root, s::table("scene", std::move(scene)).describe("What the scene is."));
    add(root, s::table("simulation", std::move(sim))
                  .defaulted()
                  .describe("Time, resolution, kernel, sound speed and domain."));
    add(root, s::table("penalty", std::move(penalty))
                  .defaulted()
                  .describe("The repulsive force that keeps fluid out of walls."));
    add(root, s::table("solid_numerics", std::move(solid))
                  .defaulted()
                  .describe("Artificial viscosity, artificial stress and time step of solids."));
    add(root, s::table("output", std::move(output)).defaulted().describe("Checkpoints."));
    add(root, s::table_list("fluid", fluid_table()).describe("A fluid body."));
    add(root, s::table_list("wall", wall_table()).describe("A rigid wall body."));
    add(root, s::table("mouth", mouth_table())
                  .optional()
                  .describe("The mouth: teeth, gums, palate, cheeks, floor and tongue as walls, "
                            "and the jaw's and tongue's motion."));
    add(root, s::table_list("material", material_table()).describe("A solid material."));
    add(root, s::table_list("solid", solid_table()).describe("A solid body (food)."));
    Table variant;
    variant.doc = "One run of `bolus sweep`: this scene with some values changed.";
    variant.params.push_back(
        s::string("name").describe("The variant's name (its output folder under the sweep's)."));
    variant.params.push_back(
        s::string_list("set").describe("Overrides as `bolus run --set` takes them, e.g. "
                                       "\"material[0].yield_stress=110e3\"."));
    add(root, s::table_list("variant", std::move(variant))
                  .describe("The variations `bolus sweep` runs (the paper's K, G, Y, k and "
                            "position studies)."));
    add(root, s::table_list("probe_region", probe_region_table())
                  .describe("A region with its own solid statistics in probes.csv."));
    return root;
}

// ---- conversion and cross-key checks -------------------------------------------------------

class Converter {
  public:
    Converter(std::filesystem::path base_dir, s::Diagnostics& errors)
        : base_dir_(std::move(base_dir)), errors_(errors) {}

    SceneConfig scene(const s::Reader& root) {
        SceneConfig c;
        const s::Reader scene = *root.table("scene");
        c.name = scene.string("name");
        c.description = scene.string("description");

        const s::Reader sim = *root.table("simulation");
        c.end_time = sim.number("end_time");
        c.output_interval = sim.number("output_interval");
        c.probe_interval = sim.number("probe_interval");
        c.spacing = sim.number("spacing") * sim.number("resolution_factor");
        c.h_over_dx = sim.number("h_over_dx");
        c.kernel = value_of(kernel_kinds, sim.string("kernel"));
        c.gravity = sim.vec3("gravity");
        c.max_speed = sim.number("max_speed");
        c.sound_speed = sim.optional_number("sound_speed");
        c.cleary_xi = sim.optional_number("cleary_xi");
        c.wall_half_space_viscosity = sim.boolean("wall_half_space_viscosity");
        c.courant = sim.number("courant");
        c.skin = sim.optional_number("skin");
        c.domain_min = sim.vec3("domain_min");
        c.domain_max = sim.vec3("domain_max");
        for (int i = 0; i < 3; ++i) {
            if (c.domain_max[i] <= c.domain_min[i]) {
                errors_.error(sim.where("domain_max"), sim.path("domain_max"),
                              fmt::format("must exceed simulation.domain_min on every axis, but "
                                          "{}: {} <= {}",
                                          axis_names[i], c.domain_max[i], c.domain_min[i]));
                break;
            }
        }
        c.periodic = sim.bool3("periodic");
        c.body_force = sim.vec3("body_force");
        c.min_time_step = sim.number("min_time_step");
        c.density_diffusion = sim.number("density_diffusion");
        c.xsph = sim.number("xsph");
        c.fluid_artificial_viscosity = sim.number("fluid_artificial_viscosity");
        c.settle_time = sim.number("settle_time");
        c.remove_escaped_fluid = sim.boolean("remove_escaped_fluid");

        const s::Reader penalty = *root.table("penalty");
        c.penalty_strength = penalty.number("strength");
        c.penalty_range = penalty.number("range");
        c.penalty_p1 = static_cast<int>(penalty.integer("p1"));
        c.penalty_p2 = static_cast<int>(penalty.integer("p2"));
        if (c.penalty_p1 <= c.penalty_p2)
            errors_.error(
                penalty.where("p1"), penalty.path("p1"),
                fmt::format("must exceed penalty.p2 ({}), got {}", c.penalty_p2, c.penalty_p1));

        const s::Reader output = *root.table("output");
        c.checkpoint_every_steps = static_cast<int>(output.integer("checkpoint_every_steps"));
        c.checkpoint_every_minutes = output.number("checkpoint_every_minutes");

        for (const auto& f : root.table_list("fluid")) {
            c.fluids.push_back(fluid(f));
            name_used(f, c.fluids.back().name);
        }
        for (const auto& w : root.table_list("wall")) {
            c.walls.push_back(wall(w));
            name_used(w, c.walls.back().name);
        }
        if (auto m = root.table("mouth")) c.mouth = mouth(*m);
        std::map<std::string, std::string> variant_at;
        for (const auto& v : root.table_list("variant")) {
            VariantConfig vc{v.string("name"), v.string_list("set")};
            auto [it, fresh] = variant_at.emplace(vc.name, s::location(v.where("name")));
            if (!fresh)
                errors_.error(v.where("name"), v.path("name"),
                              fmt::format("duplicate variant name \"{}\", already used at {}",
                                          vc.name, it->second));
            c.variants.push_back(std::move(vc));
        }

        const s::Reader sn = *root.table("solid_numerics");
        c.artificial_viscosity = {sn.number("artificial_viscosity_alpha"),
                                  sn.number("artificial_viscosity_beta")};
        c.artificial_stress = {sn.number("artificial_stress"),
                               static_cast<int>(sn.integer("artificial_stress_exponent")),
                               sn.boolean("artificial_stress_smoothed")};
        c.solid_courant = sn.number("courant");
        c.gradient_correction = sn.boolean("gradient_correction");
        c.tension_free_separation = sn.boolean("tension_free_separation");
        c.shepard_stress = sn.boolean("shepard_stress");
        c.torque_free_stress = sn.boolean("torque_free_stress");
        c.solid_xsph = sn.number("xsph");
        c.total_lagrangian = sn.boolean("total_lagrangian");
        c.hourglass = sn.number("hourglass");
        c.wall_viscosity = sn.boolean("wall_viscosity");
        c.wall_viscosity_normal = sn.boolean("wall_viscosity_normal");
        c.solid_min_density_ratio = sn.number("min_density_ratio");
        c.fragment_min_particles = static_cast<int>(sn.integer("fragment_min_particles"));

        std::map<std::string, std::string> material_at;  // name -> location
        for (const auto& m : root.table_list("material")) {
            c.materials.push_back(material(m));
            auto [it, fresh] =
                material_at.emplace(c.materials.back().name, s::location(m.where("name")));
            if (!fresh)
                errors_.error(m.where("name"), m.path("name"),
                              fmt::format("duplicate material name \"{}\", already used at {}",
                                          c.materials.back().name, it->second));
        }
        auto material_known = [&](const s::Reader& r) {
            const std::string name = r.string("material");
            if (material_at.count(name)) return;
            std::vector<std::string> names;
            for (const auto& m : c.materials) names.push_back(m.name);
            std::string hint = names.empty()
                                   ? "no [[material]] is declared"
                                   : fmt::format("the materials are: {}", fmt::join(names, ", "));
            if (auto near = s::closest_match(name, names))
                hint = fmt::format("did you mean \"{}\"?", *near);
            errors_.error(r.where("material"), r.path("material"),
                          fmt::format("unknown material \"{}\" ({})", name, hint));
        };
        for (const auto& so : root.table_list("solid")) {
            c.solids.push_back(solid(so));
            name_used(so, c.solids.back().name);
            material_known(so);
            for (const auto& inc : so.table_list("inclusion")) material_known(inc);
        }
        for (const auto& pr : root.table_list("probe_region")) {
            ProbeRegionConfig r{pr.string("name"), pr.vec3("min"), pr.vec3("max"),
                                pr.string("around")};
            above_min(pr, r.min, r.max);
            if (!r.around.empty()) {
                std::vector<std::string> names;
                for (const auto& so : c.solids) names.push_back(so.name);
                if (std::find(names.begin(), names.end(), r.around) == names.end())
                    errors_.error(
                        pr.where("around"), pr.path("around"),
                        fmt::format(
                            "no solid is called \"{}\" (the solids: {})", r.around,
                            names.empty() ? "none" : fmt::format("{}", fmt::join(names, ", "))));
            }
            c.probe_regions.push_back(r);
        }
        return c;
    }

  private:
    std::string resolve(const std::string& file) const {
        const std::filesystem::path p(file);
        if (p.is_absolute() || base_dir_.empty()) return file;
        return (base_dir_ / p).lexically_normal().string();
    }

    void name_used(const s::Reader& body, const std::string& name) {
        const std::string here = s::location(body.where("name"));
        auto [it, fresh] = names_.emplace(name, std::make_pair(body.path("name"), here));
        if (!fresh)
            errors_.error(body.where("name"), body.path("name"),
                          fmt::format("duplicate name \"{}\", already used by {} at {}", name,
                                      it->second.first, it->second.second));
    }

    void nonzero(const s::Reader& r, std::string_view key, const Vec3& v) {
        if (norm2(v) == 0) errors_.error(r.where(key), r.path(key), "must not be the zero vector");
    }

    void above_min(const s::Reader& r, const Vec3& lo, const Vec3& hi) {
        for (int i = 0; i < 3; ++i) {
            if (hi[i] <= lo[i]) {
                errors_.error(r.where("max"), r.path("max"),
                              fmt::format("must exceed `min` on every axis, but {}: {} <= {}",
                                          axis_names[i], hi[i], lo[i]));
                return;
            }
        }
    }

    ShapeConfig region(const s::Reader& r) {
        ShapeConfig sh;
        sh.kind = value_of(shape_kinds, r.tag());
        switch (sh.kind) {
            case ShapeConfig::Kind::box:
                sh.min = r.vec3("min");
                sh.max = r.vec3("max");
                above_min(r, sh.min, sh.max);
                break;
            case ShapeConfig::Kind::sphere:
                sh.center = r.vec3("center");
                sh.radius = r.number("radius");
                break;
            case ShapeConfig::Kind::cylinder:
                sh.center = r.vec3("center");
                sh.axis = r.vec3("axis");
                nonzero(r, "axis", sh.axis);
                sh.radius = r.number("radius");
                sh.length = r.number("length");
                sh.inner_radius = r.number("inner_radius");
                if (sh.inner_radius >= sh.radius)
                    errors_.error(r.where("inner_radius"), r.path("inner_radius"),
                                  fmt::format("must be below radius ({}), got {}", sh.radius,
                                              sh.inner_radius));
                break;
            case ShapeConfig::Kind::ellipsoid:
                sh.center = r.vec3("center");
                sh.radii = r.vec3("radii");
                break;
            case ShapeConfig::Kind::torus:
                sh.center = r.vec3("center");
                sh.axis = r.vec3("axis");
                nonzero(r, "axis", sh.axis);
                sh.radius = r.number("major_radius");
                sh.minor_radius = r.number("minor_radius");
                if (sh.minor_radius >= sh.radius)
                    errors_.error(r.where("minor_radius"), r.path("minor_radius"),
                                  fmt::format("must be below major_radius ({}), got {}", sh.radius,
                                              sh.minor_radius));
                break;
            case ShapeConfig::Kind::mesh:
                sh.mesh_file = resolve(r.string("file"));
                sh.mesh_scale = value_of(mesh_units, r.string("units"));
                sh.mesh_translate = r.vec3("translate");
                break;
            case ShapeConfig::Kind::food:
                sh.food = r.string("food");
                sh.food_site = r.string("site");
                sh.food_offset = r.vec3("offset");
                sh.food_rotate_deg = r.vec3("rotate");
                sh.food_volume = r.number("volume");
                sh.food_clearance = r.number("clearance");
                break;
        }
        return sh;
    }

    FluidConfig fluid(const s::Reader& r) {
        FluidConfig f;
        f.name = r.string("name");
        f.density = r.number("density");
        f.viscosity = r.number("viscosity");
        f.gamma = r.number("gamma");
        f.initial_velocity = r.vec3("initial_velocity");
        f.hydrostatic_start = r.boolean("hydrostatic_start");
        f.region = region(*r.table("region"));
        return f;
    }

    SolidMaterial material(const s::Reader& r) {
        SolidMaterial m;
        m.name = r.string("name");
        m.density = r.number("density");
        const auto K = r.optional_number("bulk_modulus"), G = r.optional_number("shear_modulus");
        const auto E = r.optional_number("youngs_modulus"), nu = r.optional_number("poisson_ratio");
        if (K && G && !E && !nu) {
            m.bulk_modulus = *K;
            m.shear_modulus = *G;
        } else if (E && nu && !K && !G) {
            m.bulk_modulus = *E / (3 * (1 - 2 * *nu));
            m.shear_modulus = *E / (2 * (1 + *nu));
        } else {
            errors_.error(r.where("name"), r.path("name"),
                          "give either bulk_modulus and shear_modulus, or youngs_modulus and "
                          "poisson_ratio (exactly one pair)");
        }
        if (auto y = r.optional_number("yield_stress")) m.yield_stress = *y;
        m.hardening = r.number("hardening");
        if (auto eps_f = r.optional_number("failure_strain")) {
            if (!m.plastic())
                errors_.error(r.where("failure_strain"), r.path("failure_strain"),
                              "a material tears by plastic strain: give `yield_stress` too");
            m.failure_strain = *eps_f;
        }
        m.weibull_modulus = r.number("weibull_modulus");
        m.flaws = value_of(flaw_models, r.string("flaws"));
        m.wall_friction = r.number("wall_friction");
        if (auto k = r.optional_number("flaw_density")) m.flaw_density = *k;
        if (auto cg = r.optional_number("crack_speed"))
            m.crack_speed = *cg;
        else
            m.crack_speed =
                0.4 * std::sqrt((m.bulk_modulus + 4.0 / 3.0 * m.shear_modulus) / m.density);
        return m;
    }

    SolidConfig solid(const s::Reader& r) {
        SolidConfig so;
        so.name = r.string("name");
        so.material = r.string("material");
        so.initial_velocity = r.vec3("initial_velocity");
        so.angular_velocity = r.vec3("angular_velocity");
        so.rotation_center = r.vec3("rotation_center");
        so.seed = static_cast<std::uint64_t>(r.integer("seed"));
        so.region = region(*r.table("region"));
        for (const auto& inc : r.table_list("inclusion"))
            so.inclusions.push_back({inc.string("material"), region(*inc.table("region"))});
        for (const auto& cl : r.table_list("clamp"))
            so.clamps.push_back({region(*cl.table("region")), cl.vec3("velocity")});
        return so;
    }

    // `scale`: SI units per file unit of the profile's value (radians per degree for an angle).
    ProfileConfig profile(const s::Reader& r, double scale) {
        ProfileConfig p;
        p.kind = value_of(profile_kinds, r.tag());
        switch (p.kind) {
            case ProfileConfig::Kind::constant:
                p.value = r.number("value") * scale;
                break;
            case ProfileConfig::Kind::ramp:
                p.value = r.number("value") * scale;
                p.rate = r.number("rate") * scale;
                p.start_time = r.number("start_time");
                p.end_time = r.number("end_time");
                if (p.end_time < p.start_time)
                    errors_.error(r.where("end_time"), r.path("end_time"),
                                  fmt::format("must not precede start_time ({}), got {}",
                                              p.start_time, p.end_time));
                break;
            case ProfileConfig::Kind::sinusoid:
                p.value = r.number("value") * scale;
                p.amplitude = r.number("amplitude") * scale;
                p.period = r.number("period");
                p.phase = r.number("phase") * radians_per_degree;
                break;
            case ProfileConfig::Kind::keyframes:
                p.csv_file = resolve(r.string("file"));
                p.csv_column = r.string("column");
                p.csv_scale = scale;
                try {
                    load_keyframes(p, p.csv_file, p.csv_column);
                    for (double& v : p.key_values) v *= scale;  // degrees to radians for angles
                } catch (const InputError& e) {
                    errors_.error(r.where("file"), r.path("file"), e.what());
                }
                break;
        }
        return p;
    }

    MotionConfig motion(const s::Reader& r) {
        MotionConfig m;
        m.pivot = r.vec3("pivot");
        m.axis = r.vec3("axis");
        nonzero(r, "axis", m.axis);
        if (auto angle = r.table("angle")) m.angle = profile(*angle, radians_per_degree);
        for (std::size_t i = 0; i < 3; ++i)
            if (auto d = r.table(fmt::format("translation_{}", axis_names[i])))
                m.translation[i] = profile(*d, 1.0);
        return m;
    }

    WallConfig wall(const s::Reader& r) {
        WallConfig w;
        w.name = r.string("name");
        const auto box = r.table("box");
        const auto mesh = r.table("mesh");
        if (box && mesh) {
            errors_.error(
                r.where("mesh"), r.path("mesh"),
                fmt::format("a wall takes one of `box` or `mesh`, and `box` is given at {}",
                            s::location(r.where("box"))));
        } else if (!box && !mesh) {
            errors_.error(r.where(), r.path(), "a wall needs one of `box` or `mesh`");
        }
        if (box) {
            w.source = WallConfig::Source::box;
            w.box_min = box->vec3("min");
            w.box_max = box->vec3("max");
            above_min(*box, w.box_min, w.box_max);
            w.box_open_faces = box->string_list("open");
        } else if (mesh) {
            w.source = WallConfig::Source::mesh;
            w.mesh_file = resolve(mesh->string("file"));
            w.mesh_scale = value_of(mesh_units, mesh->string("units"));
            w.mesh_translate = mesh->vec3("translate");
        }
        w.flip_normals = r.boolean("flip_normals");
        w.torque_point = r.vec3("torque_point");
        if (r.has("work_point")) w.work_point = r.vec3("work_point");
        if (auto m = r.table("motion")) w.motion = motion(*m);
        if (auto sk = r.table("skin")) w.skin = skin(*sk);
        return w;
    }

    MouthConfig mouth(const s::Reader& r) {
        MouthConfig m;
        m.enabled = true;
        m.parts = r.string_list("parts");
        m.parameters = r.string_list("parameters");
        m.gape_deg = r.number("gape");
        m.jaw = value_of(jaw_kinds, r.string("jaw"));
        m.bite_duration = r.number("bite_duration");
        m.food_moves_with_jaw = r.boolean("food_moves_with_jaw");
        m.chew_vertical = r.number("chew_vertical");
        m.chew_anteroposterior = r.number("chew_anteroposterior");
        m.chew_mediolateral = r.number("chew_mediolateral");
        m.chew_period = r.number("chew_period");
        m.chew_stop_gap = r.number("chew_stop_gap");
        if (m.jaw == MouthConfig::Jaw::keyframes) {
            if (r.string("jaw_file").empty())
                errors_.error(r.where("jaw"), r.path("jaw_file"),
                              "jaw = \"keyframes\" needs a jaw_file");
            else
                m.jaw_file = resolve(r.string("jaw_file"));
        }
        if (r.has("hinge_point")) m.hinge_point = r.vec3("hinge_point");
        if (r.has("hinge_axis")) {
            m.hinge_axis = r.vec3("hinge_axis");
            nonzero(r, "hinge_axis", *m.hinge_axis);
        }
        m.tongue = value_of(tongue_kinds, r.string("tongue"));
        m.tongue_start = r.number("tongue_start");
        m.tongue_duration = r.number("tongue_duration");
        for (const auto& p : r.table_list("part")) {
            MouthPartMesh pm;
            pm.part = p.string("name");
            pm.mesh_file = resolve(p.string("file"));
            pm.mesh_scale = value_of(mesh_units, p.string("units")) * p.number("scale");
            pm.rotate_deg = p.vec3("rotate");
            pm.translate = p.vec3("translate");
            m.replacements.push_back(pm);
        }
        return m;
    }

    SkinConfig skin(const s::Reader& r) {
        SkinConfig k;
        for (const auto& j : r.table_list("joint")) {
            k.joints.push_back(j.vec3("position"));
            std::array<ProfileConfig, 3> angles;
            for (std::size_t i = 0; i < 3; ++i)
                if (auto a = j.table(fmt::format("angle_{}", axis_names[i])))
                    angles[i] = profile(*a, radians_per_degree);
            k.angles.push_back(angles);
        }
        if (k.joints.empty()) errors_.error(r.where(), r.path(), "a skin needs at least one joint");
        k.tip = r.vec3("tip");
        k.weight_power = r.number("weight_power");
        return k;
    }

    std::filesystem::path base_dir_;
    s::Diagnostics& errors_;
    std::map<std::string, std::pair<std::string, std::string>> names_;  // name -> (key, location)
};

}  // namespace

const schema::Table& scene_schema() {
    static const Table schema = build_scene_schema();
    return schema;
}

SceneConfig load_scene_text(std::string_view text, const std::string& source_name,
                            const std::filesystem::path& base_dir,
                            const std::vector<std::string>& overrides) {
    toml::table root;
    try {
        root = toml::parse(text, source_name);
    } catch (const toml::parse_error& e) {
        throw InputError(
            fmt::format("{}: TOML syntax error: {}", s::location(e.source()), e.description()));
    }
    const Table& spec = scene_schema();
    for (const auto& o : overrides) s::apply_override(root, spec, o);

    toml::source_region file_start;
    file_start.begin = {1, 1};
    file_start.end = {1, 1};
    file_start.path = std::make_shared<const std::string>(source_name);
    s::Diagnostics errors;
    s::validate(root, spec, errors, file_start);
    errors.throw_if_any();
    SceneConfig config = Converter(base_dir, errors).scene(s::Reader(root, spec, "", file_start));
    errors.throw_if_any();
    config.source_file = source_name;
    std::ostringstream resolved;  // every key, defaults filled in, as JSON for summary.json
    resolved << toml::json_formatter{root};
    config.resolved_json = resolved.str();
    return config;
}

SceneConfig load_scene_file(const std::filesystem::path& file,
                            const std::vector<std::string>& overrides) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot read the scene file", file.string()));
    std::ostringstream text;
    text << in.rdbuf();
    const std::filesystem::path base = std::filesystem::absolute(file).parent_path();
    return load_scene_text(text.str(), file.string(), base, overrides);
}

std::string scene_reference_markdown() {
    return schema::reference_markdown(
        scene_schema(), "Scene file reference",
        "A bolus scene is a TOML file. Units are SI, except angles, which are in degrees. A key "
        "left out takes its default; an unknown key, a value of the wrong type or out of range is "
        "an error. Any key can be overridden from the command line with `--set key=value`, as in "
        "`--set simulation.end_time=0.5` or `--set wall[1].motion.angle.amplitude=10`. Relative "
        "file paths resolve against the scene file's folder.\n\n"
        "This file is generated from the declarations in `src/bolus/scene/scene_schema.cpp`: "
        "`bolus scene-reference > docs/scene-reference.md` rewrites it.");
}

}  // namespace bolus
