#include "bolus/anatomy/soft_tissue.hpp"

#include <algorithm>
#include <cmath>

#include "bolus/anatomy/mesh_coarsen.hpp"
#include "bolus/geometry/implicit_shapes.hpp"
#include "bolus/geometry/implicit_surface.hpp"
#include "bolus/geometry/shapes.hpp"

namespace bolus {
namespace {

constexpr double mm = 1e-3;

// Marching tetrahedra at the soft-tissue cell, then coarsened.
TriangleMesh mesh_soft(const ImplicitFunction& f, const Box& box, const MouthParameters& p,
                       const std::string& name) {
    TriangleMesh mesh = mesh_implicit(f, box, p.soft_mesh_cell, name);
    return p.coarsen > 0 ? coarsen_mesh(mesh, p.coarsen * p.soft_mesh_cell) : mesh;
}

double smooth_max(double a, double b, double k) {
    return -sdf::smooth_union(-a, -b, k);
}

// Rounded rectangle of half sizes (hx, hy) and corner radius r, centred at the origin.
double rounded_rect(double x, double y, double hx, double hy, double r) {
    const double qx = std::abs(x) - hx + r, qy = std::abs(y) - hy + r;
    const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0);
    return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0) - r;
}

double smoothstep(double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

// z of the crown-frame height w (from the occlusal plane towards the root).
double z_of(double w, bool upper, const MouthParameters& p) {
    return upper ? w : -(p.occlusal_gap + w);
}

// Lingual boundary of the gum, v < 0.
double gum_lingual(const DentalArch& arch, double s, const MouthParameters& p) {
    return -(arch.half_buccolingual(s) + p.gum_thickness);
}

// Plan-view box around the arch, grown by `margin`.
Box arch_box(const DentalArch& arch, double margin) {
    Box box{Vec3{0, 0, 0}, Vec3{0, 0, 0}};
    for (const ArchSlot& s : arch.right_slots())
        for (const Vec3& q : {s.mesial_contact, s.distal_contact, s.centre}) {
            const double r = 0.5 * s.buccolingual + margin;
            box.min = cwise_min(box.min, Vec3{-q.x - r, q.y - r, 0});
            box.max = cwise_max(box.max, Vec3{q.x + r, q.y + r, 0});
        }
    return box;
}

double max_crown_height(const DentalArch& arch) {
    double h = 0;
    for (const ArchSlot& s : arch.right_slots()) h = std::max(h, s.height);
    return h;
}
double min_crown_height(const DentalArch& arch) {
    double h = 1;
    for (const ArchSlot& s : arch.right_slots()) h = std::min(h, s.height);
    return h;
}

// Where a crown's contact area ends towards the root (teeth.cpp: the incisors' and canines'
// wedge narrows below 0.55 of the crown height, the posterior body below 0.6), and how fast
// its mesiodistal half width then shrinks per unit of depth.
double contact_area_end(const ArchSlot& s) {
    return (s.type <= 2 ? 0.55 : 0.6) * s.height;
}
double neck_taper(const ArchSlot& s) {
    return s.type <= 2 ? 0.2 : 0.15;
}

// One interdental papilla: at arc length s (|s| on both sides; 0 between the central
// incisors), its tip at depth `tip` (w, from the occlusal plane towards the root), widening
// with depth a little faster than the embrasure it fills so that it seals against both crowns.
struct Papilla {
    double s = 0, tip = 0, half_tip = 0, slope = 0, cos_slope = 1;
    double half_width(double w) const { return half_tip + slope * std::max(w - tip, 0.0); }
};

std::vector<Papilla> interdental_papillae(const DentalArch& arch, const MouthParameters& p,
                                          const std::vector<double>& rise) {
    const auto& slots = arch.right_slots();
    const auto lifted = [&](std::size_t i) { return i < rise.size() ? rise[i] : 0.0; };
    const auto make = [&](double s, std::size_t i, std::size_t j) {
        const double tip = std::min(contact_area_end(slots[i]) - lifted(i),
                                    contact_area_end(slots[j]) - lifted(j)) +
                           p.papilla_gap;
        const double slope = 1.5 * std::max(neck_taper(slots[i]), neck_taper(slots[j]));
        return Papilla{s, tip, 0.5 * p.interproximal_gap + 0.3 * mm, slope,
                       1 / std::sqrt(1 + slope * slope)};
    };
    std::vector<Papilla> out{make(0, 0, 0)};  // between the two central incisors
    for (std::size_t i = 0; i + 1 < slots.size(); ++i)
        out.push_back(make(arch.project(slots[i].distal_contact).s, i, i + 1));
    return out;
}

}  // namespace

TriangleMesh make_gum(const DentalArch& arch, bool upper, const MouthParameters& p,
                      const std::vector<double>& rise) {
    const double end = arch.end_arc() + p.gum_thickness + 1 * mm;
    const std::vector<Papilla> papillae = interdental_papillae(arch, p, rise);
    const auto f = [&arch, &p, &papillae, upper, end](const Vec3& x) {
        const ArchCoordinates a = arch.project(x);
        const double w = upper ? x.z : -(x.z + p.occlusal_gap);
        const double margin = arch.crown_height(a.s) - p.gum_cover;
        const double half_v = arch.half_buccolingual(a.s) + p.gum_thickness;
        const double half_w = 0.5 * p.gum_height;
        double section = rounded_rect(a.v, w - (margin + half_w), half_v, half_w, 1.5 * mm);
        // The papillae: wedges in (s, w), apex towards the occlusal plane.
        double plug = 1e300;
        for (const Papilla& q : papillae) {
            const double side = (std::abs(std::abs(a.s) - q.s) - q.half_width(w)) * q.cos_slope;
            plug = std::min(plug, std::max(side, q.tip - w));
        }
        // Buccolingually just past the crowns (the embrasure's depth), not the gum's full
        // thickness: a fin standing out of the gum would catch the food.
        const double half_crown = arch.half_buccolingual(a.s) + 0.3 * mm;
        plug = std::max({plug, std::abs(a.v) - half_crown, w - (margin + half_w)});
        section = sdf::smooth_union(section, plug, 0.3 * mm);
        return smooth_max(section, std::abs(a.s) - end, 1.5 * mm);
    };
    Box box = arch_box(arch, p.gum_thickness + 4 * mm);
    double w0 = min_crown_height(arch) - p.gum_cover - 0.5 * mm;
    for (const Papilla& q : papillae) w0 = std::min(w0, q.tip - 0.5 * mm);
    const double w1 = max_crown_height(arch) - p.gum_cover + p.gum_height + 0.5 * mm;
    box.min.z = std::min(z_of(w0, upper, p), z_of(w1, upper, p));
    box.max.z = std::max(z_of(w0, upper, p), z_of(w1, upper, p));
    return mesh_soft(f, box, p, upper ? "upper_gum" : "lower_gum");
}

TriangleMesh make_palate(const DentalArch& arch, const MouthParameters& p) {
    const double y_end = arch.right_slots().back().distal_contact.y;
    const double z_top = p.palate_height + 3 * mm, run = 12 * mm;
    const auto f = [&arch, &p, y_end, z_top, run](const Vec3& x) {
        const ArchCoordinates a = arch.project(x);
        const double boundary = gum_lingual(arch, a.s, p) - p.part_gap;
        const double depth = boundary - a.v;  // inward from the gum
        const double z0 = arch.crown_height(a.s) - p.gum_cover;
        const double vault = z0 + (p.palate_height - z0) * smoothstep(depth / run);
        return std::max({a.v - boundary, vault - x.z, x.z - z_top, y_end - x.y});
    };
    Box box = arch_box(arch, 0);
    box.min.y = y_end - 0.5 * mm;
    box.min.z = min_crown_height(arch) - p.gum_cover - 0.5 * mm;
    box.max.z = z_top + 0.5 * mm;
    return mesh_soft(f, box, p, "palate");
}

TriangleMesh make_floor(const DentalArch& arch, const MouthParameters& p) {
    const double y_end = arch.right_slots().back().distal_contact.y - 10 * mm;
    const double z_top = -(p.occlusal_gap + p.floor_depth), z_bottom = z_top - p.floor_thickness;
    const auto f = [&arch, &p, y_end, z_top, z_bottom](const Vec3& x) {
        const ArchCoordinates a = arch.project(x);
        // 1 mm under the lingual face of the gum, not part_gap short of it: a seam narrower
        // than two penalty ranges holds a particle between its walls, which then falls through
        // it and out of the mouth (saliva at resolution factor 2 did, along the molars).
        const double boundary = gum_lingual(arch, a.s, p) + 1 * mm;
        const double slab =
            rounded_rect(0, x.z - 0.5 * (z_top + z_bottom), 1, 0.5 * (z_top - z_bottom), 0);
        return std::max({a.v - boundary, slab, y_end - x.y});
    };
    Box box = arch_box(arch, 0);
    box.min.y = y_end - 0.5 * mm;
    box.min.z = z_bottom - 0.5 * mm;
    box.max.z = z_top + 0.5 * mm;
    return mesh_soft(f, box, p, "floor");
}

TongueModel make_tongue(const DentalArch& arch, const MouthParameters& p) {
    const double front = gum_lingual(arch, 0, p) - p.tongue_clearance;  // y of the limit ahead
    const double y_tip = front + 1.5 * mm, y_back = y_tip - p.tongue_length;
    const double z_top = -(p.occlusal_gap + p.tongue_depth);
    const double z_bottom = -(p.occlusal_gap + p.floor_depth) + p.tongue_clearance;
    const double z_mid = 0.5 * (z_top + z_bottom), half_z = 0.5 * (z_top - z_bottom);
    TongueModel tongue;
    // Joints from 6 mm inside the back to 6 mm inside the tip, evenly spaced.
    for (int i = 0; i < 4; ++i) {
        const double t = i / 3.0;
        tongue.joints[static_cast<std::size_t>(i)] =
            Vec3{0, (y_back + 6 * mm) + t * (p.tongue_length - 12 * mm), z_mid};
    }
    // Lobe semi-axes (x, y, z), back to tip: broad behind, narrowing to the tip.
    const std::array<Vec3, 4> lobes{Vec3{18 * mm, 9 * mm, half_z}, Vec3{18 * mm, 9 * mm, half_z},
                                    Vec3{15 * mm, 9 * mm, 0.95 * half_z},
                                    Vec3{10 * mm, 6 * mm, 0.8 * half_z}};
    const auto joints = tongue.joints;
    const auto f = [&arch, &p, joints, lobes, z_top, z_bottom](const Vec3& x) {
        double blob = sdf::ellipsoid(x, joints[0], lobes[0]);
        for (std::size_t i = 1; i < 4; ++i)
            blob = sdf::smooth_union(blob, sdf::ellipsoid(x, joints[i], lobes[i]), 4 * mm);
        const ArchCoordinates a = arch.project(x);
        const double lateral = a.v - (gum_lingual(arch, a.s, p) - p.tongue_clearance);
        double f = smooth_max(blob, lateral, 2 * mm);
        f = smooth_max(f, z_bottom - x.z, 1.5 * mm);
        return std::max(f, x.z - z_top);
    };
    const Box box{Vec3{-20 * mm, y_back - 1 * mm, z_bottom - 0.5 * mm},
                  Vec3{20 * mm, y_tip + 1 * mm, z_top + 0.5 * mm}};
    tongue.mesh = mesh_soft(f, box, p, "tongue");
    return tongue;
}

TriangleMesh make_cheek(double inner_x, double y0, double y1, double z0, double z1,
                        const MouthParameters& p, const std::string& name) {
    const double side = inner_x >= 0 ? 1 : -1;
    const double x0 = inner_x, x1 = inner_x + side * p.cheek_thickness;
    TriangleMesh mesh =
        make_box_mesh(Vec3{std::min(x0, x1), y0, z0}, Vec3{std::max(x0, x1), y1, z1});
    mesh.name = name;
    return mesh;
}

}  // namespace bolus
