// Wall bodies and their surface samples.
//
// A wall body is a triangle mesh (open or closed) that moves rigidly or deforms (skinning).
// Its surface is sampled at about the particle spacing; each sample is a triangle and
// barycentric coordinates, so it follows the mesh wherever its vertices go. Samples carry
// their position, velocity (for no-slip), unit normal (the side the fluid is on) and the
// area they stand for (for the penalty's tangential weight).
//
// Cost: a mouth has ~10^5 wall samples for ~3x10^4 food particles. Only the samples near
// particles (listed at the last neighbour build) are updated each step; the rest cost only
// the vertex update of their body.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"
#include "bolus/geometry/triangle_mesh.hpp"
#include "bolus/motion/rigid_motion.hpp"
#include "bolus/motion/skinning.hpp"
#include "bolus/neighbours/occupancy_mask.hpp"

namespace bolus {

struct WallBody {
    std::string name;
    TriangleMesh rest_mesh;             // the mesh at t = 0
    std::vector<Vec3> vertices;         // current vertex positions
    std::vector<Vec3> vertex_velocity;  // current vertex velocities
    std::optional<RigidMotion> motion;  // none: fixed
    // A deforming body: skinned to joints first, then carried by `motion` if it has one
    // (a tongue riding on the lower jaw).
    std::optional<SkinnedMotion> skin;
    bool flip_normals = false;
    Vec3 torque_point{0, 0, 0};
    std::vector<Vec3> vertices_at_build;  // skinned: where the vertices were at the last build
    Pose pose_at_build;                   // rigid: where the body was at the last build
    Box rest_bounds;                      // of the rest mesh (bounds a rigid body's motion)

    bool moving() const { return motion.has_value() || skin.has_value(); }
};

// All wall samples of all bodies, as a structure of arrays.
struct WallSamples {
    std::vector<std::uint32_t> body, triangle;
    std::vector<double> b1, b2, area;
    // In-plane distance from the sample to its triangle's nearest edge: a particle whose
    // tangential offset from the sample is smaller lies over the triangle.
    std::vector<double> edge_clearance;
    std::vector<Vec3> position, velocity, normal;

    std::size_t size() const { return body.size(); }
};

class Walls {
  public:
    // Adds a body and samples its surface at `spacing`.
    void add(WallBody body, double spacing);

    // Moves the moving bodies' vertices (and their velocities) to time t: of a rigid body only
    // the vertices of the triangles the active samples lie on (set_active), of a skinned body
    // all. A mouth has ~10^5 vertices, of which the food touches a few hundred.
    void move_vertices(double t);
    // Every vertex of every moving body (for output and list builds).
    void move_all_vertices(double t);
    // The samples the particles are near (from the last list build); until the first call,
    // every vertex is active.
    void set_active(std::span<const std::uint32_t> samples);
    // The fastest any point of a moving body moves at time t (a bound, m/s).
    double max_speed(double t) const;
    // Recomputes position, velocity and normal of the listed samples from their vertices; the
    // samples of a body that does not move keep what add() computed.
    void update_samples(std::span<const std::uint32_t> samples);
    void update_all_samples();
    // The samples in the marked cells of `near`, in ascending order, those of moving bodies
    // recomputed from the vertices as they are now (move them first). Only the samples of the
    // triangles whose vertices' box meets a marked cell are looked at (a sample lies in its
    // triangle): a mouth's million samples cost what its 10^5 triangles do. The samples of moving
    // bodies elsewhere keep the positions of their last update; nothing reads them until they come
    // near.
    std::vector<std::uint32_t> samples_near(const OccupancyMask& near);

    // The largest distance any wall point has moved between mark_built() and time t (bounds
    // every sample: a sample is a convex combination of its triangle's vertices; a rigid body's
    // points move by at most what the corners of its rest bounding box move).
    double max_displacement_since_build(double t) const;
    void mark_built(double t);

    const std::vector<WallBody>& bodies() const { return bodies_; }
    bool any_moving() const {
        for (const WallBody& b : bodies_)
            if (b.moving()) return true;
        return false;
    }
    const WallSamples& samples() const { return samples_; }
    std::size_t size() const { return samples_.size(); }

  private:
    void update_sample(std::size_t s);

    std::vector<WallBody> bodies_;
    WallSamples samples_;
    // The samples of each triangle: those of body b's triangle t are
    // by_triangle_[triangle_start_[first_triangle_[b] + t] .. triangle_start_[... + t + 1]).
    std::vector<std::uint32_t> first_triangle_, triangle_start_{0}, by_triangle_;
    std::vector<std::vector<std::uint32_t>> active_vertices_;  // per body; empty: all
    bool active_set_ = false;
};

}  // namespace bolus
