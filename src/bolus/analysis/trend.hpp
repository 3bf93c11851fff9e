// How a measure moves with a parameter across a sweep's variants: the least-squares line
// y = a + b x through the points and its coefficient of determination
// R^2 = 1 - sum (y - a - b x)^2 / sum (y - mean y)^2, and the relative spread
// (max y - min y) / mean |y|. The paper reports its sweeps this way: "peak force grows linearly
// with Y (R^2 = 1.00)", "changes by less than 4 % over the K range" (Harrison et al., Eur. Food
// Res. Technol. 238 (2014) 185-215, Tables 1-2).
#pragma once

#include <cstddef>
#include <optional>
#include <span>

namespace bolus {

struct LineFit {
    double intercept = 0, slope = 0;
    double r_squared = 0;  // NaN where every y is the same (the line explains nothing to explain)
    std::size_t points = 0;
};

// The line through the pairs (x_i, y_i) whose both values are finite; none where fewer than
// three such pairs are left (two points always lie on a line) or x does not vary among them.
std::optional<LineFit> fit_line(std::span<const double> x, std::span<const double> y);

// (max - min) / mean |y| over the finite values; NaN where fewer than two are finite or their
// mean magnitude is zero.
double relative_spread(std::span<const double> y);

}  // namespace bolus
