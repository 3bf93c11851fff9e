// Von Mises plasticity by radial return (Wilkins 1964; the paper's eqs. 14-18):
//
//   sigma_vm = sqrt(3/2 S_tr : S_tr)                   of the trial (elastic) deviatoric stress
//   if sigma_vm > sigma_y:
//     d eps_p = (sigma_vm - sigma_y) / (3 G + H)                                        (14)
//     eps_p += d eps_p,   sigma_y += H d eps_p                                      (15), (16)
//     S = (sigma_y / sigma_vm) S_tr                  (17), (18): eq. 18's sigma_ym is sigma_vm
//
// so the returned stress lies on the (hardened) yield surface: sqrt(3/2 S:S) = sigma_y.
// H = 0 is perfect plasticity.
#pragma once

#include <algorithm>
#include <cmath>

#include "bolus/core/sym_tensor3.hpp"

namespace bolus {

inline double von_mises(const SymTensor3& S) {
    return std::sqrt(1.5 * double_dot(S));
}

struct RadialReturn {
    SymTensor3 stress;                // S after the return
    double plastic_strain_increment;  // d eps_p >= 0
    double yield_stress;              // sigma_y after hardening
};

inline RadialReturn radial_return(const SymTensor3& trial, double yield_stress,
                                  double shear_modulus, double hardening) {
    const double vm = von_mises(trial);
    if (vm <= yield_stress) return {trial, 0.0, yield_stress};
    const double increment = (vm - yield_stress) / (3 * shear_modulus + hardening);
    const double hardened = yield_stress + hardening * increment;
    return {(hardened / vm) * trial, increment, hardened};
}

// Ductile tearing (beyond the paper, whose plastic foods never fail): the cumulative damage of
// Johnson & Cook (1985, eq. 2) with a constant strain at fracture eps_f,
//   D = sum d eps_p / eps_f = eps_p / eps_f,  capped at 1,
// so a particle loses its tensile strength in proportion to the plastic strain it has taken
// and parts from its neighbours (D = 1, a broken bond) at eps_p = eps_f. The damage removes
// the tensile part of the stress as brittle damage does (damage.hpp), so compression still
// holds. Johnson & Cook's eps_f falls with the stress triaxiality; a constant is the simplest
// member of the family and needs one measured number, the strain at which the food tears.
inline double ductile_damage(double plastic_strain, double failure_strain) {
    return std::min(1.0, plastic_strain / failure_strain);
}

}  // namespace bolus
