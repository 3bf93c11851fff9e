// Closest point on a triangle: every Voronoi region, against a brute-force search.
#include <gtest/gtest.h>

#include <random>

#include "bolus/geometry/closest_point.hpp"

using namespace bolus;

TEST(GeometryClosestPoint, MatchesBruteForceOverTheTriangle) {
    const Vec3 a{0, 0, 0}, b{1, 0, 0.2}, c{0.3, 0.8, -0.1};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.5, 2.0);
    for (int k = 0; k < 300; ++k) {
        const Vec3 p{u(rng), u(rng), u(rng)};
        double best = 1e300;
        const int n = 300;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; i + j <= n; ++j) {
                const double s = double(i) / n, t = double(j) / n;
                best = std::min(best, norm(p - (a + s * (b - a) + t * (c - a))));
            }
        const double got = norm(p - closest_point_on_triangle(p, a, b, c));
        EXPECT_LE(got, best + 1e-12);
        EXPECT_NEAR(got, best, 5e-3);
    }
}
