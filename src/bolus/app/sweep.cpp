#include "bolus/app/sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <set>
#include <sstream>
#include <string_view>
#include <thread>

#include "bolus/core/error.hpp"
#include "bolus/core/file_io.hpp"
#include "bolus/core/stop_signals.hpp"
#include "bolus/report/report.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/runner.hpp"

extern char** environ;

namespace bolus {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr int log_tail_lines = 10;  // lines of a failed run's log quoted in its error

struct VariantRun {
    std::string name;
    std::vector<std::string> overrides;  // the variant's own, after the sweep's global ones
    fs::path dir;
    bool launched = false;
    bool ok = false;
    bool interrupted = false;  // stopped by a stop to the sweep (its checkpoint written)
    bool kept = false;         // (resume) ended in the earlier sweep: kept, not run again
    bool continues = false;    // (resume) runs on from its own last checkpoint
    int exit_code = -1;        // the process's exit status; 128 + signal when killed; -1 not run
    double wall_seconds = 0;   // over every sweep that ran it
    std::string error;
};

// sweep.json's word for where a variant stands.
std::string status_of(const VariantRun& v) {
    if (v.ok) return "ok";
    if (v.interrupted) return "interrupted";
    if (!v.error.empty() || v.exit_code >= 0) return "failed";
    return v.launched ? "running" : "pending";
}

std::atomic<bool> sweep_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free);  // so a signal handler may set it

extern "C" void on_sweep_signal(int) {
    sweep_stop.store(true);
}

// ---- CSV ----------------------------------------------------------------------------------

std::string csv_field(std::string_view s) {
    if (s.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(s);
    std::string q = "\"";
    for (char c : s) {
        if (c == '"') q += '"';
        q += c;
    }
    return q + '"';
}

std::string csv_line(const std::vector<std::string>& fields) {
    std::string line;
    for (std::size_t i = 0; i < fields.size(); ++i) {
        if (i > 0) line += ',';
        line += csv_field(fields[i]);
    }
    return line + '\n';
}

// One CSV line split into fields, undoing the quoting of csv_field.
std::vector<std::string> split_csv_line(std::string_view line) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                fields.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    return fields;
}

struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
};

std::string read_text(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

// A probes.csv as its runner left it; nullopt when there is none. A killed run can leave a
// partial last line (see output/probe_table.hpp): it is dropped, as are rows of the wrong width.
std::optional<CsvTable> read_probe_table(const fs::path& path) {
    if (!fs::exists(path)) return std::nullopt;
    const std::string text = read_text(path);
    CsvTable table;
    std::size_t start = 0;
    while (start < text.size()) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos) break;  // partial last line
        auto fields = split_csv_line(std::string_view(text).substr(start, end - start));
        start = end + 1;
        if (table.header.empty())
            table.header = std::move(fields);
        else if (fields.size() == table.header.size())
            table.rows.push_back(std::move(fields));
    }
    if (table.header.empty()) return std::nullopt;
    return table;
}

std::optional<double> parse_number(const std::string& s) {
    if (s.empty()) return std::nullopt;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || errno == ERANGE) return std::nullopt;
    return v;
}

std::string number_text(double v) {
    return fmt::format("{}", v);
}

// ---- the variants -------------------------------------------------------------------------

std::string joined(const std::vector<std::string>& items, std::string_view separator) {
    std::string s;
    for (const auto& item : items) s += (s.empty() ? "" : std::string(separator)) + item;
    return s;
}

// The 1-based line of the scene text that declares `override` in the [[variant]] table named
// `name` (the first line after its name that quotes it), else the line of its name, else 0.
// Best effort: it reads the text, not the TOML, so an override spelt with escapes is not found.
int override_line(const std::string& text, const std::string& name, const std::string& override) {
    std::istringstream in(text);
    std::string line;
    int number = 0, name_line = 0;
    bool in_variant = false;
    const std::string quoted_name = '"' + name + '"';
    const std::string quoted_override = '"' + override + '"';
    while (std::getline(in, line)) {
        ++number;
        const auto first = line.find_first_not_of(" \t");
        const std::string_view body =
            first == std::string::npos ? std::string_view{} : std::string_view(line).substr(first);
        const bool header = body.size() > 1 && body[0] == '[' &&
                            (body[1] == '[' || std::isalpha(static_cast<unsigned char>(body[1])));
        if (header) {
            if (name_line > 0) break;  // past the variant's table
            in_variant = body.starts_with("[[variant]]");
            continue;
        }
        if (in_variant && name_line == 0 && body.starts_with("name") &&
            line.find(quoted_name) != std::string::npos)
            name_line = number;
        else if (name_line > 0 && !override.empty() &&
                 line.find(quoted_override) != std::string::npos)
            return number;
    }
    return name_line;
}

// An error when the scene with the global and the variant's overrides does not load.
std::optional<std::string> check_variant(const SceneSource& source,
                                         const std::vector<std::string>& global,
                                         const VariantRun& variant) {
    std::vector<std::string> all = global;
    all.insert(all.end(), variant.overrides.begin(), variant.overrides.end());
    try {
        load_scene_text(source.text, source.name, source.base_dir, all);
    } catch (const InputError& e) {
        // Name the variant's line for whichever of its overrides the message quotes.
        int line = 0;
        const std::string message = e.what();
        for (const auto& o : variant.overrides)
            if (message.find(o) != std::string::npos) {
                line = override_line(source.text, variant.name, o);
                break;
            }
        if (line == 0) line = override_line(source.text, variant.name, "");
        const std::string where = line > 0 ? fmt::format("{}:{}", source.name, line) : source.name;
        return fmt::format("{}: variant \"{}\": {}", where, variant.name, message);
    }
    return std::nullopt;
}

void check_variant_name(const std::string& scene, const std::string& name) {
    if (name.empty() || name == "." || name == ".." ||
        name.find_first_of("/\\") != std::string::npos)
        throw InputError(
            fmt::format("{}: variant name \"{}\" is not usable as a folder name (no '/', "
                        "not empty, '.' or '..')",
                        scene, name));
}

std::string last_lines(const fs::path& path, int count) {
    const std::string text = read_text(path);
    std::deque<std::string> lines;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty()) continue;
        lines.push_back(line);
        if (static_cast<int>(lines.size()) > count) lines.pop_front();
    }
    std::string s;
    for (const auto& l : lines) s += "\n  | " + l;
    return s;
}

// ---- the child processes ------------------------------------------------------------------

std::vector<std::string> run_arguments(const SweepOptions& options, const VariantRun& variant,
                                       int threads) {
    if (variant.continues) {  // its scene and overrides are in its own run.json
        std::vector<std::string> args = {options.executable.string(), "run",     "--resume",
                                         variant.dir.string(),        "--quiet", "--threads",
                                         std::to_string(threads)};
        if (options.end_time) {
            args.push_back("--end-time");
            args.push_back(number_text(*options.end_time));
        }
        return args;
    }
    std::vector<std::string> args = {
        options.executable.string(), "run",     options.scene, "--out",
        variant.dir.string(),        "--quiet", "--threads",   std::to_string(threads)};
    if (options.end_time) {
        args.push_back("--end-time");
        args.push_back(number_text(*options.end_time));
    }
    // `--set=value`, one each, so that no value is mistaken for an option or the scene.
    for (const auto& o : options.overrides) args.push_back("--set=" + o);
    for (const auto& o : variant.overrides) args.push_back("--set=" + o);
    return args;
}

// Starts `args` with stdout and stderr into `log` (after what it holds, with `append`); returns
// its pid. Throws std::runtime_error.
pid_t spawn_logged(const std::vector<std::string>& args, const fs::path& log, bool append) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                     O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC), 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0)
        throw std::runtime_error(fmt::format("cannot start {}: {}", args[0], std::strerror(rc)));
    return pid;
}

void report(const SweepOptions& options, std::string_view line) {
    if (!options.quiet) fmt::print(stderr, "sweep: {}\n", line);
}

void finish(const SweepOptions& options, VariantRun& v, int status) {
    const int signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    if ((WIFEXITED(status) && WEXITSTATUS(status) == sweep_exit_interrupted) || signal == SIGINT ||
        signal == SIGTERM) {
        // Stopped (by the sweep's stop, or a stop of its own): resumable, not failed.
        v.interrupted = true;
        v.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + signal;
        report(options, fmt::format("stopped {} ({:.1f} s)", v.name, v.wall_seconds));
        return;
    }
    if (WIFEXITED(status)) {
        v.exit_code = WEXITSTATUS(status);
        v.ok = v.exit_code == 0;
        if (!v.ok)
            v.error = fmt::format("bolus run exited with code {}; the end of {}:{}", v.exit_code,
                                  (v.dir / "log.txt").string(),
                                  last_lines(v.dir / "log.txt", log_tail_lines));
    } else {
        v.exit_code = 128 + signal;
        v.error = fmt::format("bolus run was killed by signal {} ({}); the end of {}:{}", signal,
                              strsignal(signal), (v.dir / "log.txt").string(),
                              last_lines(v.dir / "log.txt", log_tail_lines));
    }
    report(options,
           fmt::format("{:<6} {} ({:.1f} s{})", v.ok ? "ok" : "failed", v.name, v.wall_seconds,
                       v.ok ? "" : fmt::format(", exit code {}", v.exit_code)));
}

// Runs the launchable variants, at most options.jobs at once, until all have ended or, once a
// stop is asked for, until the running ones have stopped; `changed` after each start and end.
template <class Changed>
void run_variants(const SweepOptions& options, std::vector<VariantRun>& variants, int threads,
                  Changed&& changed) {
    struct Running {
        std::size_t index;
        pid_t pid;
        Clock::time_point start;
    };
    const StopSignals signals(on_sweep_signal);  // SIGINT, SIGTERM: request_sweep_stop
    std::vector<Running> running;
    std::size_t next = 0;
    bool stopping = false;
    while (true) {
        if (!stopping && sweep_stop.load()) {
            stopping = true;
            report(options, "stop asked for: the running variants write checkpoints and stop");
            for (const Running& r : running) kill(r.pid, SIGTERM);
        }
        while (!stopping && static_cast<int>(running.size()) < options.jobs &&
               next < variants.size()) {
            VariantRun& v = variants[next];
            const std::size_t index = next++;
            if (!v.error.empty() || v.kept) continue;  // failed the check, or ended before
            if (!v.continues) {
                fs::remove_all(v.dir);  // no stale probes.csv from an earlier sweep
                make_folder(v.dir);
            }
            try {
                const pid_t pid = spawn_logged(run_arguments(options, v, threads),
                                               v.dir / "log.txt", v.continues);
                v.launched = true;
                v.interrupted = false;
                v.exit_code = -1;
                running.push_back({index, pid, Clock::now()});
                report(options,
                       fmt::format("{} {} ({} thread{})", v.continues ? "resume" : "start ", v.name,
                                   threads, threads == 1 ? "" : "s"));
            } catch (const std::runtime_error& e) {
                v.error = e.what();
                report(options, fmt::format("failed {}: {}", v.name, v.error));
            }
            changed();
        }
        if (running.empty()) break;
        bool reaped = false;
        for (auto it = running.begin(); it != running.end();) {
            int status = 0;
            const pid_t r = waitpid(it->pid, &status, WNOHANG);
            if (r == 0 || (r < 0 && errno == EINTR)) {
                ++it;
                continue;
            }
            VariantRun& v = variants[it->index];
            v.wall_seconds += std::chrono::duration<double>(Clock::now() - it->start).count();
            if (r < 0) {
                v.error = fmt::format("lost the process {}: {}", it->pid, std::strerror(errno));
                report(options, fmt::format("failed {}: {}", v.name, v.error));
            } else {
                finish(options, v, status);
            }
            it = running.erase(it);
            reaped = true;
            changed();
        }
        if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

// ---- the gathered outputs -----------------------------------------------------------------

struct Gathered {
    std::vector<std::string> columns;  // the union, in order of first appearance
    std::vector<std::optional<CsvTable>> tables;
};

Gathered gather(const std::vector<VariantRun>& variants) {
    Gathered g;
    std::set<std::string> seen;
    for (const auto& v : variants) {
        g.tables.push_back(v.launched ? read_probe_table(v.dir / "probes.csv") : std::nullopt);
        if (g.tables.back())
            for (const auto& c : g.tables.back()->header)
                if (seen.insert(c).second) g.columns.push_back(c);
    }
    return g;
}

// The column's position in each table's header (npos where the table lacks it).
std::size_t column_index(const CsvTable& table, const std::string& column) {
    const auto it = std::find(table.header.begin(), table.header.end(), column);
    return it == table.header.end() ? std::string::npos
                                    : static_cast<std::size_t>(it - table.header.begin());
}

void write_sweep_csv(const fs::path& path, const std::vector<VariantRun>& variants,
                     const Gathered& g) {
    write_file_atomically(path, [&](std::ostream& out) {
        std::vector<std::string> header = {"variant"};
        header.insert(header.end(), g.columns.begin(), g.columns.end());
        out << csv_line(header);
        for (std::size_t i = 0; i < variants.size(); ++i) {
            if (!g.tables[i]) continue;
            const CsvTable& t = *g.tables[i];
            std::vector<std::size_t> at;
            for (const auto& c : g.columns) at.push_back(column_index(t, c));
            for (const auto& row : t.rows) {
                std::vector<std::string> fields = {variants[i].name};
                for (std::size_t k : at) fields.push_back(k == std::string::npos ? "" : row[k]);
                out << csv_line(fields);
            }
        }
    });
}

void write_summary_csv(const fs::path& path, const std::vector<VariantRun>& variants,
                       const Gathered& g) {
    // Numeric columns: every cell any variant has for them parses as a number.
    std::vector<std::string> numeric;
    for (const auto& c : g.columns) {
        if (c == "time") continue;
        bool all_numbers = true;
        for (const auto& t : g.tables) {
            if (!t) continue;
            const std::size_t k = column_index(*t, c);
            if (k == std::string::npos) continue;
            for (const auto& row : t->rows) all_numbers = all_numbers && parse_number(row[k]);
        }
        if (all_numbers) numeric.push_back(c);
    }
    write_file_atomically(path, [&](std::ostream& out) {
        std::vector<std::string> header = {"variant", "status", "exit_code", "wall_seconds",
                                           "overrides"};
        for (const auto& c : numeric)
            for (const char* suffix : {"_max", "_min", "_final"}) header.push_back(c + suffix);
        out << csv_line(header);
        for (std::size_t i = 0; i < variants.size(); ++i) {
            const VariantRun& v = variants[i];
            std::vector<std::string> fields = {v.name, status_of(v), std::to_string(v.exit_code),
                                               fmt::format("{:.3f}", v.wall_seconds),
                                               joined(v.overrides, "; ")};
            for (const auto& c : numeric) {
                const std::size_t k =
                    g.tables[i] ? column_index(*g.tables[i], c) : std::string::npos;
                if (k == std::string::npos || g.tables[i]->rows.empty()) {
                    fields.insert(fields.end(), 3, "");
                    continue;
                }
                double hi = -HUGE_VAL, lo = HUGE_VAL, last = 0;
                for (const auto& row : g.tables[i]->rows) {
                    last = *parse_number(row[k]);
                    hi = std::max(hi, last);
                    lo = std::min(lo, last);
                }
                fields.push_back(number_text(hi));
                fields.push_back(number_text(lo));
                fields.push_back(number_text(last));
            }
            out << csv_line(fields);
        }
    });
}

void write_sweep_json(const fs::path& path, const SweepOptions& options, const SceneSource& source,
                      const std::string& scene_name, int threads,
                      const std::vector<VariantRun>& variants) {
    nlohmann::ordered_json j;
    j["scene"] = {{"name", scene_name}, {"source", source.name}};
    j["options"] = {{"scene", options.scene},
                    {"out_dir", options.out_dir.string()},
                    {"jobs", options.jobs},
                    {"threads_per_run", threads},
                    {"end_time", options.end_time ? nlohmann::ordered_json(*options.end_time)
                                                  : nlohmann::ordered_json(nullptr)},
                    {"overrides", options.overrides},
                    {"only", options.only},
                    {"executable", options.executable.string()}};
    auto list = nlohmann::ordered_json::array();
    for (const auto& v : variants)
        list.push_back({{"name", v.name},
                        {"status", status_of(v)},
                        {"exit_code", v.exit_code},
                        {"wall_seconds", v.wall_seconds},
                        {"folder", v.launched ? nlohmann::ordered_json(v.dir.string())
                                              : nlohmann::ordered_json(nullptr)},
                        {"overrides", v.overrides},
                        {"error", v.error}});
    j["variants"] = std::move(list);
    write_file_atomically(path, j.dump(2) + '\n');
}

// The sweep in `dir` as its sweep.json recorded it: the options it ran with (into `options`)
// and its variants, each kept where it ended, continued from its checkpoint where it was
// stopped with one, and run afresh otherwise.
std::vector<VariantRun> resumed_variants(const fs::path& dir, SweepOptions& options) {
    const fs::path file = dir / "sweep.json";
    if (!fs::exists(file))
        throw InputError(
            fmt::format("{}: no sweep.json, so not a sweep folder (bolus sweep "
                        "writes it when it starts)",
                        dir.string()));
    std::vector<VariantRun> variants;
    try {
        const nlohmann::json j = nlohmann::json::parse(read_text(file));
        const nlohmann::json& o = j.at("options");
        options.scene = o.at("scene").get<std::string>();
        if (o.at("end_time").is_number()) options.end_time = o.at("end_time").get<double>();
        options.overrides = o.at("overrides").get<std::vector<std::string>>();
        options.only = o.at("only").get<std::vector<std::string>>();
        if (options.jobs == 0) options.jobs = o.at("jobs").get<int>();
        for (const nlohmann::json& v : j.at("variants")) {
            VariantRun run;
            run.name = v.at("name").get<std::string>();
            check_variant_name(file.string(), run.name);
            run.overrides = v.at("overrides").get<std::vector<std::string>>();
            run.dir = dir / run.name;
            run.exit_code = v.at("exit_code").get<int>();
            run.wall_seconds = v.at("wall_seconds").get<double>();
            run.error = v.at("error").get<std::string>();
            const std::string status = v.at("status").get<std::string>();
            run.ok = status == "ok";
            run.kept = status == "ok" || status == "failed";
            run.launched = run.kept && !v.at("folder").is_null();
            if (!run.kept) {  // pending, running when the sweep died, or interrupted
                run.exit_code = -1;
                run.error.clear();
                const fs::path checkpoints = run.dir / "checkpoints";
                run.continues = fs::exists(run.dir / "run.json") && fs::is_directory(checkpoints) &&
                                !fs::is_empty(checkpoints);
                if (!run.continues) run.wall_seconds = 0;
            }
            variants.push_back(std::move(run));
        }
    } catch (const nlohmann::json::exception& e) {
        throw InputError(fmt::format("{} is damaged: {}", file.string(), e.what()));
    }
    if (options.jobs < 1) options.jobs = 2;
    return variants;
}

}  // namespace

void request_sweep_stop() {
    sweep_stop.store(true);
}

int run_sweep(const SweepOptions& given) {
    SweepOptions options = given;
    if (options.jobs < 0)
        throw InputError(
            fmt::format("bolus sweep: --jobs must be at least 1 (got {})", options.jobs));
    const bool resuming = !options.resume.empty();
    if (!resuming && !options.add.empty())
        throw InputError(
            "--add adds variants to a stopped or finished sweep: use it with --resume DIR (a new "
            "sweep takes --only)");
    std::vector<VariantRun> variants;
    if (resuming) {
        options.out_dir = options.resume;
        variants = resumed_variants(options.resume, options);
    }
    if (options.jobs == 0) options.jobs = 2;
    const SceneSource source = read_scene_source(options.scene, options.overrides);
    const SceneConfig scene =
        load_scene_text(source.text, source.name, source.base_dir, source.overrides);
    if (!resuming && scene.variants.empty())
        throw InputError(fmt::format(
            "{}: the scene has no variants to sweep: add [[variant]] tables, e.g.\n"
            "  [[variant]]\n  name = \"thicker\"\n  set = [\"fluid[0].viscosity=0.01\"]",
            source.name));

    std::vector<std::string> names;
    for (const auto& v : scene.variants) names.push_back(v.name);
    if (options.list_only) {
        for (const auto& v : scene.variants)
            fmt::print("{:<20} {}\n", v.name,
                       v.overrides.empty() ? "(the scene as it is)" : joined(v.overrides, "  "));
        return 0;
    }
    for (const auto& wanted : resuming ? options.add : options.only)
        if (std::find(names.begin(), names.end(), wanted) == names.end())
            throw InputError(fmt::format("{}: no variant \"{}\" (the variants: {})", source.name,
                                         wanted, joined(names, ", ")));
    for (const auto& wanted : options.add)
        if (std::any_of(variants.begin(), variants.end(),
                        [&](const VariantRun& v) { return v.name == wanted; }))
            throw InputError(fmt::format("{}: variant \"{}\" is in the sweep already",
                                         (options.resume / "sweep.json").string(), wanted));

    if (options.out_dir.empty()) options.out_dir = fs::path("out") / (scene.name + "-sweep");
    if (options.executable.empty()) options.executable = fs::read_symlink("/proc/self/exe");
    if (!fs::exists(options.executable))
        throw InputError(
            fmt::format("bolus sweep: no bolus executable at {}", options.executable.string()));
    // A scene file by its absolute path, so that --resume finds it from anywhere.
    if (!resuming && fs::is_regular_file(options.scene))
        options.scene = fs::absolute(options.scene).string();
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int threads = std::max(1, cores / options.jobs);

    // The variants to run from the start: the scene's (those in `only`), or on resume those
    // added to the sweep, which `only` then names too.
    auto listed = [](const std::vector<std::string>& names, const std::string& name) {
        return std::find(names.begin(), names.end(), name) != names.end();
    };
    if (resuming && !options.only.empty())
        options.only.insert(options.only.end(), options.add.begin(), options.add.end());
    if (!resuming || !options.add.empty())
        for (const auto& v : scene.variants) {
            if (resuming ? !listed(options.add, v.name)
                         : !options.only.empty() && !listed(options.only, v.name))
                continue;
            check_variant_name(source.name, v.name);
            VariantRun run;
            run.name = v.name;
            run.overrides = v.overrides;
            run.dir = options.out_dir / v.name;
            if (auto error = check_variant(source, options.overrides, run)) {
                run.error = *error;
                report(options, fmt::format("failed {} (not run): {}", run.name, run.error));
            }
            variants.push_back(std::move(run));
        }

    make_folder(options.out_dir);
    const fs::path json_file = options.out_dir / "sweep.json";
    auto write_json = [&] {
        write_sweep_json(json_file, options, source, scene.name, threads, variants);
    };
    write_json();  // every variant pending: the folder says how far the sweep got
    sweep_stop.store(false);
    run_variants(options, variants, threads, write_json);
    sweep_stop.store(false);

    const Gathered gathered = gather(variants);
    write_sweep_csv(options.out_dir / "sweep.csv", variants, gathered);
    write_summary_csv(options.out_dir / "sweep_summary.csv", variants, gathered);
    write_json();

    const auto stopped = std::count_if(variants.begin(), variants.end(), [](const VariantRun& v) {
        return v.interrupted || (!v.ok && v.error.empty() && v.exit_code < 0);
    });
    if (stopped > 0) {
        report(options, fmt::format("stopped with {} variant{} to go; continue with: bolus sweep "
                                    "--resume {}",
                                    stopped, stopped == 1 ? "" : "s", options.out_dir.string()));
        return sweep_exit_interrupted;
    }
    const auto failed =
        std::count_if(variants.begin(), variants.end(), [](const VariantRun& v) { return !v.ok; });
    report(options, fmt::format("{} of {} variants ok -> {}", variants.size() - failed,
                                variants.size(), options.out_dir.string()));
    // The sweep's report: every variant's force and work overlaid, a table of key measures.
    try {
        const fs::path index = write_report(options.out_dir, {});
        report(options, fmt::format("report: {}", index.string()));
    } catch (const std::exception& e) {
        report(options, fmt::format("warning: no report: {}", e.what()));
    }
    return failed == 0 ? 0 : sweep_exit_some_failed;
}

}  // namespace bolus
