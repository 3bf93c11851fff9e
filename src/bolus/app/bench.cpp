#include "bolus/app/bench.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <chrono>
#include <cmath>

#include "bolus/core/error.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {
namespace {

// A 3-D dam break in a closed-top tank of mesh walls, with a column of `n` particles.
SceneConfig dam_break_scene(long long n) {
    // Column 0.4 x 0.5 x 0.4 m (a 2 x 2.5 x 2 block), spacing chosen for n particles.
    const double volume = 0.4 * 0.5 * 0.4;
    const double dx = std::cbrt(volume / static_cast<double>(n));
    SceneConfig s;
    s.name = "bench-fluid";
    s.source_file = "bench:fluid";
    s.spacing = dx;
    s.max_speed = std::sqrt(2 * 9.81 * 0.4);
    s.domain_min = {-0.1, -0.1, -0.1};
    s.domain_max = {1.7, 0.6, 0.8};
    FluidConfig water;
    water.name = "water";
    water.region.kind = ShapeConfig::Kind::box;
    water.region.min = {0, 0, 0};
    water.region.max = {0.4, 0.5, 0.4};
    s.fluids.push_back(water);
    WallConfig tank;
    tank.name = "tank";
    tank.box_min = {0, 0, 0};
    tank.box_max = {1.6, 0.5, 0.7};
    tank.flip_normals = true;  // the water is inside
    s.walls.push_back(tank);
    // An obstacle in the flow's path (the classic SPHERIC test 2 block).
    WallConfig block;
    block.name = "obstacle";
    block.box_min = {1.0, 0.2, 0};
    block.box_max = {1.12, 0.3, 0.16};
    block.box_open_faces = {"-z"};
    s.walls.push_back(block);
    return s;
}

long peak_rss_kib() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

}  // namespace

int run_benchmark(const std::string& name, const BenchOptions& options) {
    if (name != "fluid")
        throw InputError(fmt::format("bolus bench: unknown case '{}' (cases: fluid)", name));
    using Clock = std::chrono::steady_clock;
    const auto setup_start = Clock::now();
    Simulation sim(dam_break_scene(options.particles));
    const double setup = std::chrono::duration<double>(Clock::now() - setup_start).count();
    for (int k = 0; k < 5; ++k) sim.step();  // warm-up
    const std::size_t rebuilds0 = sim.neighbour_rebuilds();
    const auto start = Clock::now();
    for (int k = 0; k < options.steps; ++k) sim.step();
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    const double n = static_cast<double>(sim.particles().size());
    fmt::print("case fluid: 3-D dam break, mesh tank and obstacle\n");
    fmt::print("threads {}\n", thread_count());
    fmt::print("particles {}\n", sim.particles().size());
    fmt::print("wall samples {}\n", sim.walls().size());
    fmt::print("steps {}\n", options.steps);
    fmt::print("seconds {:.3f}\n", seconds);
    fmt::print("particle-steps/s {:.4g}\n", n * options.steps / seconds);
    fmt::print("neighbour rebuilds {}\n", sim.neighbour_rebuilds() - rebuilds0);
    fmt::print("pairs per particle {:.1f} (half lists), wall pairs per particle {:.1f}\n",
               static_cast<double>(sim.pair_count()) / n,
               static_cast<double>(sim.wall_pair_count()) / n);
    fmt::print("bytes/particle {}\n", sim.bytes_per_particle());
    fmt::print("peak RSS/particle {:.0f} bytes\n", peak_rss_kib() * 1024.0 / n);
    fmt::print("setup seconds {:.2f}\n", setup);
    fmt::print("simulated time {:.4g} s, dt {:.3g} s\n", sim.time(), sim.time_step());
    return 0;
}

}  // namespace bolus
