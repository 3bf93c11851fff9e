// Fragment labelling: separated and touching blocks, a block cut by a damaged plane, fluid
// ignored, the small-fragment filter, deterministic labels and periodic wrap-around.
#include <gtest/gtest.h>

#include <vector>

#include "bolus/analysis/fragments.hpp"
#include "bolus/core/parallel.hpp"

using namespace bolus;

namespace {

constexpr double dx = 0.01;           // m, lattice spacing
constexpr double support = 2.4 * dx;  // 2h with h = 1.2 dx
constexpr double cell_volume = dx * dx * dx;

struct Particles {
    std::vector<Vec3> position;
    std::vector<std::int32_t> body;
    std::vector<double> damage;
    std::vector<double> volume;
    std::vector<std::uint8_t> is_solid;

    // A block of nx * ny * nz lattice particles with its first corner at `origin`.
    void add_block(Vec3 origin, int nx, int ny, int nz, std::int32_t body_index,
                   bool solid = true) {
        for (int k = 0; k < nz; ++k)
            for (int j = 0; j < ny; ++j)
                for (int i = 0; i < nx; ++i) {
                    position.push_back(origin + Vec3{i * dx, j * dx, k * dx});
                    body.push_back(body_index);
                    damage.push_back(0.0);
                    volume.push_back(cell_volume);
                    is_solid.push_back(solid ? 1 : 0);
                }
    }
    FragmentInput input() const { return {position, body, damage, volume, is_solid}; }
};

struct Result {
    FragmentSummary summary;
    std::vector<std::int32_t> labels;
};

// Labels with neighbour lists built at support + skin, as the simulation builds them.
Result label(const Particles& p, std::size_t min_particles = 1, PeriodicBox box = {},
             double skin = 0.3 * dx) {
    if (!box.any()) box = PeriodicBox{{-1, -1, -1}, {1, 1, 1}};
    CellGrid grid;
    grid.build(p.position, support + skin, box);
    NeighbourLists lists;
    lists.build(p.position, grid, support + skin, box, /*half=*/true);
    Result r;
    r.labels.assign(p.position.size(), -2);
    r.summary = label_fragments(p.input(), lists, support, box, min_particles, r.labels);
    return r;
}

}  // namespace

TEST(Fragments, TwoSeparatedBlocks) {
    Particles p;
    p.add_block({0, 0, 0}, 4, 4, 4, 0);
    p.add_block({0.1, 0, 0}, 3, 3, 3, 0);
    const Result r = label(p);
    ASSERT_EQ(r.summary.count, 2u);
    ASSERT_EQ(r.summary.volumes.size(), 2u);
    EXPECT_NEAR(r.summary.volumes[0], 64 * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.volumes[1], 27 * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.largest_fraction, 64.0 / 91.0, 1e-12);
    EXPECT_NEAR(r.summary.solid_volume, 91 * cell_volume, 1e-15);
    EXPECT_EQ(r.summary.dust_volume, 0.0);
    for (std::size_t i = 0; i < 64; ++i) EXPECT_EQ(r.labels[i], 0);
    for (std::size_t i = 64; i < 91; ++i) EXPECT_EQ(r.labels[i], 1);
}

TEST(Fragments, DamagedPlaneSplitsABlockOnlyWhenWiderThanSupport) {
    // A 10 x 4 x 4 block; the planes x = 4 dx (and x = 5 dx) fully damaged.
    Particles whole;
    whole.add_block({0, 0, 0}, 10, 4, 4, 0);
    EXPECT_EQ(label(whole).summary.count, 1u);

    Particles one_layer = whole;
    for (std::size_t i = 0; i < one_layer.position.size(); ++i)
        if (i % 10 == 4) one_layer.damage[i] = 1.0;
    // The intact neighbours across the layer are 2 dx < support apart: still one piece.
    const Result joined = label(one_layer);
    EXPECT_EQ(joined.summary.count, 1u);
    EXPECT_NEAR(joined.summary.dust_volume, 16 * cell_volume, 1e-15);
    for (std::size_t i = 0; i < one_layer.position.size(); ++i)
        EXPECT_EQ(joined.labels[i], i % 10 == 4 ? -1 : 0);

    Particles two_layers = one_layer;
    for (std::size_t i = 0; i < two_layers.position.size(); ++i)
        if (i % 10 == 5) two_layers.damage[i] = 1.0;
    // The gap is now 3 dx > support, though the lists (radius support + skin) still hold
    // pairs across it when the skin is wide: the distance must be re-checked.
    for (double skin : {0.3 * dx, 1.0 * dx}) {
        const Result split = label(two_layers, 1, {}, skin);
        ASSERT_EQ(split.summary.count, 2u) << "skin " << skin;
        EXPECT_NEAR(split.summary.volumes[0], 64 * cell_volume, 1e-15);
        EXPECT_NEAR(split.summary.volumes[1], 64 * cell_volume, 1e-15);
        EXPECT_NEAR(split.summary.dust_volume, 32 * cell_volume, 1e-15);
        EXPECT_NEAR(split.summary.largest_fraction, 64.0 / 160.0, 1e-12);
        // Equal volumes: the fragment holding particle 0 is label 0.
        for (std::size_t i = 0; i < two_layers.position.size(); ++i) {
            const std::size_t column = i % 10;
            const int expected = column < 4 ? 0 : (column < 6 ? -1 : 1);
            EXPECT_EQ(split.labels[i], expected) << "particle " << i;
        }
    }
}

TEST(Fragments, PartiallyDamagedParticlesStillBond) {
    Particles p;
    p.add_block({0, 0, 0}, 10, 3, 3, 0);
    for (std::size_t i = 0; i < p.position.size(); ++i)
        if (i % 10 == 4 || i % 10 == 5) p.damage[i] = 0.999;
    EXPECT_EQ(label(p).summary.count, 1u);
}

TEST(Fragments, TouchingBlocksOfDifferentBodiesStayApart) {
    Particles p;
    p.add_block({0, 0, 0}, 4, 4, 4, 0);
    p.add_block({4 * dx, 0, 0}, 4, 4, 4, 1);  // in contact, one spacing away
    EXPECT_EQ(label(p).summary.count, 2u);

    Particles same = p;
    std::fill(same.body.begin(), same.body.end(), 0);
    EXPECT_EQ(label(same).summary.count, 1u);
}

TEST(Fragments, FluidIsIgnored) {
    // Two solid blocks joined only through a fluid bridge.
    Particles p;
    p.add_block({0, 0, 0}, 3, 3, 3, 0);
    p.add_block({3 * dx, 0, 0}, 4, 3, 3, 0, /*solid=*/false);
    p.add_block({7 * dx, 0, 0}, 3, 3, 3, 0);
    const Result r = label(p);
    EXPECT_EQ(r.summary.count, 2u);
    EXPECT_NEAR(r.summary.solid_volume, 54 * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.largest_fraction, 0.5, 1e-12);
    EXPECT_EQ(r.summary.dust_volume, 0.0);
    for (std::size_t i = 27; i < 63; ++i) EXPECT_EQ(r.labels[i], -1);
}

TEST(Fragments, SmallFragmentsBecomeDust) {
    Particles p;
    p.add_block({0, 0, 0}, 5, 5, 5, 0);
    p.add_block({0.2, 0, 0}, 2, 2, 1, 0);  // 4 particles
    p.add_block({0.4, 0, 0}, 1, 1, 1, 0);  // a lone particle
    p.add_block({0.6, 0, 0}, 2, 2, 2, 0);  // 8 particles
    p.damage[0] = 1.0;                     // one fully damaged corner of the big block
    const Result r = label(p, /*min_particles=*/5);
    ASSERT_EQ(r.summary.count, 2u);
    EXPECT_NEAR(r.summary.volumes[0], 124 * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.volumes[1], 8 * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.dust_volume, (1 + 4 + 1) * cell_volume, 1e-15);
    EXPECT_NEAR(r.summary.largest_fraction, 124.0 / 138.0, 1e-12);
    EXPECT_EQ(r.labels[0], -1);
    for (std::size_t i = 125; i < 130; ++i) EXPECT_EQ(r.labels[i], -1);
    for (std::size_t i = 130; i < 138; ++i) EXPECT_EQ(r.labels[i], 1);

    // Without the filter every cluster counts.
    EXPECT_EQ(label(p, 0).summary.count, 4u);
    EXPECT_EQ(label(p, 1).summary.count, 4u);
}

TEST(Fragments, NoSolidGivesNothing) {
    Particles p;
    p.add_block({0, 0, 0}, 3, 3, 3, 0, /*solid=*/false);
    const Result r = label(p);
    EXPECT_EQ(r.summary.count, 0u);
    EXPECT_EQ(r.summary.largest_fraction, 0.0);
    EXPECT_TRUE(r.summary.volumes.empty());
    for (std::int32_t l : r.labels) EXPECT_EQ(l, -1);

    Particles all_dust;
    all_dust.add_block({0, 0, 0}, 2, 2, 2, 0);
    std::fill(all_dust.damage.begin(), all_dust.damage.end(), 1.0);
    const Result d = label(all_dust);
    EXPECT_EQ(d.summary.count, 0u);
    EXPECT_EQ(d.summary.largest_fraction, 0.0);
    EXPECT_NEAR(d.summary.dust_volume, 8 * cell_volume, 1e-15);
}

TEST(Fragments, LabelZeroIsTheLargestAndLabelsAreDeterministic) {
    // The small block comes first in index order; the largest still gets label 0.
    Particles p;
    p.add_block({0, 0, 0}, 2, 2, 2, 0);
    p.add_block({0.1, 0, 0}, 3, 3, 3, 0);
    p.add_block({0.2, 0, 0}, 5, 5, 5, 0);
    p.add_block({0.3, 0, 0}, 2, 2, 2, 0);  // ties with the first block: it comes after it
    const int threads = thread_count();
    set_thread_count(1);
    const Result serial = label(p);
    set_thread_count(4);
    const Result threaded = label(p);
    set_thread_count(threads);
    EXPECT_EQ(serial.labels, threaded.labels);
    EXPECT_EQ(serial.summary.volumes, threaded.summary.volumes);
    ASSERT_EQ(serial.summary.count, 4u);
    EXPECT_EQ(serial.labels[8 + 27], 0);
    EXPECT_EQ(serial.labels[8], 1);
    EXPECT_EQ(serial.labels[0], 2);
    EXPECT_EQ(serial.labels[8 + 27 + 125], 3);
    EXPECT_EQ(label(p).labels, serial.labels);  // repeatable
}

TEST(Fragments, PeriodicBoxJoinsAcrossTheBoundary) {
    // Two slabs touching the opposite faces of a box periodic in x: one fragment through the
    // wrap-around, two without it.
    const PeriodicBox open{{0, 0, 0}, {0.2, 0.05, 0.05}};
    PeriodicBox wrapped = open;
    wrapped.periodic = {true, false, false};
    Particles p;
    p.add_block({0.5 * dx, 0, 0}, 3, 3, 3, 0);
    p.add_block({0.2 - 2.5 * dx, 0, 0}, 3, 3, 3, 0);
    EXPECT_EQ(label(p, 1, open).summary.count, 2u);
    const Result r = label(p, 1, wrapped);
    EXPECT_EQ(r.summary.count, 1u);
    EXPECT_NEAR(r.summary.largest_fraction, 1.0, 1e-12);
}

TEST(Fragments, MismatchedSizesThrow) {
    Particles p;
    p.add_block({0, 0, 0}, 2, 2, 2, 0);
    p.damage.pop_back();
    const PeriodicBox box{{-1, -1, -1}, {1, 1, 1}};
    CellGrid grid;
    grid.build(p.position, support, box);
    NeighbourLists lists;
    lists.build(p.position, grid, support, box, true);
    std::vector<std::int32_t> labels(p.position.size());
    EXPECT_THROW(label_fragments(p.input(), lists, support, box, 1, labels), std::logic_error);
}
