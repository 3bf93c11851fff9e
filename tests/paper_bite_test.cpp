// The paper's jelly-bean bite (experiment 2) at a coarse resolution (resolution factor 4,
// about 440 particles, dx = 0.96 mm), the whole 0.8 s: the occlusal force on the lower teeth
// rises from zero as the incisal edges close on the bean, peaks at a few tenths of a newton in
// the second half of the bite and falls towards zero as the bean is cut in two (the paper:
// "a decline to about zero as the bean is cut into two pieces"); the work done by the teeth only
// grows; the von Mises stress is capped at the yield stress; no more than a crumb leaves the
// mouth. About half a minute on two cores.
//
// The cut needs the scene's incisal clearance of 0.3 mm (scenes/paper/jelly-bean-bite.toml):
// through the mouth's default 1 mm, more than the kernel support at these spacings, a strand
// stays in the gap and keeps the two sides bonded, and the force stays at half its peak. With
// the scene's contact (friction holding the bean in the bite) and failure strain, the strand
// tears: measured 2026-12-24, a peak of 0.79 N at 0.45 s and two pieces (80 / 20 %) from 0.74 s;
// with the scene's smoothed artificial stress (2026-12-25, its sums still in double) 0.83 N at
// 0.45 s and two pieces (80 / 20 %) from 0.73 s, one particle removed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "bolus/scene/builtin_scenes.hpp"
#include "bolus/sim/simulation.hpp"

using namespace bolus;

TEST(PaperBite, CoarseJellyBeanForceRisesPeaksAndFallsAsTheBeanIsCut) {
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
    // Cut: the force falls towards zero and the bean ends in two pieces (or more, with a crumb),
    // most of it in one (the edges cut a piece off the end they close on).
    EXPECT_LT(force.back(), 0.1 * *peak);
    const Simulation::FragmentReport pieces = sim.update_derived_fields();
    EXPECT_GE(pieces.count, 2u);
    EXPECT_GT(pieces.largest_fraction, 0.5);
    // At most a crumb leaves: with the smoothed artificial stress one torn particle of the
    // strand, pinched between the passing edges, is thrown out of the domain (2026-12-25).
    EXPECT_LE(sim.removed_particles(), sim.particles().size() / 100);
}

// The paper's K variant (K 3.15 MPa, G = 6/13 K) at resolution factor 3 (1,039 particles): the
// scene's contact (Coulomb friction against the teeth, the wall viscosity on the normals alone,
// the bean moving with the jaw at t = 0) holds the bean between the edges, where the paper's
// contact let the offset edges push it out of the bite, its force under 0.04 N by 0.62-0.67 s
// (docs/paper-reproduction.md, "What holds the bean"). Held, the force at 0.7 s is still a large
// part of its peak. About a minute and a half on two free cores.
TEST(PaperBite, CoarseBeanOfThePapersKVariantIsHeldInTheBite) {
    SceneConfig scene = load_scene(
        "jelly-bean-bite", {"simulation.resolution_factor=3", "material[0].bulk_modulus=3.15e6",
                            "material[0].shear_modulus=1.454e6"});
    Simulation sim(scene);
    const std::size_t lower = 1;
    ASSERT_EQ(sim.walls().bodies()[lower].name, "lower_teeth");
    double peak = 0, next = 0, at_0_7 = -1;
    while (sim.time() < scene.end_time) {
        sim.step();
        if (sim.time() < next) continue;
        next += 0.005;
        const double force = -sim.wall_force()[lower].z;
        peak = std::max(peak, force);
        if (at_0_7 < 0 && sim.time() >= 0.7) at_0_7 = force;
    }
    EXPECT_GT(peak, 0.2);
    EXPECT_GT(at_0_7, 0.3 * peak) << "peak " << peak;
    EXPECT_LE(sim.removed_particles(), sim.particles().size() / 100);  // a crumb at most
}
