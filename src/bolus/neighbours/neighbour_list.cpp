#include "bolus/neighbours/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <omp.h>

#include "bolus/core/parallel.hpp"

namespace bolus {

void CellGrid::build(std::span<const Vec3> points, double min_cell, const PeriodicBox& box) {
    if (!(min_cell > 0)) throw std::logic_error("CellGrid: cell size must be positive");
    periodic_ = box.periodic;
    const Box spans = grid_bounds(points, min_cell);
    const Vec3 lo = spans.min, hi = spans.max;
    for (int a = 0; a < 3; ++a) {
        if (periodic_[a]) {
            const double L = box.max[a] - box.min[a];
            dims_[a] = std::max(1, static_cast<int>(std::floor(L / min_cell)));
            origin_[a] = box.min[a];
            cell_size_[a] = L / dims_[a];
        } else {
            const double extent = hi[a] - lo[a];
            // Cap the cell count so a few far-flung points cannot blow up the grid's memory.
            dims_[a] = std::clamp(static_cast<int>(std::floor(extent / min_cell)) + 1, 1, 4096);
            origin_[a] = lo[a];
            cell_size_[a] = std::max(min_cell, extent / dims_[a] * (1 + 1e-12));
        }
        inverse_cell_size_[a] = 1 / cell_size_[a];
    }
    const std::size_t cells = static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
    if (cells > (1u << 27)) throw std::runtime_error("CellGrid: too many cells");

    // Counting sort by linear cell index.
    std::vector<std::uint32_t> cell_of(points.size());
    parallel_for(points.size(), [&](std::size_t p) {
        const Vec3& x = points[p];
        cell_of[p] = static_cast<std::uint32_t>(
            linear(cell_coord(x.x, 0), cell_coord(x.y, 1), cell_coord(x.z, 2)));
    });
    cell_start_.assign(cells + 1, 0);
    for (std::uint32_t c : cell_of) ++cell_start_[c + 1];
    for (std::size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    in_cell_order_ = true;
    for (std::uint32_t p = 0; p < points.size(); ++p) {
        const std::uint32_t at = fill[cell_of[p]]++;
        order_[at] = p;
        in_cell_order_ = in_cell_order_ && at == p;
    }
}

void CellGrid::points_now_in_cell_order() {
    for (std::uint32_t p = 0; p < order_.size(); ++p) order_[p] = p;
    in_cell_order_ = true;
}

namespace {

double cells_over(const Box& b, double cell) {
    double cells = 1;
    for (int a = 0; a < 3; ++a) cells *= std::floor((b.max[a] - b.min[a]) / cell) + 1;
    return cells;
}

double cell_budget(std::size_t count) {
    return 8.0 * static_cast<double>(count) + 4096;
}

}  // namespace

Box grid_bounds(std::span<const Vec3> points, double cell) {
    const Box all = bounding_box(points);
    if (cells_over(all, cell) <= cell_budget(points.size())) return all;
    const std::size_t n = points.size(), k = n / 100;
    Box middle;
    std::vector<double> c(n);
    for (int a = 0; a < 3; ++a) {
        for (std::size_t i = 0; i < n; ++i) c[i] = points[i][a];
        std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(k), c.end());
        middle.min[a] = c[k];
        std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(n - 1 - k), c.end());
        middle.max[a] = c[n - 1 - k];
    }
    return middle;
}

double search_cell_size(std::span<const Vec3> points, double radius, const PeriodicBox& box) {
    if (box.any() || points.empty()) return radius;
    const double half = 0.5 * radius;
    return cells_over(grid_bounds(points, half), half) <= cell_budget(points.size()) ? half
                                                                                     : radius;
}

std::vector<std::uint8_t> CellGrid::cells_reaching_points(double radius) const {
    const std::size_t cells = cell_start_.empty() ? 0 : cell_start_.size() - 1;
    std::vector<std::uint8_t> mark(cells, 0), next(cells, 0);
    for (std::size_t c = 0; c < cells; ++c) mark[c] = cell_start_[c + 1] > cell_start_[c];
    // Dilate along each axis in turn by the reach (separable: a box of cells in the end).
    const std::size_t stride[3] = {1, static_cast<std::size_t>(dims_[0]),
                                   static_cast<std::size_t>(dims_[0]) * dims_[1]};
    for (int a = 0; a < 3; ++a) {
        const int reach = static_cast<int>(std::ceil(radius / cell_size_[a]));
        for (std::size_t c = 0; c < cells; ++c) {
            const int at = static_cast<int>((c / stride[a]) % dims_[a]);
            const int lo = std::max(at - reach, 0), hi = std::min(at + reach, dims_[a] - 1);
            std::uint8_t any = 0;
            for (int q = lo; q <= hi && !any; ++q)
                any = mark[c + (static_cast<std::ptrdiff_t>(q) - at) *
                                   static_cast<std::ptrdiff_t>(stride[a])];
            next[c] = any;
        }
        mark.swap(next);
    }
    return mark;
}

template <class Gather>
void NeighbourLists::build_with(std::size_t n, Gather&& gather) {
    // Each thread lists a contiguous block of particles into its own region of indices_,
    // sized from the last build's share plus 10 %; the regions are then closed up in thread
    // order. A region that overflows (the first build, or a sudden change) falls back to two
    // passes: count, prefix-sum, fill. The result does not depend on the thread count.
    const std::size_t threads = static_cast<std::size_t>(omp_get_max_threads());
    // Each thread's block of particles is of about equal work by the last build's lists (a
    // particle's list length plus one), which the sort leaves nearly where they were: equal
    // counts gave the dam break's lower half 58 % of the half lists' time and 67 % of the wall
    // lists'. Equal counts at the first build.
    std::vector<std::size_t> cut(threads + 1);
    const bool have_last = offsets_.size() == n + 1;
    for (std::size_t t = 0; t <= threads; ++t)
        cut[t] = have_last ? balanced_split(t, threads, n,
                                            [&](std::size_t i) {
                                                return static_cast<double>(offsets_[i] + i);
                                            })
                           : n * t / threads;
    offsets_.assign(n + 1, 0);
    std::vector<std::uint64_t> region(threads + 1, 0), used(threads, 0);
    bool overflow = region_share_.size() != threads;  // no last build to size the regions by
    if (!overflow) {
        for (std::size_t t = 0; t < threads; ++t)
            region[t + 1] = region[t] + region_share_[t] + region_share_[t] / 10 + 256;
        indices_.resize(region[threads]);
        const int team = static_cast<int>(threads);
#pragma omp parallel num_threads(team) reduction(|| : overflow)
        {
            const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
            const std::size_t lo = cut[t], hi = cut[t + 1];
            std::uint64_t at = region[t];
            const std::uint64_t end = region[t + 1];
            // A smaller team than asked for would leave blocks unlisted: take the two passes.
            overflow = omp_get_num_threads() != team;
            for (std::size_t i = lo; i < hi && !overflow; ++i) {
                // emit(j, keep) lists j where keep, without a branch on it: a candidate is in
                // range about one time in three, at random, which a branch mispredicts. The
                // slot is written either way and kept only where keep.
                gather(i, [&](std::uint32_t j, bool keep = true) {
                    if (at < end) indices_[at] = j;
                    at += keep;
                });
                overflow = at > end;
                offsets_[i + 1] = at;
            }
            used[t] = at - region[t];
        }
    }
    if (!overflow) {
        // Close the gaps between the regions, in thread order.
        std::uint64_t start = 0;
        for (std::size_t t = 0; t < threads; ++t) {
            const std::size_t lo = cut[t], hi = cut[t + 1];
            const std::uint64_t shift = region[t] - start;
            if (shift > 0) {
                std::copy(indices_.begin() + static_cast<std::ptrdiff_t>(region[t]),
                          indices_.begin() + static_cast<std::ptrdiff_t>(region[t] + used[t]),
                          indices_.begin() + static_cast<std::ptrdiff_t>(start));
                for (std::size_t i = lo; i < hi; ++i) offsets_[i + 1] -= shift;
            }
            start += used[t];
        }
        indices_.resize(start);
    } else {
        parallel_for(n, [&](std::size_t i) {
            std::uint64_t count = 0;
            gather(i, [&](std::uint32_t, bool keep = true) { count += keep; });
            offsets_[i + 1] = count;
        });
        for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
        indices_.resize(offsets_[n]);
        parallel_for(n, [&](std::size_t i) {
            std::uint64_t at = offsets_[i];
            gather(i, [&](std::uint32_t j, bool keep = true) {
                if (keep) indices_[at++] = j;  // the next particle's slot is another thread's
            });
        });
    }
    region_share_.resize(threads);
    for (std::size_t t = 0; t < threads; ++t)
        region_share_[t] = offsets_[cut[t + 1]] - offsets_[cut[t]];
}

void NeighbourLists::sort_each_list() {
    // Cells visited in ascending order over cell-sorted points list each particle's neighbours
    // in order already (unless a periodic image wraps): the test is cheaper than the sort.
    parallel_for(offsets_.size() - 1, [&](std::size_t i) {
        const auto begin = indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[i]);
        const auto end = indices_.begin() + static_cast<std::ptrdiff_t>(offsets_[i + 1]);
        if (!std::is_sorted(begin, end)) std::sort(begin, end);
    });
}

void NeighbourLists::split_by_group(const NeighbourLists& half, std::span<const std::int32_t> group,
                                    NeighbourLists& within, NeighbourLists& across) {
    const std::size_t n = half.offsets_.empty() ? 0 : half.offsets_.size() - 1;
    auto same = [&](std::size_t i, std::uint32_t j) {
        return group[i] >= 0 && group[i] == group[j];
    };
    within.offsets_.assign(n + 1, 0);
    across.offsets_.assign(n + 1, 0);
    // Each thread takes one range of i (about equal pair counts) and counts, then places, the
    // pairs of its range. A half list holds only j > i, so j's full list is: its partners i < j
    // in ascending order (thread by thread, each thread's i ascending), then its own half list.
    // arrived[t][j] counts the partners of j from thread t's range, and then becomes the slot
    // where thread t writes the next of them: the lists are those of a serial pass, bit for bit.
    const std::size_t team = static_cast<std::size_t>(thread_count());
    std::vector<std::vector<std::uint32_t>> arrived(team);
    std::vector<std::uint64_t> own(n);  // then the slot of i's own half list in within
    auto cost_before = [&](std::size_t i) {
        return static_cast<double>(half.listed_before(i)) + static_cast<double>(i);
    };
#pragma omp parallel num_threads(static_cast <int>(team))
    {
        const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
        const std::size_t threads = static_cast<std::size_t>(omp_get_num_threads());
        const std::size_t first = balanced_split(t, threads, n, cost_before);
        const std::size_t last = balanced_split(t + 1, threads, n, cost_before);
        std::vector<std::uint32_t>& mine = arrived[t];
        mine.assign(n, 0);
        for (std::size_t i = first; i < last; ++i) {
            std::uint64_t within_i = 0, across_i = 0;
            for (const std::uint32_t j : half.of(i)) {
                if (same(i, j)) {
                    ++within_i;
                    ++mine[j];
                } else {
                    ++across_i;
                }
            }
            own[i] = within_i;
            across.offsets_[i + 1] = across_i;
        }
#pragma omp barrier
#pragma omp single
        {
            std::uint64_t w = 0, a = 0;
            for (std::size_t j = 0; j < n; ++j) {
                within.offsets_[j] = w;
                for (std::size_t u = 0; u < threads; ++u) {
                    const std::uint32_t count = arrived[u][j];
                    arrived[u][j] = static_cast<std::uint32_t>(w - within.offsets_[j]);
                    w += count;
                }
                const std::uint64_t own_count = own[j];
                own[j] = w;
                w += own_count;
                a += across.offsets_[j + 1];
                across.offsets_[j + 1] = a;
            }
            within.offsets_[n] = w;
            within.indices_.resize(w);
            across.indices_.resize(a);
        }  // the single's implied barrier
        for (std::size_t i = first; i < last; ++i) {
            std::uint64_t o = own[i], a = across.offsets_[i];
            for (const std::uint32_t j : half.of(i)) {
                if (same(i, j)) {
                    within.indices_[within.offsets_[j] + mine[j]++] = static_cast<std::uint32_t>(i);
                    within.indices_[o++] = j;
                } else {
                    across.indices_[a++] = j;
                }
            }
        }
    }
}

void NeighbourLists::build(std::span<const Vec3> points, const CellGrid& grid, double radius,
                           const PeriodicBox& box, bool half) {
    const double r2 = radius * radius;
    const bool periodic = box.any();
    if (half && grid.in_cell_order() && !periodic) {
        // The points of a row of cells are an index range: a half list searches the rows from
        // x's own on, and only j > i.
        build_with(points.size(), [&](std::size_t i, auto&& emit) {
            const Vec3 xi = points[i];
            const std::uint32_t after = static_cast<std::uint32_t>(i) + 1;
            grid.for_each_run_near(xi, radius, /*forward=*/true,
                                   [&](std::uint32_t begin, std::uint32_t end) {
                                       for (std::uint32_t j = std::max(begin, after); j < end; ++j)
                                           emit(j, norm2(xi - points[j]) < r2);
                                   });
        });
        // The rows come in ascending cell order and the points are in cell order: each list
        // is ascending already (tested), and sort_each_list would only check it.
        return;
    } else if (half && grid.in_cell_order()) {
        // The points of a cell are an index range: a half list searches only j > i.
        build_with(points.size(), [&](std::size_t i, auto&& emit) {
            const Vec3 xi = points[i];
            const std::uint32_t after = static_cast<std::uint32_t>(i) + 1;
            grid.for_each_near_cell(xi, [&](std::uint32_t begin, std::uint32_t end) {
                for (std::uint32_t j = std::max(begin, after); j < end; ++j) {
                    const Vec3 r = periodic ? box.separation(xi, points[j]) : xi - points[j];
                    if (norm2(r) < r2) emit(j);
                }
            });
        });
    } else {
        build_with(points.size(), [&](std::size_t i, auto&& emit) {
            const Vec3 xi = points[i];
            grid.for_each_near(xi, [&](std::uint32_t j) {
                if (j == i || (half && j < i)) return;
                const Vec3 r = periodic ? box.separation(xi, points[j]) : xi - points[j];
                if (norm2(r) < r2) emit(j);
            });
        });
    }
    // Sorted neighbour indices: the same lists whatever the grid's visiting order, and
    // ascending memory access in the force loop.
    sort_each_list();
}

void NeighbourLists::build_cross(std::span<const Vec3> points, std::span<const Vec3> others,
                                 std::span<const std::uint32_t> other_ids,
                                 const CellGrid& other_grid, double radius,
                                 const PeriodicBox& box) {
    const double r2 = radius * radius;
    const bool periodic = box.any();
    if (other_grid.in_cell_order() && !periodic) {
        // Most particles are far from every wall: one look-up rules them out. The mask costs a
        // pass over every cell per axis, the search it saves about 25 row look-ups a point, so
        // it is made only where the grid has fewer than four cells a point: a food's few points
        // beside a wall grid stretched by a far-flung particle (the jelly-bean bite at the
        // paper's spacing spent a quarter of its time in the mask) search without it.
        const auto dims = other_grid.dims();
        const bool masked = static_cast<double>(dims[0]) * dims[1] * dims[2] <=
                            4.0 * static_cast<double>(points.size());
        const std::vector<std::uint8_t> reaching =
            masked ? other_grid.cells_reaching_points(radius) : std::vector<std::uint8_t>{};
        build_with(points.size(), [&](std::size_t i, auto&& emit) {
            const Vec3 xi = points[i];
            if (masked && !reaching[other_grid.cell_index(xi)]) return;
            other_grid.for_each_run_near(xi, radius, /*forward=*/false,
                                         [&](std::uint32_t begin, std::uint32_t end) {
                                             for (std::uint32_t k = begin; k < end; ++k)
                                                 emit(other_ids[k], norm2(xi - others[k]) < r2);
                                         });
        });
        sort_each_list();
        return;
    }
    build_with(points.size(), [&](std::size_t i, auto&& emit) {
        const Vec3 xi = points[i];
        other_grid.for_each_near(xi, [&](std::uint32_t k) {
            const Vec3 r = periodic ? box.separation(xi, others[k]) : xi - others[k];
            if (norm2(r) < r2) emit(other_ids[k]);
        });
    });
    sort_each_list();
}

}  // namespace bolus
