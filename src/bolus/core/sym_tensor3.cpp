#include "bolus/core/sym_tensor3.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bolus {

Principal principal(const SymTensor3& t) {
    Eigen::Matrix3d m;
    m << t.xx, t.xy, t.xz, t.xy, t.yy, t.yz, t.xz, t.yz, t.zz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(m);  // closed form (Smith's trigonometric method), ascending values
    Principal p;
    for (int k = 0; k < 3; ++k) {
        p.value[k] = solver.eigenvalues()(k);
        const auto v = solver.eigenvectors().col(k);
        p.axis[k] = {v(0), v(1), v(2)};
    }
    return p;
}

SymTensor3 from_principal(const std::array<double, 3>& value, const std::array<Vec3, 3>& axis) {
    SymTensor3 r;
    for (int k = 0; k < 3; ++k) {
        const Vec3& n = axis[k];
        const double s = value[k];
        r += SymTensor3{s * n.x * n.x, s * n.y * n.y, s * n.z * n.z,
                        s * n.x * n.y, s * n.x * n.z, s * n.y * n.z};
    }
    return r;
}

// cos(acos(x) / 3) for x in [-1, 1], without the two trigonometric calls (a particle in
// tension takes one per evaluation): the root in [1/2, 1] of 4 c^3 - 3 c = x, the triple-angle
// formula. A polynomial in s = sqrt(1 + x) starts it (c = 1/2 + s / sqrt(6) + ... near x = -1,
// where two roots meet; fitted by least squares over [0, sqrt(2)], within 4e-5 of the root)
// and two Newton steps finish it, within 1e-14 over the whole range
// (`SymTensor3.CosThirdAcosMatchesTheTrigonometricForm`).
double cos_third_acos(double x) {
    const double s = std::sqrt(1 + x);
    double c =
        0.5 +
        s * (0.4082482904638630 +
             s * (-0.05458637912044075 + s * (0.015070909594584972 + s * -0.002710446563764381)));
    for (int k = 0; k < 2; ++k) {
        const double slope = 12 * c * c - 3;
        if (!(slope > 0)) break;  // c = 1/2: x = -1, the guess is exact
        c -= (4 * c * c * c - 3 * c - x) / slope;
    }
    return c;
}

std::array<double, 3> principal_values(const SymTensor3& t) {
    const double q = (t.xx + t.yy + t.zz) / 3;
    const double dx = t.xx - q, dy = t.yy - q, dz = t.zz - q;
    const double off = t.xy * t.xy + t.xz * t.xz + t.yz * t.yz;
    const double p2 = (dx * dx + dy * dy + dz * dz + 2 * off) / 6;
    if (p2 <= 0) return {q, q, q};
    const double p = std::sqrt(p2);
    // det(T - q I) / (2 p^3) = cos(3 phi). Where two values nearly coincide (cos(3 phi) near
    // +-1) acos loses half the digits of phi, but the pair's sum and product, which is all that
    // positive_part uses of them, stay accurate.
    const double det = dx * (dy * dz - t.yz * t.yz) - t.xy * (t.xy * dz - t.yz * t.xz) +
                       t.xz * (t.xy * t.yz - dy * t.xz);
    const double c = cos_third_acos(std::clamp(det / (2 * p2 * p), -1.0, 1.0));  // cos phi
    const double sin_phi = std::sqrt(std::max(1 - c * c, 0.0));
    const double l1 = q + 2 * p * c;
    // cos(phi + 2 pi / 3) = -cos(phi) / 2 - sin(phi) sqrt(3) / 2
    const double l3 = q - p * (c + std::numbers::sqrt3 * sin_phi);
    return {l1, 3 * q - l1 - l3, l3};
}

namespace {
// (T - a I)(T - b I) = T^2 - (a + b) T + a b I.
SymTensor3 projector_numerator(const SymTensor3& t, double a, double b) {
    const SymTensor3 t2{
        t.xx * t.xx + t.xy * t.xy + t.xz * t.xz, t.xy * t.xy + t.yy * t.yy + t.yz * t.yz,
        t.xz * t.xz + t.yz * t.yz + t.zz * t.zz, t.xx * t.xy + t.xy * t.yy + t.xz * t.yz,
        t.xx * t.xz + t.xy * t.yz + t.xz * t.zz, t.xy * t.xz + t.yy * t.yz + t.yz * t.zz};
    return t2 - (a + b) * t + SymTensor3::diagonal(a * b);
}
}  // namespace

SymTensor3 positive_part(const SymTensor3& t) {
    const auto [l1, l2, l3] = principal_values(t);
    if (l1 <= 0) return {};
    if (l3 > 0) return t;
    if (l1 < 1e-6 * std::max(l1, -l3)) {
        Principal p = principal(t);
        for (double& v : p.value) v = std::max(v, 0.0);
        return from_principal(p.value, p.axis);
    }
    if (l2 <= 0) return (l1 / ((l1 - l2) * (l1 - l3))) * projector_numerator(t, l2, l3);
    return t - (l3 / ((l3 - l1) * (l3 - l2))) * projector_numerator(t, l1, l2);
}

}  // namespace bolus
