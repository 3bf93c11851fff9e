// The paper's three model foods: closed, outward, manifold meshes of exactly the paper's
// volume, centred and lying as documented; their lattice fills at the paper's spacing hold the
// paper's volume and particle count; the jelly baby fills as one piece; names parse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bolus/anatomy/foods.hpp"
#include "bolus/core/error.hpp"
#include "bolus/geometry/fill.hpp"
#include "bolus/geometry/implicit_surface.hpp"
#include "bolus/geometry/mesh_edges.hpp"

using namespace bolus;

namespace {

constexpr double mm = 1e-3;

// Each food meshed once at its default cell (the meshing is the costly part).
const TriangleMesh& food(FoodShape shape) {
    static std::map<FoodShape, TriangleMesh> cache;
    auto it = cache.find(shape);
    if (it == cache.end()) it = cache.emplace(shape, make_food({shape})).first;
    return it->second;
}

// The fill at the paper's spacing, once per food.
const std::vector<Vec3>& paper_fill(FoodShape shape) {
    static std::map<FoodShape, std::vector<Vec3>> cache;
    auto it = cache.find(shape);
    if (it == cache.end())
        it = cache.emplace(shape, fill_lattice(food(shape), paper_spacing(shape))).first;
    return it->second;
}

// Number of pieces of a lattice fill, two particles being joined when they are face
// neighbours on the lattice (6-connectivity).
int connected_pieces(const std::vector<Vec3>& points, double dx) {
    std::int64_t lo[3] = {INT64_MAX, INT64_MAX, INT64_MAX},
                 hi[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
    std::vector<std::array<std::int64_t, 3>> cells;
    for (const Vec3& p : points) {
        std::array<std::int64_t, 3> c;
        for (int a = 0; a < 3; ++a) {
            c[a] = std::llround(p[a] / dx - 0.5);  // node i at (i + 0.5) dx
            lo[a] = std::min(lo[a], c[a]);
            hi[a] = std::max(hi[a], c[a]);
        }
        cells.push_back(c);
    }
    const std::int64_t n[3] = {hi[0] - lo[0] + 1, hi[1] - lo[1] + 1, hi[2] - lo[2] + 1};
    const auto index = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        return static_cast<std::size_t>((i - lo[0]) + n[0] * ((j - lo[1]) + n[1] * (k - lo[2])));
    };
    std::vector<int> state(static_cast<std::size_t>(n[0] * n[1] * n[2]), -1);  // -1: empty
    for (const auto& c : cells) state[index(c[0], c[1], c[2])] = 0;            // 0: unvisited
    int pieces = 0;
    std::vector<std::array<std::int64_t, 3>> stack;
    for (const auto& seed : cells) {
        if (state[index(seed[0], seed[1], seed[2])] != 0) continue;
        ++pieces;
        state[index(seed[0], seed[1], seed[2])] = pieces;
        stack.push_back(seed);
        while (!stack.empty()) {
            const auto c = stack.back();
            stack.pop_back();
            for (int a = 0; a < 3; ++a)
                for (int step : {-1, 1}) {
                    auto d = c;
                    d[a] += step;
                    if (d[a] < lo[a] || d[a] > hi[a]) continue;
                    int& s = state[index(d[0], d[1], d[2])];
                    if (s != 0) continue;
                    s = pieces;
                    stack.push_back(d);
                }
        }
    }
    return pieces;
}

class AnatomyFoods : public ::testing::TestWithParam<FoodShape> {};

std::string shape_label(const ::testing::TestParamInfo<FoodShape>& info) {
    std::string name = food_name(info.param);
    std::replace(name.begin(), name.end(), '-', '_');
    return name;
}

}  // namespace

INSTANTIATE_TEST_SUITE_P(Paper, AnatomyFoods, ::testing::ValuesIn(food_shapes), shape_label);

TEST_P(AnatomyFoods, IsClosedManifoldAndConsistentlyOriented) {
    const TriangleMesh& mesh = food(GetParam());
    EXPECT_EQ(mesh.name, food_name(GetParam()));
    ASSERT_FALSE(mesh.triangles.empty());
    for (const MeshEdge& e : mesh_edges(mesh)) {
        ASSERT_FALSE(is_open(e)) << mesh.name << " edge " << e.a << "-" << e.b;
        ASSERT_FALSE(is_non_manifold(e)) << mesh.name << " edge " << e.a << "-" << e.b;
        ASSERT_FALSE(is_inconsistently_oriented(e)) << mesh.name << " edge " << e.a << "-" << e.b;
    }
    EXPECT_NO_THROW(require_closed(mesh));
}

TEST_P(AnatomyFoods, EnclosesThePapersVolumeOutward) {
    const TriangleMesh& mesh = food(GetParam());
    const double target = paper_volume(GetParam());
    EXPECT_GT(enclosed_volume(mesh), 0);  // outward
    EXPECT_NEAR(enclosed_volume(mesh) / target, 1, 1e-9);
    const FoodInfo info = food_info(mesh);
    EXPECT_EQ(info.name, food_name(GetParam()));
    EXPECT_NEAR(info.volume / target, 1, 1e-9);
}

TEST_P(AnatomyFoods, IsCentredWithItsLongAxisAlongXAndThinnestAlongZ) {
    const TriangleMesh& mesh = food(GetParam());
    EXPECT_LT(norm(volume_centroid(mesh)), 1e-9);  // m
    const Vec3 size = box_size(food_info(mesh).bounds);
    EXPECT_GE(size.x, size.y * (1 - 1e-3));
    EXPECT_LT(size.z, 0.9 * size.y);
    // Every vertex within the documented box, and the box tight on it.
    const Box b = bounding_box(mesh);
    EXPECT_LT(b.min.x, 0);
    EXPECT_GT(b.max.x, 0);
    EXPECT_NEAR(b.max.z, -b.min.z, 1e-3 * size.z);  // symmetric in z: lies flat
}

TEST_P(AnatomyFoods, PapersSpacingFillsThePapersVolumeAndCount) {
    const FoodShape shape = GetParam();
    const double dx = paper_spacing(shape);
    const auto& points = paper_fill(shape);
    const double filled = static_cast<double>(points.size()) * dx * dx * dx;
    EXPECT_NEAR(filled / paper_volume(shape), 1, 0.02);
    EXPECT_NEAR(
        static_cast<double>(points.size()) / static_cast<double>(paper_particle_count(shape)), 1,
        0.05);
    EXPECT_NEAR(fill_volume_error(food(shape), dx), filled / enclosed_volume(food(shape)) - 1,
                1e-12);
}

TEST(AnatomyFoods, SizesAreTheDocumentedOnes) {
    // foods.hpp: the sizes at the paper's volumes, mm, to 0.2 mm.
    const struct {
        FoodShape shape;
        Vec3 size;
    } expected[] = {{FoodShape::jelly_bean, {13.5, 7.9, 6.7}},
                    {FoodShape::jelly_baby, {31.2, 12.3, 6.9}},
                    {FoodShape::hoop_candy, {12.2, 12.2, 3.6}}};
    for (const auto& e : expected) {
        const Vec3 size = box_size(food_info(food(e.shape)).bounds) / mm;
        EXPECT_NEAR(size.x, e.size.x, 0.2) << food_name(e.shape);
        EXPECT_NEAR(size.y, e.size.y, 0.2) << food_name(e.shape);
        EXPECT_NEAR(size.z, e.size.z, 0.2) << food_name(e.shape);
    }
}

TEST(AnatomyFoods, JellyBabyFillsAsOnePieceWithEveryLimb) {
    const FoodShape shape = FoodShape::jelly_baby;
    const double dx = paper_spacing(shape);
    const auto& points = paper_fill(shape);
    EXPECT_EQ(connected_pieces(points, dx), 1);
    const Box b = food_info(food(shape)).bounds;
    // Two feet at -x, apart (no particle between them), two hands at the widest +-y.
    int left_foot = 0, right_foot = 0, between_feet = 0, left_arm = 0, right_arm = 0, head = 0;
    for (const Vec3& p : points) {
        if (p.x < b.min.x + 1 * mm) {
            if (p.y > 0.5 * mm) ++left_foot;
            if (p.y < -0.5 * mm) ++right_foot;
            if (std::abs(p.y) < 0.2 * mm) ++between_feet;
        }
        if (p.y > b.max.y - 1 * mm) ++left_arm;
        if (p.y < b.min.y + 1 * mm) ++right_arm;
        if (p.x > b.max.x - 1 * mm) ++head;
    }
    EXPECT_GT(left_foot, 10);
    EXPECT_GT(right_foot, 10);
    EXPECT_EQ(between_feet, 0);
    EXPECT_GT(left_arm, 10);
    EXPECT_GT(right_arm, 10);
    EXPECT_GT(head, 10);
}

TEST(AnatomyFoods, HoopCandyHasAHole) {
    for (const Vec3& p : paper_fill(FoodShape::hoop_candy))
        ASSERT_GT(std::hypot(p.x, p.y), 2 * mm) << p.x << " " << p.y;
}

TEST(AnatomyFoods, JellyBeanIsIndentedOnItsConcaveSide) {
    // The +y outline dips at the middle (x = 0) below its height 3 mm either side (by about
    // 0.4 mm, foods.cpp).
    const auto& points = paper_fill(FoodShape::jelly_bean);
    const auto top_y = [&](double x_lo, double x_hi) {
        double top = -1;
        for (const Vec3& p : points)
            if (p.x >= x_lo && p.x <= x_hi) top = std::max(top, p.y);
        return top;
    };
    const double middle = top_y(-0.5 * mm, 0.5 * mm);
    EXPECT_LT(middle, top_y(-3.5 * mm, -2.5 * mm) - 0.2 * mm);
    EXPECT_LT(middle, top_y(2.5 * mm, 3.5 * mm) - 0.2 * mm);
    // And the -y (convex) side bulges at the middle.
    double bottom_middle = 1, bottom_side = 1;
    for (const Vec3& p : points) {
        if (std::abs(p.x) < 0.5 * mm) bottom_middle = std::min(bottom_middle, p.y);
        if (std::abs(std::abs(p.x) - 4 * mm) < 0.5 * mm) bottom_side = std::min(bottom_side, p.y);
    }
    EXPECT_LT(bottom_middle, bottom_side);
}

TEST(AnatomyFoods, OtherVolumesAndCellsScale) {
    const TriangleMesh small = make_food({FoodShape::hoop_candy, 100 * mm * mm * mm, 0.2 * mm});
    EXPECT_NEAR(enclosed_volume(small) / (100 * mm * mm * mm), 1, 1e-9);
    EXPECT_TRUE(open_edges(small).empty());
    EXPECT_LT(small.triangles.size(), food(FoodShape::hoop_candy).triangles.size());
}

TEST(AnatomyFoods, NamesRoundTripAndUnknownNamesAreListed) {
    for (FoodShape shape : food_shapes) EXPECT_EQ(parse_food(food_name(shape)), shape);
    EXPECT_EQ(food_name(FoodShape::jelly_bean), "jelly-bean");
    EXPECT_EQ(food_name(FoodShape::jelly_baby), "jelly-baby");
    EXPECT_EQ(food_name(FoodShape::hoop_candy), "hoop-candy");
    try {
        parse_food("gobstopper");
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("gobstopper"), std::string::npos);
        for (FoodShape shape : food_shapes)
            EXPECT_NE(message.find(food_name(shape)), std::string::npos) << message;
    }
}

TEST(AnatomyFoods, BadSpecsAreInputErrors) {
    EXPECT_THROW(make_food({FoodShape::jelly_bean, -1.0, 0}), InputError);
    EXPECT_THROW(make_food({FoodShape::jelly_bean, std::nan(""), 0}), InputError);
    EXPECT_THROW(make_food({FoodShape::jelly_bean, 0, -1e-4}), InputError);
    EXPECT_THROW(make_food({FoodShape::jelly_bean, 0, 2 * mm}), InputError);  // too coarse
}
