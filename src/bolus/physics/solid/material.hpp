// A named solid material (paper eqs. 7-22): elastic constants, yield and hardening for
// plasticity, and the flaw statistics of brittle damage. Every particle carries the index of
// its material, so one body can hold several (a layer, a core, an inclusion).
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "bolus/physics/solid/damage.hpp"
#include "bolus/physics/solid/elastic.hpp"

namespace bolus {

// Where brittle damage may grow (damage.hpp): at a particle's weakest explicit flaw, capped at
// its share of active flaws (Benz & Asphaug, the default), or above eq. 22's threshold for the
// particle's own volume, uncapped (eq. 22 as the paper prints it; beyond the default).
enum class FlawModel { explicit_flaws, particle_threshold };

struct SolidMaterial {
    std::string name = "material";
    double density = 1200;         // rho0, kg/m^3
    double bulk_modulus = 1e6;     // K, Pa
    double shear_modulus = 0.5e6;  // G, Pa
    // Plasticity: elastic while yield_stress is infinite.
    double yield_stress = std::numeric_limits<double>::infinity();  // sigma_y, Pa
    double hardening = 0;                                           // H, Pa
    // Ductile tearing (plasticity.hpp, ductile_damage): off while failure_strain is infinite.
    double failure_strain = std::numeric_limits<double>::infinity();  // eps_f
    // Brittle damage: off while flaw_density is 0.
    double flaw_density = 0;     // k, m^-3
    double weibull_modulus = 9;  // m
    double crack_speed = 0;      // C_g, m/s
    FlawModel flaws = FlawModel::explicit_flaws;
    // Coulomb friction against walls (physics/wall_friction.hpp): 0, the paper's, is frictionless.
    double wall_friction = 0;  // mu

    bool plastic() const { return std::isfinite(yield_stress); }
    bool brittle() const { return flaw_density > 0; }
    bool tears() const { return std::isfinite(failure_strain); }
    double sound_speed() const { return solid_sound_speed(bulk_modulus, density); }  // eq. 8
    double wave_speed() const {  // the longitudinal wave's, for the time step (elastic.hpp)
        return longitudinal_wave_speed(bulk_modulus, shear_modulus, density);
    }
    double damage_alpha() const {  // eq. 20
        return grady_kipp_alpha(crack_speed, flaw_density, weibull_modulus);
    }
    double youngs_modulus() const {
        return 9 * bulk_modulus * shear_modulus / (3 * bulk_modulus + shear_modulus);
    }
};

}  // namespace bolus
