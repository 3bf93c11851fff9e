#include "bolus/geometry/inside_test.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bolus {

double solid_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double numerator = dot(a, cross(b, c));
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb;
    return 2 * std::atan2(numerator, denominator);
}

double winding_number(const TriangleMesh& mesh, Vec3 p) {
    double total = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(mesh, t);
        total += solid_angle(a - p, b - p, c - p);
    }
    return total / (4 * std::numbers::pi);
}

bool inside(const TriangleMesh& mesh, Vec3 p) {
    return std::abs(winding_number(mesh, p)) > 0.5;
}

namespace {

// A point of the yz plane (the projection along the rays).
struct Point2 {
    double y, z;
};

bool lexicographically_less(const Point2& a, const Point2& b) {
    return a.y < b.y || (a.y == b.y && a.z < b.z);
}

int sign(double v) {
    return (v > 0) - (v < 0);
}

// Side of p relative to the directed line a -> b (+1 left, -1 right), for p perturbed to
// (y + eps, z + eps^2): orient(a, b, p) = (b.y - a.y)(p.z - a.z) - (b.z - a.z)(p.y - a.y), and
// when that is zero its eps term -(b.z - a.z), then its eps^2 term (b.y - a.y). 0 only for a
// degenerate edge (a == b).
int perturbed_side_canonical(const Point2& a, const Point2& b, const Point2& p) {
    const double orient = (b.y - a.y) * (p.z - a.z) - (b.z - a.z) * (p.y - a.y);
    if (orient != 0) return sign(orient);
    if (b.z != a.z) return -sign(b.z - a.z);
    return sign(b.y - a.y);
}

// The same, always computed with the lexicographically smaller endpoint first, so the two
// triangles sharing an edge get exactly opposite answers despite rounding.
int perturbed_side(const Point2& a, const Point2& b, const Point2& p) {
    return lexicographically_less(a, b) ? perturbed_side_canonical(a, b, p)
                                        : -perturbed_side_canonical(b, a, p);
}

Point2 project(const Vec3& v) {
    return {v.y, v.z};
}

double orient(const Point2& a, const Point2& b, const Point2& p) {
    return (b.y - a.y) * (p.z - a.z) - (b.z - a.z) * (p.y - a.y);
}

// Where the ray through (p.y, p.z) along x crosses the plane of triangle (a, b, c), from the
// barycentric weights of the projection.
double crossing_x(const Vec3& a, const Vec3& b, const Vec3& c, const Point2& p) {
    const double wa = orient(project(b), project(c), p);
    const double wb = orient(project(c), project(a), p);
    const double wc = orient(project(a), project(b), p);
    const double sum = wa + wb + wc;
    if (sum == 0) return 0.5 * (std::min({a.x, b.x, c.x}) + std::max({a.x, b.x, c.x}));
    return std::clamp((wa * a.x + wb * b.x + wc * c.x) / sum, std::min({a.x, b.x, c.x}),
                      std::max({a.x, b.x, c.x}));
}

// The lattice index range [first, last] of nodes whose coordinate lies in [lo, hi], clipped
// to the block's range.
// The rows a triangle's projection may cover: one more on each side than its bounding box's,
// since a row through a vertex (a mesh made on a grid aligned with the lattice has many) can
// round to either side of lo / dx - 0.5; the exact perturbed test then decides each row.
// Without the margin such a row lost a crossing and its parity flipped along a whole span.
std::pair<std::int64_t, std::int64_t> covered_nodes(double lo, double hi, double dx,
                                                    const LatticeRange& range) {
    const LatticeRange r = lattice_range(lo, hi, dx);
    return {std::max(r.first - 1, range.first),
            std::min(r.first + r.count + 1, range.first + range.count) - 1};
}

}  // namespace

std::vector<Vec3> lattice_points_inside(const TriangleMesh& mesh, const LatticeBlock& block) {
    const double dx = block.dx;
    const LatticeRange& xs = block.axes[0];
    const LatticeRange& ys = block.axes[1];
    const LatticeRange& zs = block.axes[2];
    std::vector<Vec3> points;
    if (xs.count == 0 || ys.count == 0 || zs.count == 0) return points;

    // crossings[row] for row = (k - zs.first) * ys.count + (j - ys.first).
    std::vector<std::vector<double>> crossings(static_cast<std::size_t>(ys.count * zs.count));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(mesh, t);
        const Point2 pa = project(a), pb = project(b), pc = project(c);
        const auto [j0, j1] =
            covered_nodes(std::min({a.y, b.y, c.y}), std::max({a.y, b.y, c.y}), dx, ys);
        const auto [k0, k1] =
            covered_nodes(std::min({a.z, b.z, c.z}), std::max({a.z, b.z, c.z}), dx, zs);
        for (std::int64_t k = k0; k <= k1; ++k) {
            for (std::int64_t j = j0; j <= j1; ++j) {
                const Point2 p{lattice_coordinate(j, dx), lattice_coordinate(k, dx)};
                const int s0 = perturbed_side(pa, pb, p);
                if (s0 == 0 || perturbed_side(pb, pc, p) != s0 || perturbed_side(pc, pa, p) != s0)
                    continue;
                crossings[(k - zs.first) * ys.count + (j - ys.first)].push_back(
                    crossing_x(a, b, c, p));
            }
        }
    }

    for (std::int64_t k = zs.first; k < zs.first + zs.count; ++k) {
        for (std::int64_t j = ys.first; j < ys.first + ys.count; ++j) {
            auto& row = crossings[(k - zs.first) * ys.count + (j - ys.first)];
            std::sort(row.begin(), row.end());
            std::size_t below = 0;  // crossings with x below the current node
            for (std::int64_t i = xs.first; i < xs.first + xs.count; ++i) {
                const double x = lattice_coordinate(i, dx);
                while (below < row.size() && row[below] < x) ++below;
                if (below % 2 == 1)
                    points.push_back({x, lattice_coordinate(j, dx), lattice_coordinate(k, dx)});
            }
        }
    }
    return points;
}

}  // namespace bolus
