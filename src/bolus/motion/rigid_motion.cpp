#include "bolus/motion/rigid_motion.hpp"

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus {

// Declared in scene/scene_config.hpp: a motion moves when any of its profiles is not constant.
bool MotionConfig::moving() const {
    if (angle.kind != ProfileConfig::Kind::constant) return true;
    for (const auto& d : translation)
        if (d.kind != ProfileConfig::Kind::constant) return true;
    return false;
}

RigidMotion::RigidMotion(const MotionConfig& config) : pivot_(config.pivot), angle_(config.angle) {
    if (!is_finite(config.pivot))
        throw InputError(fmt::format("motion: pivot ({}, {}, {}) is not finite", config.pivot.x,
                                     config.pivot.y, config.pivot.z));
    const double length = norm(config.axis);
    const bool never_rotates = angle_.is_constant() && angle_.value(0) == 0;
    if (!(length > 0) || !std::isfinite(length)) {
        if (!never_rotates)
            throw InputError(fmt::format(
                "motion: the rotation axis ({}, {}, {}) has no direction, but the angle {}",
                config.axis.x, config.axis.y, config.axis.z,
                angle_.is_constant() ? "is not 0" : "changes in time"));
        axis_ = Vec3{0, 0, 1};  // unused: the angle is 0 at every time
    } else {
        axis_ = config.axis / length;
    }
    for (int i = 0; i < 3; ++i) translation_[i] = Profile(config.translation[i]);
}

Vec3 RigidMotion::translation(double t) const {
    return {translation_[0].value(t), translation_[1].value(t), translation_[2].value(t)};
}

Vec3 RigidMotion::translational_velocity(double t) const {
    return {translation_[0].rate(t), translation_[1].rate(t), translation_[2].rate(t)};
}

Pose RigidMotion::pose(double t) const {
    return Pose{rotation_about_axis(axis_, angle_.value(t)), pivot_, translation(t)};
}

Vec3 RigidMotion::velocity_of(Vec3 x_current, double t) const {
    return cross(angular_velocity(t), x_current - (pivot_ + translation(t))) +
           translational_velocity(t);
}

bool RigidMotion::moving() const {
    if (!angle_.is_constant()) return true;
    for (const auto& d : translation_)
        if (!d.is_constant()) return true;
    return false;
}

}  // namespace bolus
