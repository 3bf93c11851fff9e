// Linear blend skinning of a deforming wall (the tongue) to a chain of spherical joints.
//
// Joints j_0 (the root) ... j_{n-1} along the body's midline; bone k runs from j_k to j_{k+1}
// (the last to the tip). Joint k rotates everything beyond it about its rest position by R_k(t),
// so bone k moves by the affine map composed down the chain
//   T_k(x) = T_{k-1}(R_k (x - j_k) + j_k),   T_{-1} = identity,
//   i.e. A_k = A_{k-1} R_k,  b_k = A_{k-1} (j_k - R_k j_k) + b_{k-1},  T_k(x) = A_k x + b_k.
// A vertex with rest position x and weights w_k (sum 1) goes to (Magnenat-Thalmann et al. 1988,
// "Joint-dependent local deformations for hand animation and object grasping", Graphics
// Interface; the "linear blend" of Lewis et al. 2000, SIGGRAPH):
//   x'(t) = sum_k w_k T_k(t)(x),   v(t) = sum_k w_k (A'_k x + b'_k),
// with the exact time derivatives A'_k, b'_k of the chain from the joint angles' analytic rates
// (R = Rz Ry Rx, so R' = Rz' Ry Rx + Rz Ry' Rx + Rz Ry Rx', Ra' = a' [e_a]x Ra), never a
// finite difference. At the rest pose (all angles 0) every T_k is the identity.
//
// Weights from the bones: w_k proportional to 1 / (d_k + eps)^p, d_k the distance from the rest
// vertex to bone k's segment, eps = 1e-3 of the skeleton's length, normalised (p = 4 by
// default: a vertex follows its nearest bone, blending smoothly across the joints).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "bolus/core/mat3.hpp"
#include "bolus/core/vec3.hpp"
#include "bolus/motion/profile.hpp"
#include "bolus/scene/scene_config.hpp"

namespace bolus {

// Bone k's affine map at one time and its time derivative.
struct BoneTransform {
    Mat3 A = Mat3::identity(), A_rate{};
    Vec3 b{0, 0, 0}, b_rate{0, 0, 0};
    Vec3 apply(const Vec3& x) const { return A * x + b; }
    Vec3 velocity(const Vec3& x) const { return A_rate * x + b_rate; }
};

// Weights of `vertices` (rest positions) to the bones of `joints` ending at `tip`: one row of
// joints.size() weights per vertex, each row summing to 1.
std::vector<double> bone_weights(std::span<const Vec3> joints, const Vec3& tip,
                                 std::span<const Vec3> vertices, double power);

class SkinnedMotion {
  public:
    // Throws InputError for fewer than one joint, angle profiles not one triple per joint, a
    // non-finite joint, a bone of zero length, or weight_power <= 0.
    SkinnedMotion(const SkinConfig& config, std::span<const Vec3> rest_vertices);

    std::vector<BoneTransform> bones(double t) const;
    // Positions and velocities of every vertex at time t (x and v sized like the rest mesh).
    void deform(double t, std::span<const Vec3> rest, std::span<Vec3> x, std::span<Vec3> v) const;
    // Where the joints are at time t (joint k moves with bone k-1; the root is fixed).
    std::vector<Vec3> joint_positions(double t) const;
    bool moving() const;
    std::size_t joint_count() const { return joints_.size(); }
    std::span<const double> weights() const { return weights_; }

  private:
    std::vector<Vec3> joints_;
    Vec3 tip_;
    std::vector<std::array<Profile, 3>> angles_;
    std::vector<double> weights_;  // vertex-major, joint_count() per vertex
};

}  // namespace bolus
