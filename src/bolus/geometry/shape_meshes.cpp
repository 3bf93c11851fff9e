// Triangle meshes of the primitives (declared in shapes.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "bolus/core/error.hpp"
#include "bolus/geometry/shapes.hpp"

namespace bolus {

namespace {

constexpr double two_pi = 2 * std::numbers::pi;

// Two unit vectors e1, e2 with (e1, e2, u) a right-handed orthonormal frame.
std::pair<Vec3, Vec3> perpendicular_frame(const Vec3& u) {
    const Vec3 helper = std::abs(u.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    const Vec3 e1 = normalized(cross(helper, u));
    return {e1, cross(u, e1)};
}

void require_count(int value, int minimum, const char* what) {
    if (value < minimum)
        throw InputError(fmt::format("{} must be at least {}, got {}", what, minimum, value));
}

std::uint32_t index(std::size_t i) {
    return static_cast<std::uint32_t>(i);
}

void add_quad(TriangleMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c,
              std::uint32_t d) {
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
}

// The face of the box on side `side` (0 = min, 1 = max) of axis `axis`, "-x" .. "+z".
std::string face_name(int axis, int side) {
    return std::string(side == 0 ? "-" : "+") + static_cast<char>('x' + axis);
}

// For convex meshes: turns any triangle whose normal points towards `inner` outwards.
void orient_away_from(TriangleMesh& mesh, const Vec3& inner) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto [a, b, c] = triangle_corners(mesh, t);
        if (dot(triangle_area_vector(mesh, t), (a + b + c) / 3 - inner) < 0)
            std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
    }
}

// Splits every triangle into four through its edge midpoints, shared between neighbours, and
// pushes the new vertices onto the sphere.
void subdivide_on_sphere(TriangleMesh& mesh, const Vec3& center, double radius) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
        const auto key = std::minmax(a, b);
        const auto found = midpoints.find(key);
        if (found != midpoints.end()) return found->second;
        const Vec3 m = 0.5 * (mesh.vertices[a] + mesh.vertices[b]);
        mesh.vertices.push_back(center + radius * normalized(m - center));
        return midpoints[key] = index(mesh.vertices.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> finer;
    finer.reserve(4 * mesh.triangles.size());
    for (const auto& [a, b, c] : mesh.triangles) {
        const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
        finer.push_back({a, ab, ca});
        finer.push_back({b, bc, ab});
        finer.push_back({c, ca, bc});
        finer.push_back({ab, bc, ca});
    }
    mesh.triangles = std::move(finer);
}

}  // namespace

TriangleMesh make_box_mesh(Vec3 min, Vec3 max, std::span<const std::string> open_faces,
                           bool normals_inward) {
    validate_shape(Box{min, max});
    for (const std::string& face : open_faces)
        if (face.size() != 2 || (face[0] != '-' && face[0] != '+') || face[1] < 'x' ||
            face[1] > 'z')
            throw InputError(
                fmt::format("unknown box face '{}' (use -x, +x, -y, +y, -z or +z)", face));

    TriangleMesh mesh;
    mesh.name = "box";
    // Each face is a grid of near-square cells (two right triangles each), the same divisions
    // along an axis on every face so that shared edges match and the mesh stays closed. Near-
    // square triangles keep surface sampling close to one sample per spacing^2; the two long
    // slivers of a plain 2-triangle face would take several times more.
    const Vec3 size = max - min;
    const double shortest = std::min({size.x, size.y, size.z});
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a)
        n[a] = std::clamp(static_cast<int>(std::lround(size[a] / shortest)), 1, 256);
    std::map<std::array<int, 3>, std::uint32_t> vertex_of;
    auto vertex = [&](std::array<int, 3> g) {
        auto [it, fresh] =
            vertex_of.try_emplace(g, static_cast<std::uint32_t>(mesh.vertices.size()));
        if (fresh) {
            Vec3 p;
            for (int a = 0; a < 3; ++a)
                p[a] = g[a] == n[a] ? max[a] : min[a] + size[a] * g[a] / n[a];
            mesh.vertices.push_back(p);
        }
        return it->second;
    };

    for (int axis = 0; axis < 3; ++axis) {
        for (int side = 0; side < 2; ++side) {
            if (std::find(open_faces.begin(), open_faces.end(), face_name(axis, side)) !=
                open_faces.end())
                continue;
            // (i, j, axis) is a cyclic permutation of (x, y, z), so the quad (0,0) (1,0) (1,1)
            // (0,1) in (i, j) faces +axis; the min side walks it backwards.
            const int i = (axis + 1) % 3, j = (axis + 2) % 3;
            for (int ci = 0; ci < n[i]; ++ci)
                for (int cj = 0; cj < n[j]; ++cj) {
                    auto corner = [&](int di, int dj) {
                        std::array<int, 3> g{};
                        g[axis] = side ? n[axis] : 0;
                        g[i] = ci + di;
                        g[j] = cj + dj;
                        return vertex(g);
                    };
                    if (side == 1)
                        add_quad(mesh, corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1));
                    else
                        add_quad(mesh, corner(0, 0), corner(0, 1), corner(1, 1), corner(1, 0));
                }
        }
    }
    if (normals_inward) flip_orientation(mesh);
    return mesh;
}

TriangleMesh make_sphere_mesh(Vec3 center, double radius, int subdivisions) {
    validate_shape(Sphere{center, radius});
    require_count(subdivisions, 0, "sphere mesh subdivisions");
    if (subdivisions > 9)
        throw InputError(
            fmt::format("sphere mesh subdivisions {} is too many (at most 9: 5 million triangles)",
                        subdivisions));

    // Icosahedron: the cyclic permutations of (0, +-1, +-phi).
    const double phi = (1 + std::sqrt(5.0)) / 2;
    const Vec3 corners[12] = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                              {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                              {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
    TriangleMesh mesh;
    mesh.name = "sphere";
    for (const Vec3& c : corners) mesh.vertices.push_back(center + radius * normalized(c));
    mesh.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    orient_away_from(mesh, center);
    for (int level = 0; level < subdivisions; ++level) subdivide_on_sphere(mesh, center, radius);
    return mesh;
}

TriangleMesh make_cylinder_mesh(const Cylinder& cylinder, int segments) {
    validate_shape(cylinder);
    require_count(segments, 3, "cylinder mesh segments");
    const Vec3 u = normalized(cylinder.axis);
    const auto [e1, e2] = perpendicular_frame(u);
    const Vec3 bottom = cylinder.center - 0.5 * cylinder.length * u;
    const Vec3 top = cylinder.center + 0.5 * cylinder.length * u;

    TriangleMesh mesh;
    mesh.name = "cylinder";
    // Vertex 2k on the bottom ring, 2k + 1 above it on the top ring; then the two cap centres.
    for (int k = 0; k < segments; ++k) {
        const double angle = two_pi * k / segments;
        const Vec3 radial = cylinder.radius * (std::cos(angle) * e1 + std::sin(angle) * e2);
        mesh.vertices.push_back(bottom + radial);
        mesh.vertices.push_back(top + radial);
    }
    const std::uint32_t bottom_center = index(mesh.vertices.size());
    mesh.vertices.push_back(bottom);
    mesh.vertices.push_back(top);
    const std::uint32_t top_center = bottom_center + 1;
    for (int k = 0; k < segments; ++k) {
        const std::uint32_t b0 = index(2 * k), t0 = b0 + 1;
        const std::uint32_t b1 = index(2 * ((k + 1) % segments)), t1 = b1 + 1;
        add_quad(mesh, b0, b1, t1, t0);  // counter-clockwise about u: faces outwards
        mesh.triangles.push_back({top_center, t0, t1});
        mesh.triangles.push_back({bottom_center, b1, b0});
    }
    return mesh;
}

TriangleMesh make_torus_mesh(const Torus& torus, int major_segments, int minor_segments) {
    validate_shape(torus);
    require_count(major_segments, 3, "torus mesh major_segments");
    require_count(minor_segments, 3, "torus mesh minor_segments");
    const Vec3 u = normalized(torus.axis);
    const auto [e1, e2] = perpendicular_frame(u);

    TriangleMesh mesh;
    mesh.name = "torus";
    auto vertex = [&](int i, int j) {
        return index((i % major_segments) * minor_segments + (j % minor_segments));
    };
    for (int i = 0; i < major_segments; ++i) {
        const double around = two_pi * i / major_segments;
        const Vec3 ring = std::cos(around) * e1 + std::sin(around) * e2;
        for (int j = 0; j < minor_segments; ++j) {
            const double tube = two_pi * j / minor_segments;
            mesh.vertices.push_back(
                torus.center + (torus.major_radius + torus.minor_radius * std::cos(tube)) * ring +
                torus.minor_radius * std::sin(tube) * u);
        }
    }
    // d/d(around) x d/d(tube) points out of the tube, so this winding faces outwards.
    for (int i = 0; i < major_segments; ++i)
        for (int j = 0; j < minor_segments; ++j)
            add_quad(mesh, vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1), vertex(i, j + 1));
    return mesh;
}

}  // namespace bolus
