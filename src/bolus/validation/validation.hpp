// Validation cases: each runs a small simulation, measures one quantity and compares it with
// an analytic or measured reference (../shared/validation/README.md gives the tolerances).
// `bolus validate GROUP` prints them; tests/validation_*_test.cpp runs the same cases.
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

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
    double worst_energy_error = 0, final_energy_error = 0;  // (KE + elastic) vs t = 0
    double left_velocity = 0, right_velocity = 0;             // mean x velocity at the end
};
RingsResult validate_rubber_rings(CaseSize size, double artificial_stress);

// A cylinder (radius 6 mm, length 12 mm) of the jelly-bean gel squeezed between a fixed and a
// moving mesh platen, elastic (to 3 % strain) or elastic-perfectly plastic (to 32 %).
struct CompressionResult {
    struct Sample {
        double travel, shortening, force;  // m, m (between the end layers), N
    };
    std::vector<Sample> samples;
    double youngs_modulus = 0, area = 0, length = 0;
    double max_plastic_strain = 0;
    double middle_radius = 0;  // at the end, from the middle slice's second moment
    std::size_t particles = 0;
    long long steps = 0;
};
CompressionResult validate_compression(CaseSize size, bool plastic);

// All cases of a group ("fluid"); throws InputError for an unknown group.
std::vector<CaseResult> run_validation(const std::string& group, bool full,
                                       const std::filesystem::path& out_dir);
// Prints a table; returns true when every case passed.
bool print_validation(const std::vector<CaseResult>& results, std::FILE* out);

// Where ../shared/validation is: $BOLUS_SHARED_DIR, else ../shared beside the source tree.
std::filesystem::path shared_validation_dir();

}  // namespace bolus
