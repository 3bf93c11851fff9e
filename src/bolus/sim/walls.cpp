#include "bolus/sim/walls.hpp"

#include <algorithm>
#include <array>

#include "bolus/core/parallel.hpp"
#include "bolus/geometry/surface_sampling.hpp"

namespace bolus {

void Walls::add(WallBody body, double spacing) {
    const std::uint32_t id = static_cast<std::uint32_t>(bodies_.size());
    if (body.vertices.empty()) body.vertices = body.rest_mesh.vertices;
    body.vertex_velocity.assign(body.vertices.size(), Vec3{});
    body.vertices_at_build = body.vertices;
    body.rest_bounds = bounding_box(body.rest_mesh);
    if (body.motion) body.pose_at_build = body.motion->pose(0);
    const auto samples = sample_surface(body.rest_mesh, spacing);

    std::vector<std::uint32_t> per_triangle(body.rest_mesh.triangles.size(), 0);
    for (const auto& s : samples) ++per_triangle[s.triangle];
    // The body's triangles' sample ranges, after those of the bodies before it.
    const std::uint32_t first_sample = static_cast<std::uint32_t>(samples_.size());
    const std::size_t base = triangle_start_.size() - 1;
    first_triangle_.push_back(static_cast<std::uint32_t>(base));
    for (const std::uint32_t count : per_triangle)
        triangle_start_.push_back(triangle_start_.back() + count);
    by_triangle_.resize(triangle_start_.back());
    {
        std::vector<std::uint32_t> fill(triangle_start_.begin() + static_cast<std::ptrdiff_t>(base),
                                        triangle_start_.end() - 1);
        for (std::uint32_t k = 0; k < samples.size(); ++k)
            by_triangle_[fill[samples[k].triangle]++] = first_sample + k;
    }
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

namespace {

// The eight corners of a box: a rigid map moves every point of the box by at most what it
// moves one of them (the displacement and the velocity are affine in the point).
std::array<Vec3, 8> corners(const Box& b) {
    std::array<Vec3, 8> c;
    for (int k = 0; k < 8; ++k)
        c[k] = {(k & 1) ? b.max.x : b.min.x, (k & 2) ? b.max.y : b.min.y,
                (k & 4) ? b.max.z : b.min.z};
    return c;
}

// Moves vertices `which` (all when null) of `body` to time t.
void move_body(WallBody& body, double t, const std::vector<std::uint32_t>* which) {
    if (body.skin) {
        body.skin->deform(t, body.rest_mesh.vertices, body.vertices, body.vertex_velocity);
        if (!body.motion) return;
        // Then carried rigidly: x = R s + ..., v = R s' + the rigid velocity at x.
        const Pose pose = body.motion->pose(t);
        for (std::size_t v = 0; v < body.vertices.size(); ++v) {
            body.vertices[v] = pose.apply(body.vertices[v]);
            body.vertex_velocity[v] = pose.rotate(body.vertex_velocity[v]) +
                                      body.motion->velocity_of(body.vertices[v], t);
        }
        return;
    }
    const Pose pose = body.motion->pose(t);
    const auto move = [&](std::size_t v) {
        body.vertices[v] = pose.apply(body.rest_mesh.vertices[v]);
        body.vertex_velocity[v] = body.motion->velocity_of(body.vertices[v], t);
    };
    if (which) {
        for (const std::uint32_t v : *which) move(v);
    } else {
        parallel_for(body.vertices.size(), move);
    }
}

}  // namespace

void Walls::move_vertices(double t) {
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        if (bodies_[b].moving())
            move_body(bodies_[b], t, active_set_ ? &active_vertices_[b] : nullptr);
}

void Walls::move_all_vertices(double t) {
    for (auto& body : bodies_)
        if (body.moving()) move_body(body, t, nullptr);
}

void Walls::set_active(std::span<const std::uint32_t> samples) {
    active_vertices_.assign(bodies_.size(), {});
    std::vector<std::vector<char>> seen(bodies_.size());
    for (std::size_t b = 0; b < bodies_.size(); ++b)
        if (bodies_[b].moving()) seen[b].assign(bodies_[b].vertices.size(), 0);
    for (const std::uint32_t k : samples) {
        const std::uint32_t b = samples_.body[k];
        if (!bodies_[b].moving()) continue;
        for (const std::uint32_t v : bodies_[b].rest_mesh.triangles[samples_.triangle[k]])
            if (!seen[b][v]) {
                seen[b][v] = 1;
                active_vertices_[b].push_back(v);
            }
    }
    active_set_ = true;
}

double Walls::max_speed(double t) const {
    double fastest = 0;
    for (const auto& body : bodies_) {
        if (!body.moving()) continue;
        if (body.skin) {
            for (const Vec3& u : body.vertex_velocity) fastest = std::max(fastest, norm(u));
            continue;
        }
        const Pose pose = body.motion->pose(t);
        for (const Vec3& c : corners(body.rest_bounds))
            fastest = std::max(fastest, norm(body.motion->velocity_of(pose.apply(c), t)));
    }
    return fastest;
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
    parallel_for(samples.size(), [&](std::size_t k) {
        if (bodies_[samples_.body[samples[k]]].moving()) update_sample(samples[k]);
    });
}

void Walls::update_all_samples() {
    parallel_for(samples_.size(), [&](std::size_t s) {
        if (bodies_[samples_.body[s]].moving()) update_sample(s);
    });
}

std::vector<std::uint32_t> Walls::samples_near(const OccupancyMask& near) {
    // A sample is a convex combination of its triangle's vertices: in their box, but for the
    // rounding of the combination, which the pad covers.
    const Vec3 pad{1e-9, 1e-9, 1e-9};
    std::vector<std::uint32_t> candidates;
    std::vector<std::uint8_t> reaches;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
        const WallBody& body = bodies_[b];
        const auto& triangles = body.rest_mesh.triangles;
        reaches.assign(triangles.size(), 0);
        parallel_for(triangles.size(), [&](std::size_t t) {
            const Vec3 &x0 = body.vertices[triangles[t][0]], &x1 = body.vertices[triangles[t][1]],
                       &x2 = body.vertices[triangles[t][2]];
            reaches[t] = near.meets(cwise_min(x0, cwise_min(x1, x2)) - pad,
                                    cwise_max(x0, cwise_max(x1, x2)) + pad);
        });
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            if (!reaches[t]) continue;
            const std::size_t g = first_triangle_[b] + t;
            candidates.insert(
                candidates.end(),
                by_triangle_.begin() + static_cast<std::ptrdiff_t>(triangle_start_[g]),
                by_triangle_.begin() + static_cast<std::ptrdiff_t>(triangle_start_[g + 1]));
        }
    }
    std::vector<std::uint8_t> keep(candidates.size());
    parallel_for(candidates.size(), [&](std::size_t c) {
        const std::uint32_t k = candidates[c];
        if (bodies_[samples_.body[k]].moving()) update_sample(k);
        keep[c] = near.contains(samples_.position[k]);
    });
    std::size_t kept = 0;
    for (std::size_t c = 0; c < candidates.size(); ++c)
        if (keep[c]) candidates[kept++] = candidates[c];
    candidates.resize(kept);
    // Ascending, as the samples are numbered: the wall lists then come out of the row search
    // in order, with no sort of each list (0.7 % of the fluid benchmark when they did not).
    std::sort(candidates.begin(), candidates.end());
    return candidates;
}

double Walls::max_displacement_since_build(double t) const {
    double worst = 0;
    for (const auto& body : bodies_) {
        if (!body.moving()) continue;
        if (body.skin) {
            for (std::size_t v = 0; v < body.vertices.size(); ++v)
                worst = std::max(worst, norm2(body.vertices[v] - body.vertices_at_build[v]));
            continue;
        }
        const Pose now = body.motion->pose(t);
        for (const Vec3& c : corners(body.rest_bounds))
            worst = std::max(worst, norm2(now.apply(c) - body.pose_at_build.apply(c)));
    }
    return std::sqrt(worst);
}

void Walls::mark_built(double t) {
    for (auto& body : bodies_) {
        if (!body.moving()) continue;
        if (body.skin)
            body.vertices_at_build = body.vertices;
        else
            body.pose_at_build = body.motion->pose(t);
    }
}

}  // namespace bolus
