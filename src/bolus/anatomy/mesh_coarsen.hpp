// Coarsening a marching-tetrahedra mesh by edge collapse: fewer, better-shaped triangles.
//
// Marching tetrahedra (implicit_surface.hpp) gives about seven triangles per cell^2 of surface,
// many of them slivers. coarsen_mesh collapses edges shorter than `target_edge`, shortest first,
// each to its midpoint (Hoppe, DeRose, Duchamp, McDonald & Stuetzle 1993, "Mesh optimization",
// SIGGRAPH, the edge-collapse operator), and keeps the surface a closed 2-manifold: an edge is
// collapsed only when its two end points share exactly the two neighbours opposite it (the link
// condition of Dey, Edelsbrunner, Guha & Nekhayev 1999, "Topology preserving edge contraction")
// and when no surviving triangle around it turns by more than `max_turn_deg` or loses most of its
// area (which also keeps sharp creases, such as an incisal edge, where they are). A midpoint is a
// convex combination, so every half-space that held both end points (the occlusal plane, the
// interproximal planes) still holds it.
#pragma once

#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

TriangleMesh coarsen_mesh(const TriangleMesh& mesh, double target_edge, double max_turn_deg = 20);

}  // namespace bolus
