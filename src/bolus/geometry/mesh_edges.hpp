// The undirected edges of a welded triangle mesh and how the triangles use them: the topology
// behind "is this surface closed" and "are its triangles consistently wound".
// A closed, consistently oriented (2-manifold) surface uses every edge in exactly two triangles,
// once in each direction (a -> b in one, b -> a in the other).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

struct MeshEdge {
    std::uint32_t a = 0, b = 0;   // vertex indices, a < b
    std::uint32_t triangles = 0;  // how many triangles use the edge
    std::uint32_t forward = 0;    // how many of those traverse it as a -> b
};

// One entry per distinct undirected edge, sorted by (a, b). Degenerate edges (a == b) are left
// out.
std::vector<MeshEdge> mesh_edges(const TriangleMesh& mesh);

inline bool is_open(const MeshEdge& e) {
    return e.triangles == 1;
}
inline bool is_non_manifold(const MeshEdge& e) {
    return e.triangles > 2;
}
// Two triangles that traverse their shared edge in the same direction face opposite ways.
inline bool is_inconsistently_oriented(const MeshEdge& e) {
    return e.triangles == 2 && e.forward != 1;
}

// The boundary edges (used by one triangle only) as (a, b) vertex index pairs, a < b, sorted.
std::vector<std::pair<std::uint32_t, std::uint32_t>> open_edges(const TriangleMesh& mesh);

}  // namespace bolus
