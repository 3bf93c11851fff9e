// Signed-distance building blocks for implicit solids (implicit_surface.hpp): f < 0 inside.
// Exact distances for the sphere, capsule, rounded box and torus; the ellipsoid is the usual
// first-order bound (exact sign, distance accurate near the surface). Smooth union and
// subtraction are Quilez's polynomial smooth minimum (blend width k, in metres): they round the
// joint over about k and equal the plain min/max where the two solids are more than k apart.
// (I. Quilez, "Smooth minimum", iquilezles.org/articles/smin; J. C. Hart 1996, "Sphere
// tracing", The Visual Computer 12(10), for the distance functions.)
#pragma once

#include <algorithm>
#include <cmath>

#include "bolus/core/vec3.hpp"

namespace bolus::sdf {

inline double sphere(const Vec3& p, const Vec3& center, double radius) {
    return norm(p - center) - radius;
}

// Axis-aligned ellipsoid with semi-axes r.
inline double ellipsoid(const Vec3& p, const Vec3& center, const Vec3& r) {
    const Vec3 q = p - center;
    const Vec3 a{q.x / r.x, q.y / r.y, q.z / r.z};
    const Vec3 b{q.x / (r.x * r.x), q.y / (r.y * r.y), q.z / (r.z * r.z)};
    const double k0 = norm(a), k1 = norm(b);
    if (k1 == 0) return -std::min({r.x, r.y, r.z});
    return k0 * (k0 - 1) / k1;
}

// The segment a-b thickened by `radius`.
inline double capsule(const Vec3& p, const Vec3& a, const Vec3& b, double radius) {
    const Vec3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return norm(p - (a + t * ab)) - radius;
}

// Axis-aligned box of half sizes `half` with its edges rounded by `round` (<= every half size).
inline double rounded_box(const Vec3& p, const Vec3& center, const Vec3& half, double round) {
    const Vec3 q{std::abs(p.x - center.x) - half.x + round,
                 std::abs(p.y - center.y) - half.y + round,
                 std::abs(p.z - center.z) - half.z + round};
    const Vec3 outside{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
    return norm(outside) + std::min(std::max({q.x, q.y, q.z}), 0.0) - round;
}

// Ring torus about the unit `axis` through `center`.
inline double torus(const Vec3& p, const Vec3& center, const Vec3& axis, double major,
                    double minor) {
    const Vec3 q = p - center;
    const double along = dot(q, axis);
    const double radial = norm(q - along * axis);
    const double dr = radial - major;
    return std::sqrt(dr * dr + along * along) - minor;
}

inline double smooth_union(double a, double b, double k) {
    if (k <= 0) return std::min(a, b);
    const double h = std::max(k - std::abs(a - b), 0.0) / k;
    return std::min(a, b) - h * h * k * 0.25;
}

// a with b carved out of it.
inline double smooth_subtraction(double a, double b, double k) {
    return -smooth_union(-a, b, k);
}

inline double intersection(double a, double b) {
    return std::max(a, b);
}

}  // namespace bolus::sdf
