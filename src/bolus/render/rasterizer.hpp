// A small software rasterizer: orthographic views of triangle meshes and particles into an
// Image (render/image.hpp), plus the colour bar and text that label them.
//
// Views, in the mouth's axes (+x the subject's right, +y anterior: forward, out of the mouth,
// +z up), each a right-handed screen frame (right x up = toward the viewer):
//   front  looks along -y, from in front of the face: screen right = -x (the subject's left,
//          as a clinician facing the patient sees it), screen up = +z
//   side   looks along -x, from the subject's right: screen right = +y (anterior), up = +z
//   top    looks along -z, from above: screen right = +x (the subject's right), up = +y
//
// Meshes are flat-shaded (Lambert + ambient, two-sided) and depth-buffered; particles are
// depth-buffered discs shaded as spheres, coloured through a colour map. Everything is plain
// loops over pixels: an 800 x 600 picture of 10^5 particles takes a few tens of milliseconds.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "bolus/core/vec3.hpp"
#include "bolus/geometry/box.hpp"
#include "bolus/render/colour_map.hpp"
#include "bolus/render/image.hpp"

namespace bolus {

enum class View { front, side, top };

inline constexpr std::array<std::string_view, 3> view_names = {"front", "side", "top"};

std::string_view view_name(View view);
// The view called `name`. Throws InputError listing the valid names for any other.
View parse_view(std::string_view name);
// What the view shows, for a caption: e.g. "front: looking -y, right = -x (subject's left), up =
// +z".
std::string_view view_caption(View view);

// The screen frame of a view in world axes (unit vectors, right x up = toward_viewer).
struct ViewAxes {
    Vec3 right, up, toward_viewer;
};
ViewAxes view_axes(View view);

// A rectangle of pixels [x0, x1) x [y0, y1).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

// An orthographic camera: `centre` (a world point) lands on the middle of `viewport`, at
// `pixels_per_metre`.
struct Camera {
    View view = View::front;
    ViewAxes axes = view_axes(View::front);
    PixelRect viewport;
    Vec3 centre;
    double pixels_per_metre = 1;

    // Continuous pixel coordinates (pixel (i, j) covers [i, i+1) x [j, j+1), y downwards)
    // and depth along the viewing direction, m from `centre` (smaller is nearer).
    struct Projected {
        double x, y, depth;
    };
    Projected project(const Vec3& p) const;
};

// The camera of `view` that shows all of `box` inside `viewport`, leaving `margin` (a fraction
// of the viewport) free on each side. A box that is flat in the view (a point, a line) gets
// a 1 mm extent so that the scale stays finite.
Camera fit_camera(View view, const Box& box, PixelRect viewport, double margin = 0.05);

enum class Culling {
    none,         // both sides drawn (open surfaces)
    front_faces,  // triangles whose winding normal faces the viewer are skipped: the near
                  // side of a closed, outward-wound body vanishes and its inside shows
};

// Draws the triangles (vertex indices into `vertices`) in `colour`, shaded by the angle
// between each face and the light (from the viewer's upper left), depth-tested, clipped to
// the camera's viewport. Triangles with an index out of range are skipped.
void draw_mesh(Image& image, const Camera& camera, std::span<const Vec3> vertices,
               std::span<const std::array<std::uint32_t, 3>> triangles, Rgb colour,
               Culling culling = Culling::none);

struct ValueRange {
    double low = 0, high = 1;
};

// Draws each particle as a disc of world radius `radius` (at least one pixel), shaded as a
// sphere and coloured by values[i] on `map` over `range`, depth-tested, clipped to the
// viewport. `values` is empty (every particle in a neutral blue) or one per position.
// Throws std::invalid_argument for any other size.
void draw_particles(Image& image, const Camera& camera, std::span<const Vec3> positions,
                    std::span<const double> values, double radius, ColourMap map, ValueRange range);

// Text in stb_easy_font's bitmap font (ASCII), its top-left corner at (x, y), every font
// pixel a scale x scale block; ignores depth. Returns the width drawn, in pixels.
int draw_text(Image& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);
int text_width(std::string_view text, int scale = 1);
int text_height(int scale = 1);

// A vertical colour bar filling `bar` (low at the bottom), outlined, with tick labels for the
// low, middle and high values at its right and `label` (the field's name) above it.
void draw_colour_bar(Image& image, PixelRect bar, ColourMap map, ValueRange range,
                     std::string_view label, int text_scale = 1);

// A tick label: three significant digits, e.g. "0.0123", "1.5e+05", "0".
std::string format_tick(double value);

}  // namespace bolus
