// A coarse map of where a set of points is: the cells of a uniform grid that lie within a
// reach of some point. At each list build it culls the wall samples, triangle by triangle, to
// those a particle might reach, at a cost set by the triangles and the map, not by the
// million samples of a mouth, nor (as the points' bounding box did) by a few torn particles
// thrown across it.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bolus/core/vec3.hpp"

namespace bolus {

class OccupancyMask {
  public:
    OccupancyMask() = default;
    // Marks every cell within `reach` of one of `points`. The cells are at least `reach` on a
    // side and at most about `max_cells` over the points' bounding box grown by the reach.
    // Along an axis `ignored` marks, everything counts as near (a periodic axis).
    OccupancyMask(std::span<const Vec3> points, double reach, const std::array<bool, 3>& ignored,
                  std::size_t max_cells);

    // Whether the box [lo, hi] meets a marked cell: false guarantees that no point of the box
    // lies within the reach of any of the points.
    bool meets(const Vec3& lo, const Vec3& hi) const;
    bool contains(const Vec3& p) const { return meets(p, p); }

    std::array<int, 3> dims() const { return dims_; }

  private:
    // The cells [first, last] along `axis` that [lo, hi] spans; false when it misses the grid.
    bool span(double lo, double hi, int axis, int& first, int& last) const;

    Vec3 origin_, cell_size_;
    std::array<int, 3> dims_{1, 1, 1};
    std::array<bool, 3> ignored_{false, false, false};
    std::vector<std::uint8_t> marked_;  // by linear cell index, x fastest
};

}  // namespace bolus
