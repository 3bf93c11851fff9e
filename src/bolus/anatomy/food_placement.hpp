// Placing a food between the teeth at the start of a bite or chew (the paper's set-ups: a jelly
// bean between the central incisors, a jelly baby or candy on the first molars, the baby shifted
// 10 mm forward or back).
//
// place_food opens the jaw by opening_deg (jaw_pose), centres the food's bounding box over the
// site in plan view, moves it by the horizontal part of `offset` (x, y), lowers it along -z until
// it is `clearance` above the opened lower dentition, measured with min_distance against every
// lower tooth (so a food moved along the arch rests on whichever teeth are under it, and never
// inside a neighbour), then adds the vertical part of `offset` (z). The drop is a distance-bounded
// descent (each step lowers the food by the current distance less the clearance, which can never
// make it penetrate; it converges like sphere tracing).
//   right_central_incisors: x midway between the crown centres of 11 and the opened 41, y that
//     of the opened 41's incisal edge, resting on 41 (below 11's incisal edge).
//   right_first_molars: centred on the opened 46's occlusal centre, resting on 46 under 16.
#pragma once

#include <string>
#include <string_view>

#include "bolus/anatomy/mouth.hpp"

namespace bolus {

enum class FoodSite { right_central_incisors, right_first_molars };

std::string food_site_name(FoodSite site);
// InputError listing the valid names; hyphens may stand for the underscores.
FoodSite parse_food_site(std::string_view name);

// The FDI names of the site's upper and lower tooth ("11"/"41", "16"/"46").
std::string upper_site_tooth(FoodSite site);
std::string lower_site_tooth(FoodSite site);

// The translation to add to `food` (a closed mesh in its own frame). Throws InputError when the
// food would not come to rest on the lower teeth (it falls past them).
Vec3 place_food(const TriangleMesh& food, const Mouth& mouth, FoodSite site, double opening_deg,
                Vec3 offset, double clearance);

}  // namespace bolus
