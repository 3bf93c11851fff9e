// Monaghan's predictor-corrector (Monaghan 1989, J. Comput. Phys. 82; Monaghan 1994 eq. 4.2),
// with one evaluation of the rates per step, apart from the physics that gives the rates.
//
// State (x, v, rho) at t^n; rates (a*, D*) from the previous step's evaluation (at the half
// step t^{n-1/2}) and (a**, D**) from the one before (t^{n-3/2}).
//   predict:  x' = x + dt/2 v,   v' = v + dt/2 a_n,   rho' = rho + dt/2 D_n       (half step)
//             with the rates at t^n extrapolated: a_n = 1.5 a* - 0.5 a**  (likewise D_n)
//   evaluate: a, D at (x', v', rho', t + dt/2)                  [the physics, elsewhere]
//   correct:  v^{n+1} = v + dt a,   rho^{n+1} = rho + dt D,
//             x^{n+1} = x + dt/2 (v + v^{n+1})  (= 2 x'' - x with x'' = x + dt/2 v'')
// The rates of this evaluation become (a*, D*) and the old (a*, D*) become (a**, D**).
//
// Why extrapolate: with a single evaluation the prediction can only use rates from earlier
// evaluations. Using a* itself (the rate half a step old) makes the pressure-density coupling
// of weakly compressible SPH grow by a factor 1 + O((c dt / h)^4) per step: an acoustic mode
// at c dt / h = 0.5 gains about 3 % a step, which only a large viscosity damps. Linear
// extrapolation to t^n keeps the acoustic mode neutral up to omega dt ~ 0.5 (the Courant
// factor of eq. 5) and costs no evaluation.
#pragma once

#include <span>

#include "bolus/core/parallel.hpp"
#include "bolus/core/vec3.hpp"

namespace bolus {

struct IntegratorState {
    std::span<Vec3> position;
    std::span<Vec3> velocity;
    std::span<double> density;
    std::span<const Vec3> acceleration;  // a*, the last evaluation's rates
    std::span<const double> density_rate;
    std::span<const Vec3> previous_acceleration;  // a**, the evaluation before
    std::span<const double> previous_density_rate;
};

struct HalfStep {
    std::span<Vec3> position;
    std::span<Vec3> velocity;
    std::span<double> density;
};

inline void predict_half_step(const IntegratorState& s, const HalfStep& half, double dt) {
    const double h = 0.5 * dt;
    parallel_for(s.position.size(), [&](std::size_t i) {
        half.position[i] = s.position[i] + h * s.velocity[i];
        half.velocity[i] =
            s.velocity[i] + h * (1.5 * s.acceleration[i] - 0.5 * s.previous_acceleration[i]);
        half.density[i] =
            s.density[i] + h * (1.5 * s.density_rate[i] - 0.5 * s.previous_density_rate[i]);
    });
}

// Advances the state to t + dt with the rates evaluated at the half step. `drift` is an
// optional extra velocity for the position update only (XSPH); empty for none.
inline void correct_full_step(const IntegratorState& s, double dt, std::span<const Vec3> drift) {
    parallel_for(s.position.size(), [&](std::size_t i) {
        const Vec3 v_new = s.velocity[i] + dt * s.acceleration[i];
        Vec3 mean_velocity = 0.5 * (s.velocity[i] + v_new);
        if (!drift.empty()) mean_velocity += drift[i];
        s.position[i] += dt * mean_velocity;
        s.velocity[i] = v_new;
        s.density[i] += dt * s.density_rate[i];
    });
}

// The same scheme for a further state variable q (the solids' deviatoric stress): the
// half-step value from the extrapolated rate, and the full step from the half-step rate.
template <class T>
void predict_half_step(std::span<const T> q, std::span<const T> rate,
                       std::span<const T> previous_rate, std::span<T> half, double dt) {
    const double h = 0.5 * dt;
    parallel_for(q.size(), [&](std::size_t i) {
        half[i] = q[i] + h * (1.5 * rate[i] - 0.5 * previous_rate[i]);
    });
}

template <class T>
void correct_full_step(std::span<T> q, std::span<const T> rate, double dt) {
    parallel_for(q.size(), [&](std::size_t i) { q[i] = q[i] + dt * rate[i]; });
}

}  // namespace bolus
