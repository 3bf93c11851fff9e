#include "bolus/neighbours/occupancy_mask.hpp"

#include <algorithm>
#include <cmath>

#include "bolus/geometry/box.hpp"

namespace bolus {

OccupancyMask::OccupancyMask(std::span<const Vec3> points, double reach,
                             const std::array<bool, 3>& ignored, std::size_t max_cells)
    : ignored_(ignored) {
    if (points.empty()) {
        marked_.assign(1, 0);
        return;
    }
    const Box bounds = bounding_box(points);
    const Vec3 pad{reach, reach, reach};
    origin_ = bounds.min - pad;
    const Vec3 extent = bounds.max + pad - origin_;
    double volume = 1;  // of the axes that count
    int counted = 0;
    for (int a = 0; a < 3; ++a)
        if (!ignored_[a]) {
            volume *= std::max(extent[a], reach);
            ++counted;
        }
    const double per_cell = volume / static_cast<double>(std::max<std::size_t>(max_cells, 1));
    const double side = counted == 0 ? reach : std::max(reach, std::pow(per_cell, 1.0 / counted));
    for (int a = 0; a < 3; ++a) {
        dims_[a] = ignored_[a] ? 1 : std::max(1, static_cast<int>(std::ceil(extent[a] / side)));
        cell_size_[a] = side;
    }
    const std::size_t nx = static_cast<std::size_t>(dims_[0]),
                      ny = static_cast<std::size_t>(dims_[1]);
    const std::size_t cells = nx * ny * static_cast<std::size_t>(dims_[2]);
    std::vector<std::uint8_t> mark(cells, 0), next(cells);
    for (const Vec3& p : points) {
        int c[3];
        for (int a = 0; a < 3; ++a) span(p[a], p[a], a, c[a], c[a]);
        mark[(static_cast<std::size_t>(c[2]) * ny + c[1]) * nx + c[0]] = 1;
    }
    // Cells of at least the reach: what lies within it of a point is in the point's cell or
    // one of its 26 neighbours. Dilated one cell along each axis in turn.
    const std::size_t stride[3] = {1, nx, nx * ny};
    for (int a = 0; a < 3; ++a) {
        if (dims_[a] == 1) continue;
        for (std::size_t c = 0; c < cells; ++c) {
            const int at = static_cast<int>((c / stride[a]) % static_cast<std::size_t>(dims_[a]));
            std::uint8_t any = mark[c];
            if (at > 0) any |= mark[c - stride[a]];
            if (at + 1 < dims_[a]) any |= mark[c + stride[a]];
            next[c] = any;
        }
        mark.swap(next);
    }
    marked_ = std::move(mark);
}

bool OccupancyMask::span(double lo, double hi, int axis, int& first, int& last) const {
    if (ignored_[axis]) {
        first = last = 0;
        return true;
    }
    const double end = origin_[axis] + dims_[axis] * cell_size_[axis];
    if (hi < origin_[axis] || lo > end) return false;
    const auto cell = [&](double x) {
        return std::clamp(static_cast<int>(std::floor((x - origin_[axis]) / cell_size_[axis])), 0,
                          dims_[axis] - 1);
    };
    first = cell(lo);
    last = cell(hi);
    return true;
}

bool OccupancyMask::meets(const Vec3& lo, const Vec3& hi) const {
    int first[3], last[3];
    for (int a = 0; a < 3; ++a)
        if (!span(lo[a], hi[a], a, first[a], last[a])) return false;
    const std::size_t nx = static_cast<std::size_t>(dims_[0]),
                      ny = static_cast<std::size_t>(dims_[1]);
    for (int k = first[2]; k <= last[2]; ++k)
        for (int j = first[1]; j <= last[1]; ++j) {
            const std::size_t row = (static_cast<std::size_t>(k) * ny + j) * nx;
            for (int i = first[0]; i <= last[0]; ++i)
                if (marked_[row + i]) return true;
        }
    return false;
}

}  // namespace bolus
