// Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012, table 1), support 2h, 3-D:
//   W(q) = 21 / (16 pi h^3) (1 - q/2)^4 (2q + 1),  0 <= q < 2,  q = r / h.
// Free of the pairing instability; an alternative to the paper's cubic spline.
#pragma once

#include <numbers>

#include "bolus/core/lanes.hpp"

namespace bolus {

struct WendlandC2 {
    double h;
    double inv_h;          // 1 / h: a multiply per pair instead of a division
    double sigma_over_h3;  // 21 / (16 pi h^3)
    double sigma_over_h5;  // 21 / (16 pi h^5), for the gradient factor without a division

    explicit WendlandC2(double h_)
        : h(h_),
          inv_h(1.0 / h_),
          sigma_over_h3(21.0 / (16.0 * std::numbers::pi * h_ * h_ * h_)),
          sigma_over_h5(sigma_over_h3 / (h_ * h_)) {}

    static constexpr double support_ratio = 2.0;
    // Cleary's xi for this kernel: the value that makes eq. 2's viscous term reproduce the
    // shear viscosity mu in a Couette flow (measured by tests/validation_fluid_test.cpp).
    static constexpr double cleary_xi = 5.0;
    double support() const { return support_ratio * h; }

    double value(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        const double t = 1 - 0.5 * q;
        return sigma_over_h3 * t * t * t * t * (2 * q + 1);
    }
    // dW/dr = sigma/h^4 * (-5 q (1 - q/2)^3).
    double derivative(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        const double t = 1 - 0.5 * q;
        return sigma_over_h3 / h * (-5 * q * t * t * t);
    }
    double gradient_factor(double r) const {
        const double q = r * inv_h;
        if (q >= 2) return 0;
        const double t = 1 - 0.5 * q;
        return sigma_over_h5 * (-5 * t * t * t);
    }
    // value and gradient_factor for q < 2 (the caller has tested the support), without a
    // branch.
    template <class T>  // double, Lanes or FloatLanes (core/lanes.hpp)
    T value_branchless(T r) const {
        using E = lane_scalar_t<T>;
        const T q = r * E(inv_h);
        const T t = E(1) - E(0.5) * q;
        return E(sigma_over_h3) * t * t * t * t * (E(2) * q + E(1));
    }
    template <class T>
    T gradient_factor_branchless(T r) const {
        using E = lane_scalar_t<T>;
        const T q = r * E(inv_h);
        const T t = E(1) - E(0.5) * q;
        return E(sigma_over_h5) * (E(-5) * t * t * t);
    }
    // The same (no division to share; the caller's 1 / r is not needed).
    template <class T>
    T gradient_factor_branchless(T r, T /*inv_r*/) const {
        return gradient_factor_branchless(r);
    }
};

}  // namespace bolus
