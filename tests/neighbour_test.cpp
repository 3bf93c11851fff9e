// Neighbour lists against a brute-force search, with and without periodic axes, and the
// cell sort's permutation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "bolus/core/parallel.hpp"
#include "bolus/neighbours/neighbour_list.hpp"
#include "bolus/neighbours/occupancy_mask.hpp"

using namespace bolus;

namespace {

std::vector<Vec3> random_points(std::size_t n, Vec3 lo, Vec3 hi, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<Vec3> p(n);
    for (auto& x : p)
        x = {lo.x + u(rng) * (hi.x - lo.x), lo.y + u(rng) * (hi.y - lo.y),
             lo.z + u(rng) * (hi.z - lo.z)};
    return p;
}

void expect_matches_brute_force(const std::vector<Vec3>& points, double radius,
                                const PeriodicBox& box) {
    CellGrid grid;
    grid.build(points, radius, box);
    NeighbourLists lists;
    lists.build(points, grid, radius, box);
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::set<std::uint32_t> expected;
        for (std::size_t j = 0; j < points.size(); ++j)
            if (j != i && norm2(box.separation(points[i], points[j])) < radius * radius)
                expected.insert(static_cast<std::uint32_t>(j));
        const auto got = lists.of(i);
        std::set<std::uint32_t> actual(got.begin(), got.end());
        ASSERT_EQ(actual.size(), got.size()) << "duplicate neighbour of " << i;
        ASSERT_EQ(actual, expected) << "particle " << i;
    }
}

// `points` put in the order of `grid`'s cells (as the simulation sorts them), with the grid
// rebuilt over them.
std::vector<Vec3> sort_into_cells(const std::vector<Vec3>& points, double cell,
                                  const PeriodicBox& box, CellGrid& grid) {
    grid.build(points, cell, box);
    std::vector<Vec3> sorted;
    for (std::uint32_t k : grid.sorted()) sorted.push_back(points[k]);
    grid.build(sorted, cell, box);
    return sorted;
}

}  // namespace

TEST(Neighbours, MatchBruteForce) {
    const auto points = random_points(1500, {0, 0, 0}, {1, 0.6, 0.4}, 1);
    expect_matches_brute_force(points, 0.09, PeriodicBox{{0, 0, 0}, {1, 0.6, 0.4}});
}

TEST(Neighbours, MatchBruteForcePeriodic) {
    const auto points = random_points(1500, {0, 0, 0}, {1, 0.6, 0.4}, 2);
    expect_matches_brute_force(points, 0.09,
                               PeriodicBox{{0, 0, 0}, {1, 0.6, 0.4}, {true, false, true}});
}

// Points in cell order (the simulation sorts them so) take the half lists' index-range search;
// later builds reuse the last build's per-thread sizes, and a build that outgrows them (here a
// denser cloud) falls back to counting first. Every build must list exactly the pairs.
TEST(Neighbours, HalfListsOfCellOrderedPointsMatchBruteForceAcrossRebuilds) {
    const PeriodicBox box{{0, 0, 0}, {0.6, 0.5, 0.4}, {true, false, false}};
    const double radius = 0.07;
    NeighbourLists half;
    for (const auto& [n, seed] : {std::pair{1200, 3u}, {1200, 4u}, {3000, 5u}, {900, 6u}}) {
        auto points = random_points(static_cast<std::size_t>(n), box.min, box.max, seed);
        CellGrid grid;
        const auto sorted = sort_into_cells(points, radius, box, grid);
        ASSERT_TRUE(grid.in_cell_order());
        half.build(sorted, grid, radius, box, true);
        std::size_t pairs = 0;
        for (std::size_t i = 0; i < sorted.size(); ++i) {
            std::set<std::uint32_t> expected;
            for (std::size_t j = i + 1; j < sorted.size(); ++j)
                if (norm2(box.separation(sorted[i], sorted[j])) < radius * radius)
                    expected.insert(static_cast<std::uint32_t>(j));
            const auto got = half.of(i);
            ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected)
                << "particle " << i << " of " << n;
            ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
            pairs += expected.size();
        }
        EXPECT_EQ(half.pair_count(), pairs);
    }
}

TEST(Neighbours, HalfListsHoldEachPairOnce) {
    const auto points = random_points(800, {0, 0, 0}, {0.5, 0.5, 0.5}, 9);
    const PeriodicBox box{{0, 0, 0}, {0.5, 0.5, 0.5}, {true, true, false}};
    CellGrid grid;
    grid.build(points, 0.08, box);
    NeighbourLists full, half;
    full.build(points, grid, 0.08, box);
    half.build(points, grid, 0.08, box, true);
    EXPECT_EQ(2 * half.pair_count(), full.pair_count());
    for (std::size_t i = 0; i < points.size(); ++i) {
        std::set<std::uint32_t> expected;
        for (std::uint32_t j : full.of(i))
            if (j > i) expected.insert(j);
        const auto got = half.of(i);
        ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected);
    }
}

// The split by body: `within` holds each same-label pair in both particles' lists, ascending;
// `across` every other pair once, as in the half list. The split runs in parallel: its lists
// must be exactly these at every thread count (a partner placed in the wrong thread's slots,
// or two threads' partners out of order, breaks the ascending order or the sets).
TEST(Neighbours, SplitByGroupGivesFullListsWithinAndHalfListsAcrossAtAnyThreadCount) {
    const PeriodicBox box{{0, 0, 0}, {0.6, 0.5, 0.4}, {false, false, false}};
    const double radius = 0.07;
    CellGrid grid;
    const auto points =
        sort_into_cells(random_points(2500, box.min, box.max, 12), radius, box, grid);
    NeighbourLists half;
    half.build(points, grid, radius, box, true);
    const std::size_t n = points.size();
    std::vector<std::int32_t> group(n);
    for (std::size_t i = 0; i < n; ++i)  // three bodies and some fluid (-1)
        group[i] = points[i].y > 0.4 ? -1 : static_cast<std::int32_t>(points[i].x / 0.21);
    std::vector<std::vector<std::uint32_t>> within_expected(n), across_expected(n);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j < n; ++j) {
            if (j == i || norm2(points[i] - points[j]) >= radius * radius) continue;
            if (group[i] >= 0 && group[i] == group[j])
                within_expected[i].push_back(static_cast<std::uint32_t>(j));
            else if (j > i)
                across_expected[i].push_back(static_cast<std::uint32_t>(j));
        }
    const int threads_before = thread_count();
    for (const int threads : {1, 2, 3}) {
        set_thread_count(threads);
        NeighbourLists within, across;
        NeighbourLists::split_by_group(half, group, within, across);
        for (std::size_t i = 0; i < n; ++i) {
            const auto w = within.of(i), a = across.of(i);
            ASSERT_EQ(std::vector<std::uint32_t>(w.begin(), w.end()), within_expected[i])
                << "particle " << i << ", " << threads << " threads";
            ASSERT_EQ(std::vector<std::uint32_t>(a.begin(), a.end()), across_expected[i])
                << "particle " << i << ", " << threads << " threads";
        }
    }
    set_thread_count(threads_before);
}

TEST(Neighbours, PeriodicAxisWithFewCells) {
    // Only two cells across the periodic axis: each cell must still be visited once.
    const auto points = random_points(400, {0, 0, 0}, {0.25, 1, 1}, 3);
    expect_matches_brute_force(points, 0.1,
                               PeriodicBox{{0, 0, 0}, {0.25, 1, 1}, {true, false, false}});
}

TEST(Neighbours, SortedOrderIsAPermutationGroupedByCell) {
    const auto points = random_points(2000, {-1, -1, -1}, {1, 1, 1}, 4);
    CellGrid grid;
    grid.build(points, 0.2, PeriodicBox{});
    const auto order = grid.sorted();
    std::vector<std::uint32_t> sorted(order.begin(), order.end());
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t i = 0; i < sorted.size(); ++i) ASSERT_EQ(sorted[i], i);
}

TEST(Neighbours, CrossListFindsWallSamples) {
    const auto particles = random_points(300, {0, 0, 0}, {1, 1, 1}, 5);
    const auto samples = random_points(500, {-0.2, -0.2, -0.2}, {1.2, 1.2, 1.2}, 6);
    std::vector<std::uint32_t> ids(samples.size());
    for (std::uint32_t k = 0; k < ids.size(); ++k) ids[k] = 1000 + k;
    CellGrid grid;
    grid.build(samples, 0.15, PeriodicBox{});
    NeighbourLists lists;
    lists.build_cross(particles, samples, ids, grid, 0.15, PeriodicBox{});
    for (std::size_t i = 0; i < particles.size(); ++i) {
        std::size_t expected = 0;
        for (const Vec3& s : samples) expected += norm2(particles[i] - s) < 0.15 * 0.15;
        ASSERT_EQ(lists.of(i).size(), expected);
        for (std::uint32_t k : lists.of(i)) ASSERT_LT(norm(particles[i] - samples[k - 1000]), 0.15);
    }
}

TEST(Neighbours, BalancedSplitGivesEachThreadAnEqualShareOfTheListedPairs) {
    // Points packed densely at one end and sparsely at the other: equal index ranges would
    // give the first thread most of the pairs.
    std::vector<Vec3> pts;
    for (int i = 0; i < 2000; ++i) pts.push_back({i < 1000 ? 0.001 * i : 1.0 + 0.01 * i, 0, 0});
    const double radius = 0.02;
    CellGrid grid;
    grid.build(pts, radius, PeriodicBox{});
    NeighbourLists lists;
    lists.build(pts, grid, radius, PeriodicBox{}, /*half=*/true);
    auto cost_before = [&](std::size_t i) { return static_cast<double>(lists.listed_before(i)); };
    const std::size_t n = pts.size();
    const double total = cost_before(n);
    for (std::size_t threads : {1u, 2u, 3u, 7u}) {
        std::size_t previous = 0;
        for (std::size_t t = 0; t <= threads; ++t) {
            const std::size_t at = balanced_split(t, threads, n, cost_before);
            EXPECT_GE(at, previous);
            previous = at;
            if (t == 0) {
                EXPECT_EQ(at, 0u);
            }
            if (t == threads) {
                EXPECT_EQ(at, n);
            }
            if (t > 0 && t < threads) {
                // The cut lands where the pairs before it first reach t / threads of them.
                const double goal = total * static_cast<double>(t) / threads;
                EXPECT_GE(cost_before(at), goal);
                EXPECT_LT(cost_before(at - 1), goal);
            }
        }
    }
    // Two threads: the cut falls inside the dense half, not at its end.
    EXPECT_LT(balanced_split(1, 2, n, cost_before), 1000u);
}

// Without periodic axes the searches walk rows of cells trimmed to the radius
// (CellGrid::for_each_run_near), for any cell size: the simulation uses half the radius.
TEST(Neighbours, RowSearchesMatchBruteForceForCellsSmallerThanTheRadius) {
    const PeriodicBox box{};
    const double radius = 0.07;
    for (const double cell : {radius, radius / 2, radius / 3, 0.37 * radius}) {
        const auto points = random_points(2000, {0, 0, 0}, {0.6, 0.5, 0.4}, 11);
        CellGrid grid;
        const auto sorted = sort_into_cells(points, cell, box, grid);
        ASSERT_TRUE(grid.in_cell_order());
        NeighbourLists half;
        half.build(sorted, grid, radius, box, true);
        // A second build cuts the threads' blocks by the first one's list lengths, and the
        // regions are sized from its shares: the same lists either way.
        const std::vector<std::uint32_t> first(half.indices().begin(), half.indices().end());
        half.build(sorted, grid, radius, box, true);
        ASSERT_TRUE(
            std::equal(first.begin(), first.end(), half.indices().begin(), half.indices().end()));
        for (std::size_t i = 0; i < sorted.size(); ++i) {
            std::set<std::uint32_t> expected;
            for (std::size_t j = i + 1; j < sorted.size(); ++j)
                if (norm2(sorted[i] - sorted[j]) < radius * radius)
                    expected.insert(static_cast<std::uint32_t>(j));
            const auto got = half.of(i);
            ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected)
                << "particle " << i << ", cell " << cell;
            // Ascending by construction (the rows are searched in cell order), not by a sort.
            ASSERT_TRUE(std::is_sorted(got.begin(), got.end())) << "particle " << i;
        }

        // Samples on a slab in cell order, queried from points that reach beyond it on every
        // side (clamped into its edge cells), ids given in an arbitrary order.
        auto samples = random_points(1500, {0.1, 0.1, 0.15}, {0.5, 0.4, 0.2}, 12);
        CellGrid sample_grid;
        sample_grid.build(samples, cell, box);
        std::vector<Vec3> in_order;
        std::vector<std::uint32_t> ids;
        for (std::uint32_t k : sample_grid.sorted()) {
            in_order.push_back(samples[k]);
            ids.push_back(7 * k + 3);
        }
        sample_grid.build(in_order, cell, box);
        ASSERT_TRUE(sample_grid.in_cell_order());
        // 1,500 queries take the mask of the cells that reach a sample, 30 (fewer than a
        // quarter of the grid's cells) search without it.
        for (const std::size_t count : {std::size_t{1500}, std::size_t{30}}) {
            const auto queries = random_points(count, {-0.05, -0.05, 0}, {0.65, 0.55, 0.4}, 13);
            NeighbourLists cross;
            cross.build_cross(queries, in_order, ids, sample_grid, radius, box);
            std::size_t found = 0;
            for (std::size_t i = 0; i < queries.size(); ++i) {
                std::set<std::uint32_t> expected;
                for (std::size_t k = 0; k < in_order.size(); ++k)
                    if (norm2(queries[i] - in_order[k]) < radius * radius) expected.insert(ids[k]);
                const auto got = cross.of(i);
                ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected)
                    << "query " << i << " of " << count << ", cell " << cell;
                found += expected.size();
            }
            EXPECT_GT(found, count / 2) << count;  // the queries do reach the slab
        }
    }
}

TEST(Neighbours, SearchCellsAreHalfTheRadiusUnlessThePointsAreSpreadThinly) {
    const double radius = 0.01;
    auto points = random_points(5000, {0, 0, 0}, {0.1, 0.1, 0.1}, 21);
    EXPECT_EQ(search_cell_size(points, radius, PeriodicBox{}), 0.5 * radius);
    // Periodic axes take the 27-cell search, whose cells are the radius.
    EXPECT_EQ(search_cell_size(points, radius,
                               PeriodicBox{{0, 0, 0}, {0.1, 0.1, 0.1}, {false, true, false}}),
              radius);
    // One point a metre off: the grid spans the middle 98 % of the points along each axis, not
    // 200^3 = 8e6 half-radius cells for 5,001 points, and the cells stay half the radius.
    points.push_back({1.0, 1.0, 1.0});
    EXPECT_EQ(search_cell_size(points, radius, PeriodicBox{}), 0.5 * radius);
    const Box spans = grid_bounds(points, 0.5 * radius);
    EXPECT_LT(spans.max.x, 0.1);
    EXPECT_GT(spans.max.x, 0.09);
    // Points spread thinly over the whole metre: the cells are the radius.
    const auto thin = random_points(2000, {0, 0, 0}, {1, 1, 1}, 22);
    EXPECT_EQ(search_cell_size(thin, radius, PeriodicBox{}), radius);
}

// Torn particles thrown across the mouth: the grid spans the bulk, and the far points share its
// edge cells, which reach out to infinity. Every pair is still found: among the far points,
// between them and the bulk, and of the wall samples both reach.
TEST(Neighbours, FarFlungPointsInTheEdgeCellsKeepTheirPairs) {
    const PeriodicBox box{};
    const double radius = 0.02;
    auto points = random_points(3000, {0, 0, 0}, {0.1, 0.08, 0.06}, 31);
    // 30 strays in clusters of three a little apart, far off on every side (1 % of the
    // points, beyond the middle 98 % along some axis).
    const auto centres = random_points(10, {-1, -1, -1}, {1, 1, 1}, 32);
    for (const Vec3& c : centres)
        for (int k = 0; k < 3; ++k) points.push_back(c + Vec3{0.006 * k, -0.004 * k, 0.003 * k});
    // and a few just beyond the bulk, reaching into it
    for (int k = 0; k < 5; ++k) points.push_back({0.1 + 0.004 * k, 0.04, 0.03});
    const double cell = search_cell_size(points, radius, box);
    EXPECT_EQ(cell, 0.5 * radius);
    CellGrid grid;
    const auto sorted = sort_into_cells(points, cell, box, grid);
    ASSERT_TRUE(grid.in_cell_order());
    EXPECT_LT(static_cast<double>(grid.dims()[0]) * grid.dims()[1] * grid.dims()[2],
              8.0 * points.size() + 4096);
    NeighbourLists half;
    half.build(sorted, grid, radius, box, true);
    std::size_t far_pairs = 0;
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        std::set<std::uint32_t> expected;
        for (std::size_t j = i + 1; j < sorted.size(); ++j)
            if (norm2(sorted[i] - sorted[j]) < radius * radius) {
                expected.insert(static_cast<std::uint32_t>(j));
                far_pairs += std::abs(sorted[i].x) > 0.5 || std::abs(sorted[i].y) > 0.5;
            }
        const auto got = half.of(i);
        ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected) << "point " << i;
    }
    EXPECT_GT(far_pairs, 10u);  // the clusters' own pairs are among them

    // The points as wall samples, queried by the points themselves (the wall lists).
    std::vector<std::uint32_t> ids(sorted.size());
    for (std::uint32_t k = 0; k < ids.size(); ++k) ids[k] = k;
    NeighbourLists cross;
    cross.build_cross(sorted, sorted, ids, grid, radius, box);
    for (std::size_t i = 0; i < sorted.size(); ++i) {
        std::set<std::uint32_t> expected;
        for (std::size_t k = 0; k < sorted.size(); ++k)
            if (norm2(sorted[i] - sorted[k]) < radius * radius)
                expected.insert(static_cast<std::uint32_t>(k));
        const auto got = cross.of(i);
        ASSERT_EQ(std::set<std::uint32_t>(got.begin(), got.end()), expected) << "query " << i;
    }
}

// The wall samples' culling map: nothing within the reach of a point is ever left out, and
// most of what is far is.
TEST(Neighbours, OccupancyMaskKeepsEverythingWithinReachOfAPoint) {
    const double reach = 0.02;
    auto points = random_points(2000, {0, 0, 0}, {0.1, 0.08, 0.06}, 41);
    for (const Vec3& c : random_points(10, {-1, -1, -1}, {1, 1, 1}, 42)) points.push_back(c);
    const OccupancyMask mask(points, reach, {false, false, false}, 8 * points.size() + 4096);
    const auto probes = random_points(20000, {-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1}, 43);
    std::size_t near = 0, kept_far = 0;
    for (const Vec3& q : probes) {
        double closest = 1e300;
        for (const Vec3& p : points) closest = std::min(closest, norm2(q - p));
        if (closest <= reach * reach) {
            ++near;
            ASSERT_TRUE(mask.contains(q)) << q.x << " " << q.y << " " << q.z;
        } else {
            kept_far += mask.contains(q);
        }
    }
    // And near the bulk, where the random probes rarely fall.
    for (const Vec3& q : random_points(5000, {-0.03, -0.03, -0.03}, {0.13, 0.11, 0.09}, 44)) {
        double closest = 1e300;
        for (const Vec3& p : points) closest = std::min(closest, norm2(q - p));
        if (closest <= reach * reach) {
            ++near;
            ASSERT_TRUE(mask.contains(q));
        }
    }
    EXPECT_GT(near, 1000u);
    EXPECT_LT(kept_far, probes.size() / 20);
    // A box meets the mask where one of its points is within reach; far off, it does not.
    EXPECT_TRUE(mask.meets({0.05, 0.04, -0.5}, {0.06, 0.05, 0.5}));
    EXPECT_FALSE(mask.meets({3, 3, 3}, {4, 4, 4}));
    // A periodic axis counts as near everywhere along it.
    const OccupancyMask slab(points, reach, {false, false, true}, 4096);
    EXPECT_TRUE(slab.contains({0.05, 0.04, 5.0}));
    EXPECT_FALSE(slab.contains({0.05, 5.0, 0.03}));
}
