#include "bolus/sim/walls.hpp"

#include <algorithm>

#include "bolus/core/parallel.hpp"
#include "bolus/geometry/surface_sampling.hpp"

namespace bolus {

void Walls::add(WallBody body, double spacing) {
    const std::uint32_t id = static_cast<std::uint32_t>(bodies_.size());
    if (body.vertices.empty()) body.vertices = body.rest_mesh.vertices;
    body.vertex_velocity.assign(body.vertices.size(), Vec3{});
    body.vertices_at_build = body.vertices;
    const auto samples = sample_surface(body.rest_mesh, spacing);

    std::vector<std::uint32_t> per_triangle(body.rest_mesh.triangles.size(), 0);
    for (const auto& s : samples) ++per_triangle[s.triangle];
    for (const auto& s : samples) {
        samples_.body.push_back(id);
        samples_.triangle.push_back(s.triangle);
        samples_.b1.push_back(s.b1);
        samples_.b2.push_back(s.b2);
        samples_.area.push_back(triangle_area(body.rest_mesh, s.triangle) /
                                per_triangle[s.triangle]);
    }
    const std::size_t n = samples_.body.size();
    samples_.edge_clearance.resize(n);
    samples_.position.resize(n);
    samples_.velocity.resize(n);
    samples_.normal.resize(n);
    bodies_.push_back(std::move(body));
    for (std::size_t s = n - samples.size(); s < n; ++s) update_sample(s);
}

void Walls::move_vertices(double t) {
    for (auto& body : bodies_) {
        if (!body.moving()) continue;
        if (body.skin) {
            body.skin->deform(t, body.rest_mesh.vertices, body.vertices, body.vertex_velocity);
            if (!body.motion) continue;
            // Then carried rigidly: x = R s + ..., v = R s' + the rigid velocity at x.
            const Pose pose = body.motion->pose(t);
            for (std::size_t v = 0; v < body.vertices.size(); ++v) {
                body.vertices[v] = pose.apply(body.vertices[v]);
                body.vertex_velocity[v] = pose.rotate(body.vertex_velocity[v]) +
                                          body.motion->velocity_of(body.vertices[v], t);
            }
            continue;
        }
        const Pose pose = body.motion->pose(t);
        for (std::size_t v = 0; v < body.vertices.size(); ++v) {
            body.vertices[v] = pose.apply(body.rest_mesh.vertices[v]);
            body.vertex_velocity[v] = body.motion->velocity_of(body.vertices[v], t);
        }
    }
}

void Walls::update_sample(std::size_t s) {
    const WallBody& body = bodies_[samples_.body[s]];
    const auto& tri = body.rest_mesh.triangles[samples_.triangle[s]];
    const double b1 = samples_.b1[s], b2 = samples_.b2[s], b0 = 1 - b1 - b2;
    const Vec3 &x0 = body.vertices[tri[0]], &x1 = body.vertices[tri[1]],
               &x2 = body.vertices[tri[2]];
    samples_.position[s] = b0 * x0 + b1 * x1 + b2 * x2;
    samples_.velocity[s] = b0 * body.vertex_velocity[tri[0]] + b1 * body.vertex_velocity[tri[1]] +
                           b2 * body.vertex_velocity[tri[2]];
    const Vec3 area2 = cross(x1 - x0, x2 - x0);  // twice the area, along the normal
    const Vec3 n = normalized(area2);
    samples_.normal[s] = body.flip_normals ? -n : n;
    // Distance to an edge's line = twice the sub-triangle's area / the edge's length.
    const double twice_area = norm(area2);
    const double e0 = norm(x2 - x1), e1 = norm(x0 - x2), e2 = norm(x1 - x0);
    samples_.edge_clearance[s] =
        std::min({e0 > 0 ? b0 * twice_area / e0 : 0.0, e1 > 0 ? b1 * twice_area / e1 : 0.0,
                  e2 > 0 ? b2 * twice_area / e2 : 0.0});
}

void Walls::update_samples(std::span<const std::uint32_t> samples) {
    parallel_for(samples.size(), [&](std::size_t k) { update_sample(samples[k]); });
}

void Walls::update_all_samples() {
    parallel_for(samples_.size(), [&](std::size_t s) { update_sample(s); });
}

double Walls::max_displacement_since_build() const {
    double worst = 0;
    for (const auto& body : bodies_) {
        if (!body.moving()) continue;
        for (std::size_t v = 0; v < body.vertices.size(); ++v)
            worst = std::max(worst, norm2(body.vertices[v] - body.vertices_at_build[v]));
    }
    return std::sqrt(worst);
}

void Walls::mark_built() {
    for (auto& body : bodies_) body.vertices_at_build = body.vertices;
}

}  // namespace bolus
