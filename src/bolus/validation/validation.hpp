// Validation cases: each runs a small simulation, measures one quantity and compares it with
// an analytic or measured reference (../shared/validation/README.md gives the tolerances).
// `bolus validate GROUP` prints them; tests/validation_*_test.cpp runs the same cases.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "bolus/scene/scene_config.hpp"
#include "bolus/sim/simulation.hpp"

namespace bolus {

struct CaseResult {
    std::string name;      // e.g. "hydrostatic"
    std::string quantity;  // what was measured, in words
    double measured = 0;   // the error, in the unit of `tolerance`
    double tolerance = 0;
    std::string unit;    // "%", "particles", ...
    std::string detail;  // what the numbers were
    bool passed() const { return measured <= tolerance; }
};

// Runs a group of cases; when one blows up (NumericalError) the group becomes a single failed
// result that says so, and `bolus validate` goes on with the next group.
std::vector<CaseResult> guarded_cases(const std::string& name,
                                      const std::function<std::vector<CaseResult>()>& run_cases);

// Size of a case: quick runs in seconds (ctest), full at a finer spacing (bolus validate --full).
enum class CaseSize { quick, full };

// Two results: the bottom pressure (2 %) and the pressure along the column (5 %).
std::vector<CaseResult> validate_hydrostatic(CaseSize size);
CaseResult validate_dam_break(CaseSize size, const std::filesystem::path& shared_dir);
CaseResult validate_poiseuille(CaseSize size);
CaseResult validate_couette(CaseSize size);
CaseResult validate_paddle_leak(CaseSize size);
CaseResult validate_open_wall_impact(CaseSize size);
CaseResult validate_mass_conservation(CaseSize size);

// Solids (validation/solid_cases.cpp).
struct RingsResult {
    std::size_t fragments = 0, particles = 0;
    long long steps = 0;
    double largest_fraction = 0;
    double momentum_error = 0;  // max over steps of |sum m v| / sum m |v|(0)
    // (KE + elastic + the artificial viscosity's heat) against t = 0, its worst and final
    double worst_energy_error = 0, final_energy_error = 0;
    double final_mechanical_error = 0;  // KE + elastic alone, at the end (the heat not counted)
    double heat_fraction = 0;           // the heat at the end over the energy at t = 0
    double left_velocity = 0, right_velocity = 0;  // mean x velocity at the end
    // The widest empty sector (degrees) about a ring's centroid, the larger of the two rings': a
    // ring cut once is still one fragment, but it opens (0 for a whole ring, however flattened).
    double open_sector = 0;
    std::string failure;  // the numerical failure that stopped the run, if any
};
RingsResult validate_rubber_rings(CaseSize size, double artificial_stress,
                                  bool total_lagrangian = false);
// The widest sector (degrees, 5-degree bins) about one body's centroid in the x-y plane that none
// of its particles lies in: 0 for a closed ring, however flattened; a ring cut and opened has one.
double open_sector(const Simulation& sim, int body);

// A cylinder (radius 6 mm, length 12 mm) of the jelly-bean gel squeezed between a fixed and a
// moving mesh platen, elastic (to 3 % strain) or elastic-perfectly plastic (to 32 %).
struct CompressionResult {
    struct Sample {
        double travel, shortening, force;  // m, m (between the end layers), N
        double inner_shortening;           // m, between the layers at L0 / 4 and 3 L0 / 4
    };
    std::vector<Sample> samples;
    double bulk_modulus = 0, shear_modulus = 0, youngs_modulus = 0, yield_stress = 0;
    double area = 0, length = 0, spacing = 0;
    double max_plastic_strain = 0;
    double middle_radius = 0;  // at the end, from the middle slice's second moment
    double inner_gauge = 0;    // m, the distance between the layers inner_shortening measures
    std::size_t particles = 0;
    long long steps = 0;
};
// `shepard_stress`: with solid_numerics.shepard_stress on (off in the shipped cases' own rows).
CompressionResult validate_compression(CaseSize size, bool plastic, bool shepard_stress = false,
                                       bool total_lagrangian = false);

// The exact nominal stress (force over the undeformed area, Pa, positive in compression) of the
// paper's elastic law (eqs. 7-10) in uniaxial compression to the nominal strain e = 1 - L / L0,
// the sides free, nothing rotating. Under a pure stretch the Jaumann rate integrates to
// S = 2 G dev(ln V) and the density to rho0 / J, J = lambda_z lambda_r^2; the sides are free
// where S_rr = P = K (1 / J - 1), which fixes lambda_r; then sigma_zz = -3 P, and the nominal
// stress is 3 P lambda_r^2. It starts as E e and stiffens (the area grows, ln V is not e, P is
// not linear in J): for the squeeze cases' gel its slope over 1-3 % is 1.049 E.
double uniaxial_compression_stress(double bulk_modulus, double shear_modulus, double strain);

// A brittle bar (20 x 4 x 4 mm, the candy's material) pulled apart at a strain rate of 5 /s.
struct BrittleBarResult {
    double peak_load = 0, peak_stress = 0, peak_time = 0;  // N, Pa, s
    double max_damage = 0, mean_damage = 0;
    std::size_t fragments = 0, particles = 0;
    long long steps = 0;
    std::vector<double> crack_x;  // x of the fully damaged particles
};
BrittleBarResult validate_brittle_bar(CaseSize size, double flaw_density, std::uint64_t seed,
                                      bool total_lagrangian = false);

// A bar of `material` along x, `length` between two grips of `grip` each (clamped particles),
// `side` x `side` across, the grips pulled apart at `speed` each; gravity off, a domain of
// +-0.2 m (room for the chips a fracture throws off). Clamp 0 is the left grip, 1 the right.
SceneConfig pulled_bar_scene(const SolidMaterial& material, double dx, double length, double side,
                             double grip, double speed);

// A block of the jelly-bean gel (8 x 8 x 4 mm) on a flat mesh floor under gravity tilted by
// `angle_deg`, with Coulomb friction `friction` against it (physics/wall_friction.hpp) and the
// solid-wall pairs in the artificial viscosity or not, or on the normal alone, from t = 0.02 s
// (the drop onto the penalty rung down) to 0.1 s.
struct SlidingBlockResult {
    double acceleration = 0;          // along the slope, the slope of the mean velocity
    double coulomb_acceleration = 0;  // g (sin - mu cos), or 0 where friction holds it
    double displacement = 0;          // of the mean position over the time
    double free_displacement = 0;     // a frictionless slide's from rest over the same time
    std::size_t particles = 0;
    long long steps = 0;
};
enum class WallViscosity { off, paper, normal };  // solid_numerics.wall_viscosity(_normal)
SlidingBlockResult validate_sliding_block(CaseSize size, double friction, double angle_deg,
                                          WallViscosity wall_viscosity);

// Gray et al.'s oscillating plate at tip speed V_f c0.
struct PlateResult {
    double period = 0, theory_period = 0, max_amplitude = 0;
    int half_periods = 0;
    std::size_t fragments = 0, particles = 0;
    long long steps = 0;
};
PlateResult validate_oscillating_plate(CaseSize size, double vf, bool shepard_stress = false,
                                       bool total_lagrangian = false);

// The solid cases with their verdicts, by group, and all of them (`bolus validate solid`).
std::vector<CaseResult> plate_cases(CaseSize size);  // period at V_f 0.05, 0.01; 0.05 Shepard
std::vector<CaseResult> rings_cases(CaseSize size);  // pieces, momentum, energy, ablation
CaseResult elastic_squeeze_case(CaseSize size,
                                bool total_lagrangian = false);  // slope vs the exact law's
CaseResult plastic_squeeze_case(CaseSize size, bool shepard_stress = false,
                                bool total_lagrangian = false);  // F vs sigma_y A0 L0/L
std::vector<CaseResult> brittle_bar_cases(CaseSize size);        // load vs k, pieces, same seed
// Without the wall viscosity and with it on the normal alone: slides at mu 0 and 0.3 on 30
// degrees (acceleration within 5 %), held at 0.3 on 10 degrees; with the paper's, held at mu 0 on
// 30 degrees.
std::vector<CaseResult> friction_cases(CaseSize size);
std::vector<CaseResult> validate_solids(CaseSize size);

// All cases of a group ("fluid"); throws InputError for an unknown group.
std::vector<CaseResult> run_validation(const std::string& group, bool full,
                                       const std::filesystem::path& out_dir);
// Prints a table; returns true when every case passed.
bool print_validation(const std::vector<CaseResult>& results, std::FILE* out);

// Where ../shared/validation is: $BOLUS_SHARED_DIR, else ../shared beside the source tree.
std::filesystem::path shared_validation_dir();

}  // namespace bolus
