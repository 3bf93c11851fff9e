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
// sweep.json is written when the sweep starts (every variant "pending") and again as each
// variant ends, so a sweep folder always says how far the sweep got. SIGINT or SIGTERM to the
// sweep (or request_sweep_stop) passes the stop to the running variants, each of which writes a
// checkpoint and stops ("interrupted"), starts no more, and returns sweep_exit_interrupted.
// `bolus sweep --resume DIR` then continues the sweep as it was set up (its scene, overrides,
// end time and variants, from DIR/sweep.json): it keeps the variants that ended (ok or
// failed), continues each interrupted one from its last checkpoint (`bolus run --resume`, its
// log appended to), and runs the rest from the start. With `add`, the scene's variants of those
// names join the sweep as pending (a sweep started with --only grows by the rest).
//
// Exit codes (the return value of run_sweep): 0 every variant ran to the end, 3 at least one
// failed (see sweep_summary.csv); bad input to the sweep itself (no such scene, no variants, an
// unknown name in `only` or `add`, a name in `add` already in the sweep, bad global overrides)
// throws InputError, exit 1 in `bolus`.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bolus {

struct SweepOptions {
    std::string scene;              // scene file or built-in name, as `bolus run` takes it
    std::filesystem::path out_dir;  // empty: out/<scene name>-sweep
    std::filesystem::path resume;   // continue the sweep in this folder (scene etc. unused)
    int jobs = 0;  // variants run at once (each gets cores / jobs threads); 0: 2, or on resume
                   // the sweep's own
    std::optional<double> end_time;      // passed to every run as --end-time
    std::vector<std::string> overrides;  // --set key=value applied to every variant (first)
    std::vector<std::string> only;       // run only these variants (empty: all)
    std::vector<std::string> add;        // (resume) more of the scene's variants, run as pending
    bool list_only = false;              // print the variants and their overrides, run nothing
    std::filesystem::path executable;    // the bolus binary; empty: this process's own
    bool quiet = false;                  // no progress lines
};

// Exit code of a sweep in which some variant failed (0 done, 1 bad input and 2 numerical
// failure are those of `bolus run`).
inline constexpr int sweep_exit_some_failed = 3;
// Exit code of a sweep that was asked to stop (128 + SIGINT, as `bolus run`'s).
inline constexpr int sweep_exit_interrupted = 130;

// Asks a running sweep to stop, as SIGINT and SIGTERM do (async-signal-safe).
void request_sweep_stop();

// Runs the sweep, or with options.resume continues one; returns 0, sweep_exit_some_failed or
// sweep_exit_interrupted. Throws InputError on bad input to the sweep itself (see above; on
// resume also a folder without a readable sweep.json), std::runtime_error when an output file
// cannot be written.
int run_sweep(const SweepOptions& options);

}  // namespace bolus
