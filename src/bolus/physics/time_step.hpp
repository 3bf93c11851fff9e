// The time-step rule for the fluid (paper eq. 5; Cleary 1998) and a force criterion
// (Monaghan 1992, eq. 10.3) that also covers the wall penalty's stiffness:
//
//   dt_a = courant * h / (c + 2 xi mu_a / (h rho_a))             (5), courant = 0.5
//   dt_f = 0.25 sqrt(h / |a_a|)
//   dt_w = 0.5 r0 / sqrt(D (p1 - p2))   when there are walls (physics/wall_penalty.hpp)
//   dt   = min(dt_w, min over a of min(dt_a, dt_f))
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace bolus {

inline double viscous_courant_step(double h, double c, double xi, double mu, double rho,
                                   double courant) {
    return courant * h / (c + 2 * xi * mu / (h * rho));
}

inline double force_step(double h, double acceleration_magnitude) {
    return acceleration_magnitude > 0 ? 0.25 * std::sqrt(h / acceleration_magnitude)
                                      : std::numeric_limits<double>::infinity();
}

}  // namespace bolus
