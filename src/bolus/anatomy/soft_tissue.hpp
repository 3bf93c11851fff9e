// The soft tissues and bone of the procedural mouth as closed signed-distance solids, placed in
// the arch coordinates (s along the arch, v outward from it; dental_arch.hpp).
//
//   gum      a horseshoe following the arch: in each cross-section a rounded rectangle
//            gum_thickness beyond the crowns' buccal and lingual faces, from gum_cover above
//            the cervical line (covering the necks and the root stumps) gum_height into the
//            jaw, closed behind the last molar (the retromolar pad / maxillary tuberosity);
//            between neighbouring crowns an interdental papilla fills the gingival embrasure
//            (the wedge between two crowns below their contact area) up to papilla_gap below
//            the contact area, so saliva cannot run out between the teeth.
//   palate   the hard palate: everything lingual of the upper gum (part_gap away from it) up to
//            palate_height + 3 mm, hollowed below by a vault that rises from the gum margin to
//            palate_height over 12 mm (a smoothstep across the arch), ending at the distal
//            contact of the last molar.
//   floor    the floor of the mouth: a slab floor_thickness thick lingual of the lower gum and
//            reaching 1 mm under it (no seam for a fluid to fall through), its top floor_depth
//            below the lower occlusal plane, reaching 10 mm behind the arch.
//   tongue   four ellipsoid lobes on the midline skeleton (the joints), smooth-unioned, cut
//            tongue_clearance inside the lower gum and above the floor and tongue_depth below
//            the lower occlusal plane: the tongue at rest in the floor of the mouth.
//   cheeks   closed boxes (12 triangles) cheek_thickness thick whose inner faces are the vertical
//            planes x = +-(the most buccal tooth or gum point + cheek_spacing), so the mandible's
//            rotation about the (x) hinge axis never brings the jaw nearer to them.
// Typical sizes (palatal vault about 18-20 mm above the occlusal plane in adult men, attached
// gingiva 1-2 mm thick, vestibule a few mm) are classic textbook values; verify before citing.
#pragma once

#include <array>
#include <vector>

#include "bolus/anatomy/dental_arch.hpp"
#include "bolus/anatomy/mouth.hpp"

namespace bolus {

// rise[i]: how far the crown of right_slots()[i] (and its mirror) was raised towards the
// occlusal plane after it was built (raise_lower_teeth); empty: none.
TriangleMesh make_gum(const DentalArch& arch, bool upper, const MouthParameters& params,
                      const std::vector<double>& rise = {});
TriangleMesh make_palate(const DentalArch& upper_arch, const MouthParameters& params);
TriangleMesh make_floor(const DentalArch& lower_arch, const MouthParameters& params);

struct TongueModel {
    TriangleMesh mesh;
    std::array<Vec3, 4> joints;  // back to tip
};
TongueModel make_tongue(const DentalArch& lower_arch, const MouthParameters& params);

// One cheek wall: inner face at x = inner_x (its sign picks the side), spanning [y0, y1] and
// [z0, z1].
TriangleMesh make_cheek(double inner_x, double y0, double y1, double z0, double z1,
                        const MouthParameters& params, const std::string& name);

}  // namespace bolus
