// Monaghan's artificial viscosity (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30, eq. 4.2),
// the Pi_ab of the paper's solid momentum equation (eq. 6):
//
//   Pi_ab = (-alpha c_ab mu_ab + beta mu_ab^2) / rho_ab  when v_ab . r_ab < 0, else 0,
//   mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2),
//
// c_ab and rho_ab the pair's mean sound speed and density. It enters the acceleration as
// -m_b Pi_ab grad_a W_ab: the paper writes "+ Pi_ab I" beside sigma/rho^2 with sigma = -P I + S,
// which with this (positive for approaching pairs) Pi would be anti-dissipative, so the sign is
// the one that damps, as in Gray et al. (2001) and Monaghan (1992).
#pragma once

namespace bolus {

struct ArtificialViscosity {
    double alpha = 1.0;  // linear (bulk) term
    double beta = 2.0;   // quadratic term, for shocks
};

inline double monaghan_viscosity(double v_dot_r, double r2, double eta2, double h, double c_ab,
                                 double rho_ab, const ArtificialViscosity& p) {
    if (v_dot_r >= 0) return 0;
    const double mu = h * v_dot_r / (r2 + eta2);
    return (-p.alpha * c_ab * mu + p.beta * mu * mu) / rho_ab;
}

}  // namespace bolus
