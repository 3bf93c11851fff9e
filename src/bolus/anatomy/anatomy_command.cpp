#include "bolus/anatomy/anatomy_command.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/geometry/mesh_io.hpp"

namespace bolus {
namespace {

nlohmann::json to_json(const Vec3& v) {
    return nlohmann::json::array({v.x, v.y, v.z});
}

void save_both(const std::filesystem::path& stem, const TriangleMesh& mesh) {
    save_stl(stem.string() + ".stl", mesh);
    save_obj(stem.string() + ".obj", mesh);
}

constexpr double to_mm = 1e3;

}  // namespace

std::string anatomy_table(const Mouth& m) {
    std::string out;
    const auto line = [&out](const std::string& s) { out += s + "\n"; };
    const auto width = [&m](const char* a, const char* b, bool tip) {
        const Tooth &ta = m.tooth(a), &tb = m.tooth(b);
        return tip ? std::abs(ta.incisal_or_cusp_tip.x - tb.incisal_or_cusp_tip.x)
                   : std::abs(ta.occlusal_centre.x - tb.occlusal_centre.x);
    };
    line(
        "Procedural mouth (closed position; mm; x right, y anterior, z up; origin upper incisal "
        "point)");
    line(
        fmt::format("  upper arch: canine width (13-23 cusp tips) {:.2f}, molar width (16-26 "
                    "central fossae) {:.2f}, depth to the 16-26 line {:.2f}",
                    width("13", "23", true) * to_mm, width("16", "26", false) * to_mm,
                    -m.tooth("16").occlusal_centre.y * to_mm));
    line(
        fmt::format("  lower arch: canine width (33-43 cusp tips) {:.2f}, molar width (36-46 "
                    "central fossae) {:.2f}, depth to the 36-46 line {:.2f}",
                    width("33", "43", true) * to_mm, width("36", "46", false) * to_mm,
                    -m.tooth("46").occlusal_centre.y * to_mm));
    line(
        fmt::format("  condyles ({:.1f}, {:.1f}, {:.1f}) and ({:.1f}, {:.1f}, {:.1f}); Bonwill "
                    "side {:.1f}, Balkwill angle {:.1f} deg",
                    m.condyle_right.x * to_mm, m.condyle_right.y * to_mm, m.condyle_right.z * to_mm,
                    m.condyle_left.x * to_mm, m.condyle_left.y * to_mm, m.condyle_left.z * to_mm,
                    m.params.bonwill_side * to_mm, m.params.balkwill_angle_deg));
    const Vec3 lower_incisal = m.lower_incisal_point;
    const Vec3 opened = jaw_pose(m, m.params.gape_deg).apply(lower_incisal);
    line(fmt::format("  gape {:.1f} deg: lower incisal point moves {:.2f} (to y {:.2f}, z {:.2f})",
                     m.params.gape_deg, norm(opened - lower_incisal) * to_mm, opened.y * to_mm,
                     opened.z * to_mm));
    line(
        "  tooth   md     bl     crown  centre (x, y, z)            tip (x, y, z)        "
        "triangles");
    std::size_t tooth_triangles = 0;
    for (const Tooth& t : m.teeth) {
        const int type = t.name[1] - '1';
        const CrownSize& c = (t.upper ? m.params.upper_crowns
                                      : m.params.lower_crowns)[static_cast<std::size_t>(type)];
        line(fmt::format(
            "  {:<5} {:6.2f} {:6.2f} {:6.2f}  ({:6.2f}, {:6.2f}, {:6.2f})  ({:6.2f}, "
            "{:6.2f}, {:6.2f})  {}",
            t.name, c.mesiodistal * to_mm, c.buccolingual * to_mm, c.height * to_mm,
            t.occlusal_centre.x * to_mm, t.occlusal_centre.y * to_mm, t.occlusal_centre.z * to_mm,
            t.incisal_or_cusp_tip.x * to_mm, t.incisal_or_cusp_tip.y * to_mm,
            t.incisal_or_cusp_tip.z * to_mm, t.mesh.triangles.size()));
        tooth_triangles += t.mesh.triangles.size();
    }
    std::size_t total = tooth_triangles;
    line("  part         triangles  size x, y, z");
    for (Part p : kAllParts) {
        const TriangleMesh mesh = merged(m, p);
        const Vec3 size = box_size(bounding_box(mesh));
        line(fmt::format("  {:<12} {:9}  {:.1f}, {:.1f}, {:.1f}{}", part_name(p),
                         mesh.triangles.size(), size.x * to_mm, size.y * to_mm, size.z * to_mm,
                         moves_with_jaw(p) ? "  (moves with the jaw)" : ""));
        if (p != Part::upper_teeth && p != Part::lower_teeth) total += mesh.triangles.size();
    }
    line(fmt::format("  total triangles {}", total));
    return out;
}

void write_anatomy(const Mouth& mouth, const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir / "teeth", ec);
    if (ec)
        throw InputError(fmt::format("cannot create folder {}: {}", dir.string(), ec.message()));
    nlohmann::json j;
    j["frame"] =
        "metres; +x subject's right, +y anterior, +z superior; origin upper incisal point; "
        "closed position; occlusal plane z = 0";
    nlohmann::json params = nlohmann::json::object();
    for (const ParameterValue& v : parameter_values(mouth.params))
        params[v.name] = {{"value", v.value}, {"unit", v.unit}};
    j["parameters"] = params;
    nlohmann::json teeth = nlohmann::json::array();
    for (const Tooth& t : mouth.teeth) {
        save_both(dir / "teeth" / ("tooth_" + t.name), t.mesh);
        teeth.push_back({{"name", t.name},
                         {"upper", t.upper},
                         {"occlusal_centre", to_json(t.occlusal_centre)},
                         {"incisal_or_cusp_tip", to_json(t.incisal_or_cusp_tip)},
                         {"mesiodistal_axis", to_json(t.mesiodistal_axis)},
                         {"triangles", t.mesh.triangles.size()},
                         {"file", "teeth/tooth_" + t.name + ".stl"}});
    }
    j["teeth"] = teeth;
    nlohmann::json parts = nlohmann::json::object();
    for (Part p : kAllParts) {
        const TriangleMesh mesh = merged(mouth, p);
        save_both(dir / part_name(p), mesh);
        parts[part_name(p)] = {{"file", part_name(p) + ".stl"},
                               {"triangles", mesh.triangles.size()},
                               {"moves_with_jaw", moves_with_jaw(p)}};
    }
    save_both(dir / "cheek_right", mouth.cheek_right);
    save_both(dir / "cheek_left", mouth.cheek_left);
    j["parts"] = parts;
    j["condyle_right"] = to_json(mouth.condyle_right);
    j["condyle_left"] = to_json(mouth.condyle_left);
    j["hinge_axis_point"] = to_json(mouth.hinge_axis_point());
    j["hinge_axis"] = to_json(mouth.hinge_axis());
    j["jaw_opening"] = "positive degrees about hinge_axis lower the incisors (jaw_pose)";
    nlohmann::json joints = nlohmann::json::array();
    for (const Vec3& v : mouth.tongue_joints) joints.push_back(to_json(v));
    j["tongue_joints"] = joints;
    write_file_atomically(dir / "anatomy.json", j.dump(2) + "\n");
    write_file_atomically(dir / "dimensions.txt", anatomy_table(mouth));
}

void run_anatomy_command(const std::filesystem::path& dir,
                         const std::vector<std::string>& overrides, bool quiet) {
    MouthParameters params;
    for (const std::string& o : overrides) set_mouth_parameter(params, o);
    const auto start = std::chrono::steady_clock::now();
    const Mouth mouth = build_mouth(params);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_anatomy(mouth, dir);
    if (!quiet)
        fmt::print("{}  built in {:.2f} s -> {}\n", anatomy_table(mouth), seconds, dir.string());
}

}  // namespace bolus
