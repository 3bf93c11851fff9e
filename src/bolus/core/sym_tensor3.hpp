// SymTensor3: a symmetric 3x3 tensor in six components (stress, strain rate), the form the pair
// loops carry; Mat3 is the full matrix the particle store writes out. Principal values and axes
// come from Eigen's closed-form 3x3 solver.
#pragma once

#include <array>

#include "bolus/core/mat3.hpp"
#include "bolus/core/vec3.hpp"

namespace bolus {

struct SymTensor3 {
    double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;

    static constexpr SymTensor3 identity() { return {1, 1, 1, 0, 0, 0}; }
    static constexpr SymTensor3 diagonal(double d) { return {d, d, d, 0, 0, 0}; }
    constexpr bool operator==(const SymTensor3&) const = default;

    constexpr SymTensor3& operator+=(const SymTensor3& b) {
        xx += b.xx, yy += b.yy, zz += b.zz, xy += b.xy, xz += b.xz, yz += b.yz;
        return *this;
    }
    constexpr SymTensor3& operator-=(const SymTensor3& b) {
        xx -= b.xx, yy -= b.yy, zz -= b.zz, xy -= b.xy, xz -= b.xz, yz -= b.yz;
        return *this;
    }
    constexpr SymTensor3& operator*=(double s) {
        xx *= s, yy *= s, zz *= s, xy *= s, xz *= s, yz *= s;
        return *this;
    }
};

constexpr SymTensor3 operator+(SymTensor3 a, const SymTensor3& b) {
    return a += b;
}
constexpr SymTensor3 operator-(SymTensor3 a, const SymTensor3& b) {
    return a -= b;
}
constexpr SymTensor3 operator*(double s, SymTensor3 a) {
    return a *= s;
}
constexpr SymTensor3 operator*(SymTensor3 a, double s) {
    return a *= s;
}

// T . v
constexpr Vec3 operator*(const SymTensor3& t, const Vec3& v) {
    return {t.xx * v.x + t.xy * v.y + t.xz * v.z, t.xy * v.x + t.yy * v.y + t.yz * v.z,
            t.xz * v.x + t.yz * v.y + t.zz * v.z};
}

constexpr double trace(const SymTensor3& t) {
    return t.xx + t.yy + t.zz;
}

// T - tr(T)/3 I
constexpr SymTensor3 deviator(const SymTensor3& t) {
    const double p = trace(t) / 3;
    return {t.xx - p, t.yy - p, t.zz - p, t.xy, t.xz, t.yz};
}

// T : T, the double contraction.
constexpr double double_dot(const SymTensor3& t) {
    return t.xx * t.xx + t.yy * t.yy + t.zz * t.zz + 2 * (t.xy * t.xy + t.xz * t.xz + t.yz * t.yz);
}

// The symmetric part (A + A^T) / 2 of a full matrix.
constexpr SymTensor3 symmetric_part(const Mat3& a) {
    return {a(0, 0),
            a(1, 1),
            a(2, 2),
            0.5 * (a(0, 1) + a(1, 0)),
            0.5 * (a(0, 2) + a(2, 0)),
            0.5 * (a(1, 2) + a(2, 1))};
}

constexpr Mat3 to_mat3(const SymTensor3& t) {
    Mat3 m;
    m(0, 0) = t.xx, m(1, 1) = t.yy, m(2, 2) = t.zz;
    m(0, 1) = m(1, 0) = t.xy;
    m(0, 2) = m(2, 0) = t.xz;
    m(1, 2) = m(2, 1) = t.yz;
    return m;
}

// The adjugate (cofactor matrix) of T and T's determinant: T^-1 = adjugate / determinant.
constexpr SymTensor3 adjugate(const SymTensor3& t) {
    return {t.yy * t.zz - t.yz * t.yz, t.xx * t.zz - t.xz * t.xz, t.xx * t.yy - t.xy * t.xy,
            t.xz * t.yz - t.xy * t.zz, t.xy * t.yz - t.xz * t.yy, t.xy * t.xz - t.xx * t.yz};
}
constexpr double determinant(const SymTensor3& t, const SymTensor3& adj) {
    return t.xx * adj.xx + t.xy * adj.xy + t.xz * adj.xz;
}

// An upper bound of the largest eigenvalue (Gershgorin's discs): when it is <= 0 the tensor
// has no positive principal value and an eigen-decomposition can be skipped.
constexpr double largest_eigenvalue_bound(const SymTensor3& t) {
    const double ax = (t.xy < 0 ? -t.xy : t.xy), az = (t.xz < 0 ? -t.xz : t.xz),
                 ay = (t.yz < 0 ? -t.yz : t.yz);
    const double r0 = t.xx + ax + az, r1 = t.yy + ax + ay, r2 = t.zz + az + ay;
    return r0 > r1 ? (r0 > r2 ? r0 : r2) : (r1 > r2 ? r1 : r2);
}

// Principal values (ascending) and unit principal axes (axis[k] belongs to value[k]).
struct Principal {
    std::array<double, 3> value;
    std::array<Vec3, 3> axis;
};
Principal principal(const SymTensor3& t);

// sum_k f(value_k) axis_k axis_k^T: a tensor function applied through the principal frame.
SymTensor3 from_principal(const std::array<double, 3>& value, const std::array<Vec3, 3>& axis);

// The principal values, descending (lambda_1 >= lambda_2 >= lambda_3), in closed form (Smith
// 1961).
std::array<double, 3> principal_values(const SymTensor3& t);
// cos(acos(x) / 3) for x in [-1, 1], as principal_values takes it.
double cos_third_acos(double x);

// The tensile (positive) part of T, sum over lambda_k > 0 of lambda_k n_k (x) n_k, without its
// axes: T itself where every value is positive; else through the spectral projector of the
// value set apart, P_k = (T - lambda_l I)(T - lambda_m I) / ((lambda_k - lambda_l)(lambda_k -
// lambda_m)): lambda_1 P_1 where only lambda_1 is positive, T - lambda_3 P_3 where only
// lambda_3 is not. The values on the two sides of zero are never closer than lambda_1, so the
// division's error is at most about 1e-16 |T|^2 / lambda_1; where lambda_1 is below 1e-6 |T|
// (and that bound no longer small) the axes are taken from principal(). About a third of the
// time of principal() and from_principal() (the artificial stress and the damaged stress of
// every tensile particle, every step).
SymTensor3 positive_part(const SymTensor3& t);

}  // namespace bolus
