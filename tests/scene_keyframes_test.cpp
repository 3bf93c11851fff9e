// A scene's keyframe motion reads its CSV (relative to the scene file), in degrees for angles.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <unistd.h>

#include "bolus/core/error.hpp"
#include "bolus/scene/scene_schema.hpp"

using namespace bolus;
namespace fs = std::filesystem;

TEST(SceneKeyframes, CsvIsLoadedAndAnglesConverted) {
    const fs::path dir =
        fs::temp_directory_path() / ("bolus_scene_keyframes_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "jaw.csv") << "time,angle,z\n0,0,0\n0.5,8,-0.002\n1,0,0\n";
    const std::string text = R"(
[scene]
name = "k"
[[wall]]
name = "jaw"
box = { min = [0, 0, 0], max = [1, 1, 1] }
[wall.motion]
axis = [0, 1, 0]
angle = { type = "keyframes", file = "jaw.csv", column = "angle" }
translation_z = { type = "keyframes", file = "jaw.csv", column = "z" }
)";
    const SceneConfig c = load_scene_text(text, (dir / "k.toml").string(), dir, {});
    const auto& angle = c.walls.at(0).motion.angle;
    ASSERT_EQ(angle.key_values.size(), 3u);
    EXPECT_NEAR(angle.key_values[1], 8 * std::numbers::pi / 180, 1e-15);
    EXPECT_DOUBLE_EQ(c.walls[0].motion.translation[2].key_values[1], -0.002);

    // A missing column is an error naming the scene key and the CSV's columns.
    const std::string bad =
        std::string(text).replace(text.find("column = \"z\""), 12, "column = \"q\"");
    try {
        load_scene_text(bad, (dir / "k.toml").string(), dir, {});
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("translation_z"), std::string::npos) << m;
        EXPECT_NE(m.find("angle"), std::string::npos) << m;
    }
    fs::remove_all(dir);
}
