// The rates of change of every particle (density rate, acceleration) from its neighbours and
// the wall samples near it: the one pass over pairs per step.
//
// Particle pairs: paper eqs. 1-2 (fluid_pair.hpp). Particle-wall pairs: the penalty of
// wall_penalty.hpp in place of the pressure term, and the viscous term of eq. 2 with the
// wall's velocity (no-slip), a wall sample counting as a particle of the fluid's rest density
// and mass rho0 A_k dx (one layer of thickness dx behind area A_k).
// Solid particles (paper eq. 6, physics/solid/): pairs of one body whose particles are both
// intact (D < 1) are bonded and carry the full stress sigma_a/rho_a^2 + sigma_b/rho_b^2, Gray's
// artificial stress and Monaghan's artificial viscosity, and give the velocity gradient of
// eqs. 11-12; every other pair with a solid in it (two bodies, a broken bond, solid and fluid)
// only pushes: each side's pressure, its tensile part dropped for solids, and the artificial
// viscosity (solid-solid) or the fluid's viscous term (solid-fluid). With
// tension_free_separation (off unless the scene asks) such a pair of solids moving apart
// enters eq. 1 only to relieve a compressed particle (rho > rho0), so that an opening crack or
// gap puts neither side in tension. Solids meet walls through the penalty with their own sound
// speed, D = strength c_a^2, and no friction (the paper's frictionless food-teeth contact) unless
// the material sets one (wall_friction.hpp), with the wall sample in the artificial viscosity sum
// as the paper includes wall pairs in eq. 6's viscous term for no-slip (it damps the approach and
// drags against sliding). Optional, off unless the scene asks: density diffusion
// (delta-SPH, Molteni & Colagrossi 2009) and XSPH drift (Monaghan 1989).
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "bolus/core/lanes.hpp"
#include "bolus/core/mat3.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/core/vec3.hpp"
#include "bolus/kernels/kernel.hpp"
#include "bolus/neighbours/neighbour_list.hpp"
#include "bolus/physics/solid/artificial_stress.hpp"
#include "bolus/physics/solid/artificial_viscosity.hpp"
#include "bolus/physics/viscous_normalisation.hpp"
#include "bolus/physics/wall_friction.hpp"
#include "bolus/physics/wall_penalty.hpp"

namespace bolus {

struct ParticleView {
    std::span<const Vec3> position, velocity;
    std::span<const double> density, pressure, mass, viscosity, rest_density;
};

// What the pair pass needs of the solid particles; empty spans when the scene has none.
struct SolidView {
    struct Material {
        double sound_speed, shear_modulus;
        double wall_friction = 0;  // mu against walls (wall_friction.hpp); 0 frictionless
    };
    std::span<const std::int32_t> material;  // index into `materials`, -1 for fluid
    std::span<const std::int32_t> body;
    std::span<const Mat3> deviatoric_stress;  // S at the evaluation's state
    std::span<const double> damage;
    std::vector<Material> materials;
    // With RateSettings::total_lagrangian: the bonded pairs' share, by storage index, from
    // physics/total_lagrangian_rates.hpp (this pass then skips bonded pairs).
    std::span<const Vec3> bond_acceleration;
    std::span<const Mat3> bond_velocity_gradient;
    bool any() const { return !material.empty(); }
};

struct WallView {
    std::span<const Vec3> position, velocity, normal;
    std::span<const double> area, edge_clearance;
    std::span<const std::uint32_t> body, triangle;
    // Per body: current vertices and triangles (the penalty measures distance to the triangle).
    std::vector<std::span<const Vec3>> vertices;
    std::vector<std::span<const std::array<std::uint32_t, 3>>> triangles;
    std::size_t body_count = 0;
    std::vector<Vec3> torque_points;  // one per body
};

struct RateSettings {
    KernelKind kernel = KernelKind::cubic_spline;
    double h = 0;            // smoothing length
    double spacing = 0;      // dx
    double sound_speed = 0;  // c
    Vec3 gravity;            // plus any body force
    PenaltyParams penalty{};
    double density_diffusion = 0;  // delta; 0 off
    double xsph = 0;               // epsilon; 0 off
    double fluid_alpha = 0;        // Monaghan's alpha on fluid-fluid pairs; 0 off
    double cleary_xi = 0;          // eq. 2's xi; 0: the kernel's quoted value
    // The wall samples' weight in eq. 2's viscous sum by normal distance
    // (physics/viscous_normalisation.hpp); uniform: each sample a particle of volume A dx.
    WallViscousWeight wall_viscous_weight = WallViscousWeight::uniform();
    PeriodicBox box;
    // Solids
    ArtificialViscosity artificial_viscosity{};
    ArtificialStress artificial_stress{};
    bool gradient_correction = false;  // velocity gradient times M^{-1} (rates.cpp)
    // Solid pairs that are not bonded and move apart lower a density only while it is above
    // rho0 (rates.cpp): no tension across a crack or between two bodies.
    bool tension_free_separation = false;
    // Bonded pairs' stress times (1/S_a + 1/S_b) / 2, S_a = sum_b V_b W_ab (rates.cpp).
    bool shepard_stress = false;
    // Bonded pairs' stress forces made torque-free (physics/solid/torque_free_stress.hpp).
    bool torque_free_stress = false;
    double solid_xsph = 0;                     // XSPH epsilon over bonded solid pairs; 0 off
    bool solid_wall_viscosity = true;          // solid-wall pairs in the artificial viscosity sum
    bool solid_wall_viscosity_normal = false;  // ... on the samples' normals alone (rates.cpp)
    double time_step = 0;  // the step's dt: wall friction's drag limit (wall_friction.hpp)
    // Bonded pairs in total Lagrangian form (SolidView::bond_*), not in this pass.
    bool total_lagrangian = false;
};

struct Rates {
    std::span<Vec3> acceleration;
    std::span<double> density_rate;
    std::span<Vec3> xsph_drift;   // filled only when settings.xsph or solid_xsph > 0
    std::span<Mat3> stress_rate;  // dS/dt (eq. 10) of solid particles; filled when there are solids
    // Reaction on each wall body (the negative of what its samples did to the particles).
    std::vector<Vec3> wall_force, wall_torque;
    // Contact with each wall body: how many particles are within the penalty's range of it,
    // and the sum of the magnitudes of their reactions on it (contact area ~ count dx^2).
    std::vector<double> wall_contacts, wall_contact_force;
    // The largest over particles of sum_k w_k (-dR/dd)(d_k), the particle's wall-penalty spring
    // constant per unit mass (1/s^2): the time step must resolve it (physics/wall_penalty.hpp).
    double penalty_stiffness = 0;
    // The power (W) that Monaghan's artificial viscosity takes out of the solids' motion, in their
    // pairs with each other and with walls: sum over pairs of m_a m_b Pi_ab v_ab . grad_a W_ab,
    // >= 0 (Monaghan 1992 eq. 4.5's heating; Gray et al. 2001 keep it as thermal energy), and
    // wall friction's, -m_a a_f . v_t (wall_friction.hpp).
    double artificial_viscosity_heating = 0;
};

// Buffers evaluate_rates reuses from step to step.
struct RateWorkspace {
    // What a pair needs of each particle, packed so that one neighbour is one or two cache
    // lines instead of six arrays.
    struct PairState {
        Vec3 x, v;
        double p_over_rho2, rho, m, mu;
    };
    // What a pair needs of a particle's solid state (all particles when there are solids), in
    // two 64-byte lines that the bond pass (bonded_pairs.hpp) loads whole: the first what every
    // bond reads, the second what bonds read only where the sound speeds differ, a particle is
    // broken, or with shepard_stress or torque_free_stress.
    struct alignas(64) SolidState {
        SymTensor3 stress;  // sigma / rho^2, tension of damaged particles removed
        double volume;      // m / rho
        double mass;
        double sound_speed;
        double bond;           // body of an intact solid particle; -1 fluid, -2 broken
        double shepard_scale;  // 1 / sum_b V_b W_ab over bonded b and itself, or 1
        Vec3 spin;             // k: its stress's antisymmetric part (torque_free_stress.hpp)
        double contact;        // P+ / rho^2 for solids, P / rho^2 for fluid: unbonded pairs
        std::int16_t fluid;    // 1 for fluid
        std::int16_t tensile;  // 1 when its artificial stress is not zero
    };
    static_assert(sizeof(SolidState) == 128);
    // A solid particle as its bond partners read it (physics/bonded_pairs.hpp): four 32-byte
    // lines of floats, the first three read by every bond, the fourth only where the sound
    // speeds differ, a particle is broken, or with shepard_stress or torque_free_stress. The
    // position is x = anchor L + offset, with L a power of two near h (bond_anchor_spacing) and
    // the anchor an integer, so that a bond's separation is exact to a float's rounding of
    // itself, not of the positions: r_ab = (anchor_a - anchor_b) L + (offset_a - offset_b), the
    // anchors' difference and its product with L exact.
    struct alignas(64) BondRecord {
        float anchor[3], offset[3], rho, mass;
        float v[3], volume, stress[6], artificial[6];  // sigma / rho^2 as in SolidState; R
        float bond, sound_speed, shepard_scale, spin[3], unused[2];  // spin: k
    };
    static_assert(sizeof(BondRecord) == 4 * 32);
    // One thread's sums of the symmetric pair terms.
    struct Accumulator {
        std::vector<Mat3> velocity_gradient;      // solids
        std::vector<SymTensor3> gradient_moment;  // solids, with gradient_correction
        // d v / dt and d rho / dt together: a pair's scatter to j touches one cache line.
        struct Sum {
            alignas(32) Vec3 acceleration;
            double density_rate;
        };
        std::vector<Sum> sum;
        std::vector<Vec3> drift;
        std::vector<Vec3> force, torque;              // per wall body
        std::vector<double> contacts, contact_force;  // per wall body
        double penalty_stiffness = 0;                 // the largest over its particles
        double heating = 0;                           // artificial_viscosity_heating's share
    };
    std::vector<PairState> state;
    std::vector<SolidState> solid;
    std::vector<SymTensor3> artificial_stress;  // Gray's R_a, read only for tensile particles
    std::vector<BondRecord> bond_records;       // with the bonds apart (bonded_pairs.hpp)
    // One particle's sums over its bonded neighbourhood (rates.cpp, bonded_neighbourhood_sums):
    // with ArtificialStress::smoothed the weighted sum of sigma / rho^2, the Shepard weight, and
    // with RateSettings::torque_free_stress the moments B and C of torque_free_stress.hpp.
    struct NeighbourhoodSums {
        SymTensor3 stress, moment, artificial_moment;
        double weight = 0;
    };
    std::vector<std::vector<NeighbourhoodSums>> neighbourhood_sums;  // per thread
    std::vector<double> bond_heating;  // each particle's share of the heating, with SplitPairs
    std::vector<Accumulator> sums;
};

// The pairs within each solid body apart from the others (NeighbourLists::split_by_group with
// the body of each solid particle, -1 for fluid): `within` full lists, summed from each side by
// bonded_pairs.hpp, `across` half lists of every other pair. Only where bonds_apart(settings).
struct SplitPairs {
    const NeighbourLists* within = nullptr;
    const NeighbourLists* across = nullptr;
};

// Whether evaluate_rates takes SplitPairs for these settings: only where the lanes are the
// machine's own (core/lanes.hpp), and not with total_lagrangian (whose bonds are summed apart
// already), periodic axes, density diffusion or solid XSPH, which the bond pass does not carry.
inline bool bonds_apart(const RateSettings& s) {
    return native_lanes && native_float_lanes && !s.total_lagrangian && !s.box.any() &&
           s.density_diffusion == 0 && s.solid_xsph == 0;
}

// `pairs` are half lists (NeighbourLists::build with half = true): each pair once, its
// contribution added to both particles (Newton's third law), so each pair costs one kernel
// evaluation. Each thread sums into its own buffer and the buffers are added in thread order:
// the result is the same for the same thread count. With `split` (solids, bonds_apart), the
// pairs within each body are summed from its `within` lists and the others from `across`;
// `pairs` (all of them, as half lists) are then not read: the bonded neighbourhood sums of
// artificial_stress_smoothed, shepard_stress and torque_free_stress take `within` too.
void evaluate_rates(const ParticleView& particles, const SolidView& solids,
                    const NeighbourLists& pairs, const WallView& walls,
                    const NeighbourLists& wall_pairs, const RateSettings& settings, Rates& rates,
                    RateWorkspace& work, SplitPairs split = {});

}  // namespace bolus
