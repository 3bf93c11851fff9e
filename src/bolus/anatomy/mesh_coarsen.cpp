#include "bolus/anatomy/mesh_coarsen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <queue>
#include <vector>

namespace bolus {
namespace {

struct EdgeEntry {
    double length2;
    std::uint32_t a, b;
    bool operator>(const EdgeEntry& o) const { return length2 > o.length2; }
};

}  // namespace

TriangleMesh coarsen_mesh(const TriangleMesh& input, double target_edge, double max_turn_deg) {
    TriangleMesh mesh = input;
    auto& v = mesh.vertices;
    auto& tris = mesh.triangles;
    const std::size_t nv = v.size(), nt = tris.size();
    std::vector<std::vector<std::uint32_t>> incident(nv);
    for (std::uint32_t t = 0; t < nt; ++t)
        for (std::uint32_t c : tris[t]) incident[c].push_back(t);
    std::vector<char> tri_alive(nt, 1), vert_alive(nv, 1);
    std::priority_queue<EdgeEntry, std::vector<EdgeEntry>, std::greater<EdgeEntry>> heap;
    const double target2 = target_edge * target_edge;
    for (const auto& tri : tris)
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t a = tri[static_cast<std::size_t>(c)];
            const std::uint32_t b = tri[static_cast<std::size_t>((c + 1) % 3)];
            const double l2 = norm2(v[a] - v[b]);
            if (a < b && l2 < target2) heap.push({l2, a, b});
        }
    const double cos_max = std::cos(max_turn_deg * std::numbers::pi / 180);
    std::size_t live = nt;
    std::vector<std::uint32_t> shared, around_a, around_b;

    while (!heap.empty() && live > 8) {
        const EdgeEntry e = heap.top();
        heap.pop();
        const std::uint32_t a = e.a, b = e.b;
        if (!vert_alive[a] || !vert_alive[b] || norm2(v[a] - v[b]) != e.length2) continue;
        shared.clear();
        for (std::uint32_t t : incident[a])
            if (tri_alive[t] && std::find(tris[t].begin(), tris[t].end(), b) != tris[t].end())
                shared.push_back(t);
        if (shared.size() != 2) continue;
        // Link condition: a and b have exactly the two opposite vertices as common neighbours.
        const auto neighbours = [&](std::uint32_t x, std::vector<std::uint32_t>& out) {
            out.clear();
            for (std::uint32_t t : incident[x])
                if (tri_alive[t])
                    for (std::uint32_t c : tris[t])
                        if (c != x) out.push_back(c);
            std::sort(out.begin(), out.end());
            out.erase(std::unique(out.begin(), out.end()), out.end());
        };
        neighbours(a, around_a);
        neighbours(b, around_b);
        std::size_t common = 0;
        for (std::uint32_t x : around_a)
            if (std::binary_search(around_b.begin(), around_b.end(), x)) ++common;
        if (common != 2) continue;
        // No surviving triangle may turn too far or collapse.
        const Vec3 mid = 0.5 * (v[a] + v[b]);
        bool ok = true;
        for (std::uint32_t x : {a, b}) {
            for (std::uint32_t t : incident[x]) {
                if (!tri_alive[t] || t == shared[0] || t == shared[1]) continue;
                std::array<Vec3, 3> p{v[tris[t][0]], v[tris[t][1]], v[tris[t][2]]};
                const Vec3 before = cross(p[1] - p[0], p[2] - p[0]);
                for (int c = 0; c < 3; ++c)
                    if (tris[t][static_cast<std::size_t>(c)] == a ||
                        tris[t][static_cast<std::size_t>(c)] == b)
                        p[static_cast<std::size_t>(c)] = mid;
                const Vec3 after = cross(p[1] - p[0], p[2] - p[0]);
                const double nb = norm(before), na = norm(after);
                if (na < 0.05 * nb || dot(before, after) < cos_max * nb * na) {
                    ok = false;
                    break;
                }
            }
            if (!ok) break;
        }
        if (!ok) continue;
        // Collapse b into a.
        v[a] = mid;
        vert_alive[b] = 0;
        for (std::uint32_t t : shared) tri_alive[t] = 0;
        live -= 2;
        for (std::uint32_t t : incident[b]) {
            if (!tri_alive[t]) continue;
            for (auto& c : tris[t])
                if (c == b) c = a;
            incident[a].push_back(t);
        }
        incident[b].clear();
        std::erase_if(incident[a], [&](std::uint32_t t) { return !tri_alive[t]; });
        std::sort(incident[a].begin(), incident[a].end());
        incident[a].erase(std::unique(incident[a].begin(), incident[a].end()), incident[a].end());
        for (std::uint32_t t : incident[a])
            for (std::uint32_t c : tris[t])
                if (c != a) {
                    const double l2 = norm2(v[a] - v[c]);
                    if (l2 < target2) heap.push({l2, std::min(a, c), std::max(a, c)});
                }
    }

    // Compact.
    TriangleMesh out;
    out.name = mesh.name;
    std::vector<std::uint32_t> remap(nv, UINT32_MAX);
    for (std::size_t t = 0; t < nt; ++t) {
        if (!tri_alive[t]) continue;
        std::array<std::uint32_t, 3> tri{};
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t old = tris[t][static_cast<std::size_t>(c)];
            if (remap[old] == UINT32_MAX) {
                remap[old] = static_cast<std::uint32_t>(out.vertices.size());
                out.vertices.push_back(v[old]);
            }
            tri[static_cast<std::size_t>(c)] = remap[old];
        }
        out.triangles.push_back(tri);
    }
    return out;
}

}  // namespace bolus
