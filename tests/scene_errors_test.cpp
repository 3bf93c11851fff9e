// Scene file errors: each kind is an InputError naming file:line:column and the full dotted key.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "bolus/core/error.hpp"
#include "bolus/scene/scene_schema.hpp"

namespace bolus {
namespace {

// The InputError message of loading `text` as "test.toml" (and a test failure if none).
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
        load_scene_text(text, "test.toml", "", overrides);
    } catch (const InputError& e) {
        return e.what();
    }
    ADD_FAILURE() << "no InputError for:\n" << text;
    return {};
}

const std::string head = "[scene]\nname = \"t\"\n";  // lines 1-2

TEST(SceneErrors, UnknownKeySuggestsTheClosestAndListsValidKeys) {
    const std::string msg = error_of(head + "[simulation]\nend_tme = 2.0\n");
    EXPECT_NE(msg.find("test.toml:4:1: simulation.end_tme: unknown key"), std::string::npos) << msg;
    EXPECT_NE(msg.find("did you mean `end_time`?"), std::string::npos) << msg;
    EXPECT_NE(msg.find("valid keys: end_time, output_interval, probe_interval, spacing"),
              std::string::npos)
        << msg;
}

TEST(SceneErrors, UnknownKeyInANestedInlineTable) {
    const std::string msg =
        error_of(head + "[[wall]]\nbox = { min = [0, 0, 0], max = [1, 1, 1], opn = [\"+z\"] }\n");
    EXPECT_NE(msg.find("test.toml:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("wall[0].box.opn: unknown key (did you mean `open`?)"), std::string::npos)
        << msg;
}

TEST(SceneErrors, WrongType) {
    const std::string msg = error_of(head + "[simulation]\nspacing = \"fine\"\n");
    EXPECT_NE(
        msg.find("test.toml:4:11: simulation.spacing: expected a number, got the string \"fine\""),
        std::string::npos)
        << msg;
    EXPECT_NE(error_of(head + "[simulation]\ngravity = [0, 0]\n")
                  .find("test.toml:4:11: simulation.gravity: "
                        "expected an array of 3 numbers"),
              std::string::npos);
    EXPECT_NE(error_of(head + "[penalty]\np1 = 12.5\n")
                  .find("test.toml:4:6: penalty.p1: expected an integer"),
              std::string::npos);
}

TEST(SceneErrors, MissingRequired) {
    const std::string msg = error_of("[scene]\ndescription = \"no name\"\n");
    EXPECT_NE(msg.find("test.toml:1:1: scene.name: missing required key"), std::string::npos)
        << msg;
    const std::string region = error_of(head + "\n[[fluid]]\nname = \"water\"\n");
    EXPECT_NE(region.find("test.toml:4:1: fluid[0].region: missing required key"),
              std::string::npos)
        << region;
    const std::string radius =
        error_of(head + "[[fluid]]\nregion = { shape = \"sphere\", center = [0, 0, 0] }\n");
    EXPECT_NE(radius.find("test.toml:4:"), std::string::npos) << radius;
    EXPECT_NE(radius.find("fluid[0].region.radius: missing required key"), std::string::npos)
        << radius;
    EXPECT_NE(error_of("").find("test.toml:1:1: scene: missing required key"), std::string::npos);
}

TEST(SceneErrors, OutOfRange) {
    const std::string msg = error_of(head + "[simulation]\nh_over_dx = 3\ncourant = 0\n");
    EXPECT_NE(msg.find("test.toml:4:13: simulation.h_over_dx: must be [1, 2.5], got 3"),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("test.toml:5:11: simulation.courant: must be (0, 1], got 0"),
              std::string::npos)
        << msg;

    const std::string period = error_of(head + R"(
[[wall]]
name = "tank"
box = { min = [0, 0, 0], max = [1, 1, 1] }
[[wall]]
name = "paddle"
box = { min = [0, 0, 0], max = [1, 1, 1] }
[wall.motion]
angle = { type = "sinusoid", amplitude = 10, period = -1 }
)");
    EXPECT_NE(period.find("test.toml:11:"), std::string::npos) << period;
    EXPECT_NE(period.find("wall[1].motion.angle.period: must be > 0, got -1"), std::string::npos)
        << period;
}

TEST(SceneErrors, BadEnumListsTheChoices) {
    const std::string msg = error_of(head + "[simulation]\nkernel = \"wendland\"\n");
    EXPECT_NE(msg.find("test.toml:4:10: simulation.kernel: unknown choice \"wendland\""),
              std::string::npos)
        << msg;
    EXPECT_NE(msg.find("valid choices: \"cubic-spline\", \"wendland-c2\""), std::string::npos)
        << msg;

    const std::string shape =
        error_of(head + "[[fluid]]\nregion = { shape = \"cube\", min = [0, 0, 0] }\n");
    EXPECT_NE(shape.find("test.toml:4:20: fluid[0].region.shape: unknown choice \"cube\""),
              std::string::npos)
        << shape;
    EXPECT_NE(shape.find("\"box\", \"sphere\", \"cylinder\", \"ellipsoid\", \"torus\", \"mesh\""),
              std::string::npos)
        << shape;

    const std::string face =
        error_of(head + "[[wall]]\nbox = { min = [0, 0, 0], max = [1, 1, 1], open = [\"top\"] }\n");
    EXPECT_NE(face.find("wall[0].box.open: unknown choice \"top\""), std::string::npos) << face;
}

TEST(SceneErrors, UnknownSetKeyNamesSetAndTheKey) {
    const std::string msg = error_of(head, {"simulation.end_tim=3"});
    EXPECT_NE(msg.find("--set simulation.end_tim=3"), std::string::npos) << msg;
    EXPECT_NE(msg.find("`simulation.end_tim`: unknown key (did you mean `end_time`?)"),
              std::string::npos)
        << msg;
    EXPECT_NE(
        error_of(head, {"wall[0].name=x"}).find("--set wall[0].name=x: there is no `wall[0]`"),
        std::string::npos);
    EXPECT_NE(error_of(head, {"simulation.spacing.x=1"})
                  .find("`simulation.spacing` is a number, not a table"),
              std::string::npos);
    EXPECT_NE(error_of(head, {"end_time"}).find("--set end_time: expected key=value"),
              std::string::npos);
}

TEST(SceneErrors, SetValueOfTheWrongTypeNamesTheOverride) {
    const std::string msg = error_of(head, {"simulation.end_time=soon"});
    EXPECT_NE(
        msg.find("--set simulation.end_time=soon: simulation.end_time: expected a number, got the "
                 "string \"soon\""),
        std::string::npos)
        << msg;
    EXPECT_NE(
        error_of(head, {"simulation.end_time=-1"}).find("simulation.end_time: must be > 0, got -1"),
        std::string::npos);
}

TEST(SceneErrors, TomlSyntaxErrorGivesFileLineColumn) {
    const std::string msg = error_of("[scene]\nname = \"t\"\n[simulation\nend_time = 1\n");
    EXPECT_EQ(msg.rfind("test.toml:3:", 0), 0u) << msg;
    EXPECT_NE(msg.find("TOML syntax error"), std::string::npos) << msg;
}

TEST(SceneErrors, AllErrorsReportedTogetherInFileOrder) {
    const std::string msg =
        error_of(head + "[simulation]\ncourant = 2\nspacing = -1\nkernal = \"x\"\n");
    const auto courant = msg.find("test.toml:4:");
    const auto spacing = msg.find("test.toml:5:");
    const auto kernal = msg.find("test.toml:6:");
    ASSERT_NE(courant, std::string::npos) << msg;
    ASSERT_NE(spacing, std::string::npos) << msg;
    ASSERT_NE(kernal, std::string::npos) << msg;
    EXPECT_LT(courant, spacing);
    EXPECT_LT(spacing, kernal);
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 2) << msg;
}

TEST(SceneErrors, CrossKeyChecks) {
    const std::string domain =
        error_of(head + "[simulation]\ndomain_min = [0, 0, 0]\ndomain_max = [1, 0, 1]\n");
    EXPECT_NE(
        domain.find(
            "test.toml:5:14: simulation.domain_max: must exceed simulation.domain_min on every "
            "axis, but y: 0 <= 0"),
        std::string::npos)
        << domain;
    const std::string penalty = error_of(head + "[penalty]\np1 = 4\np2 = 6\n");
    EXPECT_NE(penalty.find("test.toml:4:6: penalty.p1: must exceed penalty.p2 (6)"),
              std::string::npos)
        << penalty;
    const std::string neither = error_of(head + "[[wall]]\nname = \"w\"\n");
    EXPECT_NE(neither.find("test.toml:3:1: wall[0]: a wall needs one of `box` or `mesh`"),
              std::string::npos)
        << neither;
    const std::string both = error_of(head +
                                      "[[wall]]\nbox = { min = [0, 0, 0], max = [1, 1, 1] }\n"
                                      "mesh = { file = \"a.stl\" }\n");
    EXPECT_NE(
        both.find("test.toml:5:8: wall[0].mesh: a wall takes one of `box` or `mesh`, and `box` is "
                  "given at test.toml:4:7"),
        std::string::npos)
        << both;
    const std::string box = error_of(
        head + "[[fluid]]\nregion = { shape = \"box\", min = [0, 0, 0], max = [1, 1, -1] }\n");
    EXPECT_NE(box.find("fluid[0].region.max: must exceed `min` on every axis, but z: -1 <= 0"),
              std::string::npos)
        << box;
    const std::string axis = error_of(head +
                                      "[[wall]]\nbox = { min = [0, 0, 0], max = [1, 1, 1] }\n"
                                      "[wall.motion]\naxis = [0, 0, 0]\n");
    EXPECT_NE(axis.find("test.toml:6:8: wall[0].motion.axis: must not be the zero vector"),
              std::string::npos)
        << axis;
}

TEST(SceneErrors, DuplicateNamesNameBothLines) {
    const std::string msg = error_of(head + R"([[fluid]]
name = "water"
region = { shape = "sphere", center = [0, 0, 0], radius = 0.1 }
[[wall]]
name = "water"
box = { min = [-1, -1, -1], max = [1, 1, 1] }
)");
    EXPECT_NE(msg.find("test.toml:7:8: wall[0].name: duplicate name \"water\", already used by "
                       "fluid[0].name at test.toml:4:8"),
              std::string::npos)
        << msg;
}

}  // namespace
}  // namespace bolus
