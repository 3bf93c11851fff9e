#include "bolus/anatomy/mouth_scene.hpp"

#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "bolus/anatomy/food_placement.hpp"
#include "bolus/anatomy/foods.hpp"
#include "bolus/anatomy/mouth.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/mat3.hpp"
#include "bolus/geometry/mesh_io.hpp"
#include "bolus/motion/mouth_motions.hpp"
#include "bolus/motion/profile.hpp"
#include "bolus/motion/rigid_motion.hpp"

namespace bolus {
namespace {

constexpr double deg = std::numbers::pi / 180;

Mat3 rotation_xyz(const Vec3& degrees) {
    return rotation_about_axis({0, 0, 1}, degrees.z * deg) *
           rotation_about_axis({0, 1, 0}, degrees.y * deg) *
           rotation_about_axis({1, 0, 0}, degrees.x * deg);
}

void rotate(TriangleMesh& mesh, const Vec3& degrees) {
    if (degrees == Vec3{0, 0, 0}) return;
    const Mat3 r = rotation_xyz(degrees);
    for (Vec3& v : mesh.vertices) v = r * v;
}

// Runs `f`, turning its InputError into one that names the scene file and the key.
template <class F>
auto with_context(const SceneConfig& scene, const std::string& key, F&& f) {
    try {
        return f();
    } catch (const InputError& e) {
        throw InputError(fmt::format("{}: {}: {}", scene.source_file, key, e.what()));
    }
}

// Every food region of the scene, with the key that names it in messages.
template <class F>
void for_each_food(SceneConfig& scene, F&& f) {
    for (std::size_t k = 0; k < scene.solids.size(); ++k) {
        SolidConfig& solid = scene.solids[k];
        if (solid.region.kind == ShapeConfig::Kind::food)
            f(solid.region, fmt::format("solid[{}].region", k));
        for (std::size_t i = 0; i < solid.inclusions.size(); ++i)
            if (solid.inclusions[i].region.kind == ShapeConfig::Kind::food)
                f(solid.inclusions[i].region, fmt::format("solid[{}].inclusion[{}].region", k, i));
    }
}

// Adds a rigid motion's velocity field at time t to a body's initial one: with the body's
// v0 + w1 x (x - c1) and the motion's v2 + w2 x (x - c2), the sum is
// (v0 + v2 + w2 x (c1 - c2)) + (w1 + w2) x (x - c1).
void add_rigid_velocity(SolidConfig& solid, const RigidMotion& motion, double t) {
    const Vec3 w2 = motion.angular_velocity(t);
    const Vec3 c1 = solid.rotation_center;
    solid.initial_velocity += motion.velocity_of(c1, t);  // v2 + w2 x (c1 - c2)
    solid.angular_velocity += w2;
}

// The food's mesh in its own frame, turned; meshed at half the particle spacing (finer than
// the fill can resolve) unless the food is small enough for the default to be coarser.
TriangleMesh food_mesh(const ShapeConfig& region, double spacing) {
    FoodSpec spec;
    spec.shape = parse_food(region.food);
    spec.volume = region.food_volume;
    const double volume = spec.volume > 0 ? spec.volume : paper_volume(spec.shape);
    spec.mesh_cell = std::min(0.5 * spacing, std::cbrt(volume) / 12);
    TriangleMesh mesh = make_food(spec);
    rotate(mesh, region.food_rotate_deg);
    return mesh;
}

// The sign s for which a rotation by s * theta about `axis` through `pivot` lowers `point`.
double opening_sign(const Vec3& pivot, const Vec3& axis, const Vec3& point) {
    const Vec3 turned = rotation_about_axis(normalized(axis), 0.01) * (point - pivot) + pivot;
    return turned.z < point.z ? 1.0 : -1.0;
}

ProfileConfig keyed(const std::string& file, const std::string& column, double scale) {
    ProfileConfig p;
    p.kind = ProfileConfig::Kind::keyframes;
    p.csv_file = file;
    p.csv_column = column;
    p.csv_scale = scale;
    load_keyframes(p, file, column);
    for (double& v : p.key_values) v *= scale;
    return p;
}

// The mouth is the same for every scene with the same parameters (a sweep's variants, a test
// suite's scenes): the last one built is kept (building takes a second or two).
const Mouth& cached_mouth(const MouthParameters& params,
                          const std::vector<std::string>& overrides) {
    static std::mutex lock;
    static std::string key;
    static std::unique_ptr<Mouth> mouth;
    const std::string wanted = fmt::format("{}|{}", fmt::join(overrides, ";"), params.gape_deg);
    std::lock_guard<std::mutex> guard(lock);
    if (!mouth || key != wanted) {
        mouth = std::make_unique<Mouth>(build_mouth(params));
        key = wanted;
    }
    return *mouth;
}

}  // namespace

SceneConfig expand_mouth(SceneConfig scene) {
    const MouthConfig& mc = scene.mouth;
    if (!mc.enabled) {
        for_each_food(scene, [&](ShapeConfig& region, const std::string& key) {
            if (region.food_site != "none")
                throw InputError(fmt::format(
                    "{}: {}.site: \"{}\" needs a mouth; add a [mouth] table or use site = "
                    "\"none\" (placed at `offset`)",
                    scene.source_file, key, region.food_site));
            TriangleMesh mesh =
                with_context(scene, key, [&] { return food_mesh(region, scene.spacing); });
            transform(mesh, 1.0, region.food_offset);
            region.generated_mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
        });
        return scene;
    }

    MouthParameters params;
    for (const std::string& o : mc.parameters)
        with_context(scene, "mouth.parameters", [&] {
            set_mouth_parameter(params, o);
            return 0;
        });
    params.gape_deg = mc.gape_deg;
    const Mouth& mouth = with_context(
        scene, "mouth", [&]() -> const Mouth& { return cached_mouth(params, mc.parameters); });

    const Vec3 hinge_point = mc.hinge_point ? *mc.hinge_point : mouth.hinge_axis_point();
    const Vec3 hinge_axis = mc.hinge_axis ? normalized(*mc.hinge_axis) : mouth.hinge_axis();
    const double sign =
        opening_sign(hinge_point, hinge_axis, mouth.tooth("41").incisal_or_cusp_tip);

    // The jaw's motion, and its pose at t = 0 (where the food is placed).
    MotionConfig jaw;
    switch (mc.jaw) {
        case MouthConfig::Jaw::still:
            jaw.pivot = hinge_point;
            jaw.axis = hinge_axis;
            jaw.angle.value = sign * mc.gape_deg * deg;
            break;
        case MouthConfig::Jaw::bite:
            jaw = bite_motion(hinge_point, hinge_axis, sign, mc.gape_deg * deg, mc.bite_duration);
            break;
        case MouthConfig::Jaw::chew:
            jaw = chewing_motion(ChewingCycle{mc.chew_vertical, mc.chew_anteroposterior,
                                              mc.chew_mediolateral, mc.chew_period,
                                              mc.chew_stop_gap});
            jaw.pivot = hinge_point;
            jaw.axis = hinge_axis;
            break;
        case MouthConfig::Jaw::keyframes:
            jaw.pivot = hinge_point;
            jaw.axis = hinge_axis;
            with_context(scene, "mouth.jaw_file", [&] {
                jaw.angle = keyed(mc.jaw_file, "opening_deg", sign * deg);
                jaw.translation[0] = keyed(mc.jaw_file, "x_mm", 1e-3);
                jaw.translation[1] = keyed(mc.jaw_file, "y_mm", 1e-3);
                jaw.translation[2] = keyed(mc.jaw_file, "z_mm", 1e-3);
                return 0;
            });
            break;
    }
    const RigidMotion jaw_motion(jaw);
    const Pose jaw_at_start = jaw_motion.pose(0);
    const double opening_at_start = Profile(jaw.angle).value(0) / (sign * deg);

    // The work of the lower teeth is taken at the tooth the (first) food sits on.
    std::string work_tooth = "41";
    bool work_site_found = false;
    for_each_food(scene, [&](ShapeConfig& region, const std::string&) {
        if (work_site_found || region.food_site == "none") return;
        work_site_found = true;
        if (region.food_site == "right-first-molars") work_tooth = "46";
    });
    const Tooth& work_node = mouth.tooth(work_tooth);
    const Vec3 work_point =
        work_tooth == "46" ? work_node.occlusal_centre : work_node.incisal_or_cusp_tip;

    for (const std::string& name : mc.parts) {
        const Part part = with_context(scene, "mouth.parts", [&] { return parse_part(name); });
        TriangleMesh mesh;
        bool replaced = false;
        for (const MouthPartMesh& r : mc.replacements)
            if (r.part == name) {
                mesh = with_context(scene, "mouth.part",
                                    [&] { return load_mesh(r.mesh_file, r.mesh_scale); });
                rotate(mesh, r.rotate_deg);
                transform(mesh, 1.0, r.translate);
                replaced = true;
            }
        if (!replaced) mesh = merged(mouth, part);
        mesh.name = part_name(part);

        WallConfig w;
        w.name = part_name(part);
        w.source = WallConfig::Source::generated;
        w.torque_point = hinge_point;
        const bool on_jaw = moves_with_jaw(part);
        if (part == Part::tongue && mc.tongue == MouthConfig::Tongue::stir) {
            w.skin.joints.assign(mouth.tongue_joints.begin(), mouth.tongue_joints.end());
            // The tip: the tongue's most anterior point.
            Vec3 tip = mouth.tongue_joints.back();
            for (const Vec3& v : mesh.vertices)
                if (v.y > tip.y) tip = v;
            w.skin.tip = tip;
            w.skin.angles = tongue_stir_angles(mc.tongue_start, mc.tongue_duration);
        }
        if (part == Part::lower_teeth) w.work_point = work_point;
        if (on_jaw) {
            if (jaw.moving()) {
                w.motion = jaw;
            } else {
                // A still jaw: the part is built where the jaw holds it (no motion to apply).
                for (Vec3& v : mesh.vertices) v = jaw_at_start.apply(v);
                for (Vec3& j : w.skin.joints) j = jaw_at_start.apply(j);
                w.skin.tip = jaw_at_start.apply(w.skin.tip);
            }
        }
        w.generated_mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
        scene.walls.push_back(std::move(w));
    }

    for_each_food(scene, [&](ShapeConfig& region, const std::string& key) {
        TriangleMesh mesh =
            with_context(scene, key, [&] { return food_mesh(region, scene.spacing); });
        Vec3 at = region.food_offset;
        if (region.food_site != "none") {
            const double clearance =
                region.food_clearance >= 0 ? region.food_clearance : scene.spacing;
            at = with_context(scene, key + ".site", [&] {
                // Placed against the jaw opened by its angle at t = 0; a translation of the jaw
                // at t = 0 (chewing starts open) carries the food resting on the lower teeth.
                return place_food(mesh, mouth, parse_food_site(region.food_site), opening_at_start,
                                  region.food_offset, clearance) +
                       jaw_at_start.translation;
            });
        }
        transform(mesh, 1.0, at);
        region.generated_mesh = std::make_shared<const TriangleMesh>(std::move(mesh));
    });
    if (mc.food_moves_with_jaw)
        for (SolidConfig& solid : scene.solids)
            if (solid.region.kind == ShapeConfig::Kind::food && solid.region.food_site != "none")
                add_rigid_velocity(solid, jaw_motion, 0);
    return scene;
}

}  // namespace bolus
