// The paper's five experiments ship as built-in scenes at the paper's resolution: each is
// listed, and its particle count is within 5 % of the paper's (MODEL.md, the experiments
// table). (Each also smoke-runs a few steps at a coarse resolution in runner_test.cpp.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/scene/scene_schema.hpp"
#include "bolus/sim/simulation.hpp"

using namespace bolus;

namespace {
struct PaperScene {
    const char* name;
    double particles;  // the paper's
    double spacing;    // m, the paper's
};
constexpr PaperScene paper_scenes[] = {{"saliva-tongue", 343800, 0.30e-3},
                                       {"jelly-bean-bite", 28000, 0.24e-3},
                                       {"jelly-baby-chew", 35500, 0.30e-3},
                                       {"candy-bite", 33700, 0.20e-3},
                                       {"candy-crush", 33700, 0.20e-3}};
}  // namespace

class PaperScenes : public ::testing::TestWithParam<PaperScene> {};

TEST_P(PaperScenes, IsListedAtThePapersSpacingAndCount) {
    const PaperScene p = GetParam();
    const auto names = builtin_scene_names();
    ASSERT_NE(std::find(names.begin(), names.end(), p.name), names.end()) << p.name;
    const SceneConfig scene = load_scene(p.name, {});
    EXPECT_DOUBLE_EQ(scene.spacing, p.spacing);
    const Simulation sim(scene);
    const double n = static_cast<double>(sim.particles().size());
    EXPECT_NEAR(n, p.particles, 0.05 * p.particles) << p.name;
    // The resolution factor coarsens it: a factor 2 has about an eighth of the particles.
    const Simulation coarse(load_scene(p.name, {"simulation.resolution_factor=2"}));
    EXPECT_NEAR(static_cast<double>(coarse.particles().size()), n / 8, 0.15 * n / 8) << p.name;
}

INSTANTIATE_TEST_SUITE_P(Paper, PaperScenes, ::testing::ValuesIn(paper_scenes),
                         [](const auto& info) {
                             std::string s = info.param.name;
                             std::replace(s.begin(), s.end(), '-', '_');
                             return s;
                         });
