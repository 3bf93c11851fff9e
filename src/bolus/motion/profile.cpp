#include "bolus/motion/profile.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string_view>

#include "bolus/core/error.hpp"

namespace bolus {

// ---- the kinds --------------------------------------------------------------------------------

double RampProfile::at(double t) const {
    return value + rate * (std::clamp(t, start_time, end_time) - start_time);
}

double RampProfile::rate_at(double t) const {
    return (t >= start_time && t < end_time) ? rate : 0.0;
}

double SinusoidProfile::at(double t) const {
    return value + amplitude * std::sin(angular_frequency * t + phase);
}

double SinusoidProfile::rate_at(double t) const {
    return amplitude * angular_frequency * std::cos(angular_frequency * t + phase);
}

namespace {

// Index k of the interval [times[k], times[k+1]) holding t; requires times[0] <= t < times.back().
std::size_t interval_of(const std::vector<double>& times, double t) {
    const auto it = std::upper_bound(times.begin(), times.end(), t);
    return static_cast<std::size_t>(it - times.begin()) - 1;
}

}  // namespace

// Cubic Hermite on [t_k, t_k+1] with s = (t - t_k) / h:
//   f = h00(s) f_k + h10(s) h m_k + h01(s) f_k+1 + h11(s) h m_k+1
double KeyframeProfile::at(double t) const {
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const std::size_t k = interval_of(times, t);
    const double h = times[k + 1] - times[k];
    const double s = (t - times[k]) / h;
    const double s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
    const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    return h00 * values[k] + h10 * h * slopes[k] + h01 * values[k + 1] + h11 * h * slopes[k + 1];
}

// d f / dt = (1/h) d f / ds, the exact derivative of at().
double KeyframeProfile::rate_at(double t) const {
    if (t <= times.front() || t >= times.back()) return 0.0;  // held ends (end slopes are 0)
    const std::size_t k = interval_of(times, t);
    const double h = times[k + 1] - times[k];
    const double s = (t - times[k]) / h;
    const double s2 = s * s;
    const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
    const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
    return (d00 * values[k] + d01 * values[k + 1]) / h + d10 * slopes[k] + d11 * slopes[k + 1];
}

// ---- construction -----------------------------------------------------------------------------

namespace {

// Fritsch-Carlson monotone tangents: zero where the secant slopes change sign (a local extremum
// stays at the key), else the weighted harmonic mean of the neighbouring secants (Fritsch &
// Butland 1984), which always satisfies Fritsch & Carlson's monotonicity region. Ends are 0.
std::vector<double> monotone_slopes(const std::vector<double>& t, const std::vector<double>& f) {
    const std::size_t n = t.size();
    std::vector<double> m(n, 0.0);
    for (std::size_t k = 1; k + 1 < n; ++k) {
        const double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
        const double d0 = (f[k] - f[k - 1]) / h0, d1 = (f[k + 1] - f[k]) / h1;
        if (d0 * d1 <= 0) continue;
        const double w0 = 2 * h1 + h0, w1 = h1 + 2 * h0;
        m[k] = (w0 + w1) / (w0 / d0 + w1 / d1);
    }
    return m;
}

std::string keyframe_source(const ProfileConfig& c) {
    if (c.csv_file.empty()) return "keyframe profile";
    return fmt::format("keyframe profile (column '{}' of {})", c.csv_column, c.csv_file);
}

KeyframeProfile make_keyframes(const ProfileConfig& c) {
    const std::string who = keyframe_source(c);
    if (c.key_times.size() != c.key_values.size())
        throw InputError(fmt::format("{}: {} key times but {} key values", who, c.key_times.size(),
                                     c.key_values.size()));
    if (c.key_times.size() < 2)
        throw InputError(
            fmt::format("{}: has {} key frames, needs at least 2", who, c.key_times.size()));
    for (std::size_t k = 0; k < c.key_times.size(); ++k) {
        if (!std::isfinite(c.key_times[k]) || !std::isfinite(c.key_values[k]))
            throw InputError(fmt::format("{}: key frame {} is not finite", who, k));
        if (k > 0 && !(c.key_times[k] > c.key_times[k - 1]))
            throw InputError(fmt::format(
                "{}: key times must be strictly increasing, but key {} (t = {}) follows t = {}",
                who, k, c.key_times[k], c.key_times[k - 1]));
    }
    KeyframeProfile p;
    p.times = c.key_times;
    p.values = c.key_values;
    p.slopes = monotone_slopes(p.times, p.values);
    return p;
}

void require_finite(double x, const char* name) {
    if (!std::isfinite(x)) throw InputError(fmt::format("profile: {} = {} is not finite", name, x));
}

}  // namespace

Profile::Profile(const ProfileConfig& c) {
    switch (c.kind) {
        case ProfileConfig::Kind::constant:
            require_finite(c.value, "value");
            shape_ = ConstantProfile{c.value};
            break;
        case ProfileConfig::Kind::ramp:
            require_finite(c.value, "value");
            require_finite(c.rate, "rate");
            require_finite(c.start_time, "start_time");
            if (std::isnan(c.end_time) || c.end_time < c.start_time)
                throw InputError(
                    fmt::format("ramp profile: end_time = {} is before start_time = {}", c.end_time,
                                c.start_time));
            shape_ = RampProfile{c.value, c.rate, c.start_time, c.end_time};
            break;
        case ProfileConfig::Kind::sinusoid:
            require_finite(c.value, "value");
            require_finite(c.amplitude, "amplitude");
            require_finite(c.phase, "phase");
            if (!(c.period > 0) || !std::isfinite(c.period))
                throw InputError(
                    fmt::format("sinusoid profile: period = {} s must be positive", c.period));
            shape_ =
                SinusoidProfile{c.value, c.amplitude, 2 * std::numbers::pi / c.period, c.phase};
            break;
        case ProfileConfig::Kind::keyframes:
            shape_ = make_keyframes(c);
            break;
    }
}

double Profile::value(double t) const {
    return std::visit([t](const auto& p) { return p.at(t); }, shape_);
}

double Profile::rate(double t) const {
    return std::visit([t](const auto& p) { return p.rate_at(t); }, shape_);
}

// ---- the CSV keyframe table -------------------------------------------------------------------

namespace {

std::string_view trim(std::string_view s) {
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) return {};
    const auto last = s.find_last_not_of(" \t\r");
    return s.substr(first, last - first + 1);
}

std::vector<std::string_view> split_cells(std::string_view line) {
    std::vector<std::string_view> cells;
    while (true) {
        const auto comma = line.find(',');
        cells.push_back(trim(line.substr(0, comma)));
        if (comma == std::string_view::npos) break;
        line.remove_prefix(comma + 1);
    }
    return cells;
}

std::string unquote(std::string_view s) {
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = trim(s.substr(1, s.size() - 2));
    return std::string(s);
}

bool parse_number(std::string_view cell, double& out) {
    if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
    const char* end = cell.data() + cell.size();
    const auto [ptr, ec] = std::from_chars(cell.data(), end, out);
    return !cell.empty() && ec == std::errc() && ptr == end && std::isfinite(out);
}

}  // namespace

void load_keyframes(ProfileConfig& config, const std::filesystem::path& csv,
                    const std::string& column) {
    std::ifstream in(csv);
    if (!in) throw InputError(fmt::format("{}: cannot open the keyframe table", csv.string()));
    const std::string file = csv.string();

    std::vector<std::string> header;
    std::size_t value_index = 0;
    std::size_t header_line = 0;
    std::vector<double> times, values;

    std::string raw;
    std::size_t line_no = 0;
    while (std::getline(in, raw)) {
        ++line_no;
        const std::string_view line = trim(raw);
        if (line.empty() || line.front() == '#') continue;
        const auto cells = split_cells(line);

        if (header.empty()) {
            header_line = line_no;
            for (const auto cell : cells) header.push_back(unquote(cell));
            if (header.front() != "time")
                throw InputError(fmt::format(
                    "{}:{}: the first column of the header must be 'time' (s), not '{}'", file,
                    line_no, header.front()));
            const auto it = std::find(header.begin() + 1, header.end(), column);
            if (it == header.end()) {
                std::string available;
                for (std::size_t i = 1; i < header.size(); ++i)
                    available += (i > 1 ? ", " : "") + fmt::format("'{}'", header[i]);
                throw InputError(
                    fmt::format("{}:{}: no column '{}'; the columns are: {}", file, line_no, column,
                                available.empty() ? "(none besides time)" : available));
            }
            value_index = static_cast<std::size_t>(it - header.begin());
            continue;
        }

        if (cells.size() != header.size())
            throw InputError(fmt::format("{}:{}: row has {} cells, the header has {}", file,
                                         line_no, cells.size(), header.size()));
        double t = 0, v = 0;
        if (!parse_number(cells[0], t))
            throw InputError(
                fmt::format("{}:{}: time '{}' is not a finite number", file, line_no, cells[0]));
        if (!parse_number(cells[value_index], v))
            throw InputError(fmt::format("{}:{}: value '{}' in column '{}' is not a finite number",
                                         file, line_no, cells[value_index], column));
        if (!times.empty() && !(t > times.back()))
            throw InputError(
                fmt::format("{}:{}: times must be strictly increasing, but t = {} follows t = {}",
                            file, line_no, t, times.back()));
        times.push_back(t);
        values.push_back(v);
    }

    if (header.empty())
        throw InputError(
            fmt::format("{}:{}: no header row (expected 'time,<columns...>')", file, line_no));
    if (times.size() < 2)
        throw InputError(fmt::format(
            "{}:{}: {} data row(s) after the header on line {}; a keyframe table needs at least 2",
            file, line_no, times.size(), header_line));

    config.key_times = std::move(times);
    config.key_values = std::move(values);
}

}  // namespace bolus
