// Profile: a prescribed scalar of time (a jaw angle in radians, a displacement in m), built from
// a ProfileConfig, with its exact analytic time derivative. The wall velocity that the penalty
// and no-slip terms see comes from rate(), so rate() must be the derivative of value(), not a
// finite difference of it.
//
// Kinds (one small value struct each, held in a std::variant):
//   constant   f(t) = v
//   ramp       f(t) = v + r (clamp(t, t0, t1) - t0): holds v before t0 and its last value after t1
//   sinusoid   f(t) = v + A sin(2 pi t / T + phi)
//   keyframes  monotone piecewise-cubic Hermite through (t_k, f_k) (Fritsch & Carlson 1980,
//              "Monotone piecewise cubic interpolation", SIAM J. Numer. Anal. 17(2)), tangents by
//              the weighted harmonic mean of Fritsch & Butland 1984 (as MATLAB's pchip), so the
//              curve never overshoots the key values (a jaw never closes past its keyed angle).
//              The end tangents are zero, so holding f_0 before t_0 and f_n after t_n keeps the
//              velocity continuous everywhere (C1), not only inside the table.
#pragma once

#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include "bolus/scene/scene_config.hpp"

namespace bolus {

struct ConstantProfile {
    double value = 0;

    double at(double) const { return value; }
    double rate_at(double) const { return 0; }
};

struct RampProfile {
    double value = 0;       // at start_time
    double rate = 0;        // per s, between start_time and end_time
    double start_time = 0;  // s
    double end_time = 0;    // s, >= start_time

    double at(double t) const;
    double rate_at(double t) const;  // `rate` on [start_time, end_time), 0 elsewhere
};

struct SinusoidProfile {
    double value = 0;
    double amplitude = 0;
    double angular_frequency = 0;  // 2 pi / period, rad/s
    double phase = 0;              // rad

    double at(double t) const;
    double rate_at(double t) const;
};

struct KeyframeProfile {
    std::vector<double> times;  // s, strictly increasing, at least 2
    std::vector<double> values;
    std::vector<double> slopes;  // d(value)/dt at each key (Fritsch-Carlson), 0 at both ends

    double at(double t) const;
    double rate_at(double t) const;
};

class Profile {
  public:
    using Shape = std::variant<ConstantProfile, RampProfile, SinusoidProfile, KeyframeProfile>;

    Profile() = default;  // constant 0
    // Throws InputError for an unusable configuration (a ramp ending before it starts, a
    // non-positive period, a keyframe table with fewer than 2 keys, unequal lengths, times not
    // strictly increasing or non-finite values).
    explicit Profile(const ProfileConfig& config);

    double value(double t) const;
    double rate(double t) const;  // exact d value / dt
    bool is_constant() const { return std::holds_alternative<ConstantProfile>(shape_); }
    const Shape& shape() const { return shape_; }

  private:
    Shape shape_{ConstantProfile{}};
};

// Reads the keyframe table `csv` into config.key_times / config.key_values (nothing else of
// `config` changes; on error it is left untouched). The file has a header row whose first
// column is `time` (s), then named value columns; blank lines and lines starting with '#' are
// skipped. Throws InputError naming "file:line" and what is wrong: a missing column (listing the
// available ones), a non-numeric or non-finite cell, a short row, times not strictly
// increasing, fewer than 2 data rows.
void load_keyframes(ProfileConfig& config, const std::filesystem::path& csv,
                    const std::string& column);

}  // namespace bolus
