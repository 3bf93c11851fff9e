// The dental arch: a curve in the occlusal plane through the incisal edges, the canine cusp tips
// and the central fossae of the posterior teeth, and the teeth placed along it.
//
// Curve: the beta function of Braun, Hnat, Fender & Legan (1998, "The form of the human dental
// arch", Angle Orthod. 68(1):29-36), y = -D (1 - (1 - (x/A)^2)^0.8) for |x| <= A (x lateral, y
// anterior, origin at the incisal point), whose sides turn parallel at x = +-A, y = -D;
// behind that it goes straight back. A and D are fitted so that, with the teeth laid along the
// curve by their mesiodistal widths (each crown the chord between its two contact points on the
// curve, the first one from the midline), the canine's crown centre lies at half the canine width
// and the first molar's at half the molar width. The arch depth then follows from the widths.
//
// Each tooth's local frame: centre c = midpoint of its chord, t = unit chord from mesial to
// distal, n = unit horizontal outward (buccal/labial) normal, z up. Neighbouring crowns are
// separated by vertical planes through the contact points whose normals bisect the two chords.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "bolus/anatomy/mouth.hpp"
#include "bolus/core/vec3.hpp"

namespace bolus {

struct ArchSlot {
    int type = 0;                         // 0 central incisor .. 7 third molar
    Vec3 mesial_contact, distal_contact;  // on the curve, z = 0
    Vec3 centre;                          // chord midpoint, z = 0
    Vec3 tangent;                         // unit, mesial to distal
    Vec3 outward;                         // unit, buccal
    Vec3 mesial_plane_normal;             // unit, horizontal, pointing distal
    Vec3 distal_plane_normal;             // unit, horizontal, pointing distal
    double mesiodistal = 0, buccolingual = 0, height = 0;
};

// Position of a point relative to the curve (in plan view): the arc length s of its closest
// point (positive on the right, x > 0), and its signed distance v (positive outward, buccal).
struct ArchCoordinates {
    double s = 0, v = 0;
};

class DentalArch {
  public:
    // Throws InputError (naming `jaw`'s width parameters) when no power arch fits the widths.
    DentalArch(const std::array<CrownSize, kToothTypes>& crowns, int teeth_per_side,
               double canine_width, double molar_width, const std::string& jaw);

    // The right side's teeth, mesial first; the left side is their mirror image in x = 0.
    const std::vector<ArchSlot>& right_slots() const { return slots_; }
    // The slot of tooth type `type` on the given side.
    ArchSlot slot(int type, bool right) const;

    double beta_half_width() const { return half_width_; }  // A
    double beta_depth() const { return depth_; }            // D
    // Arc length from the midline to the distal contact of the last tooth.
    double end_arc() const { return end_arc_; }
    // Incisal point to the line through the first molars' crown centres.
    double molar_depth() const { return -slots_.at(5).centre.y; }

    // Closest-point coordinates of p (its z is ignored). The curve continues past the last tooth
    // along its end tangent, so points behind the arch get s > end_arc().
    ArchCoordinates project(const Vec3& p) const;
    // Per-tooth quantities interpolated along |s| between the crown centres (constant beyond).
    double half_buccolingual(double s) const;
    double crown_height(double s) const;

  private:
    double interpolate(double s, double ArchSlot::*field) const;

    double half_width_ = 0, depth_ = 0, end_arc_ = 0;
    std::vector<ArchSlot> slots_;
    std::vector<double> slot_arc_;  // arc length of each slot's centre projection
    // The right half as a fine polyline (x >= 0) with cumulative arc lengths.
    std::vector<Vec3> polyline_;
    std::vector<double> arc_;
};

}  // namespace bolus
