// MeshReport: what `bolus mesh-info` tells a user about a mesh before it goes into a scene:
// size, units, quality (degenerate triangles, edge lengths) and topology (open, non-manifold and
// inconsistently oriented edges; closed or not). A wall may be open; a body to fill must be
// closed.
// Enclosed volume by the divergence theorem: V = 1/6 sum_t v0 . (v1 x v2), exact for a closed
// polyhedron; positive when the normals point outwards.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "bolus/geometry/box.hpp"
#include "bolus/geometry/mesh_edges.hpp"
#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

struct MeshReport {
    std::string name;
    std::size_t triangle_count = 0;
    std::size_t vertex_count = 0;
    Box bounds;
    std::size_t edge_count = 0;
    std::size_t open_edge_count = 0;          // edges of one triangle only (the boundary)
    std::size_t non_manifold_edge_count = 0;  // edges of three or more triangles
    std::size_t inconsistent_edge_count = 0;  // edges whose two triangles wind the same way
    std::size_t degenerate_triangle_count = 0;
    double min_edge_length = 0, mean_edge_length = 0, max_edge_length = 0;  // m
    double area = 0;                                                        // m^2
    bool closed = false;                    // no open and no non-manifold edges
    std::optional<double> enclosed_volume;  // m^3, only when closed
    std::string units_guess;                // "m", "mm" or "unknown"
    std::string units_explanation;          // one sentence saying why
};

MeshReport analyse_mesh(const TriangleMesh& mesh);

// Human-readable report, one item per line.
std::string format_report(const MeshReport& report);

// Divergence-theorem volume 1/6 sum v0 . (v1 x v2); meaningful only for a closed mesh.
double signed_volume(const TriangleMesh& mesh);

// A triangle with a repeated vertex or a height below 1e-9 of its longest edge.
bool is_degenerate(const TriangleMesh& mesh, std::size_t t);

}  // namespace bolus
