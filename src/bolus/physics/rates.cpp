#include "bolus/physics/rates.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>

#include "bolus/core/parallel.hpp"
#include "bolus/geometry/closest_point.hpp"
#include "bolus/physics/fluid_pair.hpp"

namespace bolus {
namespace {

struct Flags {
    bool periodic, diffusion, xsph;
};

// Adds one particle's reaction on wall body `body` to the thread's totals: the torque about
// the body's torque point p is sum (x_k - p) x F_k = moment - p x force. Values, not
// references, so the caller's sums stay in registers.
inline void add_reaction(RateWorkspace::Accumulator& acc, std::uint32_t body, Vec3 force,
                         Vec3 moment, const std::vector<Vec3>& torque_points) {
    if (body == UINT32_MAX) return;
    acc.force[body] += force;
    acc.torque[body] += moment - cross(torque_points[body], force);
}

template <SmoothingKernel K, bool Periodic, bool Diffusion, bool Xsph>
void evaluate(const K kernel, const ParticleView& p, const NeighbourLists& pairs, const WallView& w,
              const NeighbourLists& wall_pairs, const RateSettings& s, Rates& out,
              RateWorkspace& work) {
    const double support2 = kernel.support() * kernel.support();
    const double eta2 = 0.01 * s.h * s.h;
    const double xi = K::cleary_xi;
    const double dx = s.spacing;
    const double diffusion = s.density_diffusion * s.h * s.sound_speed;
    const double tangential_reach2 = 4 * dx * dx;  // the tangential weight's support, squared
    const TangentialKernel tangential(dx);
    const std::size_t n = p.position.size();
    const int threads = omp_get_max_threads();

    std::vector<RateWorkspace::PairState>& state = work.state;
    state.resize(n);
    parallel_for(n, [&](std::size_t i) {
        const double rho = p.density[i];
        state[i] = {p.position[i], p.velocity[i], p.pressure[i] / (rho * rho),
                    rho,           p.mass[i],     p.viscosity[i]};
    });
    std::vector<RateWorkspace::Accumulator>& sums = work.sums;
    sums.resize(threads);

#pragma omp parallel
    {
        const int tid = omp_get_thread_num();
        RateWorkspace::Accumulator& acc = sums[tid];
        acc.acceleration.assign(n, Vec3{});
        acc.density_rate.assign(n, 0.0);
        if constexpr (Xsph) acc.drift.assign(n, Vec3{});
        acc.force.assign(w.body_count, Vec3{});
        acc.torque.assign(w.body_count, Vec3{});
        Vec3* const a = acc.acceleration.data();
        double* const drho = acc.density_rate.data();

#pragma omp for schedule(static) nowait
        for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const RateWorkspace::PairState si = state[i];
            Vec3 a_i{}, drift_i{};
            double drho_i = 0;

            for (const std::uint32_t j : pairs.of(i)) {
                const RateWorkspace::PairState& sj = state[j];
                const Vec3 r = Periodic ? s.box.separation(si.x, sj.x) : si.x - sj.x;
                const double r2 = norm2(r);
                if (r2 >= support2) continue;
                const double F = kernel.gradient_factor(std::sqrt(r2));  // grad_a W = r F
                const Vec3 vij = si.v - sj.v;
                const double v_dot_r = dot(vij, r);
                // eq. 1, for both: v_ji . grad_b W_ba = v_ij . grad_a W_ab
                const double continuity = v_dot_r * F;
                drho_i += sj.m * continuity;
                drho[j] += si.m * continuity;
                if constexpr (Diffusion) {
                    // delta-SPH (Antuono et al. 2010): delta h c sum_b V_b psi_ab . grad_a W,
                    // psi_ab = 2 (rho_b - rho_a) (x_b - x_a) / (r^2 + eta^2): it diffuses,
                    // lowering the denser particle of a pair (F < 0).
                    const double d = -2 * diffusion * (sj.rho - si.rho) * r2 * F / (r2 + eta2);
                    drho_i += sj.m / sj.rho * d;
                    drho[j] -= si.m / si.rho * d;
                }
                // eq. 2: the bracket is symmetric in a and b, grad_b W_ba = -grad_a W_ab.
                const double mu_pair =
                    si.mu == sj.mu ? 2 * si.mu : cleary_pair_viscosity(si.mu, sj.mu);
                const double bracket = momentum_bracket(si.p_over_rho2, sj.p_over_rho2, si.rho,
                                                        sj.rho, mu_pair, xi, v_dot_r, r2, eta2);
                const Vec3 push = (bracket * F) * r;
                a_i -= sj.m * push;
                a[j] += si.m * push;
                if constexpr (Xsph) {
                    const double wgt = 2 * kernel.value(std::sqrt(r2)) / (si.rho + sj.rho);
                    drift_i -= (sj.m * wgt) * vij;
                    acc.drift[j] += (si.m * wgt) * vij;
                }
            }

            // Walls: penalty for the pressure term, eq. 2's viscous term with the wall's velocity.
            const double rho0_i = p.rest_density[i];
            const double wall_viscosity = 2 * si.mu;  // 4 mu mu / (mu + mu)
            // This particle's reaction on the current wall body: the force and its moment
            // about the origin, sum x_k x F_k (moved to the body's torque point when added).
            std::uint32_t body = UINT32_MAX;
            Vec3 body_force{}, body_moment{};
            for (const std::uint32_t k : wall_pairs.of(i)) {
                const Vec3 r =
                    Periodic ? s.box.separation(si.x, w.position[k]) : si.x - w.position[k];
                const double r2 = norm2(r);
                if (r2 >= support2) continue;
                const Vec3 nk = w.normal[k];
                const double d = dot(r, nk);
                Vec3 a_wall{};
                const double t2 = std::max(r2 - d * d, 0.0);
                // Only the first layer is in the penalty's range: test that before any root.
                if (d < s.penalty.range && d > -0.5 * s.penalty.range && t2 < tangential_reach2) {
                    const double t = std::sqrt(t2);
                    const auto [w2, w2_slope] = tangential.at(t);
                    const double weight = w.area[k] * w2;
                    // The distance to the sample's own triangle, not to its plane: beside a
                    // convex edge (fluid going round a tooth or a paddle) the plane passes
                    // through the particle but the face is a distance away.
                    // Within the sample's edge clearance the particle is over the triangle
                    // and the closest point need not be found.
                    double distance = d;
                    Vec3 away = nk;
                    if (t >= w.edge_clearance[k]) {
                        const std::uint32_t b = w.body[k];
                        const auto& tri = w.triangles[b][w.triangle[k]];
                        const auto& v = w.vertices[b];
                        const Vec3 c =
                            closest_point_on_triangle(si.x, v[tri[0]], v[tri[1]], v[tri[2]]);
                        const double gap2 = norm2(si.x - c);
                        if (gap2 - d * d > 1e-6 * s.penalty.range * s.penalty.range) {
                            // Beside the face: the push is along the gradient of the distance,
                            // away from the nearest edge or corner.
                            distance = std::sqrt(gap2);
                            away = (si.x - c) / distance;
                        }
                    }
                    const PenaltyValue pv = penalty_value(distance, s.penalty);
                    a_wall = (pv.acceleration * weight) * away;
                    // The tangential part of the potential's gradient (wall_penalty.hpp).
                    if (t > 1e-12 * dx) {
                        const Vec3 t_hat = (r - d * nk) / t;
                        a_wall -= (pv.potential * w.area[k] * w2_slope) * t_hat;
                    }
                }
                if (wall_viscosity > 0) {
                    const double F = kernel.gradient_factor(std::sqrt(r2));
                    const double m_k = rho0_i * w.area[k] * dx;
                    const double v_dot_r = dot(si.v - w.velocity[k], r);
                    a_wall += (m_k * xi * wall_viscosity * v_dot_r * F /
                               (si.rho * rho0_i * (r2 + eta2))) *
                              r;
                }
                a_i += a_wall;
                // The reaction on the wall body, summed here and added to the thread's totals
                // once per body and particle: a write per pair would bounce the totals' cache
                // line between the threads.
                const std::uint32_t b = w.body[k];
                if (b != body) {
                    add_reaction(acc, body, body_force, body_moment, w.torque_points);
                    body = b;
                    body_force = body_moment = Vec3{};
                }
                const Vec3 reaction = -si.m * a_wall;
                body_force += reaction;
                body_moment += cross(w.position[k], reaction);
            }
            add_reaction(acc, body, body_force, body_moment, w.torque_points);
            a[i] += a_i;
            drho[i] += drho_i;
            if constexpr (Xsph) acc.drift[i] += drift_i;
        }
    }

    // Add the thread buffers in thread order.
    parallel_for(n, [&](std::size_t i) {
        Vec3 a = s.gravity;
        double d = 0;
        Vec3 drift{};
        for (int t = 0; t < threads; ++t) {
            a += sums[t].acceleration[i];
            d += sums[t].density_rate[i];
            if constexpr (Xsph) drift += sums[t].drift[i];
        }
        out.acceleration[i] = a;
        out.density_rate[i] = d;
        if constexpr (Xsph) out.xsph_drift[i] = s.xsph * drift;
    });
    out.wall_force.assign(w.body_count, Vec3{});
    out.wall_torque.assign(w.body_count, Vec3{});
    for (int t = 0; t < threads; ++t)
        for (std::size_t b = 0; b < w.body_count; ++b) {
            out.wall_force[b] += sums[t].force[b];
            out.wall_torque[b] += sums[t].torque[b];
        }
}

template <SmoothingKernel K, bool... B>
void dispatch(const K& kernel, Flags f, auto&&... args) {
    if constexpr (sizeof...(B) == 3) {
        evaluate<K, B...>(kernel, args...);
    } else {
        const bool flag =
            sizeof...(B) == 0 ? f.periodic : (sizeof...(B) == 1 ? f.diffusion : f.xsph);
        if (flag)
            dispatch<K, B..., true>(kernel, f, args...);
        else
            dispatch<K, B..., false>(kernel, f, args...);
    }
}

}  // namespace

void evaluate_rates(const ParticleView& particles, const NeighbourLists& pairs,
                    const WallView& walls, const NeighbourLists& wall_pairs,
                    const RateSettings& settings, Rates& rates, RateWorkspace& work) {
    const Flags flags{settings.box.any(), settings.density_diffusion > 0, settings.xsph > 0};
    visit_kernel(settings.kernel, settings.h, [&](const auto kernel) {
        dispatch(kernel, flags, particles, pairs, walls, wall_pairs, settings, rates, work);
    });
}

}  // namespace bolus
