// The `bolus` command line. Exit codes: 0 done, 1 bad input, 2 numerical failure, 3 a sweep in
// which some variant failed, 130 a run or sweep stopped by SIGINT or SIGTERM (resumable).
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "bolus/anatomy/anatomy_command.hpp"
#include "bolus/app/bench.hpp"
#include "bolus/app/sweep.hpp"
#include "bolus/core/error.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/geometry/mesh_io.hpp"
#include "bolus/geometry/mesh_report.hpp"
#include "bolus/render/render_command.hpp"
#include "bolus/report/report.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/runner.hpp"
#include "bolus/validation/validation.hpp"

namespace {

// Every run ends with its report (plots, pictures, tables): DIR/report/index.html, also when
// the run broke down (the report then shows it up to the failure).
void write_run_report(const std::filesystem::path& run_dir, bool quiet) {
    try {
        const auto index = bolus::write_report(run_dir, {});
        if (!quiet) fmt::print(stderr, "report: {}\n", index.string());
    } catch (const std::exception& e) {
        fmt::print(stderr, "warning: no report for {}: {}\n", run_dir.string(), e.what());
    }
}

int run_command(const std::string& scene, const std::string& resume, bolus::RunOptions options,
                const std::vector<std::string>& overrides, bool write_report) {
    const std::filesystem::path run_dir =
        resume.empty() ? options.out_dir : std::filesystem::path(resume);
    bolus::RunResult result;
    try {
        if (!resume.empty()) {
            if (!scene.empty() || !overrides.empty())
                throw bolus::InputError(
                    "--resume continues a run as it was set up: give no scene and no --set");
            result = bolus::resume_run(resume, options);
        } else {
            if (scene.empty())
                throw bolus::InputError(
                    "bolus run: give a scene file or built-in name (see `bolus list`), or "
                    "--resume DIR");
            result = bolus::run_scene(bolus::read_scene_source(scene, overrides), options);
        }
    } catch (const bolus::NumericalError&) {
        if (write_report) write_run_report(run_dir, options.quiet);
        throw;
    }
    if (result.interrupted) {
        fmt::print(stderr,
                   "\ninterrupted at t = {:.6g} s after {} steps; a checkpoint was written. "
                   "Continue with: bolus run --resume {}\n",
                   result.simulated_time, result.steps, run_dir.string());
        return 130;  // 128 + SIGINT, as a shell reports an interrupted command
    }
    if (!options.quiet)
        fmt::print(
            stderr,
            "done: {} steps, {:.4g} s simulated in {:.1f} s wall, {:.3g} particle-steps/s -> {}\n",
            result.steps, result.simulated_time, result.wall_seconds,
            result.particle_steps_per_second, run_dir.string());
    if (write_report) write_run_report(run_dir, options.quiet);
    return 0;
}

// A finite number above zero, or with `zero_allowed` at or above it (CLI::PositiveNumber lets nan
// and inf through).
CLI::Validator finite_number(bool zero_allowed) {
    return CLI::Validator(
        [zero_allowed](const std::string& text) -> std::string {
            double value = 0;
            std::size_t used = 0;
            try {
                value = std::stod(text, &used);
            } catch (const std::exception&) {
                used = 0;
            }
            if (used == 0 || used != text.size()) return "expected a number, got '" + text + "'";
            if (std::isfinite(value) && (value > 0 || (zero_allowed && value == 0))) return {};
            return fmt::format("must be a finite number {} 0, got {}",
                               zero_allowed ? "at or above" : "above", text);
        },
        zero_allowed ? "NON-NEGATIVE" : "POSITIVE");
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
                    "Simulated time to stop at, s (overrides simulation.end_time)")
        ->check(finite_number(false));
    run->add_option("--threads,-j", threads, "OpenMP threads (default: all cores)")
        ->check(CLI::Range(0, 1024));
    run->add_option("--set", overrides,
                    "Override a scene value: key=value, e.g. fluid[0].viscosity=0.01")
        ->take_all();
    run->add_flag("--quiet,-q", options.quiet, "No progress line");
    bool no_report = false;
    run->add_flag("--no-report", no_report, "Do not write DIR/report at the end");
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
    validate->add_option("--threads,-j", threads, "OpenMP threads")->check(CLI::Range(0, 1024));

    std::string bench_case = "fluid";
    bolus::BenchOptions bench_options;
    auto* bench = app.add_subcommand(
        "bench", "Throughput benchmark: prints particles, particle-steps/s, bytes per particle");
    bench->add_option("case", bench_case, "Benchmark case: fluid (default) or solid");
    bench->add_option("--particles", bench_options.particles, "Approximate particle count")
        ->check(CLI::Range(1, 1'000'000'000));
    bench->add_option("--steps", bench_options.steps, "Time steps to time")
        ->check(CLI::Range(1, 1'000'000'000));
    bench->add_option("--threads,-j", threads, "OpenMP threads")->check(CLI::Range(0, 1024));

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

    std::string anatomy_out = "out/anatomy";
    std::vector<std::string> anatomy_sets;
    bool anatomy_quiet = false;
    auto* anatomy = app.add_subcommand(
        "anatomy", "Build the procedural mouth and write its parts (STL, OBJ, anatomy.json)");
    anatomy->add_option("--out,-o", anatomy_out, "Output folder (default: out/anatomy)");
    anatomy
        ->add_option("--set", anatomy_sets,
                     "Override a mouth parameter (SI units), e.g. mesh_cell=0.0005")
        ->take_all();
    anatomy->add_flag("--quiet,-q", anatomy_quiet, "No dimension table");

    bolus::SweepOptions sweep_options;
    double sweep_end_time = -1;
    auto* sweep = app.add_subcommand(
        "sweep",
        "Run every [[variant]] of a scene as its own run, a few at a time, and gather "
        "their probes (exit 3 when a variant failed)");
    sweep->add_option("scene", sweep_options.scene,
                      "Scene file or built-in scene name (see `bolus list`)");
    sweep->add_option("--resume", sweep_options.resume,
                      "Continue the stopped sweep in this folder, as it was set up: its ended "
                      "variants kept, its stopped ones from their checkpoints");
    sweep->add_option("--out,-o", sweep_options.out_dir,
                      "Output folder (default: out/<scene name>-sweep)");
    sweep
        ->add_option("--jobs", sweep_options.jobs,
                     "Variants run at once, each with cores / jobs threads (default: 2, or "
                     "the resumed sweep's)")
        ->check(CLI::PositiveNumber);
    sweep
        ->add_option("--end-time", sweep_end_time,
                     "Simulated time to stop every run at, s (overrides simulation.end_time)")
        ->check(finite_number(false));
    sweep
        ->add_option("--set", sweep_options.overrides,
                     "Override a scene value in every variant (before the variant's own): "
                     "key=value")
        ->take_all();
    sweep->add_option("--only", sweep_options.only, "Run only these variants: --only a,b")
        ->delimiter(',');
    sweep
        ->add_option("--add", sweep_options.add,
                     "With --resume: add more of the scene's variants to the sweep and run "
                     "them: --add c,d")
        ->delimiter(',');
    sweep->add_flag("--list", sweep_options.list_only,
                    "Print the variants and their overrides, run nothing");
    sweep->add_flag("--quiet,-q", sweep_options.quiet, "No progress lines");

    std::string report_dir;
    bolus::ReportOptions report_options;
    bool report_no_images = false;
    auto* report = app.add_subcommand(
        "report", "HTML report of a run or sweep folder: plots, tables, snapshots (DIR/report)");
    report
        ->add_option("dir", report_dir,
                     "Run folder (with probes.csv) or sweep folder (with sweep.json)")
        ->required();
    report
        ->add_option("--times", report_options.snapshot_times,
                     "Snapshot times, s: --times 0.2,0.4 (default: four evenly spaced, the last "
                     "at the last frame)")
        ->delimiter(',');
    report
        ->add_option("--fields", report_options.snapshot_fields,
                     "Snapshot fields: --fields von_mises,damage (default: von_mises, "
                     "plastic_strain, damage for solids; speed for fluids)")
        ->delimiter(',');
    report->add_flag("--no-images", report_no_images, "Plots and tables only, no snapshots");

    bolus::RenderCommandArgs render_args;
    double render_time = -1;
    auto* render = app.add_subcommand(
        "render", "PNG pictures (front, side, top) of a run's frame or of a scene at t = 0");
    render
        ->add_option("target", render_args.target,
                     "Run folder (with run.pvd), scene file or built-in scene name")
        ->required();
    render->add_option("--time,-t", render_time, "Frame nearest this time, s (default: the last)")
        ->check(finite_number(true));
    render->add_option("--field,-f", render_args.field,
                       "Colour by this field (default: von_mises where present, else speed)");
    render->add_option("--views", render_args.views, "Comma-separated: front, side, top");
    render->add_option("--out,-o", render_args.out,
                       "Output folder (default: RUN/images or out/<scene>/images)");
    render->add_option("--size", render_args.size, "Picture size WIDTHxHEIGHT (default: 800x600)");
    render->add_option("--range", render_args.range,
                       "Colour range MIN,MAX (default: the field's own)");
    render->add_option("--map", render_args.map, "Colour map: viridis (default) or coolwarm");
    render->add_option("--box", render_args.box,
                       "Fixed framing XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX, m (default: fit)");
    render->add_option("--cut", render_args.cut, "Only a slab AXIS=MIN,MAX, e.g. y=-0.001,0.001");
    render->add_flag("--walls-hide-particles", render_args.walls_hide_particles,
                     "Walls in front of particles hide them (default: particles on top)");
    render->add_option("--set", render_args.overrides, "Override a scene value: key=value")
        ->take_all();

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 1;
    }

    try {
        bolus::set_thread_count(threads);
        if (*run) {
            if (end_time > 0) options.end_time = end_time;
            return run_command(scene, resume, options, overrides, !no_report);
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
        if (*anatomy) {
            bolus::run_anatomy_command(anatomy_out, anatomy_sets, anatomy_quiet);
            return 0;
        }
        if (*sweep) {
            if (sweep_options.resume.empty() && sweep_options.scene.empty())
                throw bolus::InputError(
                    "bolus sweep: give a scene file or built-in name (see `bolus list`), or "
                    "--resume DIR");
            if (!sweep_options.resume.empty() &&
                (!sweep_options.scene.empty() || !sweep_options.overrides.empty() ||
                 !sweep_options.only.empty() || sweep_end_time > 0 || sweep_options.list_only))
                throw bolus::InputError(
                    "--resume continues a sweep as it was set up: give no scene, --set, --only, "
                    "--end-time or --list");
            if (sweep_end_time > 0) sweep_options.end_time = sweep_end_time;
            return bolus::run_sweep(sweep_options);  // 0 all ok, 3 some variant failed
        }
        if (*report) {
            report_options.images = !report_no_images;
            fmt::print("{}\n", bolus::write_report(report_dir, report_options).string());
            return 0;
        }
        if (*render) {
            if (render_time >= 0) render_args.time = render_time;
            return bolus::run_render_command(render_args);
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
