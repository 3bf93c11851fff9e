#include "bolus/geometry/implicit_surface.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus {
namespace {

// Corner c of a unit cube: bit 0 -> +x, bit 1 -> +y, bit 2 -> +z.
// The six Kuhn tetrahedra: paths 0 -> 7 adding the axes in each order.
constexpr std::array<std::array<int, 4>, 6> kKuhnTetrahedra{{
    {0, 1, 3, 7},  // x, y, z
    {0, 1, 5, 7},  // x, z, y
    {0, 2, 3, 7},  // y, x, z
    {0, 2, 6, 7},  // y, z, x
    {0, 4, 5, 7},  // z, x, y
    {0, 4, 6, 7},  // z, y, x
}};

struct Grid {
    Vec3 origin;
    double cell = 0;
    std::int64_t nx = 0, ny = 0, nz = 0;  // nodes per axis
    std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return i + nx * (j + ny * k);
    }
    Vec3 node(std::int64_t id) const {
        const std::int64_t i = id % nx, j = (id / nx) % ny, k = id / (nx * ny);
        return origin + Vec3{static_cast<double>(i) * cell, static_cast<double>(j) * cell,
                             static_cast<double>(k) * cell};
    }
};

}  // namespace

TriangleMesh mesh_implicit(const ImplicitFunction& f, const Box& box, double cell,
                           std::string name) {
    if (!(cell > 0) || !std::isfinite(cell))
        throw InputError(
            fmt::format("implicit surface '{}': cell size {} must be positive", name, cell));
    const Vec3 size = box_size(box);
    if (!(size.x > 0 && size.y > 0 && size.z > 0))
        throw InputError(fmt::format("implicit surface '{}': empty box", name));
    Grid grid;
    grid.origin = box.min;
    grid.cell = cell;
    grid.nx = static_cast<std::int64_t>(std::ceil(size.x / cell)) + 1;
    grid.ny = static_cast<std::int64_t>(std::ceil(size.y / cell)) + 1;
    grid.nz = static_cast<std::int64_t>(std::ceil(size.z / cell)) + 1;
    const std::int64_t nodes = grid.nx * grid.ny * grid.nz;
    if (nodes > (std::int64_t{1} << 31))
        throw InputError(
            fmt::format("implicit surface '{}': {} grid nodes at cell {} m; use a coarser cell",
                        name, nodes, cell));

    // Values at the nodes; the boundary counts as outside, zero counts as outside.
    std::vector<double> value(static_cast<std::size_t>(nodes));
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::int64_t k = 0; k < grid.nz; ++k)
        for (std::int64_t j = 0; j < grid.ny; ++j)
            for (std::int64_t i = 0; i < grid.nx; ++i) {
                const std::int64_t id = grid.index(i, j, k);
                double v = f(grid.node(id));
                finite = finite && std::isfinite(v);
                const bool boundary = i == 0 || j == 0 || k == 0 || i == grid.nx - 1 ||
                                      j == grid.ny - 1 || k == grid.nz - 1;
                if (boundary) v = std::max(v, 1e-12 * cell);
                value[static_cast<std::size_t>(id)] = v;
            }
    if (!finite)
        throw InputError(fmt::format("implicit surface '{}': the function is not finite", name));
    const auto inside = [&](std::int64_t id) { return value[static_cast<std::size_t>(id)] < 0; };

    TriangleMesh mesh;
    mesh.name = std::move(name);
    std::unordered_map<std::uint64_t, std::uint32_t> edge_vertex;
    const auto vertex_on = [&](std::int64_t a, std::int64_t b) -> std::uint32_t {
        if (a > b) std::swap(a, b);
        const std::uint64_t key =
            static_cast<std::uint64_t>(a) * static_cast<std::uint64_t>(nodes) +
            static_cast<std::uint64_t>(b);
        const auto [it, added] =
            edge_vertex.try_emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
        if (added) {
            const double fa = value[static_cast<std::size_t>(a)];
            const double fb = value[static_cast<std::size_t>(b)];
            const double t = std::clamp(fa / (fa - fb), 0.02, 0.98);
            const Vec3 pa = grid.node(a), pb = grid.node(b);
            mesh.vertices.push_back(pa + t * (pb - pa));
        }
        return it->second;
    };
    // Adds triangle (a, b, c) turned so that its normal points along `outward`.
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, const Vec3& outward) {
        const Vec3 n =
            cross(mesh.vertices[b] - mesh.vertices[a], mesh.vertices[c] - mesh.vertices[a]);
        if (dot(n, outward) < 0) std::swap(b, c);
        mesh.triangles.push_back({a, b, c});
    };

    for (std::int64_t k = 0; k + 1 < grid.nz; ++k)
        for (std::int64_t j = 0; j + 1 < grid.ny; ++j)
            for (std::int64_t i = 0; i + 1 < grid.nx; ++i) {
                std::array<std::int64_t, 8> corner;
                int count_inside = 0;
                for (int c = 0; c < 8; ++c) {
                    corner[static_cast<std::size_t>(c)] =
                        grid.index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
                    count_inside += inside(corner[static_cast<std::size_t>(c)]) ? 1 : 0;
                }
                if (count_inside == 0 || count_inside == 8) continue;
                for (const auto& tet : kKuhnTetrahedra) {
                    std::array<std::int64_t, 4> in{}, out{};
                    int n_in = 0, n_out = 0;
                    for (int c : tet) {
                        const std::int64_t id = corner[static_cast<std::size_t>(c)];
                        if (inside(id))
                            in[static_cast<std::size_t>(n_in++)] = id;
                        else
                            out[static_cast<std::size_t>(n_out++)] = id;
                    }
                    if (n_in == 0 || n_out == 0) continue;
                    Vec3 in_centre{0, 0, 0}, out_centre{0, 0, 0};
                    for (int a = 0; a < n_in; ++a)
                        in_centre += grid.node(in[static_cast<std::size_t>(a)]);
                    for (int a = 0; a < n_out; ++a)
                        out_centre += grid.node(out[static_cast<std::size_t>(a)]);
                    const Vec3 outward = out_centre / n_out - in_centre / n_in;
                    if (n_in == 1 || n_out == 1) {
                        const bool lone_in = n_in == 1;
                        const std::int64_t lone = lone_in ? in[0] : out[0];
                        const auto& others = lone_in ? out : in;
                        add(vertex_on(lone, others[0]), vertex_on(lone, others[1]),
                            vertex_on(lone, others[2]), outward);
                    } else {
                        // Two in, two out: the quad in0-out0, in0-out1, in1-out1, in1-out0.
                        const std::uint32_t a = vertex_on(in[0], out[0]);
                        const std::uint32_t b = vertex_on(in[0], out[1]);
                        const std::uint32_t c = vertex_on(in[1], out[1]);
                        const std::uint32_t d = vertex_on(in[1], out[0]);
                        add(a, b, c, outward);
                        add(a, c, d, outward);
                    }
                }
            }
    return mesh;
}

double enclosed_volume(const TriangleMesh& mesh) {
    double six_v = 0;
    for (const auto& t : mesh.triangles)
        six_v += dot(mesh.vertices[t[0]], cross(mesh.vertices[t[1]], mesh.vertices[t[2]]));
    return six_v / 6;
}

void scale_to_volume(TriangleMesh& mesh, double volume, const Vec3& center) {
    const double now = enclosed_volume(mesh);
    if (!(now > 0))
        throw InputError(
            fmt::format("mesh '{}' encloses no positive volume ({} m^3)", mesh.name, now));
    if (!(volume > 0))
        throw InputError(
            fmt::format("mesh '{}': target volume {} must be positive", mesh.name, volume));
    const double s = std::cbrt(volume / now);
    for (auto& v : mesh.vertices) v = center + s * (v - center);
}

}  // namespace bolus
