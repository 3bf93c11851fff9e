#include "bolus/analysis/trend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace bolus {

std::optional<LineFit> fit_line(std::span<const double> x, std::span<const double> y) {
    std::vector<double> xs, ys;
    for (std::size_t i = 0; i < x.size() && i < y.size(); ++i)
        if (std::isfinite(x[i]) && std::isfinite(y[i])) {
            xs.push_back(x[i]);
            ys.push_back(y[i]);
        }
    const std::size_t n = xs.size();
    if (n < 3) return std::nullopt;
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < n; ++i) mx += xs[i], my += ys[i];
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    // Centred sums: no cancellation for parameters like 1e26 or 3e6 with a small spread.
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = xs[i] - mx, dy = ys[i] - my;
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    if (!(sxx > 0)) return std::nullopt;
    LineFit fit;
    fit.points = n;
    fit.slope = sxy / sxx;
    fit.intercept = my - fit.slope * mx;
    double residual = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double e = ys[i] - fit.intercept - fit.slope * xs[i];
        residual += e * e;
    }
    fit.r_squared = syy > 0 ? 1 - residual / syy : std::numeric_limits<double>::quiet_NaN();
    return fit;
}

double relative_spread(std::span<const double> y) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, magnitude = 0;
    std::size_t n = 0;
    for (const double v : y)
        if (std::isfinite(v)) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            magnitude += std::abs(v);
            ++n;
        }
    if (n < 2 || !(magnitude > 0)) return std::numeric_limits<double>::quiet_NaN();
    return (hi - lo) / (magnitude / static_cast<double>(n));
}

}  // namespace bolus
