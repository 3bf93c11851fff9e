#include "bolus/physics/total_lagrangian_rates.hpp"

#include <algorithm>
#include <cmath>

#include "bolus/core/parallel.hpp"
#include "bolus/physics/solid/damage.hpp"
#include "bolus/physics/solid/elastic.hpp"
#include "bolus/physics/solid/gradient_correction.hpp"
#include "bolus/physics/solid/total_lagrangian.hpp"

namespace bolus {

void TotalLagrangianRates::build_bonds(const TotalLagrangianView& v, double support,
                                       const PeriodicBox& box) {
    std::int64_t max_id = -1;
    for (const std::int32_t a : v.id) max_id = std::max<std::int64_t>(max_id, a);
    const auto ids = static_cast<std::size_t>(max_id + 1);
    index_of_.assign(ids, -1);
    for (std::size_t i = 0; i < v.id.size(); ++i) index_of_[v.id[i]] = static_cast<std::int64_t>(i);
    // The solid particles in id order, and their reference positions.
    std::vector<std::size_t> order;
    for (std::size_t a = 0; a < ids; ++a)
        if (index_of_[a] >= 0 && v.material[index_of_[a]] >= 0)
            order.push_back(static_cast<std::size_t>(index_of_[a]));
    std::vector<Vec3> X(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) X[k] = v.reference_position[order[k]];
    CellGrid grid;
    grid.build(X, support, box);
    std::vector<std::vector<std::uint32_t>> partners(order.size());
    parallel_for(order.size(), [&](std::size_t k) {
        const std::int32_t body = v.body[order[k]];
        grid.for_each_near(X[k], [&](std::uint32_t m) {
            if (m == k || v.body[order[m]] != body) return;
            const Vec3 r = box.any() ? box.separation(X[k], X[m]) : X[k] - X[m];
            if (norm2(r) < support * support)
                partners[k].push_back(static_cast<std::uint32_t>(v.id[order[m]]));
        });
        std::sort(partners[k].begin(), partners[k].end());
    });
    offsets_.assign(ids + 1, 0);
    for (std::size_t k = 0; k < order.size(); ++k)
        offsets_[v.id[order[k]] + 1] = partners[k].size();
    for (std::size_t a = 0; a < ids; ++a) offsets_[a + 1] += offsets_[a];
    partner_.resize(offsets_[ids]);
    for (std::size_t k = 0; k < order.size(); ++k)
        std::copy(partners[k].begin(), partners[k].end(),
                  partner_.begin() + static_cast<std::ptrdiff_t>(offsets_[v.id[order[k]]]));
}

void TotalLagrangianRates::evaluate(const TotalLagrangianView& v,
                                    const TotalLagrangianSettings& s) {
    const std::size_t n = v.position.size();
    std::fill(index_of_.begin(), index_of_.end(), -1);
    for (std::size_t i = 0; i < n; ++i) index_of_[v.id[i]] = static_cast<std::int64_t>(i);
    deformation_gradient_.resize(n);
    stress_times_k_.resize(n);
    velocity_gradient_.resize(n);
    acceleration_.resize(n);
    heat_.resize(n);
    scale_.assign(n, 1.0);
    const PeriodicBox& box = s.box;
    const bool periodic = box.any();
    auto separation = [&](const Vec3& a, const Vec3& b) {
        return periodic ? box.separation(a, b) : a - b;
    };
    auto intact = [&](std::size_t i) { return v.material[i] >= 0 && v.damage[i] < 1; };
    const double eta2 = 0.01 * s.h * s.h;

    visit_kernel(s.kernel, s.h, [&](const auto kernel) {
        // Pass 1: the shape matrix, F, dF/dt, L and P K of each intact solid particle.
        parallel_for(n, [&](std::size_t i) {
            deformation_gradient_[i] = Mat3::identity();
            stress_times_k_[i] = Mat3{};
            velocity_gradient_[i] = Mat3{};
            if (!intact(i)) return;
            const std::int32_t a = v.id[i];
            SymTensor3 M{};
            Mat3 A{}, B{};
            bool any = false;
            for (std::uint64_t k = offsets_[a]; k < offsets_[a + 1]; ++k) {
                const std::int64_t jj = index_of_[partner_[k]];
                if (jj < 0 || !intact(static_cast<std::size_t>(jj))) continue;
                const auto j = static_cast<std::size_t>(jj);
                const Vec3 R = separation(v.reference_position[i], v.reference_position[j]);
                const double w =
                    -v.mass[j] / v.rest_density[j] * kernel.gradient_factor(norm(R));  // >= 0
                M += w *
                     SymTensor3{R.x * R.x, R.y * R.y, R.z * R.z, R.x * R.y, R.x * R.z, R.y * R.z};
                A += w * outer(separation(v.position[i], v.position[j]), R);
                B += w * outer(v.velocity[i] - v.velocity[j], R);
                any = true;
            }
            if (!any) return;  // a particle with no intact bond carries no stress in them
            // K = M^-1, exactly where M is well conditioned (its determinant is about 0.1 at a
            // lattice corner); near-singular neighbourhoods get the floored inverse of
            // gradient_correction.hpp.
            const Mat3 Mm = to_mat3(M);
            const Mat3 K =
                determinant(Mm) > 1e-3 ? inverse(Mm) : corrected_gradient(Mat3::identity(), M);
            const Mat3 F = A * K;
            const double J = determinant(F);
            if (!(J > 0)) return;  // inverted (J <= 0): its bonds carry no stress this time
            for (int r = 0; r < 3; ++r)
                scale_[i] =
                    std::max(scale_[i], std::abs(K(r, 0)) + std::abs(K(r, 1)) + std::abs(K(r, 2)));
            deformation_gradient_[i] = F;
            velocity_gradient_[i] = (B * K) * inverse(F);
            const SymTensor3 sigma = damaged_stress(
                total_stress(v.pressure[i], symmetric_part(v.deviatoric_stress[i])), v.damage[i]);
            stress_times_k_[i] = first_piola_kirchhoff(sigma, F) * K;
        });
        // Pass 2: the forces of the bonds, the hourglass control and the artificial viscosity.
        parallel_for(n, [&](std::size_t i) {
            acceleration_[i] = Vec3{};
            heat_[i] = 0;
            if (!intact(i)) return;
            const std::int32_t a = v.id[i];
            const TotalLagrangianView::Material& mi = v.materials[v.material[i]];
            const double m_i = v.mass[i], V_i = m_i / v.rest_density[i];
            Vec3 f{};
            double heat = 0;
            for (std::uint64_t k = offsets_[a]; k < offsets_[a + 1]; ++k) {
                const std::int64_t jj = index_of_[partner_[k]];
                if (jj < 0 || !intact(static_cast<std::size_t>(jj))) continue;
                const auto j = static_cast<std::size_t>(jj);
                const TotalLagrangianView::Material& mj = v.materials[v.material[j]];
                const double m_j = v.mass[j], V_j = m_j / v.rest_density[j];
                const Vec3 R = separation(v.reference_position[i], v.reference_position[j]);
                const double r0 = norm(R);
                const double F0 = kernel.gradient_factor(r0);
                f += (V_i * V_j * F0) * ((stress_times_k_[i] + stress_times_k_[j]) * R);
                const Vec3 x_ij = separation(v.position[i], v.position[j]);
                if (s.hourglass > 0)
                    f += hourglass_force(deformation_gradient_[i], deformation_gradient_[j], R,
                                         x_ij, V_i, V_j, mi.youngs_modulus, mj.youngs_modulus,
                                         kernel.value(r0), s.hourglass);
                const Vec3 v_ij = v.velocity[i] - v.velocity[j];
                const double v_dot_r = dot(v_ij, x_ij);
                if (v_dot_r < 0) {
                    const double pi = monaghan_viscosity(
                        v_dot_r, norm2(x_ij), eta2, s.h, 0.5 * (mi.sound_speed + mj.sound_speed),
                        0.5 * (v.density[i] + v.density[j]), s.artificial_viscosity);
                    f -= (m_i * m_j * pi * F0) * x_ij;
                    heat += 0.5 * m_i * m_j * pi * F0 * v_dot_r;  // each bond is visited twice
                }
            }
            acceleration_[i] = f / m_i;
            heat_[i] = heat;
        });
    });
    heating_ = 0;
    for (const double q : heat_) heating_ += q;
    stiffness_scale_ = 1;
    for (const double k : scale_) stiffness_scale_ = std::max(stiffness_scale_, k);
}

}  // namespace bolus
