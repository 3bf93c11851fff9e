#include "bolus/physics/rates.hpp"

#include <omp.h>

#include "bolus/physics/fluid_pair.hpp"

namespace bolus {
namespace {

struct Flags {
    bool periodic, diffusion, xsph;
};

template <SmoothingKernel K, bool Periodic, bool Diffusion, bool Xsph>
void evaluate(const K kernel, const ParticleView& p, const NeighbourLists& pairs,
              const WallView& w, const NeighbourLists& wall_pairs, const RateSettings& s,
              Rates& out) {
    const double support2 = kernel.support() * kernel.support();
    const double eta2 = 0.01 * s.h * s.h;
    const double xi = K::cleary_xi;
    const double dx = s.spacing;
    const double diffusion = s.density_diffusion * s.h * s.sound_speed;
    const std::size_t n = p.position.size();
    const int threads = omp_get_max_threads();
    std::vector<Vec3> force(threads * w.body_count), torque(threads * w.body_count);

#pragma omp parallel
    {
        const int tid = omp_get_thread_num();
        Vec3* my_force = force.data() + tid * w.body_count;
        Vec3* my_torque = torque.data() + tid * w.body_count;
#pragma omp for schedule(static)
        for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const Vec3 xi_ = p.position[i], vi = p.velocity[i];
            const double rho_i = p.density[i], mu_i = p.viscosity[i];
            const double p_rho2_i = p.pressure[i] / (rho_i * rho_i);
            double drho = 0;
            Vec3 acc{}, drift{};

            for (const std::uint32_t j : pairs.of(i)) {
                const Vec3 r = Periodic ? s.box.separation(xi_, p.position[j]) : xi_ - p.position[j];
                const double r2 = norm2(r);
                if (r2 >= support2) continue;
                const double dist = std::sqrt(r2);
                const double F = kernel.gradient_factor(dist);  // grad_a W = r F
                const Vec3 vij = vi - p.velocity[j];
                const double v_dot_r = dot(vij, r);
                const double m_j = p.mass[j], rho_j = p.density[j];
                drho += m_j * v_dot_r * F;  // eq. 1
                if constexpr (Diffusion) {
                    // delta-SPH: 2 delta h c sum m_b/rho_b (rho_b - rho_a) r.grad W / (r^2+eta^2)
                    drho += 2 * diffusion * m_j / rho_j * (rho_j - rho_i) * r2 * F / (r2 + eta2);
                }
                const double bracket = momentum_bracket(
                    p_rho2_i, p.pressure[j] / (rho_j * rho_j), rho_i, rho_j,
                    cleary_pair_viscosity(mu_i, p.viscosity[j]), xi, v_dot_r, r2, eta2);
                acc -= (m_j * bracket * F) * r;  // eq. 2
                if constexpr (Xsph) drift -= (2 * m_j / (rho_i + rho_j) * kernel.value(dist)) * vij;
            }

            // Walls: penalty for the pressure term, eq. 2's viscous term with the wall's velocity.
            const double rho0_i = p.rest_density[i];
            const double wall_viscosity = cleary_pair_viscosity(mu_i, mu_i);
            const double m_i = p.mass[i];
            for (const std::uint32_t k : wall_pairs.of(i)) {
                const Vec3 r = Periodic ? s.box.separation(xi_, w.position[k]) : xi_ - w.position[k];
                const double r2 = norm2(r);
                if (r2 >= support2) continue;
                const Vec3 nk = w.normal[k];
                const double d = dot(r, nk);
                const double t = std::sqrt(std::max(r2 - d * d, 0.0));
                Vec3 a_wall = (penalty_acceleration(d, s.penalty) * w.area[k] *
                               tangential_weight_density(t, dx)) * nk;
                if (wall_viscosity > 0) {
                    const double dist = std::sqrt(r2);
                    const double F = kernel.gradient_factor(dist);
                    const double m_k = rho0_i * w.area[k] * dx;
                    const double v_dot_r = dot(vi - w.velocity[k], r);
                    a_wall += (m_k * xi * wall_viscosity * v_dot_r * F /
                               (rho_i * rho0_i * (r2 + eta2))) * r;
                }
                acc += a_wall;
                const Vec3 reaction = -m_i * a_wall;
                const std::uint32_t b = w.body[k];
                my_force[b] += reaction;
                my_torque[b] += cross(w.position[k] - w.torque_points[b], reaction);
            }

            out.acceleration[i] = acc + s.gravity;
            out.density_rate[i] = drho;
            if constexpr (Xsph) out.xsph_drift[i] = s.xsph * drift;
        }
    }
    // Sum the thread partials in thread order: the same totals for the same thread count.
    out.wall_force.assign(w.body_count, Vec3{});
    out.wall_torque.assign(w.body_count, Vec3{});
    for (int t = 0; t < threads; ++t)
        for (std::size_t b = 0; b < w.body_count; ++b) {
            out.wall_force[b] += force[t * w.body_count + b];
            out.wall_torque[b] += torque[t * w.body_count + b];
        }
}

template <SmoothingKernel K, bool... B>
void dispatch(const K& kernel, Flags f, auto&&... args) {
    if constexpr (sizeof...(B) == 3) {
        evaluate<K, B...>(kernel, args...);
    } else {
        const bool flag = sizeof...(B) == 0 ? f.periodic : (sizeof...(B) == 1 ? f.diffusion : f.xsph);
        if (flag) dispatch<K, B..., true>(kernel, f, args...);
        else dispatch<K, B..., false>(kernel, f, args...);
    }
}

}  // namespace

void evaluate_rates(const ParticleView& particles, const NeighbourLists& pairs,
                    const WallView& walls, const NeighbourLists& wall_pairs,
                    const RateSettings& settings, Rates& rates) {
    const Flags flags{settings.box.any(), settings.density_diffusion > 0, settings.xsph > 0};
    visit_kernel(settings.kernel, settings.h, [&](const auto kernel) {
        dispatch(kernel, flags, particles, pairs, walls, wall_pairs, settings, rates);
    });
}

}  // namespace bolus
