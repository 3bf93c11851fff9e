#include "bolus/report/plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bolus/render/rasterizer.hpp"

namespace bolus {
namespace {

constexpr Rgb white{255, 255, 255};
constexpr Rgb ink{20, 20, 20};
constexpr Rgb grid{228, 228, 228};
constexpr Rgb zero_line{170, 170, 170};
constexpr Rgb frame{90, 90, 90};

bool finite_point(double x, double y) {
    return std::isfinite(x) && std::isfinite(y);
}

struct Range {
    double low = std::numeric_limits<double>::infinity();
    double high = -std::numeric_limits<double>::infinity();
    void add(double v) {
        low = std::min(low, v);
        high = std::max(high, v);
    }
    bool empty() const { return !(low <= high); }
};

// The pixels of the plotting area and the data range it shows.
struct Frame {
    PixelRect area;
    AxisTicks x, y;
    int inset = 0;  // pixels between the frame and the axis ends: a line at a limit shows whole

    double px(double x_value) const {
        return area.x0 + inset +
               (x_value - x.low) / (x.high - x.low) * (area.width() - 1 - 2 * inset);
    }
    double py(double y_value) const {
        return area.y1 - 1 - inset -
               (y_value - y.low) / (y.high - y.low) * (area.height() - 1 - 2 * inset);
    }
};

// A square of side `thickness` centred on (x, y), clipped to `clip`.
void dot(Image& image, double x, double y, int thickness, const PixelRect& clip, Rgb colour) {
    const int x0 = static_cast<int>(std::floor(x - 0.5 * (thickness - 1)));
    const int y0 = static_cast<int>(std::floor(y - 0.5 * (thickness - 1)));
    image.fill_rect(std::max(x0, clip.x0), std::max(y0, clip.y0), std::min(x0 + thickness, clip.x1),
                    std::min(y0 + thickness, clip.y1), colour);
}

void segment(Image& image, double xa, double ya, double xb, double yb, int thickness,
             const PixelRect& clip, Rgb colour) {
    const double steps = std::ceil(std::max(std::abs(xb - xa), std::abs(yb - ya)));
    // Far off screen (a huge value on a clipped axis cannot occur: the axes span the data).
    const int n = static_cast<int>(std::min(steps, 1e5));
    for (int k = 0; k <= n; ++k) {
        const double t = n > 0 ? static_cast<double>(k) / n : 0.0;
        dot(image, xa + t * (xb - xa), ya + t * (yb - ya), thickness, clip, colour);
    }
}

// `text` reading upwards, its left end (before turning) at the bottom: the text's top edge
// at column x, its end at row y_bottom.
void draw_text_upwards(Image& image, int x, int y_bottom, const std::string& text, Rgb colour,
                       int scale) {
    const int w = text_width(text, scale), h = text_height(scale);
    if (w <= 0) return;
    Image strip(w, h, white);
    draw_text(strip, 0, 0, text, colour, scale);
    for (int ty = 0; ty < h; ++ty)
        for (int tx = 0; tx < w; ++tx)
            if (strip.at(tx, ty) != white) image.set(x + ty, y_bottom - tx, strip.at(tx, ty));
}

// How many finite points of the series fall inside `box`.
int points_inside(const std::vector<Series>& series, const Frame& f, const PixelRect& box) {
    int count = 0;
    for (const auto& s : series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; i < n; ++i) {
            if (!finite_point(s.x[i], s.y[i])) continue;
            const double x = f.px(s.x[i]), y = f.py(s.y[i]);
            count += x >= box.x0 && x < box.x1 && y >= box.y0 && y < box.y1;
        }
    }
    return count;
}

void draw_legend(Image& image, const PlotSpec& spec, const Frame& f, int scale) {
    const int pad = 5 * scale, line = text_height(scale), sample = 20 * scale;
    int label_w = 0;
    for (const auto& s : spec.series) label_w = std::max(label_w, text_width(s.label, scale));
    const int w = pad + sample + pad + label_w + pad;
    const int h = pad + static_cast<int>(spec.series.size()) * line + pad / 2;
    const int inset = 6 * scale;
    // The corner of the plotting area that hides the fewest points.
    const std::array<PixelRect, 4> corners = {{
        {f.area.x1 - inset - w, f.area.y0 + inset, f.area.x1 - inset, f.area.y0 + inset + h},
        {f.area.x0 + inset, f.area.y0 + inset, f.area.x0 + inset + w, f.area.y0 + inset + h},
        {f.area.x1 - inset - w, f.area.y1 - inset - h, f.area.x1 - inset, f.area.y1 - inset},
        {f.area.x0 + inset, f.area.y1 - inset - h, f.area.x0 + inset + w, f.area.y1 - inset},
    }};
    PixelRect box = corners[0];
    int fewest = std::numeric_limits<int>::max();
    for (const auto& c : corners) {
        const int n = points_inside(spec.series, f, c);
        if (n < fewest) {
            fewest = n;
            box = c;
        }
    }
    image.fill_rect(box.x0, box.y0, box.x1, box.y1, frame);
    image.fill_rect(box.x0 + 1, box.y0 + 1, box.x1 - 1, box.y1 - 1, white);
    for (std::size_t i = 0; i < spec.series.size(); ++i) {
        const int top = box.y0 + pad + static_cast<int>(i) * line;
        const int mid = top + line / 3;
        const Rgb colour = series_colour(i);
        image.fill_rect(box.x0 + pad, mid - scale, box.x0 + pad + sample, mid + scale + 1, colour);
        draw_text(image, box.x0 + pad + sample + pad, top, spec.series[i].label, ink, scale);
    }
}

double axis_magnitude(const AxisTicks& t) {
    double m = 0;
    for (double v : t.values) m = std::max(m, std::abs(v));
    return m;
}

}  // namespace

AxisTicks nice_ticks(double low, double high, int target) {
    if (!std::isfinite(low) || !std::isfinite(high)) low = 0, high = 1;
    if (low > high) std::swap(low, high);
    const double magnitude = std::max(std::abs(low), std::abs(high));
    if (magnitude == 0) {
        high = 1;  // all zero (no damage yet, no contact): 0 at the bottom
    } else if (high - low <= 1e-12 * magnitude) {
        low -= 0.1 * magnitude;
        high += 0.1 * magnitude;
    }
    const double raw = (high - low) / std::max(1, target);
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    const double f = raw / decade;
    const double nice = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    AxisTicks t;
    t.step = nice * decade;
    const long first = std::lround(std::floor(low / t.step + 1e-9));
    const long last = std::lround(std::ceil(high / t.step - 1e-9));
    t.low = static_cast<double>(first) * t.step;
    t.high = static_cast<double>(last) * t.step;
    for (long k = first; k <= last; ++k) t.values.push_back(static_cast<double>(k) * t.step);
    return t;
}

std::string tick_label(double value, double step, double axis_magnitude) {
    step = std::abs(step);
    if (!std::isfinite(value)) return fmt::format("{}", value);
    if (std::abs(value) <= 1e-9 * step || value == 0) return "0";
    const double magnitude = axis_magnitude > 0 ? axis_magnitude : std::abs(value);
    if (step < 1e-4 || magnitude >= 1e6 || !(step > 0)) {
        // Exponent form, as many digits as the step needs at the axis's largest magnitude:
        // "1.4e-04", "8.0e-05" on one axis.
        const int digits =
            step > 0 ? std::clamp(static_cast<int>(std::floor(std::log10(magnitude) + 1e-9) -
                                                   std::floor(std::log10(step) + 1e-9)),
                                  0, 6)
                     : 2;
        return fmt::format("{:.{}e}", value, digits);
    }
    const int decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
    return fmt::format("{:.{}f}", value, decimals);
}

Rgb series_colour(std::size_t index) {
    // Tableau 10 (the matplotlib default cycle).
    static constexpr std::array<Rgb, 10> palette = {{{31, 119, 180},
                                                     {255, 127, 14},
                                                     {44, 160, 44},
                                                     {214, 39, 40},
                                                     {148, 103, 189},
                                                     {140, 86, 75},
                                                     {227, 119, 194},
                                                     {127, 127, 127},
                                                     {188, 189, 34},
                                                     {23, 190, 207}}};
    return palette[index % palette.size()];
}

SiPrefix si_prefix(double max_abs) {
    if (!(max_abs > 0) || !std::isfinite(max_abs)) return {};
    static constexpr std::array<const char*, 7> names = {"n", "u", "m", "", "k", "M", "G"};
    const int exponent =
        std::clamp(static_cast<int>(std::floor(std::log10(max_abs) / 3 + 1e-9)) * 3, -9, 9);
    return {std::pow(10.0, -exponent), names[static_cast<std::size_t>(exponent / 3 + 3)]};
}

double max_abs_y(std::span<const Series> series) {
    double m = 0;
    for (const auto& s : series)
        for (double v : s.y)
            if (std::isfinite(v)) m = std::max(m, std::abs(v));
    return m;
}

Image plot_lines(const PlotSpec& spec) {
    if (spec.width < 160 || spec.height < 120)
        throw std::invalid_argument(
            fmt::format("plot_lines: a {} x {} plot is too small", spec.width, spec.height));
    Image image(spec.width, spec.height, white);
    const int scale = std::max(1, static_cast<int>(std::lround(spec.height / 250.0)));
    const int line = text_height(scale), pad = 6 * scale, tick = 4 * scale;
    const int thickness = std::max(2, scale);

    Range xr, yr;
    for (const auto& s : spec.series) {
        const std::size_t n = std::min(s.x.size(), s.y.size());
        for (std::size_t i = 0; i < n; ++i)
            if (finite_point(s.x[i], s.y[i])) {
                xr.add(s.x[i]);
                yr.add(s.y[i]);
            }
    }
    const bool no_data = xr.empty();
    Frame f;
    f.inset = thickness;
    f.x = no_data ? nice_ticks(0, 1) : nice_ticks(xr.low, xr.high, 6);
    if (!no_data && xr.high > xr.low) {
        // The x axis (time) spans the data exactly, its ticks the whole steps within it: a run
        // that ends just past a round time does not get an empty step at the end.
        f.x.low = xr.low;
        f.x.high = xr.high;
        const double slack = 1e-6 * f.x.step;
        std::erase_if(f.x.values,
                      [&](double v) { return v < xr.low - slack || v > xr.high + slack; });
        if (f.x.values.empty()) f.x.values = {xr.low, xr.high};
    }
    f.y = no_data ? nice_ticks(0, 1) : nice_ticks(yr.low, yr.high, 5);

    int label_w = 0;
    for (double v : f.y.values)
        label_w =
            std::max(label_w, text_width(tick_label(v, f.y.step, axis_magnitude(f.y)), scale));
    const int top = pad + (spec.title.empty() ? 0 : line + pad);
    const int left = pad + (spec.y_label.empty() ? 0 : line + pad) + label_w + tick + pad;
    const int bottom = spec.height - (pad + tick + line + pad + (spec.x_label.empty() ? 0 : line));
    // Room for half the last x tick label to the right of the axis.
    const int last_half =
        text_width(tick_label(f.x.values.back(), f.x.step, axis_magnitude(f.x)), scale) / 2;
    const int right = spec.width - std::max(2 * pad, last_half + pad);
    f.area = {left, top, std::max(left + 10, right), std::max(top + 10, bottom)};

    // Grid, zero line, frame.
    for (double v : f.x.values) {
        const int x = static_cast<int>(std::lround(f.px(v)));
        image.fill_rect(x, f.area.y0, x + 1, f.area.y1, grid);
    }
    for (double v : f.y.values) {
        const int y = static_cast<int>(std::lround(f.py(v)));
        image.fill_rect(f.area.x0, y, f.area.x1, y + 1, grid);
    }
    if (f.y.low < 0 && f.y.high > 0) {
        const int y = static_cast<int>(std::lround(f.py(0)));
        image.fill_rect(f.area.x0, y, f.area.x1, y + 1, zero_line);
    }
    const PixelRect& a = f.area;
    image.fill_rect(a.x0 - 1, a.y0 - 1, a.x1 + 1, a.y0, frame);
    image.fill_rect(a.x0 - 1, a.y1, a.x1 + 1, a.y1 + 1, frame);
    image.fill_rect(a.x0 - 1, a.y0 - 1, a.x0, a.y1 + 1, frame);
    image.fill_rect(a.x1, a.y0 - 1, a.x1 + 1, a.y1 + 1, frame);

    // Ticks and their labels.
    for (double v : f.x.values) {
        const int x = static_cast<int>(std::lround(f.px(v)));
        image.fill_rect(x, a.y1 + 1, x + 1, a.y1 + 1 + tick, ink);
        const std::string label = tick_label(v, f.x.step, axis_magnitude(f.x));
        draw_text(image, x - text_width(label, scale) / 2, a.y1 + tick + pad / 2, label, ink,
                  scale);
    }
    for (double v : f.y.values) {
        const int y = static_cast<int>(std::lround(f.py(v)));
        image.fill_rect(a.x0 - 1 - tick, y, a.x0 - 1, y + 1, ink);
        const std::string label = tick_label(v, f.y.step, axis_magnitude(f.y));
        draw_text(image, a.x0 - 1 - tick - pad / 2 - text_width(label, scale), y - line / 3, label,
                  ink, scale);
    }

    // Title and axis labels.
    if (!spec.title.empty())
        draw_text(image, std::max(pad, (spec.width - text_width(spec.title, scale)) / 2), pad,
                  spec.title, ink, scale);
    if (!spec.x_label.empty())
        draw_text(image, a.x0 + (a.width() - text_width(spec.x_label, scale)) / 2,
                  spec.height - pad - line + 2 * scale, spec.x_label, ink, scale);
    if (!spec.y_label.empty()) {
        const int w = text_width(spec.y_label, scale);
        draw_text_upwards(image, pad, a.y0 + (a.height() + w) / 2, spec.y_label, ink, scale);
    }

    // The lines, clipped to the inside of the frame.
    for (std::size_t k = 0; k < spec.series.size(); ++k) {
        const Series& s = spec.series[k];
        const Rgb colour = series_colour(k);
        const std::size_t n = std::min(s.x.size(), s.y.size());
        bool have_previous = false;
        double x_prev = 0, y_prev = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (!finite_point(s.x[i], s.y[i])) {
                have_previous = false;  // a gap
                continue;
            }
            const double x = f.px(s.x[i]), y = f.py(s.y[i]);
            const bool isolated =
                !have_previous && (i + 1 >= n || !finite_point(s.x[i + 1], s.y[i + 1]));
            if (have_previous)
                segment(image, x_prev, y_prev, x, y, thickness, a, colour);
            else if (isolated)
                dot(image, x, y, 3 * thickness, a, colour);  // a lone point as a marker
            have_previous = true;
            x_prev = x;
            y_prev = y;
        }
    }

    if (no_data) {
        const std::string text = "no data";
        draw_text(image, a.x0 + (a.width() - text_width(text, scale)) / 2,
                  a.y0 + (a.height() - line) / 2, text, frame, scale);
    }
    if (spec.series.size() > 1) draw_legend(image, spec, f, scale);
    return image;
}

void save_plot(const std::filesystem::path& path, const PlotSpec& spec) {
    save_png(path, plot_lines(spec));
}

}  // namespace bolus
