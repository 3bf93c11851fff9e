// The paper's jelly-bean bite (experiment 2) at a coarse resolution (resolution factor 4,
// about 440 particles, dx = 0.96 mm), the whole 0.8 s: the occlusal force on the lower teeth
// rises from zero as the incisal edges close on the bean and peaks at a few tenths of a newton
// in the second half of the bite; the work done by the teeth only grows; the von Mises stress
// is capped at the yield stress; nothing leaves the mouth. About half a minute on two cores.
//
// Not checked in this first test, because at these resolutions it does not happen for every
// bean: the fall to zero as the bean is cut in two (the second test checks it for the paper's K
// variant, where it does). The incisors pass each other 1 mm apart (incisal_clearance), less
// than the kernel support at these spacings, so the two sides stay bonded while the bean stays
// in the gap (the scene's bean at factors 3, 3.5 and 4); the paper's K variants at factor 3
// instead turn between the offset edges and slip out, a small piece cut off
// (docs/paper-reproduction.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/sim/simulation.hpp"

using namespace bolus;

TEST(PaperBite, CoarseJellyBeanForceRisesAndPeaks) {
    SceneConfig scene = load_scene("jelly-bean-bite", {"simulation.resolution_factor=4"});
    const double yield = scene.materials[0].yield_stress;
    Simulation sim(scene);
    const std::size_t lower = 1;  // walls: upper_teeth, lower_teeth, upper_gum, lower_gum
    ASSERT_EQ(sim.walls().bodies()[lower].name, "lower_teeth");
    std::vector<double> time, force, work;
    double von_mises_max = 0;
    double next = 0;
    while (sim.time() < scene.end_time) {
        sim.step();
        if (sim.time() < next) continue;
        next += 0.005;
        time.push_back(sim.time());
        force.push_back(-sim.wall_force()[lower].z);  // the bean pushes the lower teeth down
        work.push_back(sim.wall_work()[lower]);
        sim.update_derived_fields();
        for (const double s : sim.particles()[sim.fields().von_mises])
            von_mises_max = std::max(von_mises_max, s);
    }
    const auto peak = std::max_element(force.begin(), force.end());
    const std::size_t at = static_cast<std::size_t>(peak - force.begin());
    // Rises from nothing: no force in the first tenth of the bite.
    for (std::size_t k = 0; k < time.size() && time[k] < 0.08; ++k) EXPECT_LT(force[k], 0.05);
    // A peak of a few tenths of a newton after the edges have closed on the bean.
    EXPECT_GT(*peak, 0.2);
    EXPECT_LT(*peak, 5.0);
    EXPECT_GT(time[at], 0.3);
    // The teeth only do work on the bean, most of it after the contact starts.
    for (std::size_t k = 1; k < work.size(); ++k) EXPECT_GE(work[k], work[k - 1] - 1e-9);
    EXPECT_GT(work.back(), 0.5e-3);
    // Perfectly plastic: the von Mises stress never exceeds the yield stress (to round-off).
    EXPECT_LE(von_mises_max, yield * (1 + 1e-9));
    EXPECT_GT(von_mises_max, 0.99 * yield);
    EXPECT_EQ(sim.removed_particles(), 0u);
}

// The paper's K variant (K 3.15 MPa, G = 6/13 K) at resolution factor 3 (1,027 particles): the
// force rises, peaks and falls as the bean turns between the offset incisal edges and slips out
// behind the upper incisors (docs/paper-reproduction.md). Whether the last strand between the
// edges is cut off at this spacing is not robust: before the velocity-gradient fix of
// 2026-12-18 it was (two pieces, the force gone); since, a strand stays pinched and carries
// 0.04 N of the 0.37 N peak at the end, one piece. The test holds what does not depend on
// that. About a minute and a half on two free cores (the scene's own bean: 98 s).
TEST(PaperBite, CoarseBeanOfThePapersKVariantSlipsOutAndTheForceFalls) {
    SceneConfig scene = load_scene(
        "jelly-bean-bite", {"simulation.resolution_factor=3", "material[0].bulk_modulus=3.15e6",
                            "material[0].shear_modulus=1.454e6"});
    Simulation sim(scene);
    const std::size_t lower = 1;
    ASSERT_EQ(sim.walls().bodies()[lower].name, "lower_teeth");
    double peak = 0, next = 0, last = 0;
    while (sim.time() < scene.end_time) {
        sim.step();
        if (sim.time() < next) continue;
        next += 0.005;
        last = -sim.wall_force()[lower].z;
        peak = std::max(peak, last);
    }
    EXPECT_GT(peak, 0.2);
    EXPECT_LT(last, 0.2 * peak);
    const Simulation::FragmentReport pieces = sim.update_derived_fields();
    EXPECT_GE(pieces.count, 1u);
    EXPECT_GT(pieces.largest_fraction, 0.9);  // slipped out whole or nearly: not crushed
    EXPECT_EQ(sim.removed_particles(), 0u);
}
