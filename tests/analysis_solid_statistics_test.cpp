// Solid statistics over groups: volume-weighted means, plain maxima, the body and box filters,
// fluid excluded, and the empty group.
#include <gtest/gtest.h>

#include <vector>

#include "bolus/analysis/solid_statistics.hpp"

using namespace bolus;

namespace {

struct Fields {
    std::vector<Vec3> position;
    std::vector<std::int32_t> body;
    std::vector<std::uint8_t> is_solid;
    std::vector<double> volume, von_mises, plastic_strain, damage;

    void add(Vec3 x, std::int32_t b, bool solid, double v, double s, double ep, double d) {
        position.push_back(x);
        body.push_back(b);
        is_solid.push_back(solid ? 1 : 0);
        volume.push_back(v);
        von_mises.push_back(s);
        plastic_strain.push_back(ep);
        damage.push_back(d);
    }
    StatInput input() const {
        return {position, body, is_solid, volume, von_mises, plastic_strain, damage};
    }
};

// Body 0: two particles at x = 0 and x = 1; body 1: one at x = 2; a fluid particle at x = 0.5
// with values that would dominate every statistic if it were counted.
Fields sample() {
    Fields f;
    f.add({0, 0, 0}, 0, true, 1.0, 100.0, 0.1, 0.0);
    f.add({1, 0, 0}, 0, true, 3.0, 200.0, 0.3, 0.5);
    f.add({2, 0, 0}, 1, true, 2.0, 50.0, 0.0, 1.0);
    f.add({0.5, 0, 0}, 0, false, 10.0, 1e9, 9.0, 1.0);
    return f;
}

}  // namespace

TEST(SolidStatistics, VolumeWeightedMeansAndMaxima) {
    const Fields f = sample();
    const SolidStats s = solid_statistics(f.input(), StatGroup{"all"});
    EXPECT_EQ(s.particles, 3u);
    EXPECT_NEAR(s.von_mises_mean, (1 * 100.0 + 3 * 200.0 + 2 * 50.0) / 6.0, 1e-12);
    EXPECT_NEAR(s.plastic_strain_mean, (1 * 0.1 + 3 * 0.3) / 6.0, 1e-12);
    EXPECT_NEAR(s.damage_mean, (3 * 0.5 + 2 * 1.0) / 6.0, 1e-12);
    EXPECT_EQ(s.von_mises_max, 200.0);
    EXPECT_EQ(s.plastic_strain_max, 0.3);
    EXPECT_EQ(s.damage_max, 1.0);
}

TEST(SolidStatistics, BodyFilter) {
    const Fields f = sample();
    StatGroup g{"food", 0};
    const SolidStats s = solid_statistics(f.input(), g);
    EXPECT_EQ(s.particles, 2u);
    EXPECT_NEAR(s.von_mises_mean, (100.0 + 3 * 200.0) / 4.0, 1e-12);
    EXPECT_NEAR(s.damage_mean, 1.5 / 4.0, 1e-12);
    EXPECT_EQ(s.damage_max, 0.5);

    g.body = 1;
    const SolidStats t = solid_statistics(f.input(), g);
    EXPECT_EQ(t.particles, 1u);
    EXPECT_EQ(t.von_mises_mean, 50.0);
    EXPECT_EQ(t.von_mises_max, 50.0);
}

TEST(SolidStatistics, BoxFilterIsInclusive) {
    const Fields f = sample();
    StatGroup g{"middle"};
    g.has_box = true;
    g.box_min = {0.5, -1, -1};
    g.box_max = {2.0, 1, 1};  // holds x = 1 and, on its face, x = 2
    const SolidStats s = solid_statistics(f.input(), g);
    EXPECT_EQ(s.particles, 2u);
    EXPECT_NEAR(s.von_mises_mean, (3 * 200.0 + 2 * 50.0) / 5.0, 1e-12);
    EXPECT_EQ(s.plastic_strain_max, 0.3);

    g.body = 1;  // box and body together
    EXPECT_EQ(solid_statistics(f.input(), g).particles, 1u);
}

TEST(SolidStatistics, MaximaOfNegativeOnlyValues) {
    // The maximum is the largest value present, not zero.
    Fields f;
    f.add({0, 0, 0}, 0, true, 1.0, -5.0, -1.0, 0.0);
    f.add({1, 0, 0}, 0, true, 1.0, -3.0, -2.0, 0.0);
    const SolidStats s = solid_statistics(f.input(), StatGroup{"x"});
    EXPECT_EQ(s.von_mises_max, -3.0);
    EXPECT_EQ(s.plastic_strain_max, -1.0);
}

TEST(SolidStatistics, ZeroVolumesFallBackToPlainMeans) {
    Fields f;
    f.add({0, 0, 0}, 0, true, 0.0, 10.0, 0.0, 0.2);
    f.add({1, 0, 0}, 0, true, 0.0, 30.0, 0.0, 0.4);
    const SolidStats s = solid_statistics(f.input(), StatGroup{"x"});
    EXPECT_NEAR(s.von_mises_mean, 20.0, 1e-12);
    EXPECT_NEAR(s.damage_mean, 0.3, 1e-12);
}

TEST(SolidStatistics, EmptyGroupGivesZeros) {
    const Fields f = sample();
    StatGroup g{"nobody", 7};
    const SolidStats s = solid_statistics(f.input(), g);
    EXPECT_EQ(s.particles, 0u);
    EXPECT_EQ(s.von_mises_mean, 0.0);
    EXPECT_EQ(s.von_mises_max, 0.0);
    EXPECT_EQ(s.plastic_strain_mean, 0.0);
    EXPECT_EQ(s.plastic_strain_max, 0.0);
    EXPECT_EQ(s.damage_mean, 0.0);
    EXPECT_EQ(s.damage_max, 0.0);

    StatGroup far{"far"};
    far.has_box = true;
    far.box_min = {5, 5, 5};
    far.box_max = {6, 6, 6};
    EXPECT_EQ(solid_statistics(f.input(), far).particles, 0u);
    EXPECT_EQ(solid_statistics(StatInput{}, StatGroup{"none"}).particles, 0u);
}

TEST(SolidStatistics, MismatchedSizesThrow) {
    Fields f = sample();
    f.damage.pop_back();
    EXPECT_THROW(solid_statistics(f.input(), StatGroup{"all"}), std::logic_error);
}
