// The global cubic particle lattice of spacing dx: node i on each axis sits at (i + 0.5) dx.
// Every fill uses the same lattice, so blocks filled separately (two boxes side by side) tile
// without overlap or gap.
#pragma once

#include <array>
#include <cstdint>

#include "bolus/geometry/box.hpp"

namespace bolus {

struct LatticeRange {
    std::int64_t first = 0;  // lowest node index
    std::int64_t count = 0;  // number of nodes
};

struct LatticeBlock {
    double dx = 0;
    std::array<LatticeRange, 3> axes;  // x, y, z
};

inline double lattice_coordinate(std::int64_t i, double dx) {
    return (static_cast<double>(i) + 0.5) * dx;
}

// Nodes i with lo <= (i + 0.5) dx <= hi.
LatticeRange lattice_range(double lo, double hi, double dx);

// The nodes inside `box`. Throws InputError when dx is not positive or the block would hold
// more than 2^31 nodes (almost certainly a unit mistake).
LatticeBlock lattice_block(const Box& box, double dx);

inline std::int64_t node_count(const LatticeBlock& block) {
    return block.axes[0].count * block.axes[1].count * block.axes[2].count;
}

}  // namespace bolus
