// Raw little-endian byte I/O shared by the binary output formats (VTK appended data,
// checkpoints). bolus writes the machine's own bytes, so a value round-trips bit-exactly; the
// formats are declared little-endian, which the static_assert below guarantees.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <ostream>
#include <span>
#include <type_traits>

#include "bolus/core/mat3.hpp"
#include "bolus/core/vec3.hpp"

namespace bolus::raw_bytes {

static_assert(std::endian::native == std::endian::little,
              "bolus output formats are little-endian; add byte swapping for this machine");
// Vec3 and Mat3 columns are written as flat arrays of doubles: no padding allowed.
static_assert(sizeof(Vec3) == 3 * sizeof(double) && std::is_trivially_copyable_v<Vec3>);
static_assert(sizeof(Mat3) == 9 * sizeof(double) && std::is_trivially_copyable_v<Mat3>);

template <class T>
void write_span(std::ostream& out, std::span<const T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.write(reinterpret_cast<const char*>(values.data()),
              static_cast<std::streamsize>(values.size_bytes()));
}

template <class T>
void write_value(std::ostream& out, const T& value) {
    write_span(out, std::span<const T>(&value, 1));
}

// Reads exactly values.size() elements; returns false on a short read.
template <class T>
bool read_span(std::istream& in, std::span<T> values) {
    static_assert(std::is_trivially_copyable_v<T>);
    in.read(reinterpret_cast<char*>(values.data()),
            static_cast<std::streamsize>(values.size_bytes()));
    return static_cast<std::size_t>(in.gcount()) == values.size_bytes();
}

template <class T>
bool read_value(std::istream& in, T& value) {
    return read_span(in, std::span<T>(&value, 1));
}

}  // namespace bolus::raw_bytes
