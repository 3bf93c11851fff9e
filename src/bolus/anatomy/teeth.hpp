// Tooth crowns as closed signed-distance solids, meshed by marching tetrahedra over each tooth's
// own small box.
//
// Shapes after the descriptions and crown measurements of Nelson & Ash, "Wheeler's Dental
// Anatomy, Physiology and Occlusion" (9th ed., Saunders 2010), simplified to a few primitives in
// the tooth's frame (u mesial to distal, v lingual to buccal, w from the occlusal plane towards
// the root):
//   incisors   a wedge between a labial and a lingual plane, tapering from the full labiolingual
//              diameter at 0.55 of the crown height to a 1 mm wide flat incisal edge on w = 0;
//   canine     the same wedge (2 mm at the tip) cut by mesial and distal cusp ridges rising 25
//              degrees from the cusp tip, a pointed cusp;
//   premolars  a buccal and a (shorter) lingual cusp, ellipsoid lobes, smooth-unioned on a
//              rounded body whose occlusal face lies 1.8 mm below the cusp tips;
//   molars     four ellipsoid cusps (mesio-/disto-buccal, mesio-/disto-lingual) on a rounded
//              body, the central fissure between them about 1.3 mm deep.
// Every crown narrows towards its neck, continues root_stump past the cervical line (into the
// gum), is cut flat at the occlusal plane w = 0 (so no crown crosses it) and is cut by the
// planes through its contact points (so neighbours stay interproximal_gap apart).
#pragma once

#include "bolus/anatomy/dental_arch.hpp"
#include "bolus/anatomy/mouth.hpp"
#include "bolus/geometry/box.hpp"

namespace bolus {

// The crown solid of one tooth in world coordinates: f < 0 inside.
class CrownSolid {
  public:
    CrownSolid(const ArchSlot& slot, bool upper, const MouthParameters& params);
    double operator()(const Vec3& p) const;
    // World point of the tooth-frame coordinates (u, v, w).
    Vec3 world(double u, double v, double w) const;
    // A box holding the whole solid.
    Box bounds() const;

  private:
    double crown(double u, double v, double w) const;

    ArchSlot slot_;
    bool upper_;
    double occlusal_gap_, root_stump_, half_gap_;
};

// FDI name ("11".."48") of tooth type `type` (0..7) in the given quadrant.
std::string fdi_name(int type, bool upper, bool right);

Tooth make_tooth(const ArchSlot& slot, bool upper, bool right, const MouthParameters& params);

}  // namespace bolus
