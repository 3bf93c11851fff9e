// Fragments of broken solids: the connected pieces that remain once damage has cut the bonds
// between solid particles, as counted in SPH fracture studies (Benz & Asphaug, Comput. Phys.
// Commun. 87 (1995) 253-265, sec. 4: a fragment is a friends-of-friends group of particles
// that are not fully damaged) and in the food breakdown of Harrison et al., Eur. Food Res.
// Technol. 238 (2014) 185-215.
//
// A bond joins particles i and j when both are solid, of the same body, both have D < 1, and
// |x_i - x_j| < support (minimum image along periodic axes). Fragments are the connected
// components of the bond graph, found by union-find with path compression (Tarjan, J. ACM 22
// (1975) 215-225) in O(pairs). Runs serially, at output time only, so the result is the same
// for any thread count.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/neighbours/neighbour_list.hpp"

namespace bolus {

// Borrowed per-particle fields, all of the same length n.
struct FragmentInput {
    std::span<const Vec3> position;          // m
    std::span<const std::int32_t> body;      // body index per particle
    std::span<const double> damage;          // D in [0, 1]
    std::span<const double> volume;          // m / rho, m^3
    std::span<const std::uint8_t> is_solid;  // 1 for solid particles; fluid is ignored
};

struct FragmentSummary {
    std::size_t count = 0;        // fragments with at least min_particles particles
    double largest_fraction = 0;  // largest fragment volume / total solid volume (0 if none)
    std::vector<double> volumes;  // m^3, the counted fragments, largest first
    double dust_volume = 0;       // m^3: fully damaged particles (D >= 1) plus the fragments
                                  // below min_particles
    double solid_volume = 0;      // m^3, all solid particles, damaged or not
};

// A solid particle that can still carry bonds (D < 1; a NaN damage counts as broken).
inline bool is_intact_solid(const FragmentInput& in, std::size_t i) {
    return in.is_solid[i] != 0 && in.damage[i] < 1.0;
}

// Whether an intact bond joins i and j (see the header comment).
bool is_bonded(const FragmentInput& in, std::size_t i, std::size_t j, double support,
               const PeriodicBox& box);

// Labels the fragments: labels[i] = fragment number (0 = largest by volume, ties broken by the
// lowest particle index in the fragment), or -1 for fluid particles, fully damaged particles
// and members of fragments smaller than min_particles (0 counts as 1).
// `pairs` are neighbour lists over the same n positions, built with a radius >= support (half
// lists are enough; full lists give the same result). Listed pairs farther apart than support
// are not bonded. `labels` must have n entries. Throws std::logic_error on mismatched sizes.
FragmentSummary label_fragments(const FragmentInput& in, const NeighbourLists& pairs,
                                double support, const PeriodicBox& box, std::size_t min_particles,
                                std::span<std::int32_t> labels);

}  // namespace bolus
