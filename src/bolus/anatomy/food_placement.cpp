#include "bolus/anatomy/food_placement.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "bolus/anatomy/mesh_distance.hpp"
#include "bolus/core/error.hpp"

namespace bolus {
namespace {
constexpr double mm = 1e-3;
}  // namespace

std::string food_site_name(FoodSite site) {
    return site == FoodSite::right_central_incisors ? "right_central_incisors"
                                                    : "right_first_molars";
}

FoodSite parse_food_site(std::string_view name) {
    std::string key(name);  // scene files may spell it with hyphens
    std::replace(key.begin(), key.end(), '-', '_');
    for (FoodSite s : {FoodSite::right_central_incisors, FoodSite::right_first_molars})
        if (food_site_name(s) == key) return s;
    throw InputError(fmt::format(
        "unknown food site '{}'; the sites are: right_central_incisors, right_first_molars", name));
}

std::string upper_site_tooth(FoodSite site) {
    return site == FoodSite::right_central_incisors ? "11" : "16";
}
std::string lower_site_tooth(FoodSite site) {
    return site == FoodSite::right_central_incisors ? "41" : "46";
}

Vec3 place_food(const TriangleMesh& food, const Mouth& mouth, FoodSite site, double opening_deg,
                Vec3 offset, double clearance) {
    if (food.triangles.empty()) throw InputError("place_food: the food mesh has no triangles");
    if (!(clearance >= 0)) throw InputError("place_food: clearance must be >= 0");
    const Pose pose = jaw_pose(mouth, opening_deg);
    const Tooth& upper = mouth.tooth(upper_site_tooth(site));
    const Tooth& lower = mouth.tooth(lower_site_tooth(site));
    const TriangleMesh lower_teeth = posed(merged(mouth, Part::lower_teeth), pose);
    const Vec3 lower_centre = pose.apply(lower.occlusal_centre);
    Vec3 target = lower_centre;
    if (site == FoodSite::right_central_incisors)
        target.x = 0.5 * (upper.occlusal_centre.x + lower_centre.x);
    target.x += offset.x;
    target.y += offset.y;

    const Box fb = bounding_box(food);
    const Vec3 fc = box_center(fb);
    // Start clear above every lower tooth under the food's footprint.
    double top = pose.apply(lower.occlusal_centre).z;
    const Vec3 half = 0.5 * box_size(fb);
    for (const Vec3& q : lower_teeth.vertices)
        if (std::abs(q.x - target.x) <= half.x + clearance &&
            std::abs(q.y - target.y) <= half.y + clearance)
            top = std::max(top, q.z);
    Vec3 t{target.x - fc.x, target.y - fc.y, top + clearance + 1 * mm - fb.min.z};
    const double start_z = t.z;

    const TriangleTree food_tree(food), teeth_tree(lower_teeth);
    for (int iteration = 0; iteration < 500; ++iteration) {
        const double d =
            shifted_distance(food_tree, t, teeth_tree, std::numeric_limits<double>::max());
        const double step = d - clearance;
        if (std::abs(step) < 1e-8) break;
        t.z -= step;
        if (start_z - t.z > 40 * mm)
            throw InputError(fmt::format(
                "place_food: the food does not come to rest on tooth {} at site {} (opening {} "
                "deg)",
                lower.name, food_site_name(site), opening_deg));
    }
    return t + Vec3{0, 0, offset.z};
}

}  // namespace bolus
