// A full scene file read into SceneConfig (degrees to radians, paths resolved), and --set.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>
#include <numbers>

#include "bolus/core/error.hpp"
#include "bolus/scene/scene_schema.hpp"

namespace bolus {
namespace {

constexpr double deg = std::numbers::pi / 180;

const char* const full_scene = R"(
[scene]
name = "everything"
description = "every key"

[simulation]
end_time = 0.5
output_interval = 0.01
spacing = 0.005
h_over_dx = 1.5
kernel = "wendland-c2"
gravity = [0, -9.8, 0]
max_speed = 3
sound_speed = 40
courant = 0.4
skin = 0.2
domain_min = [-2, -2, -2]
domain_max = [2, 3, 4]
periodic = [true, false, true]
body_force = [0.1, 0, 0]
min_time_step = 1e-10
density_diffusion = 0.1
xsph = 0.5

[penalty]
strength = 0.25
range = 0.9
p1 = 8
p2 = 2

[output]
checkpoint_every_steps = 100
checkpoint_every_minutes = 5

[[fluid]]
name = "water"
density = 998
viscosity = 0.002
gamma = 7.5
initial_velocity = [1, 0, 0]
hydrostatic_start = false
region = { shape = "box", min = [0, 0, 0], max = [0.1, 0.1, 0.2] }

[[fluid]]
name = "ball"
region = { shape = "sphere", center = [1, 1, 1], radius = 0.1 }

[[fluid]]
name = "can"
region = { shape = "cylinder", center = [0, 0, 1], axis = [1, 0, 0], radius = 0.1, length = 0.3 }

[[fluid]]
name = "egg"
region = { shape = "ellipsoid", center = [0, 1, 0], radii = [0.1, 0.2, 0.3] }

[[fluid]]
name = "ring"
region = { shape = "torus", center = [0, 0, 0], major_radius = 0.3, minor_radius = 0.1 }

[[fluid]]
name = "bolus"
region = { shape = "mesh", file = "meshes/bolus.stl", units = "mm", translate = [0, 0, 0.01] }

[[wall]]
name = "tank"
box = { min = [0, 0, 0], max = [1, 1, 1], open = ["+z", "-x"] }
flip_normals = true

[[wall]]
name = "jaw"
mesh = { file = "jaw.obj", units = "mm", translate = [0.1, 0.2, 0.3] }
torque_point = [0, 0.5, 0]

[wall.motion]
pivot = [0, 0, 1]
axis = [0, 1, 0]
angle = { type = "sinusoid", value = 5, amplitude = 10.0, period = 2.0, phase = 90 }
translation_x = { type = "ramp", value = 0.01, rate = 0.1, start_time = 0.2, end_time = 0.4 }
translation_y = { type = "constant", value = 0.02 }
translation_z = { type = "keyframes", file = "jaw.csv", column = "z" }
)";

// The scene folder of these tests: a temporary folder holding the keyframe table the scenes
// name (a scene's keyframes are read when the scene is loaded).
const std::string& scene_dir() {
    static const std::string dir = [] {
        // One folder per process: ctest runs the tests of this file in parallel processes.
        const auto d = std::filesystem::temp_directory_path() /
                       ("bolus_scene_load_test_" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::ofstream(d / "jaw.csv") << "time,z,angle\n0,0,0\n0.5,-0.002,8\n1,0,0\n";
        return d.string();
    }();
    return dir;
}

TEST(SceneLoad, FullSceneRoundTrips) {
    const SceneConfig c = load_scene_text(full_scene, "full.toml", scene_dir(), {});
    EXPECT_EQ(c.name, "everything");
    EXPECT_EQ(c.description, "every key");
    EXPECT_EQ(c.source_file, "full.toml");
    EXPECT_EQ(c.end_time, 0.5);
    EXPECT_EQ(c.output_interval, 0.01);
    EXPECT_EQ(c.spacing, 0.005);
    EXPECT_EQ(c.h_over_dx, 1.5);
    EXPECT_EQ(c.kernel, KernelKind::wendland_c2);
    EXPECT_EQ(c.gravity, Vec3(0, -9.8, 0));
    EXPECT_EQ(c.max_speed, 3);
    ASSERT_TRUE(c.sound_speed);
    EXPECT_EQ(*c.sound_speed, 40);
    EXPECT_EQ(c.courant, 0.4);
    ASSERT_TRUE(c.skin);
    EXPECT_EQ(*c.skin, 0.2);
    EXPECT_EQ(c.domain_min, Vec3(-2, -2, -2));
    EXPECT_EQ(c.domain_max, Vec3(2, 3, 4));
    EXPECT_EQ(c.periodic, (std::array<bool, 3>{true, false, true}));
    EXPECT_EQ(c.body_force, Vec3(0.1, 0, 0));
    EXPECT_EQ(c.min_time_step, 1e-10);
    EXPECT_EQ(c.density_diffusion, 0.1);
    EXPECT_EQ(c.xsph, 0.5);
    EXPECT_EQ(c.penalty_strength, 0.25);
    EXPECT_EQ(c.penalty_range, 0.9);
    EXPECT_EQ(c.penalty_p1, 8);
    EXPECT_EQ(c.penalty_p2, 2);
    EXPECT_EQ(c.checkpoint_every_steps, 100);
    EXPECT_EQ(c.checkpoint_every_minutes, 5);

    ASSERT_EQ(c.fluids.size(), 6u);
    const FluidConfig& water = c.fluids[0];
    EXPECT_EQ(water.name, "water");
    EXPECT_EQ(water.density, 998);
    EXPECT_EQ(water.viscosity, 0.002);
    EXPECT_EQ(water.gamma, 7.5);
    EXPECT_EQ(water.initial_velocity, Vec3(1, 0, 0));
    EXPECT_FALSE(water.hydrostatic_start);
    EXPECT_EQ(water.region.kind, ShapeConfig::Kind::box);
    EXPECT_EQ(water.region.min, Vec3(0, 0, 0));
    EXPECT_EQ(water.region.max, Vec3(0.1, 0.1, 0.2));
    EXPECT_EQ(c.fluids[1].region.kind, ShapeConfig::Kind::sphere);
    EXPECT_EQ(c.fluids[1].region.center, Vec3(1, 1, 1));
    EXPECT_EQ(c.fluids[1].region.radius, 0.1);
    EXPECT_EQ(c.fluids[1].density, FluidConfig{}.density);  // defaults
    EXPECT_TRUE(c.fluids[1].hydrostatic_start);
    const ShapeConfig& can = c.fluids[2].region;
    EXPECT_EQ(can.kind, ShapeConfig::Kind::cylinder);
    EXPECT_EQ(can.axis, Vec3(1, 0, 0));
    EXPECT_EQ(can.radius, 0.1);
    EXPECT_EQ(can.length, 0.3);
    EXPECT_EQ(c.fluids[3].region.kind, ShapeConfig::Kind::ellipsoid);
    EXPECT_EQ(c.fluids[3].region.radii, Vec3(0.1, 0.2, 0.3));
    const ShapeConfig& ring = c.fluids[4].region;
    EXPECT_EQ(ring.kind, ShapeConfig::Kind::torus);
    EXPECT_EQ(ring.axis, ShapeConfig{}.axis);
    EXPECT_EQ(ring.radius, 0.3);
    EXPECT_EQ(ring.minor_radius, 0.1);
    const ShapeConfig& bolus = c.fluids[5].region;
    EXPECT_EQ(bolus.kind, ShapeConfig::Kind::mesh);
    EXPECT_EQ(bolus.mesh_file, scene_dir() + "/meshes/bolus.stl");
    EXPECT_EQ(bolus.mesh_scale, 0.001);
    EXPECT_EQ(bolus.mesh_translate, Vec3(0, 0, 0.01));

    ASSERT_EQ(c.walls.size(), 2u);
    const WallConfig& tank = c.walls[0];
    EXPECT_EQ(tank.name, "tank");
    EXPECT_EQ(tank.source, WallConfig::Source::box);
    EXPECT_EQ(tank.box_min, Vec3(0, 0, 0));
    EXPECT_EQ(tank.box_max, Vec3(1, 1, 1));
    EXPECT_EQ(tank.box_open_faces, (std::vector<std::string>{"+z", "-x"}));
    EXPECT_TRUE(tank.flip_normals);
    EXPECT_FALSE(tank.motion.moving());

    const WallConfig& jaw = c.walls[1];
    EXPECT_EQ(jaw.source, WallConfig::Source::mesh);
    EXPECT_EQ(jaw.mesh_file, scene_dir() + "/jaw.obj");
    EXPECT_EQ(jaw.mesh_scale, 0.001);
    EXPECT_EQ(jaw.mesh_translate, Vec3(0.1, 0.2, 0.3));
    EXPECT_FALSE(jaw.flip_normals);
    EXPECT_EQ(jaw.torque_point, Vec3(0, 0.5, 0));
    const MotionConfig& m = jaw.motion;
    EXPECT_TRUE(m.moving());
    EXPECT_EQ(m.pivot, Vec3(0, 0, 1));
    EXPECT_EQ(m.axis, Vec3(0, 1, 0));
    EXPECT_EQ(m.angle.kind, ProfileConfig::Kind::sinusoid);
    EXPECT_DOUBLE_EQ(m.angle.value, 5 * deg);
    EXPECT_DOUBLE_EQ(m.angle.amplitude, 10 * deg);
    EXPECT_EQ(m.angle.period, 2.0);
    EXPECT_DOUBLE_EQ(m.angle.phase, std::numbers::pi / 2);
    const ProfileConfig& x = m.translation[0];
    EXPECT_EQ(x.kind, ProfileConfig::Kind::ramp);
    EXPECT_EQ(x.value, 0.01);
    EXPECT_EQ(x.rate, 0.1);
    EXPECT_EQ(x.start_time, 0.2);
    EXPECT_EQ(x.end_time, 0.4);
    EXPECT_EQ(m.translation[1].kind, ProfileConfig::Kind::constant);
    EXPECT_EQ(m.translation[1].value, 0.02);
    const ProfileConfig& z = m.translation[2];
    EXPECT_EQ(z.kind, ProfileConfig::Kind::keyframes);
    EXPECT_EQ(z.csv_file, scene_dir() + "/jaw.csv");
    EXPECT_EQ(z.csv_column, "z");
    EXPECT_EQ(z.csv_scale, 1.0);
}

TEST(SceneLoad, MinimalSceneTakesTheDefaultsOfSceneConfig) {
    const SceneConfig c = load_scene_text("[scene]\nname = \"m\"\n", "m.toml", "", {});
    const SceneConfig d;
    EXPECT_EQ(c.end_time, d.end_time);
    EXPECT_EQ(c.output_interval, d.output_interval);
    EXPECT_EQ(c.kernel, d.kernel);
    EXPECT_EQ(c.gravity, d.gravity);
    EXPECT_FALSE(c.sound_speed);
    EXPECT_EQ(c.domain_max, d.domain_max);
    EXPECT_EQ(c.periodic, d.periodic);
    EXPECT_EQ(c.penalty_p1, d.penalty_p1);
    EXPECT_EQ(c.checkpoint_every_minutes, d.checkpoint_every_minutes);
    EXPECT_TRUE(c.fluids.empty());
    EXPECT_TRUE(c.walls.empty());
}

TEST(SceneLoad, AngleKeyframesAreScaledFromDegrees) {
    const SceneConfig c = load_scene_text(R"([scene]
name = "k"
[[wall]]
box = { min = [0, 0, 0], max = [1, 1, 1] }
motion = { angle = { type = "keyframes", file = "jaw.csv", column = "angle" } }
)",
                                          "k.toml", scene_dir(), {});
    const ProfileConfig& a = c.walls[0].motion.angle;
    EXPECT_EQ(a.kind, ProfileConfig::Kind::keyframes);
    EXPECT_EQ(a.csv_file, scene_dir() + "/jaw.csv");
    EXPECT_DOUBLE_EQ(a.csv_scale, deg);
}

TEST(SceneLoad, OverridesApplyBeforeValidation) {
    const SceneConfig c = load_scene_text(
        full_scene, "full.toml", scene_dir(),
        {"simulation.end_time=2", "fluid[0].viscosity=0.01", "wall[1].motion.angle.amplitude=20",
         "scene.name=renamed", "simulation.kernel=cubic-spline",
         "simulation.periodic=[false, true, false]",
         "fluid[1].region={ shape = \"sphere\", center = [0, 0, 0], radius = 0.5 }",
         "wall[0].motion.translation_z.type=constant",
         " wall[0].motion.translation_z.value = 0.5 "});
    EXPECT_EQ(c.end_time, 2);
    EXPECT_EQ(c.fluids[0].viscosity, 0.01);
    EXPECT_DOUBLE_EQ(c.walls[1].motion.angle.amplitude, 20 * deg);
    EXPECT_EQ(c.walls[1].motion.angle.period, 2.0);  // the rest of the table stays
    EXPECT_EQ(c.name, "renamed");                    // a bare string
    EXPECT_EQ(c.kernel, KernelKind::cubic_spline);
    EXPECT_EQ(c.periodic, (std::array<bool, 3>{false, true, false}));
    EXPECT_EQ(c.fluids[1].region.radius, 0.5);
    EXPECT_EQ(c.walls[0].motion.translation[2].kind, ProfileConfig::Kind::constant);  // created
    EXPECT_EQ(c.walls[0].motion.translation[2].value, 0.5);
}

TEST(SceneLoad, FilePathsResolveAgainstTheSceneFolder) {
    const auto dir = std::filesystem::temp_directory_path() / "bolus_scene_load_test";
    std::filesystem::create_directories(dir);
    const auto file = dir / "s.toml";
    {
        std::ofstream out(file);
        out << "[scene]\nname = \"s\"\n[[wall]]\nmesh = { file = \"parts/jaw.stl\" }\n";
    }
    const SceneConfig c = load_scene_file(file, {"wall[0].flip_normals=true"});
    EXPECT_EQ(c.source_file, file.string());
    EXPECT_EQ(c.walls[0].mesh_file, (dir / "parts" / "jaw.stl").string());
    EXPECT_EQ(c.walls[0].mesh_scale, 1.0);
    EXPECT_TRUE(c.walls[0].flip_normals);
    std::filesystem::remove_all(dir);
    EXPECT_THROW(load_scene_file(file, {}), InputError);
}

}  // namespace
}  // namespace bolus
