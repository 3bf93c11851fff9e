// Brittle damage: the Grady-Kipp law in the Benz & Asphaug form (paper eqs. 19-22; Grady &
// Kipp 1980, Benz & Asphaug 1994 Icarus 107, 1995 Comput. Phys. Commun. 87):
//
//   d(D^{1/3}) / dt = (m + 3) / 3  alpha^{1/3}  eps^{m/3}                              (19)
//   alpha = 8 pi C_g^3 k / ((m + 1)(m + 2)(m + 3))                                     (20)
//   eps = sigma_max / (K + 4 G / 3),  sigma_max the largest principal stress           (21)
//
// The paper prints eq. 19 with eps^{1/3}; the law it comes from, D = alpha eps^m t^3 at a
// constant strain rate, gives eps^{m/3} on differentiating D^{1/3} (MODEL.md), used here.
// Damage grows only where eps exceeds the particle's weakest flaw (Benz & Asphaug's explicit
// flaws, physics/solid/flaws.hpp, whose continuum counterpart is eq. 22's threshold
// eps_th = ((m_a / rho_a) k)^{-1/m}), and a particle with n of its n_tot flaws active is limited
// to D <= n / n_tot (Benz & Asphaug 1995, sec. 3.3).
//
// D removes the tensile part of the stress in all three directions: the principal stresses
// sigma_k > 0 become (1 - D) sigma_k, compressive ones are kept (damaged_stress).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bolus/core/sym_tensor3.hpp"

namespace bolus {

// Eq. 20, in s^-3.
inline double grady_kipp_alpha(double crack_speed, double flaw_density, double weibull_modulus) {
    const double m = weibull_modulus;
    return 8 * std::numbers::pi * crack_speed * crack_speed * crack_speed * flaw_density /
           ((m + 1) * (m + 2) * (m + 3));
}

// Eq. 21.
inline double effective_tensile_strain(double max_principal_stress, double bulk_modulus,
                                       double shear_modulus) {
    return max_principal_stress / (bulk_modulus + 4.0 / 3.0 * shear_modulus);
}

// Eq. 22: the weakest flaw expected in a particle of volume m_a / rho_a.
inline double damage_threshold(double particle_volume, double flaw_density,
                               double weibull_modulus) {
    return std::pow(particle_volume * flaw_density, -1.0 / weibull_modulus);
}

// The flaws a particle counts at strain eps when eq. 22 is its only threshold (FlawModel::
// particle_threshold): one, active at or above ((m_a / rho_a) k)^{-1/m}, so that D is capped
// only at 1.
struct ThresholdFlaws {
    int active, total;
};
inline ThresholdFlaws threshold_flaws(double strain, double particle_volume, double flaw_density,
                                      double weibull_modulus) {
    return {strain >= damage_threshold(particle_volume, flaw_density, weibull_modulus) ? 1 : 0, 1};
}

// Eq. 19's right-hand side, d(D^{1/3})/dt, for eps > 0.
inline double damage_growth_rate(double strain, double alpha, double weibull_modulus) {
    if (strain <= 0) return 0;
    const double m = weibull_modulus;
    return (m + 3) / 3 * std::cbrt(alpha) * std::pow(strain, m / 3);
}

// One step of eq. 19 for a particle whose `active` of `total` flaws are active (thresholds at
// or below eps): D^{1/3} grows by dt times the rate, capped at (active / total)^{1/3} and 1.
// Damage never heals.
inline double grow_damage(double damage, double strain, double alpha, double weibull_modulus,
                          int active, int total, double dt) {
    if (active <= 0 || total <= 0) return damage;
    const double cap = std::min(1.0, static_cast<double>(active) / total);
    const double root = std::cbrt(damage) + dt * damage_growth_rate(strain, alpha, weibull_modulus);
    return std::max(damage, std::min(cap, root * root * root));
}

// sigma with its tensile principal part scaled by 1 - D.
inline SymTensor3 damaged_stress(const SymTensor3& stress, double damage) {
    if (damage <= 0 || largest_eigenvalue_bound(stress) <= 0) return stress;
    return stress - damage * positive_part(stress);
}

}  // namespace bolus
