#include "bolus/report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bolus/analysis/trend.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/core/xml_text.hpp"
#include "bolus/output/vtk_writer.hpp"
#include "bolus/render/render_views.hpp"
#include "bolus/render/vtk_reader.hpp"
#include "bolus/report/plot.hpp"

namespace bolus {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr double no_value = std::numeric_limits<double>::quiet_NaN();  // a "-" cell
constexpr int default_snapshot_count = 4;
const char* const geometry_note =
    "Absolute values depend on the procedural geometry (the mouth, teeth and food shapes are "
    "built by bolus, not the paper's scanned anatomy) and on the resolution: compare shapes, "
    "timings, orderings and ratios with the paper, not absolute numbers.";

// ---- reading ------------------------------------------------------------------------------

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot be read", path.string()));
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// The JSON file, or null when it does not exist. Throws InputError when it does not parse.
json read_json_if_present(const fs::path& path) {
    if (!fs::exists(path)) return nullptr;
    try {
        return json::parse(read_text(path));
    } catch (const json::exception& e) {
        throw InputError(fmt::format("{}: not valid JSON: {}", path.string(), e.what()));
    }
}

std::vector<std::string> split(std::string_view text, char separator) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t at = text.find(separator, start);
        parts.emplace_back(text.substr(start, at == std::string_view::npos ? at : at - start));
        if (at == std::string_view::npos) break;
        start = at + 1;
    }
    return parts;
}

std::string trimmed(std::string_view s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) return {};
    const auto last = s.find_last_not_of(" \t\r");
    return std::string(s.substr(first, last - first + 1));
}

std::optional<double> parse_number(const std::string& s) {
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) return std::nullopt;
    return v;  // ERANGE: a denormal or an overflow, still a number
}

// ---- a run's structure ---------------------------------------------------------------------

// The text before `suffix` of every column that ends with it, in column order.
std::vector<std::string> prefixes(const ProbeData& p, std::string_view suffix) {
    std::vector<std::string> names;
    for (const auto& c : p.columns)
        if (c.size() > suffix.size() && c.ends_with(suffix))
            names.push_back(c.substr(0, c.size() - suffix.size()));
    return names;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
    return std::find(names.begin(), names.end(), name) != names.end();
}

bool all_zero(const std::vector<double>* column) {
    if (!column) return true;
    return std::all_of(column->begin(), column->end(),
                       [](double v) { return !std::isfinite(v) || v == 0; });
}

struct RunData {
    fs::path dir;
    ProbeData probes;
    json summary;  // null when there is none
    std::string scene_name, description;
    std::vector<std::string> walls;        // wall bodies with force columns
    std::vector<std::string> moving;       // the walls whose force is plotted
    std::string primary;                   // the wall of the key measures; "" for none
    std::vector<std::string> stat_groups;  // solid bodies and probe regions
    std::string food;                      // the first solid body (else the first group)
    std::vector<std::string> fluids;
    std::vector<double> frame_times;  // run.pvd's, sorted; empty without frames
};

std::vector<double> force_magnitude(const ProbeData& p, const std::string& wall) {
    std::vector<double> f(p.rows(), 0.0);
    for (const char* c : {"_Fx", "_Fy", "_Fz"})
        if (const auto* col = p.find(wall + c))
            for (std::size_t i = 0; i < f.size(); ++i) f[i] += (*col)[i] * (*col)[i];
    for (double& v : f) v = std::sqrt(v);
    return f;
}

std::vector<double> torque_magnitude(const ProbeData& p, const std::string& wall) {
    std::vector<double> t(p.rows(), 0.0);
    for (const char* c : {"_Tx", "_Ty", "_Tz"})
        if (const auto* col = p.find(wall + c))
            for (std::size_t i = 0; i < t.size(); ++i) t[i] += (*col)[i] * (*col)[i];
    for (double& v : t) v = std::sqrt(v);
    return t;
}

std::vector<double> frame_times_of(const fs::path& dir) {
    if (!fs::exists(dir / "run.pvd")) return {};
    const PvdCollection pvd = PvdCollection::load(dir / "run.pvd");
    std::vector<double> times;
    for (const auto& e : pvd.entries())
        if (fs::path(e.file).extension() == ".vtu") times.push_back(e.time);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    return times;
}

RunData load_run(const fs::path& dir) {
    RunData r;
    r.dir = dir;
    r.probes = read_probe_data(dir / "probes.csv");
    r.summary = read_json_if_present(dir / "summary.json");
    const json run = read_json_if_present(dir / "run.json");
    const ProbeData& p = r.probes;

    r.scene_name = dir.filename().string();
    if (r.summary.is_object() && r.summary.contains("scene")) {
        const json& s = r.summary["scene"];
        if (s.contains("name") && s["name"].is_string()) r.scene_name = s["name"];
        const json* resolved = s.contains("resolved") ? &s["resolved"] : nullptr;
        if (resolved && resolved->is_object() && resolved->contains("scene") &&
            (*resolved)["scene"].contains("description") &&
            (*resolved)["scene"]["description"].is_string())
            r.description = (*resolved)["scene"]["description"];
    } else if (run.is_object() && run.contains("scene_name") && run["scene_name"].is_string()) {
        r.scene_name = run["scene_name"];
    }

    // Walls: summary.json's list where there is one, else every name with a force and a torque
    // or contact column (a clamp has a force only).
    std::map<std::string, bool> moving_flag;
    if (r.summary.is_object() && r.summary.contains("wall_bodies"))
        for (const auto& w : r.summary["wall_bodies"])
            if (w.contains("name") && p.find(w["name"].get<std::string>() + "_Fz"))
                moving_flag[w["name"].get<std::string>()] = w.value("moving", true);
    for (const auto& name : prefixes(p, "_Fz")) {
        const bool is_wall =
            moving_flag.count(name) ||
            (moving_flag.empty() &&
             (p.find(name + "_Tz") || p.find(name + "_contact_area") || p.find(name + "_work")));
        if (is_wall) r.walls.push_back(name);
    }
    if (contains(r.walls, "lower_teeth")) {
        r.moving = {"lower_teeth"};
    } else {
        for (const auto& w : r.walls) {
            const bool moves = moving_flag.count(w)
                                   ? moving_flag[w]
                                   : !(all_zero(p.find(w + "_Fx")) && all_zero(p.find(w + "_Fy")) &&
                                       all_zero(p.find(w + "_Fz")));
            if (moves) r.moving.push_back(w);
        }
    }
    double largest = -1;
    for (const auto& w : r.moving) {
        double peak = 0;
        for (double v : force_magnitude(p, w))
            if (std::isfinite(v)) peak = std::max(peak, v);
        if (peak > largest) largest = peak, r.primary = w;
    }

    r.stat_groups = prefixes(p, "_von_mises_mean");
    std::vector<std::string> solid_bodies;
    if (r.summary.is_object() && r.summary.contains("particle_bodies"))
        for (const auto& b : r.summary["particle_bodies"])
            if (b.is_string()) solid_bodies.push_back(b);
    for (const auto& g : r.stat_groups)
        if (r.food.empty() && contains(solid_bodies, g)) r.food = g;
    if (r.food.empty() && !r.stat_groups.empty()) r.food = r.stat_groups.front();
    r.fluids = prefixes(p, "_speed_mean");
    r.frame_times = frame_times_of(dir);
    return r;
}

// ---- measures -----------------------------------------------------------------------------

std::size_t nearest_row(const std::vector<double>& times, double t) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < times.size(); ++i)
        if (std::abs(times[i] - t) < std::abs(times[best] - t)) best = i;
    return best;
}

double nearest_value(const std::vector<double>& values, double t) {
    double best = values.empty() ? no_value : values.front();
    for (double v : values)
        if (std::abs(v - t) < std::abs(best - t)) best = v;
    return best;
}

struct Peak {
    double value = no_value, time = no_value;
};

// The value of largest magnitude (the first such) and its time.
Peak peak_of(const std::vector<double>& values, const std::vector<double>& time) {
    Peak p;
    for (std::size_t i = 0; i < values.size() && i < time.size(); ++i)
        if (std::isfinite(values[i]) &&
            (std::isnan(p.value) || std::abs(values[i]) > std::abs(p.value)))
            p = {values[i], time[i]};
    return p;
}

double last_finite(const std::vector<double>* column) {
    if (!column) return no_value;
    for (auto it = column->rbegin(); it != column->rend(); ++it)
        if (std::isfinite(*it)) return *it;
    return no_value;
}

double max_finite(const std::vector<double>* column) {
    double m = no_value;
    if (column)
        for (double v : *column)
            if (std::isfinite(v) && (std::isnan(m) || v > m)) m = v;
    return m;
}

struct KeyMeasures {
    std::string wall;
    Peak vertical, magnitude;
    double work_mj = no_value, max_area_mm2 = no_value, end_time = no_value;
    // The first probe row with two or more fragments (the food splits), and the food's mean
    // damage there (the paper reports the mean damage at fracture).
    double split_time = no_value, split_damage_mean = no_value;
};

KeyMeasures key_measures(const RunData& r) {
    KeyMeasures k;
    const ProbeData& p = r.probes;
    const auto& time = *p.find("time");
    k.end_time = last_finite(&time);
    k.wall = r.primary;
    if (!r.primary.empty()) {
        if (const auto* fz = p.find(r.primary + "_Fz")) k.vertical = peak_of(*fz, time);
        k.magnitude = peak_of(force_magnitude(p, r.primary), time);
        k.max_area_mm2 = max_finite(p.find(r.primary + "_contact_area")) * 1e6;
    }
    const std::string work_wall = p.find(r.primary + "_work") ? r.primary : [&] {
        const auto w = prefixes(p, "_work");
        return w.empty() ? std::string() : w.front();
    }();
    if (!work_wall.empty()) k.work_mj = last_finite(p.find(work_wall + "_work")) * 1e3;
    if (const auto* fragments = p.find("fragments"))
        for (std::size_t row = 0; row < fragments->size() && row < time.size(); ++row)
            if ((*fragments)[row] >= 2) {
                k.split_time = time[row];
                if (const auto* d = p.find(r.food + "_damage_mean"))
                    if (row < d->size()) k.split_damage_mean = (*d)[row];
                break;
            }
    return k;
}

struct GroupStats {
    double vm_mean_kpa = no_value, vm_max_kpa = no_value, ps_mean = no_value, ps_max = no_value,
           damage_mean = no_value, damage_max = no_value;
};

GroupStats group_stats(const ProbeData& p, const std::string& group, std::size_t row) {
    auto at = [&](const char* suffix, double factor) {
        const auto* c = p.find(group + suffix);
        return c && row < c->size() ? (*c)[row] * factor : no_value;
    };
    return {at("_von_mises_mean", 1e-3),     at("_von_mises_max", 1e-3),
            at("_plastic_strain_mean", 1.0), at("_plastic_strain_max", 1.0),
            at("_damage_mean", 1.0),         at("_damage_max", 1.0)};
}

double fragments_at(const ProbeData& p, std::size_t row) {
    const auto* c = p.find("fragments");
    return c && row < c->size() ? (*c)[row] : no_value;
}

// A snapshot time: what was asked and what it was taken to.
struct Snapshot {
    double requested = 0;
    double time = 0;      // the frame's (or the probe row's) time
    std::size_t row = 0;  // the probe row nearest `time`
};

std::vector<Snapshot> snapshot_times(const RunData& r, const ReportOptions& options,
                                     bool use_frames) {
    const auto& time = *r.probes.find("time");
    std::vector<double> requested = options.snapshot_times;
    const double last =
        use_frames && !r.frame_times.empty() ? r.frame_times.back() : last_finite(&time);
    if (requested.empty() && std::isfinite(last))
        for (int k = 1; k <= default_snapshot_count; ++k)
            requested.push_back(last * k / default_snapshot_count);
    std::vector<Snapshot> snaps;
    std::set<double> taken;
    for (double t : requested) {
        Snapshot s;
        s.requested = t;
        s.time = use_frames && !r.frame_times.empty() ? nearest_value(r.frame_times, t)
                                                      : time[nearest_row(time, t)];
        s.row = nearest_row(time, s.time);
        if (taken.insert(s.time).second) snaps.push_back(s);
    }
    return snaps;
}

// ---- HTML ---------------------------------------------------------------------------------

std::string number(double v, int digits = 4) {
    if (!std::isfinite(v)) return "&ndash;";
    return fmt::format("{:.{}g}", v, digits);
}

std::string cell(double v, int digits = 4) {
    return "<td>" + number(v, digits) + "</td>";
}

std::string made_at() {
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char text[64];
    std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S %Z", &local);
    return text;
}

const char* const page_style = R"(
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1200px; color: #222;
       padding: 0 1em; }
h1 { margin-bottom: 0.2em; }
p.description { font-size: 1.1em; margin-top: 0; }
p.meta { color: #666; font-size: 0.9em; }
p.note { background: #fff6dc; border-left: 4px solid #e0b030; padding: 0.5em 0.8em; }
table { border-collapse: collapse; margin: 0.5em 0 1.2em; font-size: 0.92em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: right; vertical-align: top; }
th { background: #f0f0f0; }
td.text, th.text { text-align: left; }
tr.failed td { background: #fde8e8; }
pre { white-space: pre-wrap; margin: 0; font-size: 0.85em; text-align: left; max-width: 40em; }
div.plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr));
            gap: 0.8em; }
div.snaps { display: grid; grid-template-columns: repeat(auto-fill, minmax(260px, 1fr));
            gap: 0.6em; }
figure { margin: 0; }
figure img { width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
)";

struct Page {
    std::string body;
    void add(std::string_view html) { body += html; }
};

std::string page_head(const std::string& title) {
    return fmt::format(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        "<title>{}</title>\n<style>{}</style>\n</head>\n<body>\n",
        xml_escape(title), page_style);
}

void add_header(Page& page, const std::string& kind, const std::string& scene,
                const std::string& description, const fs::path& dir) {
    page.add(fmt::format("<h1>{}: {}</h1>\n", xml_escape(kind), xml_escape(scene)));
    if (!description.empty())
        page.add(fmt::format("<p class=\"description\">{}</p>\n", xml_escape(description)));
    page.add(fmt::format("<p class=\"meta\">{} &middot; made {} by bolus {}</p>\n",
                         xml_escape(fs::absolute(dir).lexically_normal().string()),
                         xml_escape(made_at()), BOLUS_VERSION));
    page.add(fmt::format("<p class=\"note\">{}</p>\n", xml_escape(geometry_note)));
}

struct Figure {
    std::string file, caption;
};

void add_figures(Page& page, const std::vector<Figure>& figures) {
    if (figures.empty()) return;
    page.add("<h2>Plots</h2>\n<div class=\"plots\">\n");
    for (const auto& f : figures)
        page.add(fmt::format(
            "<figure><img src=\"{0}\" alt=\"{1}\"><figcaption>{1}</figcaption></figure>\n",
            xml_escape(f.file), xml_escape(f.caption)));
    page.add("</div>\n");
}

// The header cells of the key measures (see key_measure_cells).
std::string key_measure_headers() {
    return "<th>wall</th><th>peak vertical force, N</th><th>at t, s</th>"
           "<th>peak |force|, N</th><th>at t, s</th><th>work at end, mJ</th>"
           "<th>max contact area, mm<sup>2</sup></th><th>splits at t, s</th>"
           "<th>mean damage then</th>";
}

std::string key_measure_cells(const KeyMeasures& k) {
    return fmt::format("<td class=\"text\">{}</td>",
                       k.wall.empty() ? "&ndash;" : xml_escape(k.wall)) +
           cell(k.vertical.value) + cell(k.vertical.time) + cell(k.magnitude.value) +
           cell(k.magnitude.time) + cell(k.work_mj) + cell(k.max_area_mm2) + cell(k.split_time) +
           cell(k.split_damage_mean);
}

// The number of header cells in a row of them.
std::size_t cells_in(const std::string& headers) {
    std::size_t count = 0;
    for (std::size_t at = headers.find("<th"); at != std::string::npos;
         at = headers.find("<th", at + 1))
        ++count;
    return count;
}

std::string stats_headers() {
    return "<th>mean von Mises, kPa</th><th>max von Mises, kPa</th>"
           "<th>mean plastic strain</th><th>max plastic strain</th>"
           "<th>mean damage</th><th>max damage</th><th>fragments</th>";
}

std::string stats_cells(const GroupStats& s, double fragments) {
    return cell(s.vm_mean_kpa) + cell(s.vm_max_kpa) + cell(s.ps_mean) + cell(s.ps_max) +
           cell(s.damage_mean) + cell(s.damage_max) + cell(fragments, 6);
}

// ---- plots --------------------------------------------------------------------------------

Series column_series(const ProbeData& p, const std::string& label, const std::vector<double>& y,
                     double factor = 1) {
    Series s;
    s.label = label;
    s.x = *p.find("time");
    s.y = y;
    for (double& v : s.y) v *= factor;
    return s;
}

// A plot against time (the x label is added by PlotWriter).
PlotSpec time_plot(std::string title, std::string y_label, std::vector<Series> series = {}) {
    PlotSpec spec;
    spec.title = std::move(title);
    spec.y_label = std::move(y_label);
    spec.series = std::move(series);
    return spec;
}

class PlotWriter {
  public:
    explicit PlotWriter(fs::path dir) : dir_(std::move(dir)) {}

    // Writes the plot when it has a series; keeps its figure.
    void write(const std::string& file, PlotSpec spec, const std::string& caption) {
        if (spec.series.empty()) return;
        if (spec.x_label.empty()) spec.x_label = "time, s";
        save_plot(dir_ / file, spec);
        figures_.push_back({file, caption});
    }

    const std::vector<Figure>& figures() const { return figures_; }

  private:
    fs::path dir_;
    std::vector<Figure> figures_;
};

// The series' y multiplied into the unit `base` with a prefix for their size ("mN m").
std::string with_prefix(std::vector<Series>& series, const std::string& base) {
    const SiPrefix prefix = si_prefix(max_abs_y(series));
    for (auto& s : series)
        for (double& v : s.y) v *= prefix.factor;
    return prefix.prefix + base;
}

void run_plots(const RunData& r, PlotWriter& plots) {
    const ProbeData& p = r.probes;
    const bool teeth = contains(r.moving, "lower_teeth");
    {
        PlotSpec spec = time_plot(
            teeth ? "Occlusal force on the lower teeth" : "Force on the moving walls", "force, N");
        for (const auto& w : r.moving) {
            if (const auto* fz = p.find(w + "_Fz"))
                spec.series.push_back(column_series(p, w + " Fz", *fz));
            spec.series.push_back(column_series(p, w + " |F|", force_magnitude(p, w)));
        }
        plots.write("force.png", spec,
                    "Force on the moving teeth against time: the vertical component Fz (+ up) "
                    "and the magnitude |F|");
    }
    {
        PlotSpec spec =
            time_plot(teeth ? "Torque about the jaw joint" : "Torque on the moving walls", "");
        for (const auto& w : r.moving)
            if (p.find(w + "_Tx") || p.find(w + "_Ty") || p.find(w + "_Tz"))
                spec.series.push_back(column_series(p, w + " |T|", torque_magnitude(p, w)));
        spec.y_label = "torque, " + with_prefix(spec.series, "N m");
        plots.write("torque.png", spec,
                    teeth ? "Torque magnitude on the lower teeth about the jaw joint"
                          : "Torque magnitude on each moving wall about its torque point");
    }
    {
        PlotSpec spec = time_plot("Cumulative work", "work, mJ");
        for (const auto& w : r.walls)
            if (const auto* c = p.find(w + "_work"))
                spec.series.push_back(column_series(p, w + " work", *c, 1e3));
        plots.write("work.png", spec, "Cumulative work done by the moving teeth, mJ");
    }
    {
        PlotSpec area = time_plot("Contact area", "contact area, mm^2");
        PlotSpec pressure = time_plot("Mean contact pressure", "pressure, kPa");
        for (const auto& w : r.moving) {
            if (const auto* c = p.find(w + "_contact_area"))
                area.series.push_back(column_series(p, w, *c, 1e6));
            if (const auto* c = p.find(w + "_contact_pressure"))
                pressure.series.push_back(column_series(p, w, *c, 1e-3));
        }
        plots.write("contact_area.png", area, "Contact area between the food and the moving teeth");
        plots.write("contact_pressure.png", pressure,
                    "Mean contact pressure: normal contact force / contact area");
    }
    struct Quantity {
        const char* key;
        const char* title;
        const char* y_label;
        double factor;
        const char* file;
    };
    for (const Quantity& q :
         {Quantity{"von_mises", "von Mises stress", "stress, kPa", 1e-3, "von_mises.png"},
          Quantity{"plastic_strain", "Plastic strain", "plastic strain", 1.0, "plastic_strain.png"},
          Quantity{"damage", "Damage", "damage", 1.0, "damage.png"}}) {
        PlotSpec spec = time_plot(q.title, q.y_label);
        for (const auto& g : r.stat_groups)
            for (const char* stat : {"mean", "max"})
                if (const auto* c = p.find(fmt::format("{}_{}_{}", g, q.key, stat)))
                    spec.series.push_back(column_series(p, g + " " + stat, *c, q.factor));
        plots.write(
            q.file, spec,
            fmt::format("{}: mean and maximum over each solid body and probe region", q.title));
    }
    if (const auto* c = p.find("fragments"))
        plots.write("fragments.png",
                    time_plot("Fragments", "fragments", {column_series(p, "fragments", *c)}),
                    "Number of fragments (connected pieces of intact bonds)");
    if (const auto* c = p.find("largest_fragment_fraction"))
        plots.write("largest_fragment.png",
                    time_plot("Largest fragment", "fraction of the solid",
                              {column_series(p, "largest", *c)}),
                    "Largest fragment's share of the solid");
    {
        PlotSpec spec = time_plot("Fluid speed", "");
        for (const auto& f : r.fluids)
            for (const char* stat : {"mean", "max"})
                if (const auto* c = p.find(fmt::format("{}_speed_{}", f, stat)))
                    spec.series.push_back(column_series(p, f + " " + stat, *c));
        spec.y_label = "speed, " + with_prefix(spec.series, "m/s");
        plots.write("fluid_speed.png", spec, "Fluid speed: mean and maximum per fluid body");
    }
}

// ---- snapshots ----------------------------------------------------------------------------

std::vector<std::string> default_fields(const RunData& r, double time) {
    // The fields the frame has, from its particle file.
    const PvdCollection pvd = PvdCollection::load(r.dir / "run.pvd");
    std::vector<std::string> available;
    for (const auto& e : pvd.entries())
        if (e.time == time && fs::path(e.file).extension() == ".vtu") {
            available = available_fields(read_vtu(r.dir / e.file).point_data);
            break;
        }
    std::vector<std::string> fields;
    if (!r.stat_groups.empty())
        for (const char* f : {"von_mises", "plastic_strain", "damage"})
            if (contains(available, f)) fields.push_back(f);
    if ((!r.fluids.empty() || fields.empty()) && contains(available, "speed"))
        fields.push_back("speed");
    return fields;
}

// One box for every time: around the particles of all of them, with room for what touches them,
// but no larger than everything drawn.
Box snapshot_framing(const std::vector<RenderInput>& inputs) {
    Box particles{Vec3{1e300, 1e300, 1e300}, Vec3{-1e300, -1e300, -1e300}};
    Box all = particles;
    auto grow = [](Box& b, const Box& other) {
        b.min = {std::min(b.min.x, other.min.x), std::min(b.min.y, other.min.y),
                 std::min(b.min.z, other.min.z)};
        b.max = {std::max(b.max.x, other.max.x), std::max(b.max.y, other.max.y),
                 std::max(b.max.z, other.max.z)};
    };
    for (const auto& in : inputs) {
        RenderInput only_particles;
        only_particles.positions = in.positions;
        grow(particles, render_bounds(only_particles));
        grow(all, render_bounds(in));
    }
    const Vec3 size = particles.max - particles.min;
    const double margin = 0.35 * std::max({size.x, size.y, size.z});
    const Vec3 m{margin, margin, margin};
    Box framed{particles.min - m, particles.max + m};
    framed.min = {std::max(framed.min.x, all.min.x), std::max(framed.min.y, all.min.y),
                  std::max(framed.min.z, all.min.z)};
    framed.max = {std::min(framed.max.x, all.max.x), std::min(framed.max.y, all.max.y),
                  std::min(framed.max.z, all.max.z)};
    return framed;
}

void add_snapshots(Page& page, const RunData& r, const std::vector<Snapshot>& snaps,
                   const ReportOptions& options, const fs::path& out) {
    std::vector<std::string> fields = options.snapshot_fields;
    if (fields.empty()) fields = default_fields(r, snaps.back().time);
    if (fields.empty()) return;
    page.add(
        "<h2>Snapshots</h2>\n<p>Side (looking -x, anterior to the right) and front "
        "(looking -y) views of the frames nearest the snapshot times; the walls are cut "
        "away where they face the viewer and never hide the particles. Each field has one "
        "colour range at every time.</p>\n");
    std::optional<Box> framing;
    for (const auto& field : fields) {
        std::vector<RenderInput> inputs;
        for (const auto& s : snaps) inputs.push_back(load_run_frame(r.dir, s.time, field));
        if (!framing) framing = snapshot_framing(inputs);
        ValueRange range{std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()};
        for (const auto& in : inputs) {
            const ValueRange own = finite_range(in.values);
            range.low = std::min(range.low, own.low);
            range.high = std::max(range.high, own.high);
        }
        if (!(range.high > range.low))
            range.high = range.low + (range.low != 0 ? std::abs(range.low) : 1.0);
        RenderOptions ro;
        ro.views = {View::side, View::front};
        ro.width = 640;
        ro.height = 480;
        ro.range = range;
        ro.framing = framing;
        ro.walls_hide_particles = false;
        const std::string name = inputs.front().field;
        page.add(fmt::format("<h3>{} (colour range {} to {})</h3>\n<div class=\"snaps\">\n",
                             xml_escape(name), number(range.low, 3), number(range.high, 3)));
        for (std::size_t k = 0; k < inputs.size(); ++k) {
            const std::string stem = fmt::format("snapshot_{}_{:06d}", name, inputs[k].frame);
            const auto paths = render_views(inputs[k], ro, out, stem);
            for (std::size_t v = 0; v < paths.size(); ++v)
                page.add(fmt::format(
                    "<figure><img src=\"{}\" alt=\"{} {}\"><figcaption>{}, t = {} s ({})"
                    "</figcaption></figure>\n",
                    xml_escape(paths[v].filename().string()), xml_escape(name),
                    view_name(ro.views[v]), xml_escape(name), number(inputs[k].time),
                    view_name(ro.views[v])));
        }
        page.add("</div>\n");
    }
}

// Removes the PNGs of an earlier report (the folder holds only what the report writes).
void clear_old_images(const fs::path& out) {
    if (!fs::is_directory(out)) return;
    for (const auto& e : fs::directory_iterator(out))
        if (e.is_regular_file() && e.path().extension() == ".png") fs::remove(e.path());
}

// ---- the run report -----------------------------------------------------------------------

std::string json_text(const json& summary, const char* key) {
    if (!summary.is_object() || !summary.contains(key)) return "&ndash;";
    const json& v = summary[key];
    if (v.is_string()) return xml_escape(v.get<std::string>());
    if (v.is_number()) return number(v.get<double>(), 6);
    return xml_escape(v.dump());
}

void add_run_tables(Page& page, const RunData& r, const std::vector<Snapshot>& snaps) {
    const KeyMeasures k = key_measures(r);
    page.add("<h2>Key measures</h2>\n<table>\n<tr>" + key_measure_headers() +
             "<th>end time, s</th></tr>\n<tr>" + key_measure_cells(k) + cell(k.end_time) +
             "</tr>\n</table>\n");
    if (!r.stat_groups.empty() && !snaps.empty()) {
        page.add(
            "<h2>The food at the snapshot times</h2>\n<p>From the probe row nearest each "
            "snapshot's frame. Fragments count the whole solid.</p>\n");
        for (const auto& g : r.stat_groups) {
            page.add(
                fmt::format("<h3>{}{}</h3>\n<table>\n<tr><th>asked t, s</th><th>t, s</th>{}"
                            "</tr>\n",
                            xml_escape(g), g == r.food ? " (the food)" : "", stats_headers()));
            const auto& time = *r.probes.find("time");
            for (const auto& s : snaps)
                page.add(
                    "<tr>" + cell(s.requested) + cell(time[s.row]) +
                    stats_cells(group_stats(r.probes, g, s.row), fragments_at(r.probes, s.row)) +
                    "</tr>\n");
            page.add("</table>\n");
        }
    }
    page.add("<h2>Run</h2>\n<table>\n");
    for (const auto& [label, key] : std::vector<std::pair<const char*, const char*>>{
             {"status", "status"},
             {"failure", "failure"},
             {"particles", "particles"},
             {"steps (this session)", "steps"},
             {"steps (total)", "total_steps"},
             {"simulated time, s", "simulated_time"},
             {"wall time, s", "wall_seconds"},
             {"particle-steps/s", "particle_steps_per_second"},
             {"threads", "threads"},
             {"bolus version", "bolus_version"}}) {
        if (std::string_view(key) == "failure" &&
            (!r.summary.is_object() || r.summary.value("failure", "").empty()))
            continue;
        page.add(fmt::format("<tr><th class=\"text\">{}</th><td class=\"text\">{}</td></tr>\n",
                             label, json_text(r.summary, key)));
    }
    if (r.summary.is_object() && r.summary.contains("scene") &&
        r.summary["scene"].contains("overrides") && !r.summary["scene"]["overrides"].empty())
        page.add(
            fmt::format("<tr><th class=\"text\">overrides</th><td class=\"text\">{}</td></tr>\n",
                        xml_escape(r.summary["scene"]["overrides"].dump())));
    page.add("</table>\n");
}

fs::path write_run_report(const fs::path& dir, const ReportOptions& options) {
    const RunData r = load_run(dir);
    const fs::path out = dir / "report";
    clear_old_images(out);
    const bool images = options.images && !r.frame_times.empty();
    const std::vector<Snapshot> snaps = snapshot_times(r, options, images);

    PlotWriter plots(out);
    run_plots(r, plots);

    Page page;
    add_header(page, "Run", r.scene_name, r.description, dir);
    add_run_tables(page, r, snaps);
    add_figures(page, plots.figures());
    if (images && !snaps.empty()) add_snapshots(page, r, snaps, options, out);
    const fs::path index = out / "index.html";
    write_file_atomically(
        index, page_head("bolus report: " + r.scene_name) + page.body + "</body>\n</html>\n");
    return index;
}

// ---- the sweep report ---------------------------------------------------------------------

struct VariantData {
    std::string name, status, error;
    std::vector<std::string> overrides;
    double wall_seconds = no_value;
    std::optional<RunData> run;
};

std::vector<VariantData> load_variants(const fs::path& dir, const json& sweep) {
    std::vector<VariantData> variants;
    if (!sweep.contains("variants") || !sweep["variants"].is_array())
        throw InputError(fmt::format("{}: no \"variants\" list", (dir / "sweep.json").string()));
    for (const auto& v : sweep["variants"]) {
        VariantData d;
        d.name = v.value("name", "");
        d.status = v.value("status", "");
        d.error = v.value("error", "");
        if (v.contains("overrides") && v["overrides"].is_array())
            for (const auto& o : v["overrides"])
                if (o.is_string()) d.overrides.push_back(o);
        if (v.contains("wall_seconds") && v["wall_seconds"].is_number())
            d.wall_seconds = v["wall_seconds"];
        // The variant's folder beside sweep.json (the recorded path may be relative to where
        // the sweep ran).
        fs::path folder = dir / d.name;
        if (!fs::exists(folder / "probes.csv") && v.contains("folder") && v["folder"].is_string())
            folder = v["folder"].get<std::string>();
        if (!d.name.empty() && fs::exists(folder / "probes.csv")) {
            try {
                d.run = load_run(folder);
                if (d.run->probes.rows() == 0) d.run.reset();
            } catch (const InputError& e) {
                if (!d.error.empty()) d.error += '\n';
                d.error += e.what();
            }
        }
        variants.push_back(std::move(d));
    }
    return variants;
}

void sweep_plots(const std::vector<VariantData>& variants, PlotWriter& plots) {
    PlotSpec fz = time_plot("Vertical force, every variant", "force, N");
    PlotSpec magnitude = time_plot("Force magnitude, every variant", "force, N");
    PlotSpec work = time_plot("Cumulative work, every variant", "work, mJ");
    std::string wall;
    for (const auto& v : variants) {
        if (!v.run || v.run->primary.empty()) continue;
        const RunData& r = *v.run;
        if (wall.empty()) wall = r.primary;
        if (const auto* c = r.probes.find(r.primary + "_Fz"))
            fz.series.push_back(column_series(r.probes, v.name, *c));
        magnitude.series.push_back(
            column_series(r.probes, v.name, force_magnitude(r.probes, r.primary)));
        if (const auto* c = r.probes.find(r.primary + "_work"))
            work.series.push_back(column_series(r.probes, v.name, *c, 1e3));
    }
    plots.write("force.png", fz,
                fmt::format("Vertical force Fz on {} (+ up), one line per variant", wall));
    plots.write("force_magnitude.png", magnitude,
                fmt::format("Force magnitude |F| on {}, one line per variant", wall));
    plots.write("work.png", work, fmt::format("Cumulative work of {}, one line per variant", wall));
}

// ---- the sweep's trends -------------------------------------------------------------------

// An override "key=value" whose value is a number.
struct NumericOverride {
    std::string key;
    double value = 0;
};

std::optional<NumericOverride> numeric_override(const std::string& text) {
    const auto at = text.find('=');
    if (at == std::string::npos) return std::nullopt;
    const auto value = parse_number(trimmed(std::string_view(text).substr(at + 1)));
    if (!value || !std::isfinite(*value)) return std::nullopt;
    return NumericOverride{trimmed(std::string_view(text).substr(0, at)), *value};
}

// The finished variants that set the same keys to numbers, by the first key's value: one
// parameter the sweep varies (the K variants set K and G together).
struct ParameterSeries {
    std::vector<std::string> keys;
    std::vector<std::pair<double, const VariantData*>> members;  // ascending value
    bool logarithmic = false;  // the values span two decades or more: fitted against log10
};

std::vector<ParameterSeries> parameter_series(const std::vector<VariantData>& variants) {
    std::vector<ParameterSeries> series;
    for (const auto& v : variants) {
        if (!v.run || v.status != "ok" || v.overrides.empty()) continue;
        std::vector<std::string> keys;
        std::optional<double> first;
        for (const auto& o : v.overrides) {
            const auto n = numeric_override(o);
            if (!n) {
                keys.clear();
                break;
            }
            keys.push_back(n->key);
            if (!first) first = n->value;
        }
        if (keys.empty()) continue;
        auto it = std::find_if(series.begin(), series.end(),
                               [&](const ParameterSeries& s) { return s.keys == keys; });
        if (it == series.end()) it = series.insert(series.end(), ParameterSeries{keys, {}});
        it->members.emplace_back(*first, &v);
    }
    std::vector<ParameterSeries> varied;
    for (auto& s : series) {
        std::stable_sort(s.members.begin(), s.members.end(),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
        std::set<double> values;
        for (const auto& m : s.members) values.insert(m.first);
        if (values.size() < 3) continue;
        s.logarithmic = *values.begin() > 0 && *values.rbegin() >= 100 * *values.begin();
        varied.push_back(std::move(s));
    }
    return varied;
}

// "a + b x" of a fitted line, or a dash.
std::string line_cell(const std::optional<LineFit>& fit) {
    if (!fit) return "<td>&ndash;</td>";
    return fmt::format("<td>{} {} {} x</td>", number(fit->intercept),
                       fit->slope < 0 ? "&minus;" : "+", number(std::abs(fit->slope)));
}

// Each varied parameter's table: the key measures of its variants, then their least-squares
// lines against it, R^2 and the spread.
void add_trend_tables(Page& page, const std::vector<VariantData>& variants) {
    const std::vector<ParameterSeries> all = parameter_series(variants);
    if (all.empty()) return;
    page.add(
        "<h2>Trends</h2>\n<p>The variants that set the same parameters, in the order of the "
        "first one's value x, with each measure's least-squares line against x (against log10 x "
        "where the values span two decades or more), its R<sup>2</sup>, and the spread (max "
        "&minus; min) / mean.</p>\n");
    struct Measure {
        const char* header;
        double (*of)(const KeyMeasures&);
    };
    const Measure measures[] = {
        {"peak |force|, N", [](const KeyMeasures& k) { return std::abs(k.magnitude.value); }},
        {"work at end, mJ", [](const KeyMeasures& k) { return k.work_mj; }},
        {"max contact area, mm<sup>2</sup>", [](const KeyMeasures& k) { return k.max_area_mm2; }},
        {"splits at t, s", [](const KeyMeasures& k) { return k.split_time; }},
        {"mean damage then", [](const KeyMeasures& k) { return k.split_damage_mean; }},
    };
    for (const ParameterSeries& s : all) {
        const std::string x_name = s.logarithmic ? "log10 x" : "x";
        page.add(fmt::format(
            "<h3>{}</h3>\n<table>\n<tr><th class=\"text\">variant</th><th>x = "
            "{}</th>",
            xml_escape(fmt::format("{}", fmt::join(s.keys, ", "))), xml_escape(s.keys.front())));
        for (const Measure& m : measures) page.add(fmt::format("<th>{}</th>", m.header));
        page.add("</tr>\n");
        std::vector<double> x;
        std::vector<std::vector<double>> y(std::size(measures));
        for (const auto& [value, v] : s.members) {
            const KeyMeasures k = key_measures(*v->run);
            x.push_back(s.logarithmic ? std::log10(value) : value);
            std::string row =
                fmt::format("<tr><td class=\"text\">{}</td>", xml_escape(v->name)) + cell(value, 6);
            for (std::size_t q = 0; q < std::size(measures); ++q) {
                y[q].push_back(measures[q].of(k));
                row += cell(y[q].back());
            }
            page.add(row + "</tr>\n");
        }
        std::string line = fmt::format(
                        "<tr><td class=\"text\">least-squares line</td><td "
                        "class=\"text\">in {}</td>",
                        x_name),
                    r2 = "<tr><td class=\"text\">R<sup>2</sup></td><td></td>",
                    spread = "<tr><td class=\"text\">spread</td><td></td>";
        for (const auto& values : y) {
            const std::optional<LineFit> fit = fit_line(x, values);
            line += line_cell(fit);
            r2 += fit ? cell(fit->r_squared) : "<td>&ndash;</td>";
            const double rs = relative_spread(values);
            spread += std::isfinite(rs) ? fmt::format("<td>{} %</td>", number(100 * rs, 3))
                                        : "<td>&ndash;</td>";
        }
        page.add(line + "</tr>\n" + r2 + "</tr>\n" + spread + "</tr>\n</table>\n");
    }
}

fs::path write_sweep_report(const fs::path& dir, const ReportOptions& options) {
    const json sweep = read_json_if_present(dir / "sweep.json");
    const std::vector<VariantData> variants = load_variants(dir, sweep);
    std::string scene = dir.filename().string(), description;
    if (sweep.contains("scene") && sweep["scene"].contains("name"))
        scene = sweep["scene"]["name"].get<std::string>();
    for (const auto& v : variants)
        if (v.run && description.empty()) description = v.run->description;
    const fs::path out = dir / "report";
    clear_old_images(out);

    PlotWriter plots(out);
    sweep_plots(variants, plots);

    Page page;
    add_header(page, "Sweep", scene, description, dir);
    page.add(
        fmt::format("<h2>Variants</h2>\n<p>{} variants, {} ok. The statistics are those of "
                    "the food at the end of each run.</p>\n<table>\n<tr><th "
                    "class=\"text\">variant</th><th class=\"text\">status</th><th "
                    "class=\"text\">overrides</th>{}<th>end time, s</th>{}<th>particles</th>"
                    "<th>wall time, s</th><th class=\"text\">error</th></tr>\n",
                    variants.size(),
                    std::count_if(variants.begin(), variants.end(),
                                  [](const VariantData& v) { return v.status == "ok"; }),
                    key_measure_headers(), stats_headers()));
    for (const auto& v : variants) {
        std::string row = fmt::format(
            "<tr{}><td class=\"text\">{}</td><td class=\"text\">{}</td><td class=\"text\">{}</td>",
            v.status == "ok" ? "" : " class=\"failed\"", xml_escape(v.name), xml_escape(v.status),
            v.overrides.empty() ? "(the scene as it is)"
                                : xml_escape(fmt::format("{}", fmt::join(v.overrides, "; "))));
        if (v.run) {
            const KeyMeasures k = key_measures(*v.run);
            const std::size_t last = v.run->probes.rows() - 1;
            row += key_measure_cells(k) + cell(k.end_time) +
                   stats_cells(group_stats(v.run->probes, v.run->food, last),
                               fragments_at(v.run->probes, last)) +
                   "<td>" + json_text(v.run->summary, "particles") + "</td>";
        } else {
            // In place of the key measures, the end time, the statistics and the particles.
            row += fmt::format("<td colspan=\"{}\" class=\"text\">no probes</td>",
                               cells_in(key_measure_headers()) + 1 + cells_in(stats_headers()) + 1);
        }
        row += cell(v.wall_seconds) + "<td class=\"text\">" +
               (v.error.empty() ? "" : "<pre>" + xml_escape(v.error) + "</pre>") + "</td></tr>\n";
        page.add(row);
    }
    page.add("</table>\n");
    add_trend_tables(page, variants);

    // The food of every variant at the snapshot times.
    bool any_stats = false;
    for (const auto& v : variants) any_stats = any_stats || (v.run && !v.run->food.empty());
    if (any_stats) {
        page.add(
            fmt::format("<h2>The food at the snapshot times</h2>\n<table>\n<tr><th "
                        "class=\"text\">variant</th><th class=\"text\">food</th><th>asked t, "
                        "s</th><th>t, s</th>{}</tr>\n",
                        stats_headers()));
        for (const auto& v : variants) {
            if (!v.run || v.run->food.empty()) continue;
            const auto& time = *v.run->probes.find("time");
            for (const auto& s : snapshot_times(*v.run, options, false))
                page.add(fmt::format("<tr><td class=\"text\">{}</td><td class=\"text\">{}</td>",
                                     xml_escape(v.name), xml_escape(v.run->food)) +
                         cell(s.requested) + cell(time[s.row]) +
                         stats_cells(group_stats(v.run->probes, v.run->food, s.row),
                                     fragments_at(v.run->probes, s.row)) +
                         "</tr>\n");
        }
        page.add("</table>\n");
    }
    add_figures(page, plots.figures());
    page.add(
        "<h2>The variants' own reports</h2>\n<p>Run <code>bolus report "
        "DIR/&lt;variant&gt;</code> for a variant's plots and snapshots.</p>\n");
    const fs::path index = out / "index.html";
    write_file_atomically(
        index, page_head("bolus sweep report: " + scene) + page.body + "</body>\n</html>\n");
    return index;
}

}  // namespace

const std::vector<double>* ProbeData::find(std::string_view name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == name) return &values[i];
    return nullptr;
}

ProbeData read_probe_data(const fs::path& csv) {
    if (!fs::exists(csv))
        throw InputError(fmt::format("{}: no such file (not a run folder?)", csv.string()));
    const std::string text = read_text(csv);
    ProbeData p;
    p.file = csv;
    const std::vector<std::string> lines = split(text, '\n');
    const bool ends_with_newline = !text.empty() && text.back() == '\n';
    std::size_t line_count = lines.size();
    if (ends_with_newline) --line_count;  // the empty piece after the last newline
    for (std::size_t n = 0; n < line_count; ++n) {
        const std::string& line = lines[n];
        const int number = static_cast<int>(n) + 1;
        if (trimmed(line).empty()) continue;
        std::vector<std::string> fields = split(line, ',');
        for (auto& f : fields) f = trimmed(f);
        if (p.columns.empty()) {
            p.columns = fields;
            for (const auto& c : p.columns)
                if (c.empty())
                    throw InputError(fmt::format("{}:{}: the header has an empty column name",
                                                 csv.string(), number));
            p.values.assign(p.columns.size(), {});
            continue;
        }
        if (fields.size() != p.columns.size()) {
            if (n + 1 == line_count && !ends_with_newline && fields.size() < p.columns.size())
                break;  // a partial last line: the run was killed while writing it
            throw InputError(fmt::format("{}:{}: {} fields, but the header has {} columns",
                                         csv.string(), number, fields.size(), p.columns.size()));
        }
        for (std::size_t c = 0; c < fields.size(); ++c) {
            const auto v = parse_number(fields[c]);
            if (!v)
                throw InputError(fmt::format("{}:{}: column {} ({}): '{}' is not a number",
                                             csv.string(), number, c + 1, p.columns[c], fields[c]));
            p.values[c].push_back(*v);
        }
    }
    if (p.columns.empty()) throw InputError(fmt::format("{}: empty (no header)", csv.string()));
    if (!p.find("time"))
        throw InputError(fmt::format("{}:1: no 'time' column in the header", csv.string()));
    return p;
}

fs::path write_report(const fs::path& dir, const ReportOptions& options) {
    if (!fs::is_directory(dir)) throw InputError(fmt::format("{}: no such folder", dir.string()));
    const bool sweep = fs::exists(dir / "sweep.json");
    if (!sweep && !fs::exists(dir / "probes.csv"))
        throw InputError(fmt::format(
            "{}: neither a run folder (no probes.csv) nor a sweep folder (no sweep.json)",
            dir.string()));
    for (double t : options.snapshot_times)
        if (!std::isfinite(t) || t < 0)
            throw InputError(fmt::format("bolus report: snapshot time {} is not a time >= 0", t));
    make_folder(dir / "report");
    return sweep ? write_sweep_report(dir, options) : write_run_report(dir, options);
}

}  // namespace bolus
