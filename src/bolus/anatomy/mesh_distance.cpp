#include "bolus/anatomy/mesh_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bolus/geometry/closest_point.hpp"
#include "bolus/geometry/inside_test.hpp"

namespace bolus {
namespace {

double box_distance2(const Box& b, const Vec3& p) {
    double d2 = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = std::max({b.min[k] - p[k], 0.0, p[k] - b.max[k]});
        d2 += d * d;
    }
    return d2;
}

bool boxes_overlap(const Box& a, const Box& b) {
    for (int k = 0; k < 3; ++k)
        if (a.max[k] < b.min[k] || b.max[k] < a.min[k]) return false;
    return true;
}

Box triangle_box(const std::array<Vec3, 3>& t) {
    return {cwise_min(t[0], cwise_min(t[1], t[2])), cwise_max(t[0], cwise_max(t[1], t[2]))};
}

// Moller-Trumbore for the segment a + t (b - a), t in [0, 1].
bool segment_crosses_triangle(const Vec3& a, const Vec3& b, const std::array<Vec3, 3>& tri) {
    const Vec3 dir = b - a;
    const Vec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
    const Vec3 h = cross(dir, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-30) return false;  // parallel (coplanar contact is left out)
    const double inv = 1 / det;
    const Vec3 s = a - tri[0];
    const double u = inv * dot(s, h);
    if (u < 0 || u > 1) return false;
    const Vec3 q = cross(s, e1);
    const double v = inv * dot(dir, q);
    if (v < 0 || u + v > 1) return false;
    const double t = inv * dot(e2, q);
    return t >= 0 && t <= 1;
}

}  // namespace

TriangleTree::TriangleTree(const TriangleMesh& mesh) : mesh_(&mesh) {
    order_.resize(mesh.triangles.size());
    for (std::uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    nodes_.reserve(order_.size() / 2 + 2);
    if (order_.empty()) {
        nodes_.push_back({});
        return;
    }
    build(0, static_cast<std::uint32_t>(order_.size()));  // the root is node 0
}

std::uint32_t TriangleTree::build(std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.push_back({});
    Box box = triangle_box(triangle_corners(*mesh_, order_[first]));
    Box centres{box_center(box), box_center(box)};
    for (std::uint32_t i = first; i < first + count; ++i) {
        const Box b = triangle_box(triangle_corners(*mesh_, order_[i]));
        box = {cwise_min(box.min, b.min), cwise_max(box.max, b.max)};
        centres = {cwise_min(centres.min, box_center(b)), cwise_max(centres.max, box_center(b))};
    }
    nodes_[index].box = box;
    if (count <= 4) {
        nodes_[index].first = first;
        nodes_[index].count = count;
        return index;
    }
    const Vec3 extent = box_size(centres);
    const int axis =
        extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    const std::uint32_t half = count / 2;
    const auto centre_of = [&](std::uint32_t t) {
        return box_center(triangle_box(triangle_corners(*mesh_, t)))[axis];
    };
    std::nth_element(order_.begin() + first, order_.begin() + first + half,
                     order_.begin() + first + count,
                     [&](std::uint32_t a, std::uint32_t b) { return centre_of(a) < centre_of(b); });
    const std::uint32_t left = build(first, half);
    const std::uint32_t right = build(first + half, count - half);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

double TriangleTree::distance(const Vec3& p, double bound) const {
    if (order_.empty()) return bound;
    double best2 = bound * bound;
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (box_distance2(node.box, p) >= best2) continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i) {
                const auto t = triangle_corners(*mesh_, order_[i]);
                best2 = std::min(best2, norm2(closest_point_on_triangle(p, t[0], t[1], t[2]) - p));
            }
            continue;
        }
        // Nearer child last, so it is popped first.
        const double dl = box_distance2(nodes_[node.left].box, p);
        const double dr = box_distance2(nodes_[node.right].box, p);
        if (dl < dr) {
            stack[top++] = node.right;
            stack[top++] = node.left;
        } else {
            stack[top++] = node.left;
            stack[top++] = node.right;
        }
    }
    return std::sqrt(best2);
}

bool TriangleTree::segment_hits(const Vec3& a, const Vec3& b) const {
    if (order_.empty()) return false;
    const Box seg{cwise_min(a, b), cwise_max(a, b)};
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        if (!boxes_overlap(node.box, seg)) continue;
        if (node.count > 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                if (segment_crosses_triangle(a, b, triangle_corners(*mesh_, order_[i])))
                    return true;
            continue;
        }
        stack[top++] = node.left;
        stack[top++] = node.right;
    }
    return false;
}

double shifted_distance(const TriangleTree& a, const Vec3& shift, const TriangleTree& b,
                        double bound) {
    double best = bound;
    for (const Vec3& p : a.mesh().vertices) best = b.distance(p + shift, best);
    const Box& box = a.bounds();
    const Vec3 pad{best, best, best};
    const Box near{box.min + shift - pad, box.max + shift + pad};
    for (const Vec3& q : b.mesh().vertices) {
        if (q.x < near.min.x || q.x > near.max.x || q.y < near.min.y || q.y > near.max.y ||
            q.z < near.min.z || q.z > near.max.z)
            continue;
        best = a.distance(q - shift, best);
    }
    return best;
}

double min_distance(const TriangleMesh& a, const TriangleMesh& b) {
    double best = std::numeric_limits<double>::infinity();
    if (a.triangles.empty() || b.triangles.empty()) return best;
    const TriangleTree ta(a), tb(b);
    for (const Vec3& p : a.vertices) best = tb.distance(p, best);
    for (const Vec3& p : b.vertices) best = ta.distance(p, best);
    return best;
}

namespace {
// Does an edge of `edges_of` cross a triangle of `tree`'s mesh? Only edges near the overlap.
bool edges_cross(const TriangleMesh& edges_of, const TriangleTree& tree) {
    const Box& box = tree.bounds();
    for (std::size_t t = 0; t < edges_of.triangles.size(); ++t) {
        const auto c = triangle_corners(edges_of, t);
        if (!boxes_overlap(triangle_box(c), box)) continue;
        for (int e = 0; e < 3; ++e)
            if (tree.segment_hits(c[static_cast<std::size_t>(e)],
                                  c[static_cast<std::size_t>((e + 1) % 3)]))
                return true;
    }
    return false;
}
}  // namespace

bool meshes_intersect(const TriangleMesh& a, const TriangleMesh& b) {
    if (a.triangles.empty() || b.triangles.empty()) return false;
    if (!boxes_overlap(bounding_box(a), bounding_box(b))) return false;
    const TriangleTree ta(a), tb(b);
    if (edges_cross(a, tb) || edges_cross(b, ta)) return true;
    return inside(b, a.vertices.front()) || inside(a, b.vertices.front());
}

}  // namespace bolus
