// Line plots to PNG for `bolus report`: axes, "nice" ticks (1-2-5 steps) with labels, light
// grid lines, one line per series in a distinct colour and a legend when there are several.
//
// The plot draws the numbers it is given: convert to the unit the axis label names first (the
// report gives force in N, work in mJ, stress in kPa, area in mm^2; si_prefix() picks a prefix
// for quantities without a fixed one). Non-finite points (NaN, inf) are skipped and break the
// line there. Drawn with the software renderer's Image and bitmap font (render/).
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "bolus/render/image.hpp"

namespace bolus {

struct Series {
    std::string label;
    std::vector<double> x, y;  // the same length (the longer one is cut to the shorter)
};

struct PlotSpec {
    std::string title, x_label, y_label;
    std::vector<Series> series;
    int width = 800, height = 500;  // pixels
};

// Tick positions of an axis spanning at least [low, high]: a step of 1, 2 or 5 x 10^k giving
// about `target` intervals, the axis widened to whole steps (low = first value, high = last).
struct AxisTicks {
    double low = 0, high = 1, step = 0.2;
    std::vector<double> values;  // low, low + step, ..., high
};
// A degenerate range is widened first: all zero to [0, 1], a constant by 10 % either side, a
// non-finite one to [0, 1].
AxisTicks nice_ticks(double low, double high, int target = 5);

// A tick label for `value` on an axis of step `step`: as many decimals as the step needs
// ("0.25", "3", "-0.002"); exponent form when the step is below 1e-4 or the axis reaches 1e6,
// with the digits the step needs at `axis_magnitude` (the axis's largest |tick|; 0: |value|),
// so that one axis reads "1.4e-04", "8.0e-05"; "0" for zero.
std::string tick_label(double value, double step, double axis_magnitude = 0);

// The colour of the i-th series (a ten-colour qualitative palette, Tableau 10, then repeating).
Rgb series_colour(std::size_t index);

// An SI prefix for values of largest magnitude `max_abs`: the factor to multiply by and the
// prefix ("m", "u" for micro, "k", ...) so that the scaled values lie in [1, 1000) where they
// can; factor 1 and no prefix for zero or non-finite.
struct SiPrefix {
    double factor = 1;
    std::string prefix;
};
SiPrefix si_prefix(double max_abs);
// The largest finite |value| over all series' y (0 when there is none).
double max_abs_y(std::span<const Series> series);

// The plot as a picture. Throws std::invalid_argument for a size below 160 x 120.
Image plot_lines(const PlotSpec& spec);

// plot_lines written as a PNG, atomically, creating the folder. Throws std::runtime_error
// naming the path when it cannot be written.
void save_plot(const std::filesystem::path& path, const PlotSpec& spec);

}  // namespace bolus
