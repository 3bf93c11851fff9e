#include "bolus/anatomy/teeth.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bolus/anatomy/mesh_coarsen.hpp"
#include "bolus/geometry/implicit_shapes.hpp"
#include "bolus/geometry/implicit_surface.hpp"

namespace bolus {
namespace {

constexpr double mm = 1e-3;

// Smooth maximum (rounded intersection) of blend width k: never larger than the solids' overlap.
double smooth_max(double a, double b, double k) {
    return -sdf::smooth_union(-a, -b, k);
}

// Signed distance to the plane through (v0, 0) and (v1, h) in the (v, w) plane, positive on the
// side of larger v: the labial face of a wedge (v0 half the edge, v1 half the full diameter).
double wedge_face(double v, double w, double v0, double v1, double h) {
    const double slope = (v1 - v0) / h;
    return (v - v0 - slope * w) / std::sqrt(1 + slope * slope);
}

// The wedge of the incisors and canine: full labiolingual diameter above 0.55 h, `edge_half`
// half thickness at w = 0.
double wedge(double u, double v, double w, const ArchSlot& s, double edge_half) {
    const double h = s.height, taper_height = 0.55 * h;
    const double half_md = 0.5 * s.mesiodistal - 0.2 * std::max(0.0, w - 0.55 * h);
    const double half_ll = 0.5 * s.buccolingual - 0.15 * std::max(0.0, w - 0.7 * h);
    const double faces = std::max(wedge_face(v, w, edge_half, 0.5 * s.buccolingual, taper_height),
                                  wedge_face(-v, w, edge_half, 0.5 * s.buccolingual, taper_height));
    double f = smooth_max(std::abs(u) - half_md, faces, 0.6 * mm);
    return smooth_max(f, std::abs(v) - half_ll, 0.6 * mm);
}

// Rounded body of the posterior teeth from w = top down to the root, narrowing at the neck.
double body(double u, double v, double w, const ArchSlot& s, double top) {
    const double h = s.height;
    const double half_md = 0.5 * s.mesiodistal - 0.15 * std::max(0.0, w - 0.6 * h);
    const double half_bl = 0.5 * s.buccolingual - 0.2 * std::max(0.0, w - 0.6 * h);
    double f = smooth_max(std::abs(u) - half_md, std::abs(v) - half_bl, 1.2 * mm);
    return smooth_max(f, top - w, 1.0 * mm);
}

// Ellipsoid cusp lobe whose lowest point is at (u0, v0, tip).
double cusp(double u, double v, double w, double u0, double v0, double tip, const Vec3& radii) {
    return sdf::ellipsoid(Vec3{u, v, w}, Vec3{u0, v0, tip + radii.z}, radii);
}

}  // namespace

CrownSolid::CrownSolid(const ArchSlot& slot, bool upper, const MouthParameters& params)
    : slot_(slot),
      upper_(upper),
      occlusal_gap_(params.occlusal_gap),
      root_stump_(params.root_stump),
      half_gap_(0.5 * params.interproximal_gap) {}

Vec3 CrownSolid::world(double u, double v, double w) const {
    const Vec3 horizontal = slot_.centre + u * slot_.tangent + v * slot_.outward;
    return {horizontal.x, horizontal.y, upper_ ? w : -(occlusal_gap_ + w)};
}

Box CrownSolid::bounds() const {
    const double hu = 0.5 * slot_.mesiodistal + 1.5 * mm, hv = 0.5 * slot_.buccolingual + 1 * mm;
    const double w0 = -0.3 * mm, w1 = slot_.height + root_stump_ + 0.3 * mm;
    Box box{world(-hu, -hv, w0), world(-hu, -hv, w0)};
    for (double u : {-hu, hu})
        for (double v : {-hv, hv})
            for (double w : {w0, w1}) {
                const Vec3 p = world(u, v, w);
                box.min = cwise_min(box.min, p);
                box.max = cwise_max(box.max, p);
            }
    return box;
}

double CrownSolid::crown(double u, double v, double w) const {
    const ArchSlot& s = slot_;
    const double W = s.mesiodistal, D = s.buccolingual;
    switch (s.type) {
        case 0:
        case 1:
            return wedge(u, v, w, s, 0.5 * mm);
        case 2: {
            const double slope = std::tan(25.0 * 3.14159265358979 / 180);
            const double ridges = (slope * std::abs(u) - w) / std::sqrt(1 + slope * slope);
            return smooth_max(wedge(u, v, w, s, 1.0 * mm), ridges, 0.5 * mm);
        }
        case 3:
        case 4: {
            const double rz = 2.4 * mm;
            const double lingual_tip = upper_ ? 0.5 * mm : 1.2 * mm;  // lower lingual cusp small
            const double buccal = cusp(u, v, w, 0, 0.25 * D, 0, {0.45 * W, 0.3 * D, rz});
            const double lingual =
                cusp(u, v, w, 0, -0.25 * D, lingual_tip, {0.4 * W, 0.28 * D, rz});
            const double cusps = sdf::smooth_union(buccal, lingual, 0.5 * mm);
            return sdf::smooth_union(body(u, v, w, s, 1.8 * mm), cusps, 1.0 * mm);
        }
        default: {
            // Molars: mesial is -u. Upper: the mesiolingual cusp is the largest; lower: the
            // buccal ones are the working cusps.
            const Vec3 r{0.3 * W, 0.28 * D, 2.4 * mm};
            const double mb = cusp(u, v, w, -0.25 * W, 0.25 * D, 0, r);
            const double db = cusp(u, v, w, 0.25 * W, 0.25 * D, 0.3 * mm, r);
            const double ml = cusp(u, v, w, -0.25 * W, -0.25 * D, upper_ ? 0 : 0.2 * mm, r);
            const double dl = cusp(u, v, w, 0.25 * W, -0.25 * D, 0.6 * mm, r);
            const double k = 0.5 * mm;
            const double cusps =
                sdf::smooth_union(sdf::smooth_union(mb, db, k), sdf::smooth_union(ml, dl, k), k);
            return sdf::smooth_union(body(u, v, w, s, 2.2 * mm), cusps, 1.0 * mm);
        }
    }
}

double CrownSolid::operator()(const Vec3& p) const {
    const Vec3 d{p.x - slot_.centre.x, p.y - slot_.centre.y, 0};
    const double u = dot(d, slot_.tangent), v = dot(d, slot_.outward);
    const double w = upper_ ? p.z : -(p.z + occlusal_gap_);
    double f = crown(u, v, w);
    // Flat at the occlusal plane and at the end of the root stump.
    f = std::max({f, -w, w - (slot_.height + root_stump_)});
    // Interproximal planes through the contact points.
    const Vec3 pm{p.x - slot_.mesial_contact.x, p.y - slot_.mesial_contact.y, 0};
    const Vec3 pd{p.x - slot_.distal_contact.x, p.y - slot_.distal_contact.y, 0};
    f = std::max(f, half_gap_ - dot(pm, slot_.mesial_plane_normal));
    f = std::max(f, half_gap_ + dot(pd, slot_.distal_plane_normal));
    return f;
}

std::string fdi_name(int type, bool upper, bool right) {
    const int quadrant = upper ? (right ? 1 : 2) : (right ? 4 : 3);
    return fmt::format("{}{}", quadrant, type + 1);
}

Tooth make_tooth(const ArchSlot& slot, bool upper, bool right, const MouthParameters& params) {
    const CrownSolid solid(slot, upper, params);
    Tooth tooth;
    tooth.name = fdi_name(slot.type, upper, right);
    tooth.upper = upper;
    tooth.mesh = mesh_implicit([&](const Vec3& p) { return solid(p); }, solid.bounds(),
                               params.mesh_cell, "tooth_" + tooth.name);
    if (params.coarsen > 0)
        tooth.mesh = coarsen_mesh(tooth.mesh, params.coarsen * params.mesh_cell);
    const double W = slot.mesiodistal, D = slot.buccolingual;
    tooth.occlusal_centre = solid.world(0, 0, 0);
    if (slot.type <= 2)
        tooth.incisal_or_cusp_tip = solid.world(0, 0, 0);
    else if (slot.type <= 4)
        tooth.incisal_or_cusp_tip = solid.world(0, 0.25 * D, 0);
    else
        tooth.incisal_or_cusp_tip = solid.world(-0.25 * W, 0.25 * D, 0);
    tooth.mesiodistal_axis = slot.tangent;
    return tooth;
}

}  // namespace bolus
