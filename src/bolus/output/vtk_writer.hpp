// VTK XML output for ParaView: particle frames (.vtu), wall surfaces (.vtp) and the time
// collection (.pvd) that opens a whole run at once.
//
// Frames are binary: every array is in one `<AppendedData encoding="raw">` block, each array
// preceded by its UInt64 byte count (VTKFile version 1.0, header_type="UInt64", LittleEndian;
// see https://docs.vtk.org/en/latest/vtk_file_formats/vtkxml_file_format.html). All files are
// written atomically (core/file_io.hpp), so a killed run never leaves a half-written frame.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/particles/particle_store.hpp"

namespace bolus {

// Writes particles [0, count) of `store` as a VTK UnstructuredGrid: Points are `positions`
// (Float64 x 3), one VTK_VERTEX cell per particle (so every ParaView representation shows
// them), and PointData holds every field with info.output == true except `positions`:
// double -> Float64, Vec3 -> Float64 x 3, int32 -> Int32, Mat3 -> Float64 x 9 (row-major,
// the order ParaView expects for tensors). The array Name is the field name.
// Throws std::invalid_argument if count > store.size() or `positions` is not a field of it.
void write_vtu(const std::filesystem::path& path, const ParticleStore& store,
               FieldId<Vec3> positions, std::size_t count);

// Writes a triangle surface as VTK PolyData (Polys), with optional per-vertex 3-vectors
// (e.g. the wall velocity), each named by its pair's first member.
// Throws std::invalid_argument on a vertex index out of range or a vector array whose size is
// not vertices.size().
void write_vtp(const std::filesystem::path& path, std::span<const Vec3> vertices,
               std::span<const std::array<std::uint32_t, 3>> triangles,
               const std::vector<std::pair<std::string, std::vector<Vec3>>>& vertex_vectors = {});

// A ParaView .pvd collection: one DataSet per (time, part), where the particles and each wall
// body are separate parts of the same time step. write() rewrites the whole file atomically,
// so call it after each add (a .pvd is small). For a resumed run: load() the collection,
// truncate_after(resume time), then keep adding.
class PvdCollection {
  public:
    struct Entry {
        double time = 0;
        std::string file;  // relative to the .pvd's folder
        int part = 0;
        std::string name;  // the block name ParaView shows for this part
    };

    explicit PvdCollection(std::filesystem::path pvd_file);

    // Adds a data set. An empty `name` reuses the name this part had before, else "part<N>".
    void add(double time, std::string relative_file, int part = 0, std::string name = {});
    // Atomically rewrites the whole .pvd.
    void write() const;
    // Drops every entry with time > `time` (resume: frames after the checkpoint are rewritten).
    // Does not touch the file; call write() after.
    void truncate_after(double time);
    // Parses a .pvd written by write(). Throws InputError naming the file if it is missing or
    // malformed.
    static PvdCollection load(const std::filesystem::path& pvd_file);

    const std::vector<Entry>& entries() const { return entries_; }
    const std::filesystem::path& path() const { return path_; }

  private:
    std::filesystem::path path_;
    std::vector<Entry> entries_;
};

}  // namespace bolus
