// Distances and intersections between triangle meshes, for placing food and checking the mouth.
//
// A bounding-volume hierarchy over a mesh's triangles (axis-aligned boxes, median split on the
// longest axis, four triangles a leaf) prunes both queries. The distance is the smallest
// vertex-to-triangle distance taken both ways (Ericson 2005, section 5.1.5, closest point on a
// triangle); it leaves out edge-edge pairs, so it may exceed the true distance by about the
// square of the edge length over the local radius of curvature (micrometres for sub-millimetre
// cells). Two meshes intersect when an edge of one crosses a triangle of the other (Moller and
// Trumbore 1997, "Fast, minimum storage ray-triangle intersection", J. Graphics Tools 2(1)) or
// when one lies wholly inside the other (a vertex of it inside the other by the winding number,
// inside_test.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "bolus/geometry/box.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

class TriangleTree {
  public:
    explicit TriangleTree(const TriangleMesh& mesh);

    // Distance from p to the nearest triangle when it is below `bound`, else `bound`.
    double distance(const Vec3& p, double bound) const;
    // Does the segment a-b cross any triangle (end points included)?
    bool segment_hits(const Vec3& a, const Vec3& b) const;
    const Box& bounds() const { return nodes_.front().box; }
    const TriangleMesh& mesh() const { return *mesh_; }

  private:
    struct Node {
        Box box;
        std::uint32_t first = 0, count = 0;  // leaf: triangles order_[first, first + count)
        std::uint32_t left = 0, right = 0;   // inner node: children
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count);

    const TriangleMesh* mesh_;
    std::vector<std::uint32_t> order_;
    std::vector<Node> nodes_;
};

// Distance between the surfaces of a's mesh moved by `shift` and b's mesh (as min_distance, b's
// vertices taken only near a), or `bound` when that is smaller.
double shifted_distance(const TriangleTree& a, const Vec3& shift, const TriangleTree& b,
                        double bound);

// Smallest distance between the surfaces of a and b (0 only when they touch; it does not see
// intersection: use meshes_intersect). Infinity when either is empty.
double min_distance(const TriangleMesh& a, const TriangleMesh& b);

// Do the surfaces cross, or does one closed mesh hold the other?
bool meshes_intersect(const TriangleMesh& a, const TriangleMesh& b);

}  // namespace bolus
