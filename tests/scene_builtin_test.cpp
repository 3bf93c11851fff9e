// The built-in scenes and the generated scene reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "bolus/core/error.hpp"
#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"

namespace bolus {
namespace {

TEST(SceneBuiltin, TheShippedScenesAreEmbedded) {
    const std::vector<std::string> expected{"couette",     "dam-break",  "gummy-squeeze",
                                            "hydrostatic", "poiseuille", "sloshing-paddle"};
    const auto names = builtin_scene_names();
    for (const auto& name : expected) {
        EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
        EXPECT_TRUE(builtin_scene_text(name)) << name;
    }
    EXPECT_FALSE(builtin_scene_text("no-such-scene"));
}

TEST(SceneBuiltin, EveryBuiltinSceneLoadsAndIsLaptopSized) {
    for (const auto& name : builtin_scene_names()) {
        SCOPED_TRACE(name);
        const SceneConfig c = load_scene(name);
        EXPECT_EQ(c.name, name);
        EXPECT_EQ(c.source_file, "builtin:" + name);
        // The paper's scenes (a mouth, foods, the paper's particle counts) have their own
        // tests: scene_paper_test.cpp.
        if (c.mouth.enabled) continue;
        EXPECT_FALSE(c.fluids.empty() && c.solids.empty());
        EXPECT_FALSE(c.walls.empty());
        double particles = 0;
        for (const auto& s : c.solids) {  // a cylinder's volume over dx^3
            ASSERT_EQ(s.region.kind, ShapeConfig::Kind::cylinder);
            particles += std::acos(-1.0) * s.region.radius * s.region.radius * s.region.length /
                         std::pow(c.spacing, 3);
        }
        for (const auto& f : c.fluids) {
            ASSERT_EQ(f.region.kind, ShapeConfig::Kind::box);
            const Vec3 size = f.region.max - f.region.min;
            particles += std::round(size.x / c.spacing) * std::round(size.y / c.spacing) *
                         std::round(size.z / c.spacing);
            for (int i = 0; i < 3; ++i) {  // the fluid starts inside the domain
                EXPECT_GE(f.region.min[i], c.domain_min[i]);
                EXPECT_LE(f.region.max[i], c.domain_max[i]);
            }
        }
        EXPECT_LT(particles, 60000);
        EXPECT_GT(particles, 1000);
    }
}

TEST(SceneBuiltin, GummySqueezeHasTwoMaterialsAndAProbeRegion) {
    const SceneConfig c = load_scene("gummy-squeeze");
    ASSERT_EQ(c.materials.size(), 2u);
    EXPECT_TRUE(c.materials[0].plastic());
    EXPECT_FALSE(c.materials[0].brittle());
    EXPECT_TRUE(c.materials[1].brittle());
    EXPECT_NEAR(c.materials[1].damage_alpha(),
                8 * std::acos(-1.0) * std::pow(45.0, 3) * 1e26 / 1320, 1e20);
    ASSERT_EQ(c.solids.size(), 1u);
    ASSERT_EQ(c.solids[0].inclusions.size(), 1u);
    EXPECT_EQ(c.solids[0].inclusions[0].material, "candy");
    ASSERT_EQ(c.probe_regions.size(), 1u);
    EXPECT_EQ(c.walls[1].motion.translation[2].rate, -0.1);
}

TEST(SceneBuiltin, DamBreakValues) {
    const SceneConfig c = load_scene("dam-break", {"simulation.end_time=0.1"});
    EXPECT_EQ(c.end_time, 0.1);
    EXPECT_EQ(c.spacing, 0.01);
    EXPECT_NEAR(c.max_speed, std::sqrt(2 * 9.81 * 0.4), 0.01);
    ASSERT_EQ(c.walls.size(), 1u);
    EXPECT_EQ(c.walls[0].box_open_faces, (std::vector<std::string>{"+z"}));
}

TEST(SceneBuiltin, SloshingPaddleRotatesAboutAHorizontalAxis) {
    const SceneConfig c = load_scene("sloshing-paddle");
    ASSERT_EQ(c.walls.size(), 2u);
    const MotionConfig& m = c.walls[1].motion;
    EXPECT_TRUE(m.moving());
    EXPECT_EQ(m.axis.z, 0.0);
    EXPECT_EQ(m.angle.kind, ProfileConfig::Kind::sinusoid);
    EXPECT_NEAR(m.angle.amplitude, 10 * std::acos(-1.0) / 180, 1e-12);
}

TEST(SceneBuiltin, CouetteAndPoiseuilleArePeriodicInXAndY) {
    for (const char* name : {"couette", "poiseuille"}) {
        const SceneConfig c = load_scene(name);
        EXPECT_EQ(c.periodic, (std::array<bool, 3>{true, true, false})) << name;
    }
    const SceneConfig couette = load_scene("couette");
    EXPECT_EQ(couette.walls[1].motion.translation[0].kind, ProfileConfig::Kind::ramp);
    EXPECT_GT(couette.walls[1].motion.translation[0].rate, 0);
    EXPECT_GT(load_scene("poiseuille").body_force.x, 0);
}

TEST(SceneBuiltin, UnknownSceneListsTheBuiltinNames) {
    try {
        load_scene("dam-brake");
        FAIL() << "no InputError";
    } catch (const InputError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("dam-brake"), std::string::npos) << msg;
        EXPECT_NE(msg.find("dam-break"), std::string::npos) << msg;
        EXPECT_NE(msg.find("sloshing-paddle"), std::string::npos) << msg;
    }
}

TEST(SceneBuiltin, AnExistingFileWinsOverABuiltinName) {
    const auto dir = std::filesystem::temp_directory_path() / "bolus_scene_builtin_test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "dam-break";
    std::ofstream(file) << "[scene]\nname = \"mine\"\n";
    EXPECT_EQ(load_scene(file.string()).name, "mine");
    std::filesystem::remove_all(dir);
}

// docs/scene-reference.md is generated from the declarations; this keeps the copy current.
TEST(SceneReference, DocsAreUpToDate) {
    const std::string generated = scene_reference_markdown();
    const std::filesystem::path doc =
        std::filesystem::path(BOLUS_SOURCE_DIR) / "docs" / "scene-reference.md";
    if (std::getenv("BOLUS_UPDATE_SCENE_REFERENCE")) {
        std::ofstream(doc, std::ios::binary) << generated;
    }
    std::ifstream in(doc, std::ios::binary);
    std::ostringstream committed;
    committed << in.rdbuf();
    EXPECT_TRUE(committed.str() == generated)
        << doc << " is out of date with src/bolus/scene/scene_schema.cpp; regenerate it with\n"
        << "  bolus scene-reference > docs/scene-reference.md\n"
        << "or BOLUS_UPDATE_SCENE_REFERENCE=1 bolus_tests --gtest_filter=SceneReference.*";
}

TEST(SceneReference, EveryKeyIsDocumented) {
    const std::string doc = scene_reference_markdown();
    for (const char* key :
         {"`end_time`", "`h_over_dx`", "`sound_speed`", "`[[fluid]]`", "`[[wall]]`",
          "`fluid.region`", "`wall.motion.angle`", "`major_radius`", "`open`",
          "`checkpoint_every_minutes`", "`\"wendland-c2\"`", "Pa s", "deg"})
        EXPECT_NE(doc.find(key), std::string::npos) << key;
}

}  // namespace
}  // namespace bolus
