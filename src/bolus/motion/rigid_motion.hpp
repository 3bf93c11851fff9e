// RigidMotion: the prescribed 6-degree-of-freedom motion of a wall body (the jaw), built from a
// MotionConfig:
//   x(t) = R(theta(t), u) (x0 - p) + p + d(t)
// with a fixed unit axis u, pivot p, angle profile theta(t) (rad) and translation profiles d(t)
// (m). Because the axis is fixed, dR/dt = theta'(t) [u]x R, so the velocity of the material point
// now at x is
//   v(x, t) = omega x (x - (p + d(t))) + d'(t),   omega = theta'(t) u,
// exact (from the profiles' analytic rates), never a finite difference.
#pragma once

#include <array>

#include "bolus/core/mat3.hpp"
#include "bolus/core/vec3.hpp"
#include "bolus/motion/profile.hpp"
#include "bolus/scene/scene_config.hpp"

namespace bolus {

// Where a body is at one time: x = R (x0 - pivot) + pivot + translation.
struct Pose {
    Mat3 rotation = Mat3::identity();
    Vec3 pivot{0, 0, 0};
    Vec3 translation{0, 0, 0};

    Vec3 apply(Vec3 x0) const { return rotation * (x0 - pivot) + pivot + translation; }
    Vec3 rotate(Vec3 n) const { return rotation * n; }  // directions: normals, tangents
};

class RigidMotion {
  public:
    RigidMotion() = default;  // at rest
    // Normalises the axis. Throws InputError for a zero or non-finite axis unless the angle is
    // the constant 0 (a body that never rotates needs no axis), a non-finite pivot, or a profile
    // that Profile rejects.
    explicit RigidMotion(const MotionConfig& config);

    Pose pose(double t) const;
    Vec3 angular_velocity(double t) const { return axis_ * angle_.rate(t); }  // rad/s
    Vec3 translational_velocity(double t) const;                              // m/s, d'(t)
    // Velocity of the material point currently at x_current (not its reference position).
    Vec3 velocity_of(Vec3 x_current, double t) const;
    bool moving() const;

    const Vec3& axis() const { return axis_; }
    const Vec3& pivot() const { return pivot_; }

  private:
    Vec3 translation(double t) const;

    Vec3 pivot_{0, 0, 0};
    Vec3 axis_{0, 0, 1};
    Profile angle_;
    std::array<Profile, 3> translation_;
};

}  // namespace bolus
