// The SIMD lanes of the pair loops (core/lanes.hpp), at whatever width this build has: eight
// doubles with AVX-512, four with AVX2 (or GCC's emulation of four without either), and the
// bond pass's float lanes, sixteen with AVX-512 and eight with AVX2.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "bolus/core/lanes.hpp"

using namespace bolus;

namespace {

// Record r, field f holds 100 r + f; a record is 64 bytes with some padding after it.
struct Record {
    alignas(64) double field[record_fields];
    double padding[3];
};

std::vector<Record> records(int n) {
    std::vector<Record> out(static_cast<std::size_t>(n));
    for (int r = 0; r < n; ++r)
        for (int f = 0; f < record_fields; ++f) out[r].field[f] = 100.0 * r + f;
    return out;
}

}  // namespace

TEST(Lanes, LoadTransposedGivesOneVectorPerFieldOfTheIndexedRecords) {
    const std::vector<Record> data = records(40);
    const std::array<std::uint32_t, 8> index{37, 3, 3, 0, 21, 8, 39, 12};  // repeats allowed
    Lanes m[record_fields];
    load_transposed(data.data(), sizeof(Record), index.data(), m);
    for (int f = 0; f < record_fields; ++f)
        for (int q = 0; q < lane_count; ++q)
            EXPECT_EQ(m[f][q], 100.0 * index[static_cast<std::size_t>(q)] + f)
                << "field " << f << ", lane " << q;
}

TEST(Lanes, SumAnyAndSquareRootAcrossTheLanes) {
    Lanes x{};
    double expected = 0;
    for (int q = 0; q < lane_count; ++q) {
        x[q] = (q + 1) * (q + 1);
        expected += x[q];
    }
    EXPECT_EQ(lane_sum(x), expected);  // small integers: every order gives the same sum
    const Lanes roots = lane_sqrt(x);
    for (int q = 0; q < lane_count; ++q) EXPECT_EQ(roots[q], q + 1);

    const LaneBits k = lane_indices();
    for (int q = 0; q < lane_count; ++q) EXPECT_EQ(k[q], q);
    EXPECT_FALSE(any(k < 0));
    EXPECT_TRUE(any(k == lane_count - 1));  // only the last lane
    EXPECT_TRUE(any(k == 0));               // only the first
    EXPECT_EQ(broadcast(2.5)[lane_count - 1], 2.5);
}

#if defined(__AVX2__)
// Record r, field f holds 100 r + f as a float; a record is 32 bytes inside a 96-byte stride.
TEST(FloatLanes, LoadTransposedGivesOneVectorPerFieldOfTheIndexedRecords) {
    struct FloatRecord {
        alignas(32) float field[float_record_fields];
        float other[16];
    };
    std::vector<FloatRecord> data(40);
    for (int r = 0; r < 40; ++r)
        for (int f = 0; f < float_record_fields; ++f) data[r].field[f] = 100.0f * r + f;
    const std::array<std::uint32_t, 16> index{37, 3, 3, 0,  21, 8,  39, 12,
                                              1,  2, 5, 38, 11, 30, 7,  19};
    FloatLanes m[float_record_fields];
    load_transposed(data.data(), sizeof(FloatRecord), index.data(), m);
    for (int f = 0; f < float_record_fields; ++f)
        for (int q = 0; q < float_lane_count; ++q)
            EXPECT_EQ(m[f][q], 100.0f * index[static_cast<std::size_t>(q)] + f)
                << "field " << f << ", lane " << q;
}

// lane_sums reduces many vectors together and must give each lane_sum bitwise, for any count
// (a part-filled last group included): random lanes over 80 binary orders of magnitude and
// both signs. Over 24 orders the double sums of sixteen floats are exact in any order, and a
// different order of the additions would not show (swapping two lanes in round 1 of the tree
// gives 75 mismatches here, none over 24 orders).
TEST(FloatLanes, SumsOfManyVectorsAreEachLaneSumBitwise) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> mantissa(-1.0f, 1.0f);
    std::uniform_int_distribution<int> exponent(-20, 20);
    for (std::size_t n = 1; n <= 23; ++n) {
        std::vector<FloatLanes> v(n);
        for (auto& x : v)
            for (int q = 0; q < float_lane_count; ++q)
                x[q] = std::ldexp(mantissa(rng), 2 * exponent(rng));
        std::vector<double> out(n, -1.0);
        lane_sums(v.data(), n, out.data());
        for (std::size_t q = 0; q < n; ++q)
            EXPECT_EQ(out[q], lane_sum(v[q])) << "n " << n << ", vector " << q;
    }
}

TEST(FloatLanes, SumInDoubleAnyAndSquareRootAcrossTheLanes) {
    FloatLanes x{};
    for (int q = 0; q < float_lane_count; ++q) x[q] = static_cast<float>((q + 1) * (q + 1));
    double expected = 0;
    for (int q = 0; q < float_lane_count; ++q) expected += x[q];
    EXPECT_EQ(lane_sum(x), expected);
    // Summed in double: a float sum would lose the small lane next to the large ones.
    FloatLanes y{};
    y[0] = 1e8f, y[1] = 1.0f, y[float_lane_count - 1] = -1e8f;
    EXPECT_EQ(lane_sum(y), 1.0);
    const FloatLanes roots = lane_sqrt(x);
    for (int q = 0; q < float_lane_count; ++q) EXPECT_EQ(roots[q], q + 1.0f);
    const FloatLaneBits k = float_lane_indices();
    for (int q = 0; q < float_lane_count; ++q) EXPECT_EQ(k[q], q);
    EXPECT_FALSE(any_float_lane(k < 0));
    EXPECT_TRUE(any_float_lane(k == float_lane_count - 1));
    EXPECT_TRUE(any_float_lane(k == 0));
    EXPECT_EQ(broadcast_float(2.5)[float_lane_count - 1], 2.5f);
}
#endif
