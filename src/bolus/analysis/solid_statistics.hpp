// Solid statistics: the von Mises stress, plastic strain and damage of solid food particles,
// summarised over a body or an axis-aligned region, as reported for the chewed foods of
// Harrison et al., Eur. Food Res. Technol. 238 (2014) 185-215.
//
// Means are volume-weighted, <q> = sum_i V_i q_i / sum_i V_i (an SPH particle stands for its
// volume V = m / rho, so this is the integral mean of q over the material); maxima are plain
// particle maxima. Runs at output time only, serially.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "bolus/core/vec3.hpp"

namespace bolus {

// A named group of solid particles to report statistics over: a body, a box region, or both.
struct StatGroup {
    std::string name;
    std::int32_t body = -1;     // -1: any solid body
    bool has_box = false;       // when set, only particles with box_min <= x <= box_max
    Vec3 box_min{}, box_max{};  // m, inclusive
};

struct SolidStats {
    std::size_t particles = 0;
    double von_mises_mean = 0, von_mises_max = 0;            // Pa
    double plastic_strain_mean = 0, plastic_strain_max = 0;  // dimensionless
    double damage_mean = 0, damage_max = 0;                  // D in [0, 1]
};

// Borrowed per-particle fields, all of the same length n.
struct StatInput {
    std::span<const Vec3> position;          // m
    std::span<const std::int32_t> body;      // body index per particle
    std::span<const std::uint8_t> is_solid;  // 1 for solid particles
    std::span<const double> volume;          // m / rho, m^3
    std::span<const double> von_mises;       // Pa
    std::span<const double> plastic_strain;  // equivalent plastic strain
    std::span<const double> damage;          // D in [0, 1]
};

// Whether particle i is a solid particle of the group (body and box filters).
bool in_group(const StatInput& in, const StatGroup& group, std::size_t i);

// The group's statistics. An empty group gives zeros and particles = 0; a group whose volumes
// sum to zero falls back to plain means. Throws std::logic_error on mismatched field sizes.
SolidStats solid_statistics(const StatInput& in, const StatGroup& group);

}  // namespace bolus
