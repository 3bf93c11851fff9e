// The procedural mouth: closed outward parts, FDI teeth, arch widths, occlusion (incisors with
// overjet and overbite, molars cusp to cusp without interpenetration), a rest pose where nothing
// touches but the teeth and their gums, food placement, parameter validation. Coarse cells keep it
// quick.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "bolus/anatomy/food_placement.hpp"
#include "bolus/anatomy/mesh_distance.hpp"
#include "bolus/anatomy/mouth.hpp"
#include "bolus/core/error.hpp"
#include "bolus/geometry/implicit_shapes.hpp"
#include "bolus/geometry/implicit_surface.hpp"
#include "bolus/geometry/inside_test.hpp"
#include "bolus/geometry/mesh_edges.hpp"

using namespace bolus;

namespace {

constexpr double mm = 1e-3;

MouthParameters coarse_parameters() {
    MouthParameters p;
    p.mesh_cell = 0.7 * mm;
    p.soft_mesh_cell = 1.2 * mm;
    return p;
}

const Mouth& coarse_mouth() {
    static const Mouth mouth = build_mouth(coarse_parameters());
    return mouth;
}

void expect_closed_outward(const TriangleMesh& mesh) {
    ASSERT_FALSE(mesh.triangles.empty()) << mesh.name;
    for (const MeshEdge& e : mesh_edges(mesh)) {
        ASSERT_FALSE(is_open(e)) << mesh.name;
        ASSERT_FALSE(is_non_manifold(e)) << mesh.name;
        ASSERT_FALSE(is_inconsistently_oriented(e)) << mesh.name;
    }
    EXPECT_GT(enclosed_volume(mesh), 0) << mesh.name;
}

struct Body {
    std::string name;
    TriangleMesh mesh;
    bool upper_jaw_gum = false, lower_jaw_gum = false;
    int tooth_jaw = 0;  // 1 upper tooth, -1 lower tooth, 0 not a tooth
};

// Every closed body with the lower ones opened by `opening_deg`.
std::vector<Body> bodies(const Mouth& m, double opening_deg) {
    const Pose jaw = jaw_pose(m, opening_deg);
    std::vector<Body> out;
    for (const Tooth& t : m.teeth)
        out.push_back(
            {t.name, t.upper ? t.mesh : posed(t.mesh, jaw), false, false, t.upper ? 1 : -1});
    out.push_back({"upper_gum", m.upper_gum, true, false, 0});
    out.push_back({"lower_gum", posed(m.lower_gum, jaw), false, true, 0});
    out.push_back({"palate", m.palate});
    out.push_back({"cheek_right", m.cheek_right});
    out.push_back({"cheek_left", m.cheek_left});
    out.push_back({"floor", posed(m.floor, jaw)});
    out.push_back({"tongue", posed(m.tongue, jaw)});
    return out;
}

// Teeth sit in their gums, and the floor of the mouth reaches under the lower gum (no seam).
bool floor_and_lower_gum(const Body& a, const Body& b) {
    return (a.name == "floor" && b.name == "lower_gum") ||
           (a.name == "lower_gum" && b.name == "floor");
}
bool allowed_overlap(const Body& a, const Body& b) {
    return (a.tooth_jaw == 1 && b.upper_jaw_gum) || (b.tooth_jaw == 1 && a.upper_jaw_gum) ||
           (a.tooth_jaw == -1 && b.lower_jaw_gum) || (b.tooth_jaw == -1 && a.lower_jaw_gum) ||
           floor_and_lower_gum(a, b);
}

TriangleMesh test_food() {
    // 8 mm across the arch, 12 mm along it, 7 mm tall.
    const Vec3 r{4 * mm, 6 * mm, 3.5 * mm};
    return mesh_implicit([&](const Vec3& p) { return sdf::ellipsoid(p, Vec3{}, r); },
                         Box{-1.1 * r, 1.1 * r}, 0.5 * mm, "food");
}

}  // namespace

TEST(AnatomyMouth, EveryPartIsClosedManifoldAndOutward) {
    const Mouth& m = coarse_mouth();
    for (const Tooth& t : m.teeth) expect_closed_outward(t.mesh);
    for (const TriangleMesh* mesh : {&m.upper_gum, &m.lower_gum, &m.palate, &m.cheek_right,
                                     &m.cheek_left, &m.floor, &m.tongue})
        expect_closed_outward(*mesh);
    for (Part p : kAllParts) EXPECT_EQ(parse_part(part_name(p)), p);
}

TEST(AnatomyMouth, TeethCarryTheirFdiNames) {
    const Mouth& m = coarse_mouth();
    std::set<std::string> names;
    int upper = 0;
    for (const Tooth& t : m.teeth) {
        names.insert(t.name);
        upper += t.upper;
        EXPECT_EQ(t.upper, t.name[0] == '1' || t.name[0] == '2') << t.name;
        EXPECT_NEAR(norm(t.mesiodistal_axis), 1, 1e-12);
    }
    EXPECT_EQ(m.teeth.size(), 28u);
    EXPECT_EQ(upper, 14);
    for (int q = 1; q <= 4; ++q)
        for (int i = 1; i <= 7; ++i) EXPECT_TRUE(names.count(std::to_string(10 * q + i)));
    EXPECT_THROW(m.tooth("18"), InputError);

    MouthParameters p = coarse_parameters();
    p.mesh_cell = p.soft_mesh_cell = 1.5 * mm;
    p.teeth_per_arch = 16;
    const Mouth full = build_mouth(p);
    EXPECT_EQ(full.teeth.size(), 32u);
    EXPECT_NO_THROW(full.tooth("48"));
}

TEST(AnatomyMouth, ArchWidthsMatchTheParameters) {
    const Mouth& m = coarse_mouth();
    const MouthParameters& p = m.params;
    const auto dx = [&](const char* a, const char* b, bool tip) {
        const Tooth &ta = m.tooth(a), &tb = m.tooth(b);
        return tip ? std::abs(ta.incisal_or_cusp_tip.x - tb.incisal_or_cusp_tip.x)
                   : std::abs(ta.occlusal_centre.x - tb.occlusal_centre.x);
    };
    EXPECT_NEAR(dx("13", "23", true), p.upper_canine_width, 1 * mm);
    EXPECT_NEAR(dx("16", "26", false), p.upper_molar_width, 1 * mm);
    EXPECT_NEAR(dx("33", "43", true), p.lower_canine_width, 1 * mm);
    EXPECT_NEAR(dx("36", "46", false), p.lower_molar_width, 1 * mm);
    // The canine crowns really reach their cusp tips, the mesh agrees with the landmark.
    const Box canine = bounding_box(m.tooth("13").mesh);
    EXPECT_NEAR(canine.min.z, 0, 0.15 * mm);  // the tip between grid nodes at 0.7 mm
}

TEST(AnatomyMouth, AtRestOnlyTeethAndTheirGumsOverlap) {
    const Mouth& m = coarse_mouth();
    const auto all = bodies(m, m.params.gape_deg);
    for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j) {
            if (allowed_overlap(all[i], all[j])) continue;
            EXPECT_FALSE(meshes_intersect(all[i].mesh, all[j].mesh))
                << all[i].name << " and " << all[j].name;
        }
}

TEST(AnatomyMouth, FloorReachesUnderTheLowerGumLeavingNoSeam) {
    // A seam between them narrower than two penalty ranges holds a fluid particle between its
    // walls, and it falls through out of the mouth (saliva at 0.6 mm did): they must overlap.
    const Mouth& m = coarse_mouth();
    const auto all = bodies(m, m.params.gape_deg);
    int pairs = 0;
    for (const Body& a : all)
        for (const Body& b : all)
            if (&a < &b && floor_and_lower_gum(a, b)) {
                EXPECT_TRUE(meshes_intersect(a.mesh, b.mesh));
                ++pairs;
            }
    EXPECT_EQ(pairs, 1);
}

TEST(AnatomyMouth, ClosedIncisorsOverlapLikeScissorBlades) {
    const Mouth& m = coarse_mouth();
    for (const auto& [up, low] : {std::pair{"11", "41"}, std::pair{"21", "31"}}) {
        const Tooth& a = m.tooth(up);
        const Tooth& b = m.tooth(low);
        // Behind by the overjet and above by most of the overbite, yet clear of the upper crown.
        EXPECT_NEAR(a.incisal_or_cusp_tip.y - b.incisal_or_cusp_tip.y, m.params.overjet, 0.7 * mm)
            << up << "-" << low;
        EXPECT_GT(b.incisal_or_cusp_tip.z, 0.6 * m.params.overbite) << low;
        EXPECT_LE(b.incisal_or_cusp_tip.z, m.params.overbite) << low;
        EXPECT_NEAR(min_distance(a.mesh, b.mesh), m.params.incisal_clearance, 0.05 * mm)
            << up << "-" << low;
        EXPECT_FALSE(meshes_intersect(a.mesh, b.mesh)) << up << "-" << low;
    }
    EXPECT_NEAR(m.lower_incisal_point.z, m.tooth("41").incisal_or_cusp_tip.z, 1e-12);
}

TEST(AnatomyMouth, ClosedMolarsTouchWithoutInterpenetrating) {
    const Mouth& m = coarse_mouth();
    const auto all = bodies(m, 0);
    for (const Body& a : all)
        for (const Body& b : all) {
            if (a.tooth_jaw != 1 || b.tooth_jaw != -1) continue;
            EXPECT_FALSE(meshes_intersect(a.mesh, b.mesh)) << a.name << "-" << b.name;
        }
    for (const auto& [up, low] : {std::pair{"16", "46"}, std::pair{"26", "36"}})
        EXPECT_LE(min_distance(m.tooth(up).mesh, m.tooth(low).mesh), 0.3 * mm);
}

TEST(AnatomyMouth, TongueKeepsClearOfTheTeethAtRest) {
    const Mouth& m = coarse_mouth();
    const Pose jaw = jaw_pose(m, m.params.gape_deg);
    const TriangleMesh tongue = posed(m.tongue, jaw);
    for (const Tooth& t : m.teeth)
        EXPECT_GT(min_distance(tongue, t.upper ? t.mesh : posed(t.mesh, jaw)), 0.4 * mm) << t.name;
    EXPECT_GT(min_distance(tongue, posed(m.floor, jaw)), 0.4 * mm);
    EXPECT_GT(min_distance(tongue, posed(m.lower_gum, jaw)), 0.4 * mm);
}

// The gingival embrasures (the wedges between neighbouring crowns below their contact areas)
// are filled by the gums' papillae: in the cross-section through the middle of the arch, every
// point from just below the contact area down into the gum lies in one of the two crowns or in
// the gum. Without the papillae saliva ran out of the mouth between the front teeth.
TEST(AnatomyMouth, PapillaeCloseTheEmbrasuresBetweenTheFrontTeeth) {
    static const Mouth m = build_mouth(MouthParameters{});  // the papillae need the fine cells
    const auto height = [&](const Tooth& t) {
        const int type = t.name[1] - '1';
        return (t.upper ? m.params.upper_crowns : m.params.lower_crowns)[type].height;
    };
    for (const auto& [a_name, b_name] :
         {std::pair{"11", "21"}, std::pair{"11", "12"}, std::pair{"12", "13"},
          std::pair{"31", "41"}, std::pair{"41", "42"}, std::pair{"42", "43"}}) {
        const Tooth& a = m.tooth(a_name);
        const Tooth& b = m.tooth(b_name);
        const TriangleMesh& gum = a.upper ? m.upper_gum : m.lower_gum;
        const double into_root = a.upper ? 1 : -1;
        // The contact area ends 0.55 of the crown height from the (raised) incisal edge.
        const double end_a = a.occlusal_centre.z + into_root * 0.55 * height(a);
        const double end_b = b.occlusal_centre.z + into_root * 0.55 * height(b);
        const double start = (a.upper ? std::max(end_a, end_b) : std::min(end_a, end_b)) +
                             into_root * (m.params.papilla_gap + 0.3 * mm);
        const Vec3 mid = 0.5 * (a.occlusal_centre + b.occlusal_centre);
        Vec3 along = b.occlusal_centre - a.occlusal_centre;
        along.z = 0;
        along = along / norm(along);
        int open = 0, tested = 0;
        for (double depth = 0; depth <= 3 * mm; depth += 0.25 * mm)
            for (double s = -0.8 * mm; s <= 0.8 * mm; s += 0.1 * mm) {
                Vec3 p = mid + s * along;
                p.z = start + into_root * depth;
                ++tested;
                if (!inside(a.mesh, p) && !inside(b.mesh, p) && !inside(gum, p)) ++open;
            }
        EXPECT_EQ(open, 0) << a_name << "-" << b_name << ": " << open << " of " << tested
                           << " points of the embrasure are open";
    }
}

TEST(AnatomyMouth, JawHingesAtTheCondyles) {
    const Mouth& m = coarse_mouth();
    EXPECT_NEAR(m.hinge_axis().x, 1, 1e-12);
    const Vec3 lower_incisal = m.lower_incisal_point;
    EXPECT_NEAR(norm(m.condyle_right - lower_incisal), 100 * mm, 1e-9);
    EXPECT_NEAR(norm(m.condyle_left - lower_incisal), 100 * mm, 1e-9);
    EXPECT_NEAR(norm(m.condyle_right - m.condyle_left), 100 * mm, 1e-9);
    EXPECT_GT(m.condyle_right.z, 20 * mm);
    EXPECT_LT(m.condyle_right.z, 30 * mm);
    const Vec3 opened = jaw_pose(m, 8).apply(lower_incisal);
    EXPECT_LT(opened.z, -8 * mm);  // 12 mm down and back, from 2 mm above the upper edges
    EXPECT_LT(opened.y, 0);
    EXPECT_TRUE(moves_with_jaw(Part::tongue));
    EXPECT_FALSE(moves_with_jaw(Part::palate));
}

TEST(AnatomyMouth, PlacedFoodRestsOnTheLowerToothAndTouchesNothing) {
    const Mouth& m = coarse_mouth();
    const TriangleMesh food = test_food();
    const double clearance = 0.5 * mm, gape = m.params.gape_deg;
    const Pose jaw = jaw_pose(m, gape);
    for (FoodSite site : {FoodSite::right_central_incisors, FoodSite::right_first_molars}) {
        EXPECT_EQ(parse_food_site(food_site_name(site)), site);
        const Vec3 t = place_food(food, m, site, gape, Vec3{}, clearance);
        TriangleMesh placed = food;
        transform(placed, 1, t);
        const TriangleMesh lower = posed(m.tooth(lower_site_tooth(site)).mesh, jaw);
        const double d = min_distance(placed, lower);
        EXPECT_LE(d, clearance + 0.1 * mm) << food_site_name(site);
        EXPECT_GE(d, clearance - 0.05 * mm) << food_site_name(site);
        for (const Body& b : bodies(m, gape))
            EXPECT_FALSE(meshes_intersect(placed, b.mesh)) << food_site_name(site) << " " << b.name;
        // A horizontal offset moves the food before it is lowered: it still rests on the teeth.
        const Vec3 shifted = place_food(food, m, site, gape, Vec3{0, 2 * mm, 0}, clearance);
        EXPECT_NEAR(shifted.x - t.x, 0, 1e-12);
        EXPECT_NEAR(shifted.y - t.y, 2 * mm, 1e-12);
        TriangleMesh moved = food;
        transform(moved, 1, shifted);
        EXPECT_NEAR(min_distance(moved, posed(merged(m, Part::lower_teeth), jaw)), clearance,
                    0.1 * mm)
            << food_site_name(site);
        // The vertical part is added after the drop.
        const Vec3 raised = place_food(food, m, site, gape, Vec3{0, 2 * mm, 1 * mm}, clearance);
        EXPECT_NEAR(norm(raised - shifted - Vec3{0, 0, 1 * mm}), 0, 1e-12);
    }
}

TEST(AnatomyMouth, BadInputIsAnInputErrorNamingIt) {
    const auto message = [](const MouthParameters& p) {
        try {
            build_mouth(p);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    MouthParameters p = coarse_parameters();
    p.upper_canine_width = 0.1;
    EXPECT_NE(message(p).find("upper_canine_width"), std::string::npos);
    p = coarse_parameters();
    p.teeth_per_arch = 15;
    EXPECT_NE(message(p).find("teeth_per_arch"), std::string::npos);
    p = coarse_parameters();
    p.mesh_cell = -1;
    EXPECT_NE(message(p).find("mesh_cell"), std::string::npos);
    p = coarse_parameters();
    EXPECT_THROW(set_mouth_parameter(p, "no_such_thing=1"), InputError);
    EXPECT_THROW(set_mouth_parameter(p, "gape_deg=abc"), InputError);
    set_mouth_parameter(p, "upper_m1_mesiodistal=0.0105");
    EXPECT_DOUBLE_EQ(p.upper_crowns[5].mesiodistal, 0.0105);
    EXPECT_THROW(parse_part("lips"), InputError);
    EXPECT_THROW(parse_food_site("left_molars"), InputError);
    try {
        parse_part("lips");
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("upper_teeth"), std::string::npos);
    }
}
