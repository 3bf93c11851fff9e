#include "bolus/render/render_views.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "bolus/core/error.hpp"
#include "bolus/output/vtk_writer.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {
namespace fs = std::filesystem;
namespace {

const Rgb background{238, 241, 245};
const Rgb ink{20, 20, 20};
// Wall colours, one per body in turn: bone, light grey, warm grey, pale blue-grey.
const Rgb wall_palette[] = {{226, 214, 190}, {200, 202, 206}, {214, 200, 186}, {190, 198, 212}};

bool in_slab(const Vec3& p, const Slab& s) {
    return p[s.axis] >= s.min && p[s.axis] <= s.max;
}

bool triangle_in_slab(const RenderMesh& m, const std::array<std::uint32_t, 3>& t, const Slab& s) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::uint32_t v : t) {
        if (v >= m.vertices.size()) return false;
        lo = std::min(lo, m.vertices[v][s.axis]);
        hi = std::max(hi, m.vertices[v][s.axis]);
    }
    return hi >= s.min && lo <= s.max;
}

// How a wall is wound, judged by the volume it encloses about its centroid (for an open
// shell, the cone from the centroid): outward (positive), inward (negative), or flat (zero:
// a plane sheet has no inside, and is drawn from both sides).
enum class Winding { flat, outward, inward };

Winding winding(const RenderMesh& m) {
    if (m.vertices.empty() || m.triangles.empty()) return Winding::flat;
    Vec3 centroid{};
    for (const Vec3& v : m.vertices) centroid += v;
    centroid /= static_cast<double>(m.vertices.size());
    Box box{m.vertices[0], m.vertices[0]};
    for (const Vec3& v : m.vertices) box = {cwise_min(box.min, v), cwise_max(box.max, v)};
    double volume6 = 0;
    for (const auto& t : m.triangles) {
        if (t[0] >= m.vertices.size() || t[1] >= m.vertices.size() || t[2] >= m.vertices.size())
            continue;
        volume6 += dot(m.vertices[t[0]] - centroid,
                       cross(m.vertices[t[1]] - centroid, m.vertices[t[2]] - centroid));
    }
    const double diagonal = box_diagonal(box);
    if (std::abs(volume6) <= 1e-6 * diagonal * diagonal * diagonal) return Winding::flat;
    return volume6 > 0 ? Winding::outward : Winding::inward;
}

// A "nice" length (1, 2 or 5 x 10^k m) near `target` m, and its label.
std::pair<double, std::string> scale_bar_length(double target) {
    const double decade = std::pow(10.0, std::floor(std::log10(target)));
    double length = decade;
    for (double f : {2.0, 5.0, 10.0})
        if (f * decade <= target) length = f * decade;
    const std::string label = length >= 0.1    ? fmt::format("{:g} m", length)
                              : length >= 1e-3 ? fmt::format("{:g} mm", length * 1e3)
                                               : fmt::format("{:g} um", length * 1e6);
    return {length, label};
}

std::string join(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

}  // namespace

Box render_bounds(const RenderInput& input, const std::optional<Slab>& cut) {
    bool any = false;
    Box box{};
    auto add = [&](const Vec3& p) {
        if (!is_finite(p)) return;
        box = any ? Box{cwise_min(box.min, p), cwise_max(box.max, p)} : Box{p, p};
        any = true;
    };
    for (const Vec3& p : input.positions)
        if (!cut || in_slab(p, *cut)) add(p);
    for (const auto& m : input.meshes)
        for (const auto& t : m.triangles)
            if (!cut || triangle_in_slab(m, t, *cut))
                for (std::uint32_t v : t)
                    if (v < m.vertices.size()) add(m.vertices[v]);
    return box;
}

ValueRange finite_range(std::span<const double> values) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double v : values)
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    if (lo > hi) return {0, 1};
    return {lo, hi};
}

Image render_view(const RenderInput& input, const RenderOptions& options, View view) {
    Image image(options.width, options.height, background);
    const int scale = std::max(1, static_cast<int>(std::lround(options.height / 400.0)));
    const int line = text_height(scale);
    const bool coloured = !input.values.empty();
    const ValueRange range = options.range ? *options.range : finite_range(input.values);

    // Layout: title line on top, caption at the bottom, colour bar at the right.
    const int pad = 6 * scale;
    const int title_h = line + 2 * pad;
    const int caption_h = line + pad;
    int bar_area = 0;
    if (coloured) {
        int label_w = 0;
        const double mid = 0.5 * (range.low + range.high);
        for (double v : {range.low, mid, range.high})
            label_w = std::max(label_w, text_width(format_tick(v), scale));
        const int name_w = text_width(input.field, scale);
        bar_area = std::max(16 * scale + 6 * scale + label_w, name_w) + 3 * pad;
    }
    const PixelRect viewport{pad, title_h, std::max(pad + 1, options.width - bar_area - pad),
                             std::max(title_h + 1, options.height - caption_h - pad)};

    const Box box = options.framing ? *options.framing : render_bounds(input, options.cut);
    const Camera camera = fit_camera(view, box, viewport);

    // Walls.
    for (std::size_t m = 0; m < input.meshes.size(); ++m) {
        const RenderMesh& mesh = input.meshes[m];
        std::vector<std::array<std::uint32_t, 3>> triangles;
        triangles.reserve(mesh.triangles.size());
        for (const auto& t : mesh.triangles)
            if (!options.cut || triangle_in_slab(mesh, t, *options.cut)) triangles.push_back(t);
        const Winding w = winding(mesh);
        if (w == Winding::inward)
            for (auto& t : triangles) std::swap(t[1], t[2]);
        draw_mesh(image, camera, mesh.vertices, triangles,
                  wall_palette[m % std::size(wall_palette)],
                  w == Winding::flat ? Culling::none : Culling::front_faces);
    }
    if (!options.walls_hide_particles) image.clear_depth();

    // Particles.
    std::vector<Vec3> positions;
    std::vector<double> values;
    if (options.cut) {
        for (std::size_t i = 0; i < input.positions.size(); ++i)
            if (in_slab(input.positions[i], *options.cut)) {
                positions.push_back(input.positions[i]);
                if (coloured) values.push_back(input.values[i]);
            }
    }
    const std::span<const Vec3> shown_positions =
        options.cut ? std::span<const Vec3>(positions) : std::span<const Vec3>(input.positions);
    const std::span<const double> shown_values =
        options.cut ? std::span<const double>(values) : std::span<const double>(input.values);
    draw_particles(image, camera, shown_positions, shown_values, input.particle_radius,
                   options.colour_map, range);

    // Overlays.
    std::string title = input.title;
    if (options.cut)
        title += fmt::format("  (cut {:.4g} <= {} <= {:.4g})", options.cut->min,
                             "xyz"[options.cut->axis], options.cut->max);
    draw_text(image, pad, pad, title, ink, scale);
    draw_text(image, pad, options.height - caption_h, view_caption(view), ink, scale);
    // The scale bar: under the colour bar, or at the bottom right of the viewport without one.
    const int scale_h = line + 6 * scale;
    int scale_right = viewport.x1 - pad, scale_y = viewport.y1 - pad;
    double scale_target_px = 0.2 * viewport.width();
    if (coloured) {
        const int bar_w = 16 * scale;
        const int x0 = options.width - bar_area + pad;
        const int y0 = title_h + line + 2 * pad;
        const int y1 = std::max(y0 + 2, options.height - caption_h - 3 * pad - scale_h);
        draw_colour_bar(image, {x0, y0, x0 + bar_w, y1}, options.colour_map, range, input.field,
                        scale);
        scale_right = options.width - pad;
        scale_y = options.height - caption_h - pad;
        scale_target_px = std::min(scale_target_px, bar_area - 2.0 * pad);
    }
    const auto [length, label] = scale_bar_length(scale_target_px / camera.pixels_per_metre);
    const int bar_px = static_cast<int>(std::lround(length * camera.pixels_per_metre));
    const int sx0 = scale_right - bar_px;
    image.fill_rect(sx0, scale_y - scale, scale_right, scale_y + scale, ink);
    image.fill_rect(sx0, scale_y - 3 * scale, sx0 + scale, scale_y + scale, ink);
    image.fill_rect(scale_right - scale, scale_y - 3 * scale, scale_right, scale_y + scale, ink);
    draw_text(image, sx0 + bar_px / 2 - text_width(label, scale) / 2, scale_y - 4 * scale - line,
              label, ink, scale);
    return image;
}

std::vector<fs::path> render_views(const RenderInput& input, const RenderOptions& options,
                                   const fs::path& out_dir, const std::string& stem) {
    std::vector<fs::path> written;
    for (View view : options.views) {
        const fs::path path = out_dir / fmt::format("{}_{}.png", stem, view_name(view));
        save_png(path, render_view(input, options, view));
        written.push_back(path);
    }
    return written;
}

// ---------------------------------------------------------------------------------------------
// Fields

namespace {

constexpr std::array<std::string_view, 3> vector_components = {"x", "y", "z"};
constexpr std::array<std::string_view, 9> tensor_components = {"xx", "xy", "xz", "yx", "yy",
                                                               "yz", "zx", "zy", "zz"};

const VtkArray* named(const std::vector<VtkArray>& arrays, std::string_view name) {
    for (const auto& a : arrays)
        if (a.name == name) return &a;
    return nullptr;
}

std::vector<double> magnitude(const VtkArray& a) {
    const std::size_t n = a.tuples(), c = static_cast<std::size_t>(a.components);
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0;
        for (std::size_t k = 0; k < c; ++k) s += a.values[i * c + k] * a.values[i * c + k];
        out[i] = std::sqrt(s);
    }
    return out;
}

std::vector<double> component(const VtkArray& a, std::size_t k) {
    const std::size_t n = a.tuples(), c = static_cast<std::size_t>(a.components);
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = a.values[i * c + k];
    return out;
}

}  // namespace

std::vector<std::string> available_fields(const std::vector<VtkArray>& arrays) {
    std::set<std::string> names;
    for (const auto& a : arrays) {
        names.insert(a.name);
        if (a.name == "velocity" && a.components == 3) names.insert("speed");
    }
    return {names.begin(), names.end()};
}

std::vector<double> field_values(const std::vector<VtkArray>& arrays, const std::string& field,
                                 const std::string& where, std::string* resolved) {
    std::string name = field;
    if (name.empty()) name = named(arrays, "von_mises") ? "von_mises" : "speed";
    if (resolved) *resolved = name;

    if (name == "speed" && !named(arrays, "speed")) {
        if (const VtkArray* v = named(arrays, "velocity"); v && v->components == 3)
            return magnitude(*v);
    }
    if (const VtkArray* a = named(arrays, name))
        return a->components == 1 ? a->values : magnitude(*a);
    // NAME.component
    if (const std::size_t dot_at = name.rfind('.'); dot_at != std::string::npos) {
        const std::string base = name.substr(0, dot_at), suffix = name.substr(dot_at + 1);
        if (const VtkArray* a = named(arrays, base)) {
            if (a->components == 3)
                for (std::size_t k = 0; k < 3; ++k)
                    if (suffix == vector_components[k]) return component(*a, k);
            if (a->components == 9)
                for (std::size_t k = 0; k < 9; ++k)
                    if (suffix == tensor_components[k]) return component(*a, k);
            throw InputError(fmt::format(
                "{}: field '{}' has no component '{}' (it has {} components; use .x .y .z for a "
                "vector, .xx .. .zz for a tensor)",
                where, base, suffix, a->components));
        }
    }
    throw InputError(
        fmt::format("{}: no field '{}' (available: {}; NAME.x/.y/.z picks a vector's component)",
                    where, name, join(available_fields(arrays))));
}

// ---------------------------------------------------------------------------------------------
// Sources

namespace {

double median_spacing(const VtuFrame& frame) {
    const VtkArray* mass = frame.find("mass");
    const VtkArray* density = frame.find("density");
    std::vector<double> spacing;
    if (mass && density && mass->components == 1 && density->components == 1)
        for (std::size_t i = 0; i < mass->values.size(); ++i)
            if (density->values[i] > 0 && mass->values[i] > 0)
                spacing.push_back(std::cbrt(mass->values[i] / density->values[i]));
    if (!spacing.empty()) {
        std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
        return spacing[spacing.size() / 2];
    }
    // No mass or density: the spacing of the particles filling their bounding box.
    RenderInput points;
    points.positions = frame.points;
    const Vec3 size = box_size(render_bounds(points));
    const double volume = std::max(size.x, 1e-9) * std::max(size.y, 1e-9) * std::max(size.z, 1e-9);
    return frame.points.empty() ? 1e-3
                                : std::cbrt(volume / static_cast<double>(frame.points.size()));
}

// The scene's name as run.json records it ("builtin:NAME" or a file path), else the folder's.
std::string run_scene_name(const fs::path& run_dir) {
    std::ifstream in(run_dir / "run.json");
    if (in) {
        try {
            const auto run = nlohmann::json::parse(in);
            std::string name = run.value("scene_name", std::string());
            if (name.rfind("builtin:", 0) == 0) return name.substr(8);
            if (!name.empty()) return fs::path(name).stem().string();
        } catch (const std::exception&) {
        }
    }
    const fs::path dir = fs::absolute(run_dir).lexically_normal();
    return (dir.has_filename() ? dir.filename() : dir.parent_path().filename()).string();
}

std::string title_of(const std::string& scene, double time) {
    return fmt::format("{}   t = {:.4g} s", scene, time);
}

}  // namespace

RenderInput load_run_frame(const fs::path& run_dir, std::optional<double> time,
                           const std::string& field) {
    if (!fs::exists(run_dir / "run.pvd"))
        throw InputError(fmt::format("{}: not a run folder (no run.pvd)", run_dir.string()));
    const PvdCollection pvd = PvdCollection::load(run_dir / "run.pvd");
    std::vector<double> times;
    for (const auto& e : pvd.entries()) times.push_back(e.time);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    if (times.empty())
        throw InputError(fmt::format("{}: the collection has no frames", pvd.path().string()));
    double chosen = times.back();
    if (time) {
        for (double t : times)
            if (std::abs(t - *time) < std::abs(chosen - *time)) chosen = t;
    }
    const int frame_index =
        static_cast<int>(std::find(times.begin(), times.end(), chosen) - times.begin());

    RenderInput input;
    input.time = chosen;
    input.frame = frame_index;
    input.title = title_of(run_scene_name(run_dir), chosen);
    bool have_particles = false;
    for (const auto& e : pvd.entries()) {
        if (e.time != chosen) continue;
        const fs::path file = run_dir / e.file;
        if (file.extension() == ".vtu") {
            if (have_particles) continue;  // one particle set per time
            const VtuFrame frame = read_vtu(file);
            input.positions = frame.points;
            input.values = field_values(frame.point_data, field, file.string(), &input.field);
            input.particle_radius = 0.5 * median_spacing(frame);
            have_particles = true;
        } else if (file.extension() == ".vtp") {
            VtpSurface surface = read_vtp(file);
            input.meshes.push_back(
                {e.name, std::move(surface.points), std::move(surface.triangles)});
        }
    }
    if (!have_particles)
        throw InputError(
            fmt::format("{}: no particle frame (.vtu) at t = {}", pvd.path().string(), chosen));
    return input;
}

RenderInput scene_render_input(const Simulation& sim, const std::string& field) {
    const ParticleStore& store = sim.particles();
    const std::size_t n = store.size();
    std::vector<VtkArray> arrays;
    for (std::size_t f = 0; f < store.fields().size(); ++f) {
        const auto& column = store.fields()[f];
        if (!column.info.output || f == sim.fields().position.index) continue;
        VtkArray a;
        a.name = column.info.name;
        std::visit(
            [&](const auto& data) {
                using T = typename std::decay_t<decltype(data)>::value_type;
                if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::int32_t>) {
                    a.type = std::is_same_v<T, double> ? "Float64" : "Int32";
                    a.values.assign(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(n));
                } else if constexpr (std::is_same_v<T, Vec3>) {
                    a.type = "Float64";
                    a.components = 3;
                    for (std::size_t i = 0; i < n; ++i)
                        a.values.insert(a.values.end(), {data[i].x, data[i].y, data[i].z});
                } else {
                    a.type = "Float64";
                    a.components = 9;
                    for (std::size_t i = 0; i < n; ++i)
                        for (int r = 0; r < 3; ++r)
                            for (int c = 0; c < 3; ++c) a.values.push_back(data[i](r, c));
                }
            },
            column.data);
        arrays.push_back(std::move(a));
    }

    RenderInput input;
    input.time = sim.time();
    input.title = title_of(sim.scene().name, sim.time());
    const auto positions = store[sim.fields().position];
    input.positions.assign(positions.begin(), positions.end());
    input.values = field_values(arrays, field, "scene " + sim.scene().name, &input.field);
    input.particle_radius = 0.5 * sim.scene().spacing;
    for (const auto& w : sim.walls().bodies())
        input.meshes.push_back({w.name, w.vertices, w.rest_mesh.triangles});
    return input;
}

}  // namespace bolus
