// The mouth in a scene: [mouth] parts become walls (the jaw's parts moving with the bite), a
// food placed by site sits against its tooth without overlapping it and keeps its volume, the
// bite closes the incisors, a food site needs a mouth, and a part can be the user's own mesh
// (the real ArtiSynth teeth, skipped without ../shared).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "bolus/anatomy/foods.hpp"
#include "bolus/anatomy/mesh_distance.hpp"
#include "bolus/anatomy/mouth.hpp"
#include "bolus/core/error.hpp"
#include "bolus/geometry/closest_point.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"
#include "test_files.hpp"

using namespace bolus;

namespace {

const WallBody* wall_named(const Simulation& sim, const std::string& name) {
    for (const auto& b : sim.walls().bodies())
        if (b.name == name) return &b;
    return nullptr;
}

// The smallest distance from any particle to the body's mesh where it is now.
double particle_gap(const Simulation& sim, const WallBody& body) {
    const auto x = sim.particles()[sim.fields().position];
    double best = 1e300;
    for (const Vec3& p : x)
        for (const auto& t : body.rest_mesh.triangles) {
            const Vec3 c = closest_point_on_triangle(p, body.vertices[t[0]], body.vertices[t[1]],
                                                     body.vertices[t[2]]);
            best = std::min(best, norm(p - c));
        }
    return best;
}

SceneConfig quick_bean() {
    return load_scene("jelly-bean-bite", {"simulation.resolution_factor=3"});
}

}  // namespace

TEST(MouthScene, BiteSceneHasTheJawsPartsAsWallsAndTheBeanAgainstItsTooth) {
    Simulation sim(quick_bean());
    for (const char* name : {"upper_teeth", "lower_teeth", "upper_gum", "lower_gum"})
        ASSERT_NE(wall_named(sim, name), nullptr) << name;
    const WallBody& lower = *wall_named(sim, "lower_teeth");
    EXPECT_TRUE(lower.moving());
    EXPECT_FALSE(wall_named(sim, "upper_teeth")->moving());
    ASSERT_TRUE(sim.scene().walls[1].work_point.has_value());

    // Every lattice point of the bean was kept (none was inside or against a tooth): the count
    // is the food's volume over dx^3 within the lattice's rounding.
    const double dx = sim.scene().spacing;
    const double expected = paper_volume(FoodShape::jelly_bean) / (dx * dx * dx);
    EXPECT_NEAR(static_cast<double>(sim.particles().size()), expected, 0.04 * expected);
    // It rests on the lower teeth: within one spacing and a half of them; it does not touch the
    // upper ones either.
    const double gap_lower = particle_gap(sim, lower);
    EXPECT_GT(gap_lower, 0.45 * dx);
    EXPECT_LT(gap_lower, 1.6 * dx);
    EXPECT_GT(particle_gap(sim, *wall_named(sim, "upper_teeth")), 0.45 * dx);
}

TEST(MouthScene, TheBiteClosesTheIncisorsAtItsEnd) {
    const SceneConfig scene = quick_bean();
    Simulation sim(scene);
    const WallBody& lower = *wall_named(sim, "lower_teeth");
    const Mouth mouth = build_mouth(MouthParameters{});
    const Vec3 tip = mouth.tooth("41").incisal_or_cusp_tip;
    const Vec3 open = lower.motion->pose(0).apply(tip);
    const Vec3 closed = lower.motion->pose(scene.mouth.bite_duration).apply(tip);
    EXPECT_LT(open.z, tip.z - 0.010);  // 8 degrees about the hinge: about 12 mm lower
    EXPECT_LT(norm(closed - tip), 1e-12);
    // Closed, the lower central incisor's edge is above and behind the upper one's (they have
    // passed each other), incisal_clearance from its crown.
    const Vec3 upper_tip = mouth.tooth("11").incisal_or_cusp_tip;
    EXPECT_GT(closed.z, upper_tip.z + 1e-3);
    EXPECT_LT(closed.y, upper_tip.y - 2e-3);
    EXPECT_NEAR(min_distance(mouth.tooth("11").mesh, mouth.tooth("41").mesh),
                mouth.params.incisal_clearance, 0.05e-3);
}

TEST(MouthScene, AFoodMovingWithTheJawStartsWithTheLowerTeethsVelocity) {
    // Each of the bean's particles starts at the velocity the lower teeth have at its place, so
    // the closing jaw does not strike it; without the key, it starts at rest.
    SceneConfig scene = load_scene(
        "jelly-bean-bite", {"simulation.resolution_factor=4", "mouth.food_moves_with_jaw=true"});
    Simulation sim(scene);
    const RigidMotion& jaw = *wall_named(sim, "lower_teeth")->motion;
    const auto x = sim.particles()[sim.fields().position];
    const auto v = sim.particles()[sim.fields().velocity];
    ASSERT_GT(x.size(), 100u);
    const double speed = norm(jaw.velocity_of(x[0], 0));
    EXPECT_GT(speed, 0.01);  // m/s: 8 degrees in 0.8 s, about 0.1 m from the hinge
    for (std::size_t i = 0; i < x.size(); ++i)
        ASSERT_LT(norm(v[i] - jaw.velocity_of(x[i], 0)), 1e-12 * speed) << i;
    const Simulation at_rest(load_scene(
        "jelly-bean-bite", {"simulation.resolution_factor=4", "mouth.food_moves_with_jaw=false"}));
    for (const Vec3& vi : at_rest.particles()[at_rest.fields().velocity]) ASSERT_EQ(norm(vi), 0);
}

TEST(MouthScene, RunsAFewStepsAndReportsWorkAndContact) {
    SceneConfig scene = quick_bean();
    Simulation sim(scene);
    for (int i = 0; i < 5; ++i) sim.step();
    EXPECT_EQ(sim.wall_work().size(), sim.walls().bodies().size());
    EXPECT_EQ(sim.wall_contacts().size(), sim.walls().bodies().size());
    EXPECT_TRUE(std::isfinite(sim.wall_work()[1]));
}

TEST(MouthScene, AFoodSiteNeedsAMouth) {
    const char* text = R"(
[scene]
name = "no-mouth"
[simulation]
spacing = 0.001
[[material]]
name = "gel"
bulk_modulus = 1e6
shear_modulus = 1e5
[[solid]]
name = "bean"
material = "gel"
region = { shape = "food", food = "jelly-bean", site = "right-central-incisors" }
)";
    const SceneConfig scene = load_scene_text(text, "no-mouth.toml", ".");
    try {
        Simulation sim(scene);
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("no-mouth.toml"), std::string::npos) << m;
        EXPECT_NE(m.find("solid[0].region.site"), std::string::npos) << m;
        EXPECT_NE(m.find("[mouth]"), std::string::npos) << m;
    }
}

TEST(MouthScene, AFoodAtSiteNoneSitsAtItsOffset) {
    const char* text = R"(
[scene]
name = "candy-alone"
[simulation]
spacing = 0.0005
gravity = [0, 0, 0]
[[material]]
name = "candy"
bulk_modulus = 12.5e6
shear_modulus = 5.8e6
[[solid]]
name = "candy"
material = "candy"
region = { shape = "food", food = "hoop-candy", offset = [0.01, 0.02, -0.03] }
)";
    Simulation sim(load_scene_text(text, "candy.toml", "."));
    Vec3 c{0, 0, 0};
    const auto x = sim.particles()[sim.fields().position];
    for (const Vec3& p : x) c += p;
    c /= static_cast<double>(x.size());
    EXPECT_LT(norm(c - Vec3{0.01, 0.02, -0.03}), 0.5 * 0.0005);
    EXPECT_NEAR(sim.bodies()[0].initial_centroid.x, c.x, 1e-12);
}

TEST(MouthScene, AnUnknownPartOrFoodIsAnErrorNamingIt) {
    const char* text = R"(
[scene]
name = "bad"
[mouth]
parts = ["upper_teeth", "lower_teef"]
)";
    try {
        load_scene_text(text, "bad.toml", ".");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad.toml:5"), std::string::npos) << m;
        EXPECT_NE(m.find("lower_teeth"), std::string::npos) << m;  // a valid choice named
    }
}

TEST(MouthScene, PartsCanBeTheRealArtiSynthTeeth) {
    const std::filesystem::path dir =
        std::filesystem::path(BOLUS_SHARED_DIR) / "data" / "meshes" / "artisynth";
    if (!std::filesystem::exists(dir / "lowerteeth.obj"))
        GTEST_SKIP() << "no ArtiSynth meshes at " << dir;
    const std::string text = R"(
[scene]
name = "artisynth"
[simulation]
spacing = 0.0008
gravity = [0, 0, 0]
domain_min = [-0.2, -0.2, -0.2]
domain_max = [0.2, 0.2, 0.2]
[mouth]
parts = ["upper_teeth", "lower_teeth"]
jaw = "bite"
hinge_point = [0, -0.08, 0.03]
hinge_axis = [1, 0, 0]
[[mouth.part]]
name = "upper_teeth"
file = ")" + (dir / "upperteeth.obj").string() +
                             R"("
rotate = [0, 0, 90]
translate = [0, 0.11, -0.07]
[[mouth.part]]
name = "lower_teeth"
file = ")" + (dir / "lowerteeth.obj").string() +
                             R"("
rotate = [0, 0, 90]
translate = [0, 0.11, -0.07]
[[material]]
name = "gel"
bulk_modulus = 1e6
shear_modulus = 1e5
[[solid]]
name = "bean"
material = "gel"
region = { shape = "food", food = "jelly-bean", offset = [0, 0.0, 0.05] }
)";
    Simulation sim(load_scene_text(text, "artisynth.toml", "."));
    const WallBody& upper = *wall_named(sim, "upper_teeth");
    const WallBody& lower = *wall_named(sim, "lower_teeth");
    EXPECT_EQ(upper.rest_mesh.triangles.size(), 28156u);
    EXPECT_EQ(lower.rest_mesh.triangles.size(), 26482u);
    EXPECT_TRUE(lower.moving());
    // Turned 90 degrees about z: the file's x extent (58 mm) is now along y.
    const Box b = bounding_box(lower.rest_mesh);
    EXPECT_NEAR(b.max.y - b.min.y, 0.058221, 1e-6);
    EXPECT_NEAR(lower.motion->pivot().y, -0.08, 1e-15);
    for (int i = 0; i < 3; ++i) sim.step();
    EXPECT_GT(sim.time(), 0);
}

TEST(MouthScene, TheJawFollowsKeyframesFromACsv) {
    const auto dir = test_files::fresh_dir("jaw_keys");
    {
        std::ofstream csv(dir / "track.csv");
        csv << "time,opening_deg,x_mm,y_mm,z_mm\n0,8,0,0,0\n0.5,4,0,1,0\n1,0,0,0,0\n";
    }
    const std::string text = R"(
[scene]
name = "tracked"
[simulation]
spacing = 0.001
gravity = [0, 0, 0]
domain_min = [-0.06, -0.11, -0.07]
domain_max = [0.06, 0.04, 0.05]
[mouth]
parts = ["lower_teeth"]
jaw = "keyframes"
jaw_file = "track.csv"
[[fluid]]
name = "drop"
region = { shape = "sphere", center = [0, 0.03, 0.03], radius = 0.002 }
)";
    Simulation sim(load_scene_text(text, (dir / "tracked.toml").string(), dir));
    const WallBody& lower = *wall_named(sim, "lower_teeth");
    ASSERT_TRUE(lower.moving());
    const Mouth mouth = build_mouth(MouthParameters{});
    const Vec3 tip = mouth.tooth("41").incisal_or_cusp_tip;
    const Vec3 opened = lower.motion->pose(0).apply(tip);
    const Vec3 expected = jaw_pose(mouth, 8).apply(tip);
    EXPECT_LT(norm(opened - expected), 1e-9);
    // Half way: opened by 4 degrees and moved 1 mm forward.
    const Vec3 half = lower.motion->pose(0.5).apply(tip);
    EXPECT_LT(norm(half - (jaw_pose(mouth, 4).apply(tip) + Vec3{0, 0.001, 0})), 1e-9);
    EXPECT_LT(norm(lower.motion->pose(1.0).apply(tip) - tip), 1e-12);

    // A table without a needed column is an error naming the file and the missing column.
    {
        std::ofstream csv(dir / "track.csv");
        csv << "time,opening_deg\n0,8\n1,0\n";
    }
    try {
        Simulation bad(load_scene_text(text, (dir / "tracked.toml").string(), dir));
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("track.csv"), std::string::npos) << m;
        EXPECT_NE(m.find("x_mm"), std::string::npos) << m;
    }
}
