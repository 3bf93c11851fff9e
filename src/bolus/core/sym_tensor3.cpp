#include "bolus/core/sym_tensor3.hpp"

#include <Eigen/Eigenvalues>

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

}  // namespace bolus
