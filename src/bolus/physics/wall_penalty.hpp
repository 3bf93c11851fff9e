// Particle-wall repulsion: a Lennard-Jones style penalty on the normal distance to a wall
// sample (Monaghan 1994, "Simulating free surface flows with SPH", eq. 4.1), which replaces the
// pressure term for particle-wall pairs (paper, "SPH solid boundary conditions"):
//
//   a_a += sum_k w_k(t) R(d) n_k,    R(d) = D / d [ (r0 / d)^p1 - (r0 / d)^p2 ]   for d < r0,
//
// d = (x_a - x_k) . n_k the normal distance in front of wall sample k (the distance to the
// sample's triangle where the particle is not over it: see physics/rates.cpp), n_k its unit normal
// (pointing into the fluid), t the tangential distance, and D = strength * c^2 (m^2/s^2).
// Monaghan's own pair is p1 = 12, p2 = 4, with r0 the initial particle spacing.
//
// Real meshes are sampled at about the particle spacing but irregularly, so each sample's
// push is weighted by w_k = A_k W2(t; dx), a 2-D cubic spline over the tangential distance
// times the sample's area: sum_k w_k ~ 1 over a flat wall, so the force does not depend on how
// densely a wall happens to be sampled. The force is the gradient of the potential
// sum_k Phi(d_k) w_k(t_k), Phi' = -R: besides R w n it has the tangential part
// -Phi(d) dw/dt t_hat. Without it the field would have a curl wherever sum_k w_k varies along
// the wall, and a fixed wall would feed energy into fluid resting against it. Closer than 3/4 r0
// the push is held at R(3/4 r0) = 37.9 D / r0 and so it stays down to r0 / 2 behind the wall: a
// particle that got that deep is pushed back out with a force the time-step rules can follow (an
// unbounded (r0/d)^13 would give one particle kicks of thousands of m/s in a single step). A sample
// acts only on particles with d > -r0 / 2: the far face of a thin closed body, or a face of one
// body lying on another body's wall, must not push the fluid on the other side through it.
//
// Stiffness: near d = r0 the penalty is a spring of stiffness dR/dd = -D (p1 - p2) / r0^2, so an
// explicit step needs omega dt = sqrt(D (p1 - p2)) dt / r0 below about 0.5
// (penalty_time_step). With r0 = dx / 2 and D = 0.02 c^2 that limit, 0.62 dx / c, is just
// above eq. 5's 0.5 h / c = 0.65 dx / c at h = 1.3 dx: the default strength is the stiffest
// that does not shorten the step. The energy barrier from r0 to 3/4 r0 is 2.0 D = 0.04 c^2 per
// unit mass to 3/4 r0, and 0.95 c^2 more to r0 / 2 behind: a particle must arrive faster than
// 1.4 c to pass, against 0.005 c^2 for one at V_max = c / 10.
#pragma once

#include <cmath>
#include <numbers>
#include <utility>

namespace bolus {

struct PenaltyParams {
    double strength;  // D, m^2/s^2
    double range;     // r0, m
    int p1 = 12, p2 = 4;
};

// x^n for n >= 0 by repeated squaring (12 takes 5 multiplies, not 12); x a double or Lanes
// (core/lanes.hpp).
template <class T>
inline T int_pow(T x, int n) {
    T r{};
    r += 1;
    while (n > 0) {
        if (n & 1) r *= x;
        x *= x;
        n >>= 1;
    }
    return r;
}

// R(d) and Phi(d) together, sharing the powers (the form the pair loop uses).
struct PenaltyValue {
    double acceleration;  // R(d), m/s^2
    double potential;     // Phi(d), m^2/s^2
    double stiffness;     // -dR/dd, 1/s^2: 0 where R is held (d < 3/4 r0) and out of range
};

// R(d) of the header, m/s^2; zero at and beyond r0.
inline double penalty_acceleration(double d, const PenaltyParams& p) {
    if (d >= p.range || d <= -0.5 * p.range) return 0;
    const double d_eff = d > 0.75 * p.range ? d : 0.75 * p.range;
    const double ratio = p.range / d_eff;
    return p.strength / d_eff * (int_pow(ratio, p.p1) - int_pow(ratio, p.p2));
}

// The potential of R: Phi(d) = integral from d to r0 of R, so that R = -dPhi/dd; linear where R
// is held constant (d < 3/4 r0). Zero at and beyond r0.
inline double penalty_potential(double d, const PenaltyParams& p) {
    if (d >= p.range || d <= -0.5 * p.range) return 0;
    const double d_cap = 0.75 * p.range;
    const double d_eff = d > d_cap ? d : d_cap;
    const double ratio = p.range / d_eff;
    const double phi =
        p.strength * ((int_pow(ratio, p.p1) - 1) / p.p1 - (int_pow(ratio, p.p2) - 1) / p.p2);
    return d > d_cap ? phi : phi + penalty_acceleration(d_cap, p) * (d_cap - d);
}

inline PenaltyValue penalty_value(double d, const PenaltyParams& p) {
    if (d >= p.range || d <= -0.5 * p.range) return {0, 0, 0};
    const double d_cap = 0.75 * p.range;
    const double d_eff = d > d_cap ? d : d_cap;
    const double inv_d = 1 / d_eff;  // the one division
    const double ratio = p.range * inv_d;
    double x1, x2;
    if (p.p1 == 12 && p.p2 == 4) {  // Monaghan's pair, the default: no loops, no branches
        const double r2 = ratio * ratio;
        x2 = r2 * r2;
        x1 = x2 * x2 * x2;
    } else {
        x1 = int_pow(ratio, p.p1);
        x2 = int_pow(ratio, p.p2);
    }
    const double R = p.strength * inv_d * (x1 - x2);
    const double phi = p.strength * ((x1 - 1) * (1.0 / p.p1) - (x2 - 1) * (1.0 / p.p2));
    if (d <= d_cap) return {R, phi + R * (d_cap - d), 0};
    return {R, phi, p.strength * inv_d * inv_d * ((p.p1 + 1) * x1 - (p.p2 + 1) * x2)};
}

// The tangential weight and its slope together, for a smoothing length whose reciprocal and
// normalisation are worked out once (the form the pair loop uses; see the two functions below).
struct TangentialKernel {
    double inv_s, sigma;  // 1 / s, 10 / (7 pi s^2)
    explicit TangentialKernel(double s)
        : inv_s(1 / s), sigma(10.0 / (7.0 * std::numbers::pi * s * s)) {}
    // {W2(t), dW2/dt}
    std::pair<double, double> at(double t) const {
        const double q = t * inv_s;
        if (q >= 2) return {0, 0};
        if (q < 1)
            return {sigma * (1 - 1.5 * q * q + 0.75 * q * q * q),
                    sigma * inv_s * (-3 * q + 2.25 * q * q)};
        const double u = 2 - q;
        return {sigma * 0.25 * u * u * u, -sigma * inv_s * 0.75 * u * u};
    }
};

// The largest stable step for the penalty spring at d = r0 (omega dt = 0.5). Deeper in, the
// spring stiffens (-dR/dd rises 29 times from r0 to 0.81 r0), and a particle pinched in a gap
// narrower than 2 r0 feels two of them: the step rule then also takes the stiffest particle's
// summed stiffness K, dt <= 1 / sqrt(K) (Rates::penalty_stiffness; Simulation::next_time_step).
inline double penalty_time_step(const PenaltyParams& p) {
    return 0.5 * p.range / std::sqrt(p.strength * (p.p1 - p.p2));
}

// The 2-D cubic spline (Monaghan 1992) with smoothing length s, normalised over the plane;
// support 2 s.
inline double tangential_weight_density(double t, double s);

// d/dt of tangential_weight_density.
inline double tangential_weight_slope(double t, double s) {
    const double q = t / s;
    if (q >= 2) return 0;
    const double sigma = 10.0 / (7.0 * std::numbers::pi * s * s * s);
    if (q < 1) return sigma * (-3 * q + 2.25 * q * q);
    const double u = 2 - q;
    return -sigma * 0.75 * u * u;
}

inline double tangential_weight_density(double t, double s) {
    const double q = t / s;
    if (q >= 2) return 0;
    const double sigma = 10.0 / (7.0 * std::numbers::pi * s * s);
    if (q < 1) return sigma * (1 - 1.5 * q * q + 0.75 * q * q * q);
    const double u = 2 - q;
    return sigma * 0.25 * u * u * u;
}

}  // namespace bolus
