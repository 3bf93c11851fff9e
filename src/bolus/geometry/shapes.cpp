#include "bolus/geometry/shapes.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "bolus/core/error.hpp"

namespace bolus {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
    using Ts::operator()...;
};

void require(bool ok, const std::string& message) {
    if (!ok) throw InputError(message);
}

void require_finite(const Vec3& v, const char* shape, const char* what) {
    require(is_finite(v),
            fmt::format("{} {} ({}, {}, {}) is not finite", shape, what, v.x, v.y, v.z));
}

void require_positive(double value, const char* shape, const char* what) {
    require(value > 0 && std::isfinite(value),
            fmt::format("{} {} must be positive and finite, got {}", shape, what, value));
}

void require_axis(const Vec3& axis, const char* shape) {
    require_finite(axis, shape, "axis");
    require(norm2(axis) > 0, fmt::format("{} axis must not be the zero vector", shape));
}

void validate(const Box& b) {
    require_finite(b.min, "box", "min");
    require_finite(b.max, "box", "max");
    require(b.min.x < b.max.x && b.min.y < b.max.y && b.min.z < b.max.z,
            fmt::format("box min ({}, {}, {}) must be below max ({}, {}, {}) on every axis",
                        b.min.x, b.min.y, b.min.z, b.max.x, b.max.y, b.max.z));
}
void validate(const Sphere& s) {
    require_finite(s.center, "sphere", "center");
    require_positive(s.radius, "sphere", "radius");
}
void validate(const Cylinder& c) {
    require_finite(c.center, "cylinder", "center");
    require_axis(c.axis, "cylinder");
    require_positive(c.radius, "cylinder", "radius");
    require_positive(c.length, "cylinder", "length");
    if (!(c.inner_radius >= 0 && c.inner_radius < c.radius))
        throw InputError(fmt::format("cylinder: inner_radius must lie in [0, radius = {}), got {}",
                                     c.radius, c.inner_radius));
}
void validate(const Ellipsoid& e) {
    require_finite(e.center, "ellipsoid", "center");
    require_positive(e.radii.x, "ellipsoid", "radius x");
    require_positive(e.radii.y, "ellipsoid", "radius y");
    require_positive(e.radii.z, "ellipsoid", "radius z");
}
void validate(const Torus& t) {
    require_finite(t.center, "torus", "center");
    require_axis(t.axis, "torus");
    require_positive(t.major_radius, "torus", "major_radius");
    require_positive(t.minor_radius, "torus", "minor_radius");
    require(t.minor_radius < t.major_radius,
            fmt::format("torus minor_radius {} must be below major_radius {} (a ring torus)",
                        t.minor_radius, t.major_radius));
}

bool strictly_inside(const Box& b, Vec3 p) {
    return p.x > b.min.x && p.x < b.max.x && p.y > b.min.y && p.y < b.max.y && p.z > b.min.z &&
           p.z < b.max.z;
}
bool strictly_inside(const Sphere& s, Vec3 p) {
    return norm2(p - s.center) < s.radius * s.radius;
}
bool strictly_inside(const Cylinder& c, Vec3 p) {
    const Vec3 u = normalized(c.axis);
    const Vec3 q = p - c.center;
    const double along = dot(q, u);
    const double rho2 = norm2(q - along * u);
    return std::abs(along) < 0.5 * c.length && rho2 < c.radius * c.radius &&
           rho2 > c.inner_radius * c.inner_radius;
}
bool strictly_inside(const Ellipsoid& e, Vec3 p) {
    const Vec3 q = p - e.center;
    const double x = q.x / e.radii.x, y = q.y / e.radii.y, z = q.z / e.radii.z;
    return x * x + y * y + z * z < 1;
}
// (rho - R)^2 + h^2 < r^2 with h the height along the axis and rho the distance from it.
bool strictly_inside(const Torus& t, Vec3 p) {
    const Vec3 u = normalized(t.axis);
    const Vec3 q = p - t.center;
    const double h = dot(q, u);
    const double rho = norm(q - h * u);
    const double d = rho - t.major_radius;
    return d * d + h * h < t.minor_radius * t.minor_radius;
}

// Half-extent along world axis e of a disc of radius r whose normal is the unit vector u:
// r sqrt(1 - u_e^2).
Vec3 disc_half_extent(const Vec3& u, double r) {
    return {r * std::sqrt(std::max(0.0, 1 - u.x * u.x)),
            r * std::sqrt(std::max(0.0, 1 - u.y * u.y)),
            r * std::sqrt(std::max(0.0, 1 - u.z * u.z))};
}

Box bounds(const Box& b) {
    return b;
}
Box bounds(const Sphere& s) {
    const Vec3 r{s.radius, s.radius, s.radius};
    return {s.center - r, s.center + r};
}
Box bounds(const Cylinder& c) {
    const Vec3 u = normalized(c.axis);
    const Vec3 cap = disc_half_extent(u, c.radius);
    const Vec3 half{std::abs(u.x) * 0.5 * c.length + cap.x, std::abs(u.y) * 0.5 * c.length + cap.y,
                    std::abs(u.z) * 0.5 * c.length + cap.z};
    return {c.center - half, c.center + half};
}
Box bounds(const Ellipsoid& e) {
    return {e.center - e.radii, e.center + e.radii};
}
Box bounds(const Torus& t) {
    const Vec3 ring = disc_half_extent(normalized(t.axis), t.major_radius);
    const Vec3 half = ring + Vec3{t.minor_radius, t.minor_radius, t.minor_radius};
    return {t.center - half, t.center + half};
}

constexpr double pi = std::numbers::pi;
double volume_of(const Box& b) {
    const Vec3 s = box_size(b);
    return s.x * s.y * s.z;
}
double volume_of(const Sphere& s) {
    return 4.0 / 3.0 * pi * s.radius * s.radius * s.radius;
}
double volume_of(const Cylinder& c) {
    return pi * (c.radius * c.radius - c.inner_radius * c.inner_radius) * c.length;
}
double volume_of(const Ellipsoid& e) {
    return 4.0 / 3.0 * pi * e.radii.x * e.radii.y * e.radii.z;
}
double volume_of(const Torus& t) {
    return 2 * pi * pi * t.major_radius * t.minor_radius * t.minor_radius;
}

}  // namespace

void validate_shape(const Shape& shape) {
    std::visit([](const auto& s) { validate(s); }, shape);
}

bool contains(const Shape& shape, Vec3 p) {
    return std::visit(
        [&](const auto& s) {
            validate(s);
            return strictly_inside(s, p);
        },
        shape);
}

Box bounding_box(const Shape& shape) {
    return std::visit(
        [](const auto& s) {
            validate(s);
            return bounds(s);
        },
        shape);
}

double volume(const Shape& shape) {
    return std::visit(
        [](const auto& s) {
            validate(s);
            return volume_of(s);
        },
        shape);
}

std::string shape_kind(const Shape& shape) {
    return std::visit(
        Overloaded{[](const Box&) { return "box"; }, [](const Sphere&) { return "sphere"; },
                   [](const Cylinder&) { return "cylinder"; },
                   [](const Ellipsoid&) { return "ellipsoid"; },
                   [](const Torus&) { return "torus"; }},
        shape);
}

}  // namespace bolus
