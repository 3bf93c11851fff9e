// Artificial stress against the tensile instability (Monaghan 2000, J. Comput. Phys. 159;
// Gray, Monaghan & Swift 2001, Comput. Methods Appl. Mech. Engrg. 190, eqs. 3.4-3.7):
//
//   d v_a / dt += sum_b m_b f_ab^n (R_a + R_b) . grad_a W_ab,   f_ab = W(r_ab) / W(dx),
//
// R_a built in the principal frame of sigma_a: R'^ii = -epsilon sigma'^ii / rho_a^2 where the
// principal stress sigma'^ii is tensile (> 0), else 0, and rotated back. The paper uses
// epsilon = 0.3; n = 4 is Gray's exponent. Both are scene parameters.
#pragma once

#include "bolus/core/lanes.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/physics/wall_penalty.hpp"  // int_pow

namespace bolus {

struct ArtificialStress {
    double coefficient = 0.3;  // epsilon; 0 switches it off
    int exponent = 4;          // n
    // R_a from the Shepard mean of sigma / rho^2 over a and its bonded neighbours, not from
    // sigma_a alone (physics/rates.cpp); false is Gray's form.
    bool smoothed = false;
};

// R_a from sigma_a / rho_a^2.
inline SymTensor3 artificial_stress(const SymTensor3& stress_over_rho2, double coefficient) {
    if (coefficient == 0 || largest_eigenvalue_bound(stress_over_rho2) <= 0) return {};
    return -coefficient * positive_part(stress_over_rho2);
}

// f_ab^n, with w = W(r_ab) and w_dx = W(dx); w a double, Lanes or FloatLanes (core/lanes.hpp).
template <class T>
inline T artificial_stress_factor(T w, double inverse_w_dx, int exponent) {
    return int_pow(w * lane_scalar_t<T>(inverse_w_dx), exponent);
}

}  // namespace bolus
