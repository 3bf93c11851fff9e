// The `bolus` command line. Exit codes: 0 done, 1 bad input, 2 numerical failure.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "bolus/app/bench.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/geometry/mesh_io.hpp"
#include "bolus/geometry/mesh_report.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/runner.hpp"
#include "bolus/validation/validation.hpp"

namespace {

int run_command(const std::string& scene, const std::string& resume, bolus::RunOptions options,
                const std::vector<std::string>& overrides) {
    bolus::RunResult result;
    if (!resume.empty()) {
        if (!scene.empty() || !overrides.empty())
            throw bolus::InputError(
                "--resume continues a run as it was set up: give no scene and no --set");
        result = bolus::resume_run(resume, options);
    } else {
        if (scene.empty())
            throw bolus::InputError(
                "bolus run: give a scene file or built-in name (see `bolus list`), or --resume "
                "DIR");
        result = bolus::run_scene(bolus::read_scene_source(scene, overrides), options);
    }
    if (!options.quiet)
        fmt::print(
            stderr,
            "done: {} steps, {:.4g} s simulated in {:.1f} s wall, {:.3g} particle-steps/s -> {}\n",
            result.steps, result.simulated_time, result.wall_seconds,
            result.particle_steps_per_second,
            (resume.empty() ? options.out_dir : std::filesystem::path(resume)).string());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"bolus: smoothed particle hydrodynamics of food and saliva in the mouth"};
    app.require_subcommand(1);
    app.set_version_flag("--version", BOLUS_VERSION);

    std::string scene, resume;
    std::vector<std::string> overrides;
    bolus::RunOptions options;
    double end_time = -1;
    int threads = 0;
    auto* run = app.add_subcommand(
        "run", "Run a scene (a TOML file or a built-in name) into an output folder");
    run->add_option("scene", scene, "Scene file or built-in scene name (see `bolus list`)");
    run->add_option("--out,-o", options.out_dir, "Output folder (default: out)");
    run->add_option("--end-time", end_time,
                    "Simulated time to stop at, s (overrides simulation.end_time)");
    run->add_option("--threads,-j", threads, "OpenMP threads (default: all cores)");
    run->add_option("--set", overrides,
                    "Override a scene value: key=value, e.g. fluid[0].viscosity=0.01")
        ->take_all();
    run->add_flag("--quiet,-q", options.quiet, "No progress line");
    run->add_option("--resume", resume,
                    "Continue the run in this output folder from its last checkpoint");

    auto* list = app.add_subcommand("list", "List the built-in scenes");

    std::string group = "fluid";
    bool full = false;
    std::string validate_out = "out/validate";
    auto* validate =
        app.add_subcommand("validate", "Run validation cases and compare with references");
    validate->add_option("group", group, "Group of cases: fluid (default) or solid");
    validate->add_flag("--full", full, "Full-size cases (slower, tighter)");
    validate->add_option("--out,-o", validate_out, "Folder for the cases' outputs");
    validate->add_option("--threads,-j", threads, "OpenMP threads");

    std::string bench_case = "fluid";
    bolus::BenchOptions bench_options;
    auto* bench = app.add_subcommand(
        "bench", "Throughput benchmark: prints particles, particle-steps/s, bytes per particle");
    bench->add_option("case", bench_case, "Benchmark case: fluid (default) or solid");
    bench->add_option("--particles", bench_options.particles, "Approximate particle count");
    bench->add_option("--steps", bench_options.steps, "Time steps to time");
    bench->add_option("--threads,-j", threads, "OpenMP threads");

    std::string mesh_file;
    std::string units = "m";
    auto* mesh_info = app.add_subcommand(
        "mesh-info",
        "Report a mesh: size, units guess, open and non-manifold edges, closed or not");
    mesh_info->add_option("file", mesh_file, "STL, OBJ or PLY file")->required();
    mesh_info->add_option("--units", units, "Units of the file's coordinates: m or mm")
        ->check(CLI::IsMember({"m", "mm"}));

    auto* reference =
        app.add_subcommand("scene-reference", "Print the scene file reference (Markdown)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }

    try {
        bolus::set_thread_count(threads);
        if (*run) {
            if (end_time > 0) options.end_time = end_time;
            return run_command(scene, resume, options, overrides);
        }
        if (*list) {
            for (const auto& name : bolus::builtin_scene_names()) {
                const auto config = bolus::load_scene(name, {});
                fmt::print("{:<20} {}\n", name, config.description);
            }
            return 0;
        }
        if (*validate) {
            const auto results = bolus::run_validation(group, full, validate_out);
            return bolus::print_validation(results, stdout) ? 0 : 2;
        }
        if (*bench) return bolus::run_benchmark(bench_case, bench_options);
        if (*mesh_info) {
            const auto mesh = bolus::load_mesh(mesh_file, units == "mm" ? 1e-3 : 1.0);
            auto report = bolus::analyse_mesh(mesh);
            // The units guess is about the file's own numbers, before --units scales them.
            const auto raw =
                units == "mm" ? bolus::analyse_mesh(bolus::load_mesh(mesh_file, 1.0)) : report;
            report.units_guess = raw.units_guess;
            report.units_explanation = raw.units_explanation;
            fmt::print("{}", bolus::format_report(report));
            return 0;
        }
        if (*reference) {
            fmt::print("{}", bolus::scene_reference_markdown());
            return 0;
        }
    } catch (const bolus::InputError& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 1;
    } catch (const bolus::NumericalError& e) {
        fmt::print(stderr, "\nnumerical failure: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 1;
    }
    return 0;
}
