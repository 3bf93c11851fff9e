// Tait equation of state for a weakly compressible fluid (paper eqs. 3-4; Batchelor 1967,
// Monaghan 1994):
//   P = P0 [ (rho / rho0)^gamma - 1 ],   gamma P0 / rho0 = c^2 = (10 V_max)^2.
#pragma once

#include <cmath>

namespace bolus {

struct TaitParams {
    double rest_density;  // rho0, kg/m^3
    double sound_speed;   // c, m/s
    double gamma = 7;

    double reference_pressure() const { return rest_density * sound_speed * sound_speed / gamma; }
};

// Integer powers for the common gamma = 7 stay exact and fast.
inline double tait_pressure(double density, const TaitParams& p) {
    const double ratio = density / p.rest_density;
    double pow_ratio;
    if (p.gamma == 7.0) {
        const double r2 = ratio * ratio, r3 = r2 * ratio;
        pow_ratio = r3 * r3 * ratio;
    } else {
        pow_ratio = std::pow(ratio, p.gamma);
    }
    return p.reference_pressure() * (pow_ratio - 1);
}

// The density that gives pressure P (inverse of tait_pressure), for hydrostatic starts.
inline double tait_density(double pressure, const TaitParams& p) {
    return p.rest_density * std::pow(1 + pressure / p.reference_pressure(), 1 / p.gamma);
}

}  // namespace bolus
