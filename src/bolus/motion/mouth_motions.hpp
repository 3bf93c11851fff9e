// The paper's prescribed motions of the mouth, as motion and skin configurations.
//
// Jaw (lower teeth and gums, one rigid body), in the mouth frame (+x the subject's right, +y
// anterior, +z up):
//  - bite (paper experiments 2 and 4): a rotation about the temporomandibular (hinge) axis in
//    the sagittal plane, from open by `gape` to closed, at a constant rate over `duration`
//    (the paper gives 8 degrees over 0.8 s; it does not give the profile within the stroke, and
//    a constant rate is the simplest choice). Opening is the rotation that lowers the incisors.
//  - chewing (experiments 3 and 5): a periodic translation; vertical amplitude A_z, and antero-
//    posterior A_y and medio-lateral A_x at 180 degrees to it (paper: 4, 1.5 and 0.5 mm, period
//    1 s). Each component is a (1 + cos) cycle that starts open and closes at half a period:
//      z(t) = -A_z (1 + cos wt),  y(t) = A_y (1 + cos wt) (opening goes forward),
//      x(t) = A_x (1 + cos wt) (towards the working side, +x for the right molars),
//    so the teeth meet (zero displacement) at t = T/2, 3T/2, ... and the gap is 2 A_z at t = 0;
//    with a stop gap g, z(t) = -g - A_z (1 + cos wt): the jaw closes to g short of occlusion.
//    "Amplitude 4 mm" is read as the sinusoid's amplitude: an 8 mm opening at the start, which
//    with a 7 mm food gives the paper's "no force for the first 0.1 s".
// Tongue (experiment 1): joint-angle keyframes for a four-joint skin (skinning.hpp): after
// `start`, over `duration`, the tip dips into the saliva on the left, sweeps right and back,
// dips deeper on the right and then the left, and rises out (the paper's description; its
// angles are not given, so these are a choice, in tongue_stir_keys()).
#pragma once

#include <array>
#include <vector>

#include "bolus/core/vec3.hpp"
#include "bolus/scene/scene_config.hpp"

namespace bolus {

// Rotation about the unit `hinge_axis` through `hinge_point` by `opening_sign * gape` at t = 0
// to 0 at `duration`; opening_sign (+1 or -1) is the sign of the rotation that lowers the
// incisors about that axis.
MotionConfig bite_motion(const Vec3& hinge_point, const Vec3& hinge_axis, double opening_sign,
                         double gape_rad, double duration);

struct ChewingCycle {
    double vertical = 4e-3;           // A_z, m
    double anteroposterior = 1.5e-3;  // A_y, m
    double mediolateral = 0.5e-3;     // A_x, m, towards +x
    double period = 1;                // s
    double stop_gap = 0;              // m: the jaw stays this far below occlusion
};
MotionConfig chewing_motion(const ChewingCycle& cycle);

// One keyframe of the tongue: joint angles (radians) about x, y, z for each of four joints.
struct TongueKey {
    double time;  // fraction of the stroke, 0 to 1
    std::array<std::array<double, 3>, 4> angles;
};
const std::vector<TongueKey>& tongue_stir_keys();

// Angle profiles for the four joints: held at rest until `start`, then the keys over
// `duration`, then held at the last key.
std::vector<std::array<ProfileConfig, 3>> tongue_stir_angles(double start, double duration);

}  // namespace bolus
