// Image: an RGB8 picture with a float depth buffer, the canvas of the software renderer
// (render/rasterizer.hpp), and its PNG encoding.
//
// Pixel (0, 0) is the top-left corner; rows run downwards. Depth is the distance along the
// viewing direction (smaller is nearer, +infinity where nothing is drawn): a pixel is painted
// only where what is drawn is nearer than what is there (plot()).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bolus {

struct Rgb {
    std::uint8_t r = 0, g = 0, b = 0;
    constexpr bool operator==(const Rgb&) const = default;
};

// An 8-bit colour from components in [0, 1] (clamped; NaN reads as 0).
Rgb rgb_from_unit(double r, double g, double b);
// `c` with every component multiplied by `factor` (>= 0, clamped to 255).
Rgb scaled(Rgb c, double factor);

struct Image {
    int width = 0, height = 0;
    std::vector<Rgb> pixels;   // width * height, row-major from the top row
    std::vector<float> depth;  // width * height; +infinity: empty

    // A width x height image filled with `background`, its depth buffer empty.
    // Throws std::invalid_argument for a non-positive size.
    Image(int width, int height, Rgb background);

    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
               static_cast<std::size_t>(x);
    }
    Rgb at(int x, int y) const { return pixels[index(x, y)]; }

    // Paints (x, y) with `colour` if it lies inside and `z` is nearer than the depth there;
    // returns whether it painted.
    bool plot(int x, int y, float z, Rgb colour);
    // Paints (x, y) regardless of depth (overlays: text, colour bar); ignores points outside.
    void set(int x, int y, Rgb colour);
    // Fills [x0, x1) x [y0, y1), clipped to the image, regardless of depth.
    void fill_rect(int x0, int y0, int x1, int y1, Rgb colour);
    // Forgets all depth (what is drawn next lies over everything drawn so far).
    void clear_depth();
};

// The image as PNG bytes (8-bit RGB, no interlace).
std::string encode_png(const Image& image);

// Writes the image as a PNG file, atomically (core/file_io.hpp), creating its folder.
// Throws std::runtime_error naming the path if it cannot be written.
void save_png(const std::filesystem::path& path, const Image& image);

}  // namespace bolus
