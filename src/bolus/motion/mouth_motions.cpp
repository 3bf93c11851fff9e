#include "bolus/motion/mouth_motions.hpp"

#include <numbers>

namespace bolus {
namespace {
constexpr double deg = std::numbers::pi / 180;

// value + amplitude sin(2 pi t / period + phase) with phase pi/2: value + amplitude cos(wt).
ProfileConfig one_plus_cos(double amplitude, double period) {
    ProfileConfig p;
    p.kind = ProfileConfig::Kind::sinusoid;
    p.value = amplitude;
    p.amplitude = amplitude;
    p.period = period;
    p.phase = std::numbers::pi / 2;
    return p;
}
}  // namespace

MotionConfig bite_motion(const Vec3& hinge_point, const Vec3& hinge_axis, double opening_sign,
                         double gape_rad, double duration) {
    MotionConfig m;
    m.pivot = hinge_point;
    m.axis = hinge_axis;
    m.angle.kind = ProfileConfig::Kind::ramp;
    m.angle.value = opening_sign * gape_rad;
    m.angle.rate = -opening_sign * gape_rad / duration;
    m.angle.start_time = 0;
    m.angle.end_time = duration;
    return m;
}

MotionConfig chewing_motion(const ChewingCycle& c) {
    MotionConfig m;
    m.translation[0] = one_plus_cos(c.mediolateral, c.period);
    m.translation[1] = one_plus_cos(c.anteroposterior, c.period);
    m.translation[2] = one_plus_cos(-c.vertical, c.period);
    m.translation[2].value -= c.stop_gap;
    return m;
}

// Joint 0 is the root (the back of the tongue), joint 3 near the tip. Angles in degrees about
// x (positive lifts the part in front: +y towards +z), y (roll) and z (positive swings the
// part in front towards the subject's left, -x).
const std::vector<TongueKey>& tongue_stir_keys() {
    static const std::vector<TongueKey> keys = [] {
        struct Row {
            double time, pitch1, pitch23, yaw1, yaw2;
        };
        // time  pitch of joint 1, of joints 2 and 3, yaw of joint 1, of joint 2
        const Row rows[] = {
            {0.00, 0, 0, 0, 0},        // at rest, above the saliva
            {0.15, -4, -12, 10, 6},    // the tip dips in on the left
            {0.40, 2, -10, -10, -6},   // sweeps right and back (the tip curls back up)
            {0.60, -6, -20, -12, -6},  // dips deeper on the right
            {0.80, -6, -20, 12, 6},    // and on the left
            {1.00, 6, 8, 0, 0},        // rises out
        };
        std::vector<TongueKey> out;
        for (const Row& r : rows) {
            TongueKey k{r.time, {}};
            k.angles[1] = {r.pitch1 * deg, 0, r.yaw1 * deg};
            k.angles[2] = {r.pitch23 * deg, 0, r.yaw2 * deg};
            k.angles[3] = {r.pitch23 * deg, 0, 0};
            out.push_back(k);
        }
        return out;
    }();
    return keys;
}

std::vector<std::array<ProfileConfig, 3>> tongue_stir_angles(double start, double duration) {
    const auto& keys = tongue_stir_keys();
    std::vector<std::array<ProfileConfig, 3>> out(4);
    for (std::size_t j = 0; j < 4; ++j)
        for (std::size_t a = 0; a < 3; ++a) {
            ProfileConfig& p = out[j][a];
            bool constant = true;
            for (const auto& k : keys) constant = constant && k.angles[j][a] == 0;
            if (constant) continue;
            p.kind = ProfileConfig::Kind::keyframes;
            for (const auto& k : keys) {
                p.key_times.push_back(start + k.time * duration);
                p.key_values.push_back(k.angles[j][a]);
            }
        }
    return out;
}

}  // namespace bolus
