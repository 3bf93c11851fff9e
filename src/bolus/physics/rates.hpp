// The rates of change of every particle (density rate, acceleration) from its neighbours and
// the wall samples near it: the one pass over pairs per step.
//
// Particle pairs: paper eqs. 1-2 (fluid_pair.hpp). Particle-wall pairs: the penalty of
// wall_penalty.hpp in place of the pressure term, and the viscous term of eq. 2 with the
// wall's velocity (no-slip), a wall sample counting as a particle of the fluid's rest density
// and mass rho0 A_k dx (one layer of thickness dx behind area A_k).
// Optional, off unless the scene asks: density diffusion (delta-SPH, Molteni & Colagrossi
// 2009) and XSPH drift (Monaghan 1989).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/kernels/kernel.hpp"
#include "bolus/neighbours/neighbour_list.hpp"
#include "bolus/physics/wall_penalty.hpp"

namespace bolus {

struct ParticleView {
    std::span<const Vec3> position, velocity;
    std::span<const double> density, pressure, mass, viscosity, rest_density;
};

struct WallView {
    std::span<const Vec3> position, velocity, normal;
    std::span<const double> area, edge_clearance;
    std::span<const std::uint32_t> body, triangle;
    // Per body: current vertices and triangles (the penalty measures distance to the triangle).
    std::vector<std::span<const Vec3>> vertices;
    std::vector<std::span<const std::array<std::uint32_t, 3>>> triangles;
    std::size_t body_count = 0;
    std::vector<Vec3> torque_points;  // one per body
};

struct RateSettings {
    KernelKind kernel = KernelKind::cubic_spline;
    double h = 0;            // smoothing length
    double spacing = 0;      // dx
    double sound_speed = 0;  // c
    Vec3 gravity;            // plus any body force
    PenaltyParams penalty{};
    double density_diffusion = 0;  // delta; 0 off
    double xsph = 0;               // epsilon; 0 off
    PeriodicBox box;
};

struct Rates {
    std::span<Vec3> acceleration;
    std::span<double> density_rate;
    std::span<Vec3> xsph_drift;  // filled only when settings.xsph > 0
    // Reaction on each wall body (the negative of what its samples did to the particles).
    std::vector<Vec3> wall_force, wall_torque;
};

// Buffers evaluate_rates reuses from step to step.
struct RateWorkspace {
    // What a pair needs of each particle, packed so that one neighbour is one or two cache
    // lines instead of six arrays.
    struct PairState {
        Vec3 x, v;
        double p_over_rho2, rho, m, mu;
    };
    // One thread's sums of the symmetric pair terms.
    struct Accumulator {
        std::vector<Vec3> acceleration, drift;
        std::vector<double> density_rate;
        std::vector<Vec3> force, torque;  // per wall body
    };
    std::vector<PairState> state;
    std::vector<Accumulator> sums;
};

// `pairs` are half lists (NeighbourLists::build with half = true): each pair once, its
// contribution added to both particles (Newton's third law), so each pair costs one kernel
// evaluation. Each thread sums into its own buffer and the buffers are added in thread order:
// the result is the same for the same thread count.
void evaluate_rates(const ParticleView& particles, const NeighbourLists& pairs,
                    const WallView& walls, const NeighbourLists& wall_pairs,
                    const RateSettings& settings, Rates& rates, RateWorkspace& work);

}  // namespace bolus
