// Simulation: the particles, the walls and the time loop of one scene.
//
// Data flows one way through a step: neighbour upkeep (sort + lists, only when the skin is
// used up) -> walls moved to the half step -> predict -> rates (physics/rates.hpp) -> correct
// (integrate/predictor_corrector.hpp) -> checks -> next time step. Output, probes and
// checkpoints are the Runner's business (sim/runner.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "bolus/neighbours/neighbour_list.hpp"
#include "bolus/particles/particle_store.hpp"
#include "bolus/physics/rates.hpp"
#include "bolus/physics/solid/flaws.hpp"
#include "bolus/physics/solid/material.hpp"
#include "bolus/physics/tait.hpp"
#include "bolus/physics/total_lagrangian_rates.hpp"
#include "bolus/scene/scene_config.hpp"
#include "bolus/sim/walls.hpp"

namespace bolus {

// Handles of the fields every simulation declares.
struct ParticleFields {
    FieldId<Vec3> position, velocity, acceleration, previous_acceleration;
    FieldId<double> density, density_rate, previous_density_rate, pressure, mass, viscosity,
        rest_density;
    FieldId<std::int32_t> id, body;
    // Solids (declared only when the scene has solid bodies).
    FieldId<std::int32_t> material, active_flaws, fragment, clamped;
    FieldId<Mat3> deviatoric_stress, stress_rate, previous_stress_rate;
    FieldId<double> plastic_strain, yield_stress, damage, von_mises;
    FieldId<Vec3> principal_stress;
    FieldId<Vec3> reference_position;  // solids in total Lagrangian form
};

// A body of particles (a fluid region or a solid); its index is the particle field `body`.
struct ParticleBody {
    std::string name;
    TaitParams eos;                  // fluid
    double viscosity;                // fluid
    int material = -1;               // solid: the body's main material (inclusions may differ)
    Vec3 initial_centroid{0, 0, 0};  // of its particles at t = 0
    bool solid() const { return material >= 0; }
};

class Simulation {
  public:
    explicit Simulation(SceneConfig scene);

    // Advances one time step.
    void step();

    double time() const { return time_; }
    double time_step() const { return dt_; }
    long long step_count() const { return step_; }
    const SceneConfig& scene() const { return scene_; }
    double sound_speed() const { return sound_speed_; }
    double cleary_xi() const { return settings_.cleary_xi; }  // eq. 2's xi as used
    double smoothing_length() const { return h_; }
    double list_skin() const { return skin_; }  // m
    // The wall penalty's own step limit, at the stiffest particle's sound speed.
    double penalty_time_step() const;

    ParticleStore& particles() { return store_; }
    const ParticleStore& particles() const { return store_; }
    const ParticleFields& fields() const { return f_; }
    const std::vector<ParticleBody>& bodies() const { return bodies_; }
    const std::vector<SolidMaterial>& materials() const { return materials_; }
    bool has_solids() const { return f_.material.valid(); }
    const FlawTable& flaws() const { return flaws_; }
    // Every clamp of every solid, in scene order, with the force the particles' neighbours
    // exert on it at the last evaluation (the negative is what holds it: a load cell).
    struct Clamp {
        std::string name;  // "<solid>_clamp<k>"
        Vec3 velocity;
        Vec3 force;
    };
    const std::vector<Clamp>& clamps() const { return clamps_; }
    // Fills the derived solid fields (von Mises stress, principal stresses, fragment labels)
    // for output; returns the fragments' summary.
    struct FragmentReport {
        std::size_t count = 0;
        double largest_fraction = 0, dust_volume = 0, solid_volume = 0;
        std::vector<double> volumes;
    };
    FragmentReport update_derived_fields();
    const Walls& walls() const { return walls_; }
    // Moves every wall vertex to the current time (steps move only those near particles):
    // call before reading whole wall meshes, for output.
    void sync_walls() { walls_.move_all_vertices(time_); }
    // Reaction force and torque (about each body's torque point) of the last evaluation.
    const std::vector<Vec3>& wall_force() const { return rates_.wall_force; }
    const std::vector<Vec3>& wall_torque() const { return rates_.wall_torque; }
    // Per wall body: particles within the penalty's range of it and the sum of the magnitudes
    // of their reactions (contact area ~ contacts dx^2, mean pressure = force / area).
    const std::vector<double>& wall_contacts() const { return rates_.wall_contacts; }
    const std::vector<double>& wall_contact_force() const { return rates_.wall_contact_force; }
    // Per wall body: the work it has done on the particles since t = 0, the integral of
    // -F_reaction . v(work point) dt (midpoint rule, at the evaluation of each step), for rigidly
    // moving bodies with a work point (WallConfig::work_point); 0 for the others.
    const std::vector<double>& wall_work() const { return wall_work_; }
    // The energy (J) Monaghan's artificial viscosity has turned into heat in the solids since
    // t = 0 (rates.hpp): with the kinetic and elastic energies, the budget of a solid collision.
    double artificial_viscosity_heat() const { return artificial_viscosity_heat_; }
    // Solid particles that left the domain (chips a fracture threw off, particles squeezed out
    // of a closing gap at high speed), and fluid ones with remove_escaped_fluid, are removed from
    // the run, not a failure: how many so far.
    std::size_t removed_particles() const { return removed_particles_; }

    double kinetic_energy() const;
    // Linear elastic energy of the solids, sum V (P^2 / 2K + S:S / 4G).
    double elastic_energy() const;
    // Total momentum sum m v.
    Vec3 momentum() const;
    double max_speed() const;
    double total_mass() const;
    std::size_t neighbour_rebuilds() const { return rebuilds_; }
    std::size_t pair_count() const { return pairs_.pair_count(); }
    std::size_t wall_pair_count() const { return wall_pairs_.pair_count(); }
    std::size_t bytes_per_particle() const;

    // State that, with the checkpointed fields, continues the run bitwise.
    nlohmann::json checkpoint_state() const;
    void restore(const nlohmann::json& state);
    // Makes the next step rebuild the neighbour lists (done at every checkpoint, so that a run
    // resumed from it and the uninterrupted run sort and list the particles identically).
    void request_rebuild() { rebuild_requested_ = true; }

  private:
    // The lattice points of a body's region, clear of the walls (none: an InputError).
    std::vector<Vec3> body_points(const char* kind, const std::string& name,
                                  const ShapeConfig& region) const;
    void fill_bodies();
    void fill_solids();
    void declare_solid_fields();
    // After the corrector: radial return (eqs. 14-18) and damage growth (eqs. 19-22).
    void update_plasticity_and_damage(double dt);
    void hold_clamped(std::span<Vec3> velocity);
    std::vector<Vec3> clear_of_walls(std::vector<Vec3> points) const;
    // Wall samples lie at most 0.87 of this apart (geometry/surface_sampling.hpp): close
    // enough for the penalty's tangential weight of smoothing length dx to sum to 1.
    double wall_sample_spacing() const { return scene_.spacing; }
    void build_walls();
    void add_wall_work(double t, double dt);
    // Solid densities below solid_min_density_ratio rho0 are raised to it (a particle squeezed
    // out of a closing gap between two teeth would otherwise expand without bound).
    void keep_solid_density_floor(std::span<double> density);
    // Removes the solid particles (and, with remove_escaped_fluid, the fluid ones) that left
    // the domain, counting them; many at once fail the run as a blow-up.
    void remove_escaped_particles();
    bool lists_need_rebuild() const;
    void rebuild_lists();
    // Rates at the given state (the walls must already be where that state's time puts them).
    void evaluate(std::span<const Vec3> x, std::span<const Vec3> v, std::span<const double> rho,
                  std::span<const Mat3> stress);
    bool uses_xsph() const { return scene_.xsph > 0 || scene_.solid_xsph > 0; }
    bool total_lagrangian() const { return f_.reference_position.valid(); }
    TotalLagrangianView total_lagrangian_view(std::span<const Vec3> x, std::span<const Vec3> v,
                                              std::span<const double> rho,
                                              std::span<const double> pressure,
                                              std::span<const Mat3> stress) const;
    void remember_rates();  // the last rates become the previous ones, copied
    void retire_rates();    // the same by exchanging the fields, before an evaluation
    // What the end of a step needs from every particle, in one pass.
    struct ParticleScan {
        std::size_t first_bad;  // the lowest index of a particle that is not finite, has a
                                // density <= 0 or left the domain; the particle count if none
        // The largest mu / rho and |a|^2 over the particles: eq. 5's step and the force
        // criterion are theirs (physics/time_step.hpp).
        double max_kinematic_viscosity, max_acceleration2;
    };
    ParticleScan scan_particles() const;
    double next_time_step(const ParticleScan& scan) const;
    void check_state(const ParticleScan& scan) const;
    [[noreturn]] void fail(std::size_t i, const std::string& what, const std::string& cause) const;

    SceneConfig scene_;
    ParticleStore store_;
    ParticleFields f_;
    std::vector<ParticleBody> bodies_;
    std::vector<SolidMaterial> materials_;
    FlawTable flaws_;
    std::vector<Clamp> clamps_;
    std::vector<double> wall_work_;
    double artificial_viscosity_heat_ = 0;
    std::size_t removed_particles_ = 0;
    Walls walls_;

    double h_ = 0, sound_speed_ = 0, support_ = 0, skin_ = 0;
    RateSettings settings_;
    PeriodicBox box_;

    CellGrid grid_, wall_grid_;
    NeighbourLists pairs_, wall_pairs_;
    // With solids and bonds_apart(settings): pairs_ split into the pairs within each body (full
    // lists) and the rest (half lists), by body_group_ (the body of a solid particle, -1 fluid).
    bool bonds_apart() const { return has_solids() && bolus::bonds_apart(settings_); }
    NeighbourLists bonds_within_, bonds_across_;
    std::vector<std::int32_t> body_group_;
    std::vector<std::uint32_t> active_samples_;
    std::vector<std::uint32_t> sample_to_active_;  // scratch of rebuild_lists
    std::vector<Vec3> position_at_build_;
    // Whether each particle had nothing within the list radius plus stray_margin() at the last
    // build: a stray may travel that margin further before its lists go stale.
    std::vector<std::uint8_t> stray_at_build_;
    double stray_margin() const { return 4 * skin_; }
    bool rebuild_requested_ = true;
    std::size_t rebuilds_ = 0;

    // Half-step state and scratch, not fields: they live within one step.
    std::vector<Vec3> half_position_, half_velocity_, xsph_drift_;
    std::vector<double> half_density_, half_pressure_;
    std::vector<Mat3> half_stress_;
    SolidView solid_view_;
    TotalLagrangianRates total_lagrangian_;
    TotalLagrangianSettings total_lagrangian_settings_;
    // The active wall samples' state, in wall-list numbering (see rebuild_lists).
    struct PackedSamples {
        std::vector<Vec3> position, velocity, normal;
        std::vector<double> area, edge_clearance;
        std::vector<std::uint32_t> body, triangle;
    };
    void pack_active_samples();
    PackedSamples packed_;
    bool packed_stale_ = true;  // packed_ no longer holds the active samples as they are
    WallView wall_view_;
    Rates rates_;
    RateWorkspace workspace_;

    double time_ = 0, dt_ = 0;
    long long step_ = 0;
};

// Builds the reference pressure P(rho) for every particle (Tait, eq. 3).
// (and the linear solid EOS, eq. 7, for solid particles).
void compute_pressure(const ParticleStore& store, const ParticleFields& f,
                      const std::vector<ParticleBody>& bodies,
                      const std::vector<SolidMaterial>& materials, std::span<const double> density,
                      std::span<double> pressure);

}  // namespace bolus
