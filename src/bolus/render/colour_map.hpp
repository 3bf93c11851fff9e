// Colour maps: a value in [0, 1] -> an RGB colour, for colouring particles by a field.
//
//   viridis   perceptually uniform, dark blue -> green -> yellow (van der Walt & Smith, the
//             matplotlib default; CC0): 17 of its 256 entries, interpolated linearly (within
//             6/255 of the full table everywhere). The default.
//   coolwarm  diverging, blue -> grey -> red (Moreland, "Diverging color maps for scientific
//             visualization", ISVC 2009): every other of his 33 stops. For signed fields
//             (a pressure, a principal stress) with the range centred on zero.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include "bolus/core/error.hpp"
#include "bolus/render/image.hpp"

namespace bolus {

enum class ColourMap { viridis, coolwarm };

inline constexpr std::array<std::string_view, 2> colour_map_names = {"viridis", "coolwarm"};

inline std::string_view colour_map_name(ColourMap map) {
    return colour_map_names[static_cast<std::size_t>(map)];
}

// The map called `name`. Throws InputError listing the valid names for any other.
inline ColourMap parse_colour_map(std::string_view name) {
    for (std::size_t i = 0; i < colour_map_names.size(); ++i)
        if (name == colour_map_names[i]) return static_cast<ColourMap>(i);
    throw InputError(fmt::format("unknown colour map '{}' (valid: {})", name,
                                 fmt::join(colour_map_names, ", ")));
}

namespace colour_map_detail {

using Stop = std::array<double, 3>;

// viridis at entries round(255 i / 16), i = 0..16, of matplotlib's _viridis_data.
inline constexpr std::array<Stop, 17> viridis = {{
    {0.267004, 0.004874, 0.329415},
    {0.282327, 0.094955, 0.417331},
    {0.278826, 0.175490, 0.483397},
    {0.258965, 0.251537, 0.524736},
    {0.229739, 0.322361, 0.545706},
    {0.199430, 0.387607, 0.554642},
    {0.172719, 0.448791, 0.557885},
    {0.149039, 0.508051, 0.557250},
    {0.127568, 0.566949, 0.550556},
    {0.120081, 0.622161, 0.534946},
    {0.153894, 0.680203, 0.504172},
    {0.239374, 0.735588, 0.455688},
    {0.360741, 0.785964, 0.387814},
    {0.506271, 0.828786, 0.300362},
    {0.668054, 0.861999, 0.196293},
    {0.835270, 0.886029, 0.102646},
    {0.993248, 0.906157, 0.143936},
}};

// Moreland's cool-warm stops 0, 2, ..., 32 (of 33).
inline constexpr std::array<Stop, 17> coolwarm = {{
    {0.229805700, 0.298717966, 0.753683153},
    {0.303868910, 0.406535296, 0.844958670},
    {0.383013340, 0.509419040, 0.917387822},
    {0.466667080, 0.604562568, 0.968154911},
    {0.552953156, 0.688929332, 0.995375608},
    {0.639176211, 0.759599947, 0.998151185},
    {0.722193294, 0.813952739, 0.976574709},
    {0.798691636, 0.849786142, 0.931688648},
    {0.865395197, 0.865410210, 0.865395561},
    {0.924127593, 0.827384882, 0.774508472},
    {0.958852946, 0.769767752, 0.678007945},
    {0.969954137, 0.694266682, 0.579375448},
    {0.958003065, 0.602842431, 0.481775914},
    {0.923944917, 0.497308560, 0.387970225},
    {0.869186849, 0.378313092, 0.300267182},
    {0.795631745, 0.241283790, 0.220525627},
    {0.705673158, 0.015556160, 0.150232812},
}};

template <std::size_t N>
Rgb interpolate(const std::array<Stop, N>& stops, double t) {
    const double s = std::clamp(t, 0.0, 1.0) * static_cast<double>(N - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(s), N - 2);
    const double f = s - static_cast<double>(i);
    const Stop& a = stops[i];
    const Stop& b = stops[i + 1];
    return rgb_from_unit(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]),
                         a[2] + f * (b[2] - a[2]));
}

}  // namespace colour_map_detail

// The colour of the map at t: 0 is the low end, 1 the high end; t outside [0, 1] is clamped.
// NaN (a value the field does not have) is mid grey.
inline Rgb colour_at(ColourMap map, double t) {
    if (std::isnan(t)) return {128, 128, 128};
    switch (map) {
        case ColourMap::coolwarm:
            return colour_map_detail::interpolate(colour_map_detail::coolwarm, t);
        case ColourMap::viridis:
        default:
            return colour_map_detail::interpolate(colour_map_detail::viridis, t);
    }
}

// The colour of `value` on a map spanning [low, high] (a zero-width range maps to the middle).
inline Rgb colour_of(ColourMap map, double value, double low, double high) {
    if (std::isnan(value)) return colour_at(map, value);
    const double width = high - low;
    return colour_at(map, width > 0 ? (value - low) / width : 0.5);
}

}  // namespace bolus
