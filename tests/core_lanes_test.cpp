// The SIMD lanes of the pair loops (core/lanes.hpp), at whatever width this build has: eight
// doubles with AVX-512, four with AVX2 (or GCC's emulation of four without either).
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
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
