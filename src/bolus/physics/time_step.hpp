// The time-step rule for the fluid (paper eq. 5; Cleary 1998) and a force criterion
// (Monaghan 1992, eq. 10.3) that also covers the wall penalty's stiffness:
//
//   dt_a = courant * h / (c + 2 xi nu_a / h)                     (5), courant = 0.5
//   dt_v = h^2 / (8 xi nu_a)                                     viscous diffusion, below
//   dt_f = 0.25 sqrt(h / |a_a|)
//   dt_w = 0.5 r0 / sqrt(D (p1 - p2))   when there are walls (physics/wall_penalty.hpp)
//   dt   = min(dt_w, min over a of min(dt_a, dt_v, dt_f))
// with nu_a = mu_a / rho_a. Each of dt_a, dt_v and dt_f falls as nu_a or |a_a| grows, so the
// minimum over the particles is the step of the largest nu_a and the largest |a_a|: a scan
// finds those two maxima and the steps are computed once.
//
// Why dt_v: where the viscosity dominates (2 xi mu / (h rho) >> c), eq. 5 tends to
// 0.25 h^2 rho / (xi mu), and that is unstable with this integrator. Eq. 2's viscous term on a
// cubic lattice has its fastest-decaying mode at the grid's shortest wavelength, a
// checkerboard along one axis, with rate lambda_max = 3.19 xi nu / h^2 (cubic spline, h = 1.3
// dx; 3.02-3.21 for h / dx 1.2-1.5; the Wendland C2 3.5-3.6; lattice sums over the Brillouin
// zone). Monaghan's predictor-corrector with extrapolated rates (integrate/
// predictor_corrector.hpp) damps v' = -lambda v stably only for lambda dt < 2/3 (the roots
// of its three-step recurrence), so dt must stay below 0.19-0.22 h^2 / (xi nu): eq. 5 gives
// lambda dt = 0.80, and a Poiseuille channel at 32 layers grew a checkerboard from round-off
// at 1.15 a step until the lattice broke up (measured: stable at lambda dt = 0.63, unstable at
// 0.71). dt_v = h^2 / (8 xi nu) keeps lambda dt at 0.40-0.45, about 60 % of the bound. It only
// binds for viscous flows at a fine spacing: at the paper's spacing the saliva's limit is
// 3.8e-4 s against its step of about 6e-5 s.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace bolus {

// nu: the kinematic viscosity mu / rho.
inline double viscous_courant_step(double h, double c, double xi, double nu, double courant) {
    return courant * h / (c + 2 * xi * nu / h);
}

inline double viscous_diffusion_step(double h, double xi, double nu) {
    return nu > 0 ? h * h / (8 * xi * nu) : std::numeric_limits<double>::infinity();
}

inline double force_step(double h, double acceleration_magnitude) {
    return acceleration_magnitude > 0 ? 0.25 * std::sqrt(h / acceleration_magnitude)
                                      : std::numeric_limits<double>::infinity();
}

}  // namespace bolus
