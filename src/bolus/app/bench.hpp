// `bolus bench CASE`: throughput benchmarks that print their figures (never timed tests).
#pragma once

#include <string>

namespace bolus {

struct BenchOptions {
    long long particles =
        0;            // approximate particle count; 0: the case's own (fluid 210,000, solid 32,000)
    int steps = 200;  // steps timed (after a few warm-up steps)
};

// Runs the case and prints `particles N`, `particle-steps/s X`, `bytes/particle B` and more.
// Returns the process exit code.
int run_benchmark(const std::string& name, const BenchOptions& options);

}  // namespace bolus
