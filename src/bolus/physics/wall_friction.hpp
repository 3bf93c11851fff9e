// Coulomb friction between a solid particle and a wall body (beyond the paper, which leaves
// food-teeth contact frictionless; off unless a material sets `wall_friction`):
//
//   a_f = - v_t min(mu N / |v_t|, 1 / (2 dt)),
//
// N = sum_k w_k R(d_k) the particle's normal push from the body's samples (wall_penalty.hpp, an
// acceleration), v_t = sum_k w_k R_k (v_a - v_k)_t / N the push-weighted velocity of the
// particle relative to the wall, tangential to each sample's push direction, and mu the
// material's friction coefficient. Sliding, it is Coulomb's law: mu N against the relative
// motion. Slower than 2 dt mu N it is a drag that takes half the tangential relative velocity
// each step: a particle under a tangential load f < mu N then creeps at 2 dt f (about 2e-6 m/s
// for g at dt = 1e-7 s), which holds it as static friction would, with no contact history to
// store or checkpoint. The drag rate 1 / (2 dt) is what an explicit step can take (a rate below
// 2 / dt is stable; two bodies gripping one particle make it 1 / dt).
#pragma once

#include <algorithm>
#include <cmath>

#include "bolus/core/vec3.hpp"

namespace bolus {

// The friction acceleration of a particle pushed by `normal_push` (m/s^2, >= 0) and sliding at
// `tangential_velocity` relative to the wall, under a time step dt (none before the first step's
// dt is known: dt <= 0).
inline Vec3 wall_friction_acceleration(Vec3 tangential_velocity, double normal_push,
                                       double friction, double dt) {
    const double speed = norm(tangential_velocity);
    if (!(speed > 0) || !(normal_push > 0) || !(friction > 0) || !(dt > 0)) return {};
    const double rate = std::min(friction * normal_push / speed, 0.5 / dt);
    return -rate * tangential_velocity;
}

// The tangential part of a relative velocity against a push along the unit vector `along`.
inline Vec3 tangential_part(Vec3 velocity, Vec3 along) {
    return velocity - dot(velocity, along) * along;
}

}  // namespace bolus
