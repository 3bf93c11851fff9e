// Cubic spline kernel (Monaghan & Lattanzio 1985; Monaghan 1992, eq. 2.6), support 2h, 3-D:
//   W(q) = sigma / h^3 * { 1 - 1.5 q^2 + 0.75 q^3        0 <= q < 1
//                          0.25 (2 - q)^3                1 <= q < 2
//                          0                             q >= 2 },   q = r / h, sigma = 1/pi.
// The kernel of the paper. Plain value type: no virtuals, no static state.
#pragma once

#include <numbers>

#include "bolus/core/lanes.hpp"

namespace bolus {

struct CubicSpline {
    double h;
    double inv_h;          // 1 / h: a multiply per pair instead of a division
    double sigma_over_h3;  // 1 / (pi h^3)
    double sigma_over_h4;  // 1 / (pi h^4)
    double sigma_over_h5;  // 1 / (pi h^5), for the gradient factor without a division

    explicit CubicSpline(double h_)
        : h(h_),
          inv_h(1.0 / h_),
          sigma_over_h3(1.0 / (std::numbers::pi * h_ * h_ * h_)),
          sigma_over_h4(sigma_over_h3 / h_),
          sigma_over_h5(sigma_over_h3 / (h_ * h_)) {}

    static constexpr double support_ratio = 2.0;  // support radius / h
    // Cleary's viscosity normalisation xi for this kernel (Cleary 1998; paper eq. 2).
    static constexpr double cleary_xi = 4.963;
    double support() const { return support_ratio * h; }

    double value(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        if (q < 1) return sigma_over_h3 * (1 - 1.5 * q * q + 0.75 * q * q * q);
        const double t = 2 - q;
        return sigma_over_h3 * 0.25 * t * t * t;
    }
    // dW/dr.
    double derivative(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        if (q < 1) return sigma_over_h3 / h * (-3 * q + 2.25 * q * q);
        const double t = 2 - q;
        return -sigma_over_h3 / h * 0.75 * t * t;
    }
    // F(r) = (dW/dr) / r, so that grad_a W_ab = r_ab F(r). Finite at r -> 0.
    double gradient_factor(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        if (q < 1) return sigma_over_h5 * (-3 + 2.25 * q);
        const double t = 2 - q;
        return -sigma_over_h5 * 0.75 * t * t / q;
    }
    // value and gradient_factor for q < 2 (the caller has tested the support), as selects
    // that vectorise.
    template <class T>  // double, Lanes or FloatLanes (core/lanes.hpp)
    T value_branchless(T r) const {
        using E = lane_scalar_t<T>;
        const T q = r * E(inv_h);
        const T t = E(2) - q;
        const T inner = E(sigma_over_h3) * (E(1) - E(1.5) * q * q + E(0.75) * q * q * q);
        const T outer = E(sigma_over_h3) * E(0.25) * t * t * t;
        return q < E(1) ? inner : outer;
    }
    template <class T>
    T gradient_factor_branchless(T r) const {
        using E = lane_scalar_t<T>;
        const T q = r * E(inv_h);
        const T t = E(2) - q;
        const T inner = E(sigma_over_h5) * (E(-3) + E(2.25) * q);
        const T outer = E(-sigma_over_h5) * E(0.75) * t * t / q;
        return q < E(1) ? inner : outer;
    }
    // The same given 1 / r from the caller (no division here).
    template <class T>
    T gradient_factor_branchless(T r, T inv_r) const {
        using E = lane_scalar_t<T>;
        const T q = r * E(inv_h);
        const T t = E(2) - q;
        const T inner = E(sigma_over_h5) * (E(-3) + E(2.25) * q);
        const T outer = E(-sigma_over_h4) * E(0.75) * t * t * inv_r;
        return q < E(1) ? inner : outer;
    }
};

}  // namespace bolus
