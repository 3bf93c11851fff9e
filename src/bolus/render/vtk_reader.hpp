// Reads back what bolus writes (output/vtk_writer.hpp): particle frames (.vtu) and wall
// surfaces (.vtp) in VTK XML with every array in one raw `<AppendedData>` block, each array
// preceded by its byte count (header_type UInt64, or VTK's default UInt32), little-endian.
// The collection (.pvd) is read by PvdCollection::load (output/vtk_writer.hpp).
//
// This is not a general VTK reader: inline (ascii, base64) arrays and compressed files are
// refused with an InputError that says so. Every error names the file and what is wrong.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "bolus/core/vec3.hpp"

namespace bolus {

// One DataArray, its values converted to double (exact for every type bolus writes:
// Float64, Int32, Int64 below 2^53, UInt8).
struct VtkArray {
    std::string name;
    std::string type;  // the VTK type as written: "Float64", "Int32", ...
    int components = 1;
    std::vector<double> values;  // tuple-major: values[i * components + c]

    std::size_t tuples() const {
        return components > 0 ? values.size() / static_cast<std::size_t>(components) : 0;
    }
};

// A particle frame: the points and their PointData arrays (a Mat3 field is 9 components,
// row-major).
struct VtuFrame {
    std::vector<Vec3> points;
    std::vector<VtkArray> point_data;

    // The point-data array called `name`, or nullptr.
    const VtkArray* find(std::string_view name) const;
};

// A wall surface: its vertices, its polygons as triangles (a polygon of n > 3 corners becomes
// a fan of n - 2), and its per-vertex arrays (bolus writes the wall velocity).
struct VtpSurface {
    std::vector<Vec3> points;
    std::vector<std::array<std::uint32_t, 3>> triangles;
    std::vector<VtkArray> point_data;

    const VtkArray* find(std::string_view name) const;
};

// Throw InputError naming the file for a missing or unreadable file, a file of another
// type, truncated appended data, an array whose size does not match the point count, or a
// polygon that uses a vertex out of range.
VtuFrame read_vtu(const std::filesystem::path& path);
VtpSurface read_vtp(const std::filesystem::path& path);

}  // namespace bolus
