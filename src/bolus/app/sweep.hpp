// `bolus sweep SCENE`: runs every `[[variant]]` of a scene (the scene with that variant's
// `--set` overrides) as its own `bolus run` process, a few at a time, and gathers their probe
// tables into one place, for the paper's parameter studies (K, G, Y, k, position).
//
//   DIR/<variant>/            that variant's `bolus run` folder (probes.csv, frames, ...)
//   DIR/<variant>/log.txt     the child's stdout and stderr
//   DIR/sweep.csv             every variant's probes.csv rows stacked, first column `variant`;
//                             the union of the columns where the variants' headers differ
//   DIR/sweep_summary.csv     one row a variant: status, exit code, wall time, overrides, and
//                             the max, min and final value of every numeric probe column
//   DIR/sweep.json            the scene, the options, and per variant its status and error
//
// A variant whose overrides do not apply to the scene is reported failed without being run; a
// variant whose process fails is reported with its exit code and the end of its log; the other
// variants run to the end either way. A failed run's partial probes.csv rows are gathered too.
// A variant's folder left by an earlier sweep is removed before its run starts.
//
// Exit codes (the return value of run_sweep): 0 every variant ran to the end, 3 at least one
// failed (see sweep_summary.csv); bad input to the sweep itself (no such scene, no variants, an
// unknown name in `only`, bad global overrides) throws InputError, exit 1 in `bolus`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bolus {

struct SweepOptions {
    std::string scene;                   // scene file or built-in name, as `bolus run` takes it
    std::filesystem::path out_dir;       // empty: out/<scene name>-sweep
    int jobs = 2;                        // variants run at once (each gets cores / jobs threads)
    std::optional<double> end_time;      // passed to every run as --end-time
    std::vector<std::string> overrides;  // --set key=value applied to every variant (first)
    std::vector<std::string> only;       // run only these variants (empty: all)
    bool list_only = false;              // print the variants and their overrides, run nothing
    std::filesystem::path executable;    // the bolus binary; empty: this process's own
    bool quiet = false;                  // no progress lines
};

// Exit code of a sweep in which some variant failed (0 done, 1 bad input and 2 numerical
// failure are those of `bolus run`).
inline constexpr int sweep_exit_some_failed = 3;

// Runs the sweep; returns 0 or sweep_exit_some_failed. Throws InputError on bad input to the
// sweep itself (see above), std::runtime_error when an output file cannot be written.
int run_sweep(const SweepOptions& options);

}  // namespace bolus
