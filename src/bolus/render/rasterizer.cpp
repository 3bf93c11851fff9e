#include "bolus/render/rasterizer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "bolus/core/error.hpp"

#include <stb/stb_easy_font.h>

namespace bolus {
namespace {

// Lambert + ambient: the fraction of full brightness where the surface faces the light at
// angle theta is ambient + (1 - ambient) cos(theta).
constexpr double mesh_ambient = 0.35;
constexpr double particle_ambient = 0.45;

// The light comes from the viewer's upper left, in screen coordinates (right, up, toward).
const Vec3 screen_light = normalized(Vec3{-0.35, 0.5, 1.0});

Vec3 world_light(const ViewAxes& a) {
    return screen_light.x * a.right + screen_light.y * a.up + screen_light.z * a.toward_viewer;
}

double edge(double ax, double ay, double bx, double by, double px, double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

}  // namespace

std::string_view view_name(View view) {
    return view_names[static_cast<std::size_t>(view)];
}

View parse_view(std::string_view name) {
    for (std::size_t i = 0; i < view_names.size(); ++i)
        if (name == view_names[i]) return static_cast<View>(i);
    throw InputError(
        fmt::format("unknown view '{}' (valid: {})", name, fmt::join(view_names, ", ")));
}

std::string_view view_caption(View view) {
    switch (view) {
        case View::side:
            return "side: looking -x, right = +y (anterior), up = +z";
        case View::top:
            return "top: looking -z, right = +x (subject's right), up = +y (anterior)";
        case View::front:
        default:
            return "front: looking -y, right = -x (subject's left), up = +z";
    }
}

ViewAxes view_axes(View view) {
    switch (view) {
        case View::side:
            return {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}};
        case View::top:
            return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        case View::front:
        default:
            return {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}};
    }
}

Camera::Projected Camera::project(const Vec3& p) const {
    const Vec3 d = p - centre;
    const double cx = 0.5 * (viewport.x0 + viewport.x1);
    const double cy = 0.5 * (viewport.y0 + viewport.y1);
    return {cx + dot(d, axes.right) * pixels_per_metre, cy - dot(d, axes.up) * pixels_per_metre,
            -dot(d, axes.toward_viewer)};
}

Camera fit_camera(View view, const Box& box, PixelRect viewport, double margin) {
    Camera camera;
    camera.view = view;
    camera.axes = view_axes(view);
    camera.viewport = viewport;
    camera.centre = box_center(box);
    const Vec3 size = box_size(box);
    auto extent = [&](const Vec3& axis) {
        return std::abs(size.x * axis.x) + std::abs(size.y * axis.y) + std::abs(size.z * axis.z);
    };
    const double min_extent = 1e-3;
    const double width = std::max(extent(camera.axes.right), min_extent);
    const double height = std::max(extent(camera.axes.up), min_extent);
    const double usable = std::max(0.0, 1.0 - 2.0 * margin);
    camera.pixels_per_metre =
        std::max(1e-9, usable * std::min(viewport.width() / width, viewport.height() / height));
    return camera;
}

void draw_mesh(Image& image, const Camera& camera, std::span<const Vec3> vertices,
               std::span<const std::array<std::uint32_t, 3>> triangles, Rgb colour,
               Culling culling) {
    const Vec3 light = world_light(camera.axes);
    const int clip_x0 = std::max(camera.viewport.x0, 0);
    const int clip_y0 = std::max(camera.viewport.y0, 0);
    const int clip_x1 = std::min(camera.viewport.x1, image.width);
    const int clip_y1 = std::min(camera.viewport.y1, image.height);
    for (const auto& t : triangles) {
        if (t[0] >= vertices.size() || t[1] >= vertices.size() || t[2] >= vertices.size()) continue;
        const Vec3& v0 = vertices[t[0]];
        const Vec3& v1 = vertices[t[1]];
        const Vec3& v2 = vertices[t[2]];
        const Vec3 normal = normalized(cross(v1 - v0, v2 - v0));
        if (culling == Culling::front_faces && dot(normal, camera.axes.toward_viewer) > 0) continue;
        const double shade = mesh_ambient + (1 - mesh_ambient) * std::abs(dot(normal, light));
        const Rgb lit = scaled(colour, shade);

        const Camera::Projected p[3] = {camera.project(v0), camera.project(v1), camera.project(v2)};
        const double area = edge(p[0].x, p[0].y, p[1].x, p[1].y, p[2].x, p[2].y);
        if (std::abs(area) < 1e-12) continue;  // edge-on
        const int x0 =
            std::max(clip_x0, static_cast<int>(std::floor(std::min({p[0].x, p[1].x, p[2].x}))));
        const int x1 =
            std::min(clip_x1, static_cast<int>(std::ceil(std::max({p[0].x, p[1].x, p[2].x}))));
        const int y0 =
            std::max(clip_y0, static_cast<int>(std::floor(std::min({p[0].y, p[1].y, p[2].y}))));
        const int y1 =
            std::min(clip_y1, static_cast<int>(std::ceil(std::max({p[0].y, p[1].y, p[2].y}))));
        for (int y = y0; y < y1; ++y) {
            const double py = y + 0.5;
            for (int x = x0; x < x1; ++x) {
                const double px = x + 0.5;
                // Barycentric weights from the edge functions, each in [0, 1] inside.
                // A pixel centre on an edge shared by two triangles belongs to both (the
                // tolerance keeps rounding from leaving a crack along it).
                const double w0 = edge(p[1].x, p[1].y, p[2].x, p[2].y, px, py) / area;
                const double w1 = edge(p[2].x, p[2].y, p[0].x, p[0].y, px, py) / area;
                const double w2 = edge(p[0].x, p[0].y, p[1].x, p[1].y, px, py) / area;
                constexpr double tolerance = -1e-9;
                if (w0 < tolerance || w1 < tolerance || w2 < tolerance) continue;
                const double depth = w0 * p[0].depth + w1 * p[1].depth + w2 * p[2].depth;
                image.plot(x, y, static_cast<float>(depth), lit);
            }
        }
    }
}

void draw_particles(Image& image, const Camera& camera, std::span<const Vec3> positions,
                    std::span<const double> values, double radius, ColourMap map,
                    ValueRange range) {
    if (!values.empty() && values.size() != positions.size())
        throw std::invalid_argument(fmt::format("draw_particles: {} values for {} particles",
                                                values.size(), positions.size()));
    const Rgb neutral{90, 140, 210};
    const double r_px = std::max(0.0, radius * camera.pixels_per_metre);
    const int reach = static_cast<int>(std::ceil(r_px));
    const PixelRect clip{std::max(camera.viewport.x0, 0), std::max(camera.viewport.y0, 0),
                         std::min(camera.viewport.x1, image.width),
                         std::min(camera.viewport.y1, image.height)};
    auto inside_clip = [&](int x, int y) {
        return x >= clip.x0 && x < clip.x1 && y >= clip.y0 && y < clip.y1;
    };
    for (std::size_t i = 0; i < positions.size(); ++i) {
        const Rgb base =
            values.empty() ? neutral : colour_of(map, values[i], range.low, range.high);
        const Camera::Projected c = camera.project(positions[i]);
        const int cx = static_cast<int>(std::floor(c.x));
        const int cy = static_cast<int>(std::floor(c.y));
        if (r_px < 0.75) {  // under a pixel: the one pixel the centre falls in
            if (inside_clip(cx, cy))
                image.plot(
                    cx, cy, static_cast<float>(c.depth - radius),
                    scaled(base, particle_ambient + (1 - particle_ambient) * screen_light.z));
            continue;
        }
        for (int y = cy - reach; y <= cy + reach; ++y) {
            for (int x = cx - reach; x <= cx + reach; ++x) {
                if (!inside_clip(x, y)) continue;
                // The sphere's normal at this pixel, in screen axes (right, up, toward).
                const double u = (x + 0.5 - c.x) / r_px;
                const double v = -(y + 0.5 - c.y) / r_px;
                const double d2 = u * u + v * v;
                if (d2 > 1.0) continue;
                const double w = std::sqrt(1.0 - d2);
                const double lambert =
                    std::max(0.0, u * screen_light.x + v * screen_light.y + w * screen_light.z);
                image.plot(x, y, static_cast<float>(c.depth - w * radius),
                           scaled(base, particle_ambient + (1 - particle_ambient) * lambert));
            }
        }
    }
}

int text_width(std::string_view text, int scale) {
    std::string copy(text);
    return stb_easy_font_width(copy.data()) * scale;
}

int text_height(int scale) {
    return 12 * scale;  // stb_easy_font's line height
}

int draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale) {
    if (text.empty()) return 0;
    std::string copy(text);
    // stb_easy_font writes 4 vertices of 16 bytes (x, y, z floats and a colour) per quad and
    // about 270 bytes per character; 1 KB per character is ample.
    std::vector<char> buffer(1024 * copy.size() + 64);
    const int quads = stb_easy_font_print(0, 0, copy.data(), nullptr, buffer.data(),
                                          static_cast<int>(buffer.size()));
    for (int q = 0; q < quads; ++q) {
        float corner[2][2];  // the first and third vertex: opposite corners
        for (int k = 0; k < 2; ++k)
            std::memcpy(corner[k], buffer.data() + (4 * q + 2 * k) * 16, 2 * sizeof(float));
        const int qx0 =
            x + static_cast<int>(std::lround(std::min(corner[0][0], corner[1][0]) * scale));
        const int qx1 =
            x + static_cast<int>(std::lround(std::max(corner[0][0], corner[1][0]) * scale));
        const int qy0 =
            y + static_cast<int>(std::lround(std::min(corner[0][1], corner[1][1]) * scale));
        const int qy1 =
            y + static_cast<int>(std::lround(std::max(corner[0][1], corner[1][1]) * scale));
        image.fill_rect(qx0, qy0, qx1, qy1, colour);
    }
    return text_width(text, scale);
}

std::string format_tick(double value) {
    if (value == 0) return "0";
    return fmt::format("{:.3g}", value);
}

void draw_colour_bar(Image& image, PixelRect bar, ColourMap map, ValueRange range,
                     std::string_view label, int text_scale) {
    const Rgb ink{20, 20, 20};
    const int h = bar.height();
    if (h <= 0 || bar.width() <= 0) return;
    for (int y = bar.y0; y < bar.y1; ++y) {
        const double t = h > 1 ? 1.0 - static_cast<double>(y - bar.y0) / (h - 1) : 0.5;
        image.fill_rect(bar.x0, y, bar.x1, y + 1, colour_at(map, t));
    }
    // Outline.
    image.fill_rect(bar.x0 - 1, bar.y0 - 1, bar.x1 + 1, bar.y0, ink);
    image.fill_rect(bar.x0 - 1, bar.y1, bar.x1 + 1, bar.y1 + 1, ink);
    image.fill_rect(bar.x0 - 1, bar.y0, bar.x0, bar.y1, ink);
    image.fill_rect(bar.x1, bar.y0, bar.x1 + 1, bar.y1, ink);
    // Ticks and their labels: high at the top, middle, low at the bottom.
    const double values[3] = {range.high, 0.5 * (range.low + range.high), range.low};
    const int rows[3] = {bar.y0, bar.y0 + (h - 1) / 2, bar.y1 - 1};
    const int tick = std::max(3, bar.width() / 3);
    for (int k = 0; k < 3; ++k) {
        image.fill_rect(bar.x1, rows[k], bar.x1 + tick, rows[k] + 1, ink);
        draw_text(image, bar.x1 + tick + 2 * text_scale, rows[k] - text_height(text_scale) / 3,
                  format_tick(values[k]), ink, text_scale);
    }
    draw_text(image, bar.x0, bar.y0 - text_height(text_scale) - 2 * text_scale, label, ink,
              text_scale);
}

}  // namespace bolus
