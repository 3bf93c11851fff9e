// Neighbour search: a cell grid with a counting sort, and Verlet-style neighbour lists that are
// reused across steps while a skin distance allows.
//
// build() sorts the particles by cell (the caller applies the returned permutation to every
// field through the ParticleStore registry, so the particles stay cache-friendly), then
// gathers, for every particle, all others within the list radius = support + skin. Lists are
// full (each pair in both particles' lists) or half (each pair once, in the list of the
// lower index), for pair sums that use Newton's third law.
// The lists stay valid while no particle has moved more than skin / 2 since the build
// (Verlet 1967; Allen & Tildesley, ch. 5.3).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"

namespace bolus {

// The simulation box: used for periodic wrapping (minimum image) along periodic axes.
struct PeriodicBox {
    Vec3 min, max;
    std::array<bool, 3> periodic{false, false, false};

    bool any() const { return periodic[0] || periodic[1] || periodic[2]; }
    Vec3 length() const { return max - min; }
    // The shortest vector from b to a under the periodic images (r_ab = x_a - x_b).
    Vec3 separation(const Vec3& a, const Vec3& b) const {
        Vec3 r = a - b;
        const Vec3 L = length();
        for (int k = 0; k < 3; ++k)
            if (periodic[k]) r[k] -= L[k] * std::nearbyint(r[k] / L[k]);
        return r;
    }
    // Wraps a position back into the box along periodic axes.
    Vec3 wrap(Vec3 x) const {
        const Vec3 L = length();
        for (int k = 0; k < 3; ++k)
            if (periodic[k]) x[k] -= L[k] * std::floor((x[k] - min[k]) / L[k]);
        return x;
    }
};

// A uniform grid of cubic-ish cells no smaller than a cut-off, over a set of points.
class CellGrid {
  public:
    // Bins `points` into cells of at least `min_cell` on a side. The grid spans
    // grid_bounds(points, min_cell), or the whole box along periodic axes (where it wraps
    // around). Its edge cells reach out to infinity: they hold the points beyond its box too.
    void build(std::span<const Vec3> points, double min_cell, const PeriodicBox& box);

    // Point indices sorted by cell; the points of cell c are sorted()[start(c) .. start(c+1)).
    std::span<const std::uint32_t> sorted() const { return order_; }

    // Calls f(j) for every point j in the 27 cells around x (wrapping along periodic axes).
    // Along a periodic axis with fewer than 3 cells, cells are visited once each.
    template <class F>
    void for_each_near(const Vec3& x, F&& f) const {
        for_each_near_cell(x, [&](std::uint32_t begin, std::uint32_t end) {
            for (std::uint32_t s = begin; s < end; ++s) f(order_[s]);
        });
    }

    // Calls f(begin, end) for each of the 27 cells around x: the cell's points are
    // sorted()[begin .. end).
    template <class F>
    void for_each_near_cell(const Vec3& x, F&& f) const;

    // Calls f(begin, end) for runs of sorted() positions that together hold every point within
    // `radius` of x: along each row of cells (consecutive in x, so consecutive in the sort) that
    // can reach x, the cells that can. With `forward`, only the rows at and after x's own, whose
    // points come after x's cell in the sort (for half lists of points in cell order). Any cell
    // size; cells of radius / 2 test about a third of the points that 27 cells of the radius
    // hold. Not along periodic axes (callers take for_each_near_cell there).
    template <class F>
    void for_each_run_near(const Vec3& x, double radius, bool forward, F&& f) const;

    // For each cell (by linear index), whether for_each_run_near(x, radius, ...) from a point x
    // in it can find any point: some cell within the radius's reach along every axis holds one.
    // A dilation of the occupied cells, so most cells far from every point test false.
    std::vector<std::uint8_t> cells_reaching_points(double radius) const;
    // The linear index of the cell x falls in (clamped to the grid).
    std::size_t cell_index(const Vec3& x) const {
        return linear(cell_coord(x.x, 0), cell_coord(x.y, 1), cell_coord(x.z, 2));
    }

    // The points were permuted by sorted() after build(): the grid now bins them as they are
    // (the same cells, sorted() the identity), without binning them again.
    void points_now_in_cell_order();

    // True when the points were already in cell order (sorted() is 0, 1, 2, ...), so that the
    // points of a cell are the index range [begin, end) itself.
    bool in_cell_order() const { return in_cell_order_; }

    std::array<int, 3> dims() const { return dims_; }

  private:
    // Inline and by a multiplication: the row search calls it twice per row of cells (a call
    // and a division each were 2 % of the fluid bench).
    int cell_coord(double x, int axis) const {
        int c = static_cast<int>(std::floor((x - origin_[axis]) * inverse_cell_size_[axis]));
        if (periodic_[axis]) {
            c %= dims_[axis];
            if (c < 0) c += dims_[axis];
            return c;
        }
        return std::clamp(c, 0, dims_[axis] - 1);
    }
    std::size_t linear(int i, int j, int k) const {
        return (static_cast<std::size_t>(k) * dims_[1] + j) * dims_[0] + i;
    }

    Vec3 origin_;
    Vec3 cell_size_;
    Vec3 inverse_cell_size_;  // 1 / cell_size_
    std::array<int, 3> dims_{1, 1, 1};
    std::array<bool, 3> periodic_{false, false, false};
    std::vector<std::uint32_t> cell_start_;  // dims product + 1
    std::vector<std::uint32_t> order_;
    bool in_cell_order_ = false;
};

// The box a grid of `cell` spans over `points`: their bounding box, or, where that would hold
// more than 8 cells a point (and 4,096), the box of the middle 98 % of the points along each
// axis. A few far-flung points (the torn strands a bite throws out) would otherwise cost the
// grid time and memory in proportion to the box's volume: a bean's 28,000 particles spread
// over the mouth took 1.9 million cells of the radius. Beyond the box they share the edge cells.
Box grid_bounds(std::span<const Vec3> points, double cell);

// The cell size for listing pairs within `radius` among `points`: half the radius (the row
// search then tests about a third of the candidates of 27 cells of the radius), or the radius
// itself along a periodic axis (whose search is the 27 cells) or where half-radius cells over
// grid_bounds would still outnumber the points many times over (points spread thinly).
double search_cell_size(std::span<const Vec3> points, double radius, const PeriodicBox& box);

// Compressed neighbour lists: the neighbours of i are indices()[offsets()[i] .. offsets()[i+1]).
class NeighbourLists {
  public:
    // Lists every j != i of `points` within `radius` of i (minimum image), using a grid built
    // over the same points. With `half`, only j > i: each pair once, for symmetric pair sums.
    void build(std::span<const Vec3> points, const CellGrid& grid, double radius,
               const PeriodicBox& box, bool half = false);

    // Lists, for each of `points`, the `others` (a second set, e.g. wall samples) within
    // `radius`, using a grid built over `others`; `other_ids` maps grid indices to the ids
    // stored in the list.
    void build_cross(std::span<const Vec3> points, std::span<const Vec3> others,
                     std::span<const std::uint32_t> other_ids, const CellGrid& other_grid,
                     double radius, const PeriodicBox& box);

    std::span<const std::uint32_t> of(std::size_t i) const {
        return {indices_.data() + offsets_[i], indices_.data() + offsets_[i + 1]};
    }
    std::span<const std::uint32_t> indices() const { return indices_; }
    // The number of pairs listed for the particles before i (0 for lists never built).
    std::uint64_t listed_before(std::size_t i) const { return offsets_.empty() ? 0 : offsets_[i]; }
    // From half lists, by a label per particle: the pairs of two particles with the same label
    // (>= 0) into `within` as full lists (each pair in both particles' lists, in ascending
    // order), every other pair into `across` as half lists.
    static void split_by_group(const NeighbourLists& half, std::span<const std::int32_t> group,
                               NeighbourLists& within, NeighbourLists& across);
    // Replaces every listed index j by map[j] (renumbering the listed set).
    void remap(std::span<const std::uint32_t> map) {
        for (std::uint32_t& j : indices_) j = map[j];
    }
    std::size_t pair_count() const { return indices_.size(); }
    std::size_t bytes() const {
        return indices_.capacity() * sizeof(std::uint32_t) +
               offsets_.capacity() * sizeof(std::uint64_t);
    }

  private:
    void sort_each_list();  // each particle's list in ascending order
    template <class Gather>
    void build_with(std::size_t n, Gather&& gather);

    std::vector<std::uint64_t> offsets_;
    std::vector<std::uint32_t> indices_;
    // Each thread's share of the pairs at the last build: the next build's regions.
    std::vector<std::uint64_t> region_share_;
};

template <class F>
void CellGrid::for_each_run_near(const Vec3& x, double radius, bool forward, F&& f) const {
    if (order_.empty()) return;
    int c[3], reach[3];
    for (int a = 0; a < 3; ++a) {
        c[a] = cell_coord(x[a], a);
        reach[a] = static_cast<int>(std::ceil(radius / cell_size_[a]));
    }
    // The gap from x to a cell's slab along an axis, shrunk by a hair so that rounding in the
    // cell bounds can only keep a cell, never drop one.
    // The edge cells reach out to infinity (they hold the points beyond the grid's box).
    auto gap = [&](int a, int cell) {
        constexpr double far = std::numeric_limits<double>::infinity();
        const double start = origin_[a] + cell * cell_size_[a];
        const double lo = cell == 0 ? -far : start;
        const double hi = cell == dims_[a] - 1 ? far : start + cell_size_[a];
        return std::max(0.0, std::max(lo - x[a], x[a] - hi) - 1e-9 * cell_size_[a]);
    };
    const double r2 = radius * radius;
    // The squared gaps to the cells along x at offsets -reach .. reach from x's own, once: a
    // row then keeps the cells whose gap leaves room within the radius, counted without a
    // root or a division (the row's ends by the half-width, sqrt(r2 - g2), cost a chain of
    // them per row).
    constexpr int max_reach = 8;
    const int rx = std::min(reach[0], max_reach);
    double gx2[2 * max_reach + 1];
    for (int d = -rx; d <= rx; ++d) {
        const double g = gap(0, c[0] + d);
        gx2[d + max_reach] = g * g;
    }
    const int k_lo = std::max(forward ? c[2] : c[2] - reach[2], 0);
    const int k_hi = std::min(c[2] + reach[2], dims_[2] - 1);
    for (int k = k_lo; k <= k_hi; ++k) {
        const double gz = gap(2, k), gz2 = gz * gz;
        if (gz2 >= r2) continue;
        const int j_lo = std::max(forward && k == c[2] ? c[1] : c[1] - reach[1], 0);
        const int j_hi = std::min(c[1] + reach[1], dims_[1] - 1);
        for (int j = j_lo; j <= j_hi; ++j) {
            const double gy = gap(1, j), g2 = gy * gy + gz2;
            if (g2 >= r2) continue;
            // Along the row, the cells within the half-width the other two gaps leave.
            int i_lo, i_hi;
            if (reach[0] <= max_reach) {
                const double room = r2 - g2;
                int left = 0, right = 0;  // cells at each end whose gap alone is too far
                for (int d = 1; d <= rx; ++d) {
                    left += gx2[max_reach - d] >= room;
                    right += gx2[max_reach + d] >= room;
                }
                i_lo = std::max(c[0] - rx + left, 0);
                i_hi = std::min(c[0] + rx - right, dims_[0] - 1);
            } else {
                const double w = std::sqrt(r2 - g2) + 1e-9 * cell_size_[0];
                i_lo = cell_coord(x.x - w, 0);
                i_hi = cell_coord(x.x + w, 0);
            }
            f(cell_start_[linear(i_lo, j, k)], cell_start_[linear(i_hi, j, k) + 1]);
        }
    }
}

template <class F>
void CellGrid::for_each_near_cell(const Vec3& x, F&& f) const {
    if (order_.empty()) return;
    int c[3];
    for (int a = 0; a < 3; ++a) c[a] = cell_coord(x[a], a);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        if (periodic_[a] && dims_[a] < 3) {
            lo[a] = 0;
            hi[a] = dims_[a] - 1;
        } else {
            lo[a] = c[a] - 1;
            hi[a] = c[a] + 1;
        }
    }
    for (int k = lo[2]; k <= hi[2]; ++k) {
        int kk = k;
        if (periodic_[2])
            kk = (k + dims_[2]) % dims_[2];
        else if (k < 0 || k >= dims_[2])
            continue;
        for (int j = lo[1]; j <= hi[1]; ++j) {
            int jj = j;
            if (periodic_[1])
                jj = (j + dims_[1]) % dims_[1];
            else if (j < 0 || j >= dims_[1])
                continue;
            for (int i = lo[0]; i <= hi[0]; ++i) {
                int ii = i;
                if (periodic_[0])
                    ii = (i + dims_[0]) % dims_[0];
                else if (i < 0 || i >= dims_[0])
                    continue;
                const std::size_t cell = linear(ii, jj, kk);
                f(cell_start_[cell], cell_start_[cell + 1]);
            }
        }
    }
}

}  // namespace bolus
