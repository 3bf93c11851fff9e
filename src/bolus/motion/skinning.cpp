#include "bolus/motion/skinning.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "bolus/core/error.hpp"

namespace bolus {
namespace {

// [e]x: the cross-product matrix of a unit axis.
Mat3 cross_matrix(const Vec3& e) {
    Mat3 m{};
    m(0, 1) = -e.z;
    m(0, 2) = e.y;
    m(1, 0) = e.z;
    m(1, 2) = -e.x;
    m(2, 0) = -e.y;
    m(2, 1) = e.x;
    return m;
}

double distance_to_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double t = std::clamp(dot(p - a, ab) / dot(ab, ab), 0.0, 1.0);
    return norm(p - (a + t * ab));
}

constexpr std::array<Vec3, 3> kAxes{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};

}  // namespace

std::vector<double> bone_weights(std::span<const Vec3> joints, const Vec3& tip,
                                 std::span<const Vec3> vertices, double power) {
    const std::size_t n = joints.size();
    double length = 0;
    for (std::size_t k = 0; k < n; ++k)
        length += norm((k + 1 < n ? joints[k + 1] : tip) - joints[k]);
    const double eps = 1e-3 * length;
    std::vector<double> w(vertices.size() * n);
    for (std::size_t v = 0; v < vertices.size(); ++v) {
        double sum = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double d =
                distance_to_segment(vertices[v], joints[k], k + 1 < n ? joints[k + 1] : tip);
            w[v * n + k] = std::pow(1.0 / (d + eps), power);
            sum += w[v * n + k];
        }
        for (std::size_t k = 0; k < n; ++k) w[v * n + k] /= sum;
    }
    return w;
}

SkinnedMotion::SkinnedMotion(const SkinConfig& config, std::span<const Vec3> rest_vertices)
    : joints_(config.joints), tip_(config.tip) {
    if (joints_.empty()) throw InputError("skin: needs at least one joint");
    if (config.angles.size() != joints_.size())
        throw InputError(fmt::format("skin: {} joints but {} joint angle triples", joints_.size(),
                                     config.angles.size()));
    if (!(config.weight_power > 0))
        throw InputError(
            fmt::format("skin: weight_power {} must be positive", config.weight_power));
    for (std::size_t k = 0; k < joints_.size(); ++k) {
        if (!is_finite(joints_[k]))
            throw InputError(fmt::format("skin: joint {} is not finite", k));
        const Vec3 end = k + 1 < joints_.size() ? joints_[k + 1] : tip_;
        if (!is_finite(end) || !(norm(end - joints_[k]) > 0))
            throw InputError(fmt::format("skin: bone {} (joint {} to the {}) has no length", k, k,
                                         k + 1 < joints_.size() ? "next joint" : "tip"));
    }
    for (const auto& triple : config.angles)
        angles_.push_back({Profile(triple[0]), Profile(triple[1]), Profile(triple[2])});
    weights_ = bone_weights(joints_, tip_, rest_vertices, config.weight_power);
}

std::vector<BoneTransform> SkinnedMotion::bones(double t) const {
    std::vector<BoneTransform> out(joints_.size());
    BoneTransform parent;  // identity, at rest
    for (std::size_t k = 0; k < joints_.size(); ++k) {
        // R = Rz Ry Rx and its rate.
        std::array<Mat3, 3> r, r_rate;
        for (int a = 0; a < 3; ++a) {
            const double angle = angles_[k][a].value(t);
            r[a] = rotation_about_axis(kAxes[a], angle);
            r_rate[a] = angles_[k][a].rate(t) * (cross_matrix(kAxes[a]) * r[a]);
        }
        const Mat3 R = r[2] * r[1] * r[0];
        const Mat3 R_rate =
            r_rate[2] * r[1] * r[0] + r[2] * r_rate[1] * r[0] + r[2] * r[1] * r_rate[0];
        const Vec3& j = joints_[k];
        BoneTransform bone;
        bone.A = parent.A * R;
        bone.A_rate = parent.A_rate * R + parent.A * R_rate;
        const Vec3 offset = j - R * j;
        bone.b = parent.A * offset + parent.b;
        bone.b_rate = parent.A_rate * offset - parent.A * (R_rate * j) + parent.b_rate;
        out[k] = bone;
        parent = bone;
    }
    return out;
}

void SkinnedMotion::deform(double t, std::span<const Vec3> rest, std::span<Vec3> x,
                           std::span<Vec3> v) const {
    const auto bone = bones(t);
    const std::size_t n = joints_.size();
    for (std::size_t i = 0; i < rest.size(); ++i) {
        Vec3 p{0, 0, 0}, u{0, 0, 0};
        for (std::size_t k = 0; k < n; ++k) {
            const double w = weights_[i * n + k];
            if (w < 1e-12) continue;
            p += w * bone[k].apply(rest[i]);
            u += w * bone[k].velocity(rest[i]);
        }
        x[i] = p;
        v[i] = u;
    }
}

std::vector<Vec3> SkinnedMotion::joint_positions(double t) const {
    const auto bone = bones(t);
    std::vector<Vec3> out(joints_.size());
    for (std::size_t k = 0; k < joints_.size(); ++k)
        out[k] = k == 0 ? joints_[0] : bone[k - 1].apply(joints_[k]);
    return out;
}

bool SkinnedMotion::moving() const {
    for (const auto& triple : angles_)
        for (const auto& p : triple)
            if (!p.is_constant()) return true;
    return false;
}

}  // namespace bolus
