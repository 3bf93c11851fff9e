// Reading triangle meshes (STL ASCII and binary, OBJ, PLY through assimp) and writing them
// (binary STL, OBJ, by hand).
// Reading keeps the file's winding and ignores its normals (assimp is not allowed to generate,
// fix or flip anything), merges every mesh in the file into one, and welds vertices with
// identical positions so that shared edges share vertex indices (STL stores every triangle's
// corners separately; OBJ files with per-corner normals are split by assimp).
#pragma once

#include <filesystem>

#include "bolus/geometry/triangle_mesh.hpp"

namespace bolus {

// Loads `path` and scales its coordinates by `metres_per_unit` (1 for metres, 0.001 for mm).
// The mesh is named after the file stem.
// Throws InputError naming the file when it is missing, unreadable, of an unknown format
// (not .stl, .obj or .ply) or holds no triangles, or when metres_per_unit is not positive.
TriangleMesh load_mesh(const std::filesystem::path& path, double metres_per_unit);

// Binary STL (little-endian, float32, facet normals from the right-hand rule), atomically.
void save_stl(const std::filesystem::path& path, const TriangleMesh& mesh);

// Wavefront OBJ with full double precision, atomically.
void save_obj(const std::filesystem::path& path, const TriangleMesh& mesh);

}  // namespace bolus
