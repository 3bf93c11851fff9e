#include "bolus/render/render_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cstdio>

#include "bolus/core/error.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/runner.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t at = text.find(separator); at != std::string::npos;
         at = text.find(separator, start)) {
        parts.push_back(text.substr(start, at - start));
        start = at + 1;
    }
    parts.push_back(text.substr(start));
    return parts;
}

template <class Number>
Number parse_number(const std::string& text, const std::string& what) {
    Number value{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size())
        throw InputError(fmt::format("{}: '{}' is not a number", what, text));
    return value;
}

std::vector<double> parse_numbers(const std::string& text, std::size_t count,
                                  const std::string& what, const std::string& form) {
    const auto parts = split(text, ',');
    if (parts.size() != count)
        throw InputError(fmt::format("{} '{}': expected {}", what, text, form));
    std::vector<double> values;
    for (const auto& p : parts) values.push_back(parse_number<double>(p, what));
    return values;
}

}  // namespace

RenderOptions parse_render_options(const RenderCommandArgs& args) {
    RenderOptions options;
    options.views.clear();
    for (const auto& name : split(args.views, ',')) {
        const View view = parse_view(name);
        if (std::find(options.views.begin(), options.views.end(), view) == options.views.end())
            options.views.push_back(view);
    }

    const auto size = split(args.size, 'x');
    if (size.size() != 2)
        throw InputError(
            fmt::format("--size '{}': expected WIDTHxHEIGHT, e.g. 800x600", args.size));
    options.width = parse_number<int>(size[0], "--size");
    options.height = parse_number<int>(size[1], "--size");
    if (options.width < 64 || options.height < 64 || options.width > 16384 ||
        options.height > 16384)
        throw InputError(fmt::format("--size {}: each side must be 64 to 16384 pixels", args.size));

    options.colour_map = parse_colour_map(args.map);

    if (!args.range.empty()) {
        const auto r = parse_numbers(args.range, 2, "--range", "MIN,MAX");
        if (!(r[0] < r[1]))
            throw InputError(fmt::format("--range {}: MIN must be below MAX", args.range));
        options.range = ValueRange{r[0], r[1]};
    }
    if (!args.box.empty()) {
        const auto b = parse_numbers(args.box, 6, "--box", "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (m)");
        const Box box{{b[0], b[1], b[2]}, {b[3], b[4], b[5]}};
        if (!(box.min.x <= box.max.x && box.min.y <= box.max.y && box.min.z <= box.max.z))
            throw InputError(
                fmt::format("--box {}: each minimum must not exceed its maximum", args.box));
        options.framing = box;
    }
    if (!args.cut.empty()) {
        const std::size_t eq = args.cut.find('=');
        const std::string axis = eq == std::string::npos ? "" : args.cut.substr(0, eq);
        if (axis != "x" && axis != "y" && axis != "z")
            throw InputError(
                fmt::format("--cut '{}': expected AXIS=MIN,MAX with AXIS x, y or z", args.cut));
        const auto r = parse_numbers(args.cut.substr(eq + 1), 2, "--cut", "AXIS=MIN,MAX");
        if (!(r[0] <= r[1]))
            throw InputError(fmt::format("--cut {}: MIN must not exceed MAX", args.cut));
        options.cut = Slab{axis[0] - 'x', r[0], r[1]};
    }
    options.walls_hide_particles = args.walls_hide_particles;
    return options;
}

int run_render_command(const RenderCommandArgs& args) {
    if (args.target.empty())
        throw InputError(
            "bolus render: give a run folder (with run.pvd) or a scene file or built-in name");
    const RenderOptions options = parse_render_options(args);

    RenderInput input;
    fs::path out_dir = args.out;
    std::string stem;
    const fs::path target(args.target);
    if (fs::is_directory(target) && fs::exists(target / "run.pvd")) {
        if (!args.overrides.empty())
            throw InputError("bolus render: --set applies to a scene, not to a run folder");
        input = load_run_frame(target, args.time, args.field);
        if (out_dir.empty()) out_dir = target / "images";
        stem = fmt::format("frame{:06d}_{}", input.frame, input.field);
    } else {
        if (fs::is_directory(target))
            throw InputError(
                fmt::format("{}: a folder without run.pvd: not a run folder", target.string()));
        if (args.time)
            throw InputError(
                "bolus render: --time needs a run folder; a scene is drawn before its first step");
        const SceneSource source = read_scene_source(args.target, args.overrides);
        Simulation sim(
            load_scene_text(source.text, source.name, source.base_dir, source.overrides));
        sim.update_derived_fields();
        input = scene_render_input(sim, args.field);
        if (out_dir.empty()) out_dir = fs::path("out") / sim.scene().name / "images";
        stem = fmt::format("{}_t0_{}", sim.scene().name, input.field);
    }
    for (const auto& path : render_views(input, options, out_dir, stem))
        fmt::print("{}\n", path.string());
    std::fflush(stdout);
    return 0;
}

}  // namespace bolus
