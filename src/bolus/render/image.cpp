#include "bolus/render/image.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bolus/core/file_io.hpp"

// stb_image_write (public domain, Debian's libstb-dev) compiled here, its functions static to
// this file: nothing to link, and no clash with another copy of stb elsewhere.
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

namespace bolus {
namespace {

std::uint8_t to_byte(double unit) {
    if (!(unit > 0)) return 0;  // also NaN
    if (unit >= 1) return 255;
    return static_cast<std::uint8_t>(std::lround(unit * 255.0));
}

void append_bytes(void* context, void* data, int size) {
    auto* out = static_cast<std::string*>(context);
    out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

Rgb rgb_from_unit(double r, double g, double b) {
    return {to_byte(r), to_byte(g), to_byte(b)};
}

Rgb scaled(Rgb c, double factor) {
    return rgb_from_unit(c.r * factor / 255.0, c.g * factor / 255.0, c.b * factor / 255.0);
}

Image::Image(int width_, int height_, Rgb background) : width(width_), height(height_) {
    if (width <= 0 || height <= 0)
        throw std::invalid_argument(fmt::format("image size {}x{} is not positive", width, height));
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    pixels.assign(n, background);
    depth.assign(n, std::numeric_limits<float>::infinity());
}

bool Image::plot(int x, int y, float z, Rgb colour) {
    if (!contains(x, y)) return false;
    const std::size_t i = index(x, y);
    if (!(z < depth[i])) return false;
    depth[i] = z;
    pixels[i] = colour;
    return true;
}

void Image::set(int x, int y, Rgb colour) {
    if (contains(x, y)) pixels[index(x, y)] = colour;
}

void Image::fill_rect(int x0, int y0, int x1, int y1, Rgb colour) {
    x0 = std::max(x0, 0);
    y0 = std::max(y0, 0);
    x1 = std::min(x1, width);
    y1 = std::min(y1, height);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) pixels[index(x, y)] = colour;
}

void Image::clear_depth() {
    std::fill(depth.begin(), depth.end(), std::numeric_limits<float>::infinity());
}

std::string encode_png(const Image& image) {
    static_assert(sizeof(Rgb) == 3, "pixels are packed RGB bytes");
    std::string bytes;
    const int ok = stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 3,
                                          image.pixels.data(), image.width * 3);
    if (!ok) throw std::runtime_error("PNG encoding failed");
    return bytes;
}

void save_png(const std::filesystem::path& path, const Image& image) {
    write_file_atomically(path, encode_png(image));
}

}  // namespace bolus
