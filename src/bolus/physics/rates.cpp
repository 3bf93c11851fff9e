#include "bolus/physics/rates.hpp"

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstring>

#include "bolus/core/lanes.hpp"
#include "bolus/core/parallel.hpp"
#include "bolus/geometry/closest_point.hpp"
#include "bolus/physics/bonded_pairs.hpp"
#include "bolus/physics/fluid_pair.hpp"
#include "bolus/physics/solid/damage.hpp"
#include "bolus/physics/solid/elastic.hpp"
#include "bolus/physics/solid/gradient_correction.hpp"
#include "bolus/physics/solid/torque_free_stress.hpp"

namespace bolus {
namespace {

struct Flags {
    bool periodic, diffusion, xsph, solids;
};

// The per-particle part of the solid pair terms, once per evaluation: sigma / rho^2 with the
// damaged tensile part removed, Gray's R, the contact pressure and the bond key.
void prepare_solid_state(const ParticleView& p, const SolidView& sv, const RateSettings& s,
                         std::vector<RateWorkspace::SolidState>& out,
                         std::vector<SymTensor3>& artificial) {
    out.resize(p.position.size());
    artificial.resize(p.position.size() + 2);  // readable 64 bytes from each (bonded_pairs.hpp)
    parallel_for(out.size(), [&](std::size_t i) {
        const double rho = p.density[i], inv_rho2 = 1 / (rho * rho);
        RateWorkspace::SolidState st{};
        artificial[i] = SymTensor3{};
        st.volume = p.mass[i] / rho;
        st.mass = p.mass[i];
        st.shepard_scale = 1;
        const std::int32_t mat = sv.material[i];
        if (mat < 0) {
            st.stress = SymTensor3::diagonal(-p.pressure[i] * inv_rho2);
            st.contact = p.pressure[i] * inv_rho2;
            st.bond = -1;
            st.fluid = 1;
            st.sound_speed = s.sound_speed;
        } else {
            const double D = sv.damage[i];
            const SymTensor3 sigma =
                total_stress(p.pressure[i], symmetric_part(sv.deviatoric_stress[i]));
            st.stress = inv_rho2 * damaged_stress(sigma, D);
            if (!s.artificial_stress.smoothed) {  // else from the neighbourhood's mean, below
                artificial[i] = artificial_stress(st.stress, s.artificial_stress.coefficient);
                st.tensile = !(artificial[i] == SymTensor3{});
            }
            st.contact = std::max(p.pressure[i], 0.0) * inv_rho2;
            st.bond = D < 1 ? sv.body[i] : -2;
            st.fluid = 0;
            st.sound_speed = sv.materials[mat].sound_speed;
        }
        out[i] = st;
    });
}

// Two intact particles of one solid body: the pair carries stress (rates.hpp).
inline bool bonded(const RateWorkspace::SolidState& a, const RateWorkspace::SolidState& b) {
    return a.bond == b.bond && a.bond >= 0;
}

// Adds one particle's reaction on wall body `body` to the thread's totals: the torque about
// the body's torque point p is sum (x_k - p) x F_k = moment - p x force. Values, not
// references, so the caller's sums stay in registers.
// A particle touches the body when the penalty of one of its samples acts on it.
inline void add_reaction(RateWorkspace::Accumulator& acc, std::uint32_t body, Vec3 force,
                         Vec3 moment, bool touching, const std::vector<Vec3>& torque_points) {
    if (body == UINT32_MAX) return;
    acc.force[body] += force;
    acc.torque[body] += moment - cross(torque_points[body], force);
    if (touching) {
        acc.contacts[body] += 1;
        acc.contact_force[body] += norm(force);
    }
}

// Four doubles in one SIMD register (GCC's vector extension): a particle's d v / dt and
// d rho / dt, as RateWorkspace::Accumulator::Sum lays them out.
using Lane4 = double __attribute__((vector_size(32)));
static_assert(sizeof(Lane4) == sizeof(RateWorkspace::Accumulator::Sum));

// A block of one particle's pairs: the separations r_ab, and (kernel_terms) r^2 with the kernel's
// gradient factor F and value W (when asked), zero outside the support.
struct PairBlock {
    static constexpr std::size_t size = 64;
    alignas(64) double rx[size], ry[size], rz[size], r2[size], F[size], W[size];
};

// `position_of(j)` is j's position (a reference: a copy of the whole Vec3 would be one load of
// an aggregate, which GCC does not vectorise): a particle's or a wall sample's.
template <bool Periodic, class PositionOf>
inline void separations(const Vec3& xi, const std::uint32_t* jj, std::size_t len,
                        PositionOf position_of, const PeriodicBox& box, PairBlock& b) {
    for (std::size_t k = 0; k < len; ++k) {
        const Vec3& xj = position_of(jj[k]);
        const Vec3 r = Periodic ? box.separation(xi, xj) : xi - xj;
        b.rx[k] = r.x;
        b.ry[k] = r.y;
        b.rz[k] = r.z;
    }
}

// Lane by lane, so that the square roots and the kernel's division vectorise. W only when
// `Value` (the wall pairs do not use it).
template <bool Periodic, bool Value = true, SmoothingKernel K, class PositionOf>
inline void kernel_terms(const K kern, const Vec3& xi, const std::uint32_t* jj, std::size_t len,
                         PositionOf position_of, const PeriodicBox& box, double cutoff2,
                         PairBlock& b) {
    separations<Periodic>(xi, jj, len, position_of, box, b);
#pragma omp simd
    for (std::size_t k = 0; k < len; ++k) {
        const double r2 = b.rx[k] * b.rx[k] + b.ry[k] * b.ry[k] + b.rz[k] * b.rz[k];
        const bool inside = r2 < cutoff2;
        const double r = std::sqrt(r2);
        b.r2[k] = r2;
        b.F[k] = inside ? kern.gradient_factor_branchless(r) : 0.0;
        if constexpr (Value) b.W[k] = inside ? kern.value_branchless(r) : 0.0;
    }
}

// The bonded neighbourhood sums of solid particle a, over a and its bonded partners b, in one
// pass over the pairs before the rates' pass: the Shepard sum S_a = sum_b V_b W_ab, (with
// `smoothed_stress`) sum_b V_b W_ab sigma_b / rho_b^2, and (with `torque_free`) the moments of
// torque_free_stress.hpp. From them:
// - Gray's R from the Shepard mean of sigma / rho^2 instead of a's own (smoothed_stress): the
//   artificial stress then answers the tension a body carries and not a particle-scale
//   checkerboard, which at the paper's coefficient it pumps (docs/validation.md, "A resting
//   solid's stress noise");
// - 1 / S_a for shepard_stress, which scales a's share of its bonded pairs' stress. S is 1
//   inside a body (0.997 on a cubic lattice for the cubic spline at h = 1.3 dx) and about 0.77
//   on a flat free face, where a pair sum across any plane through the face layers misses the
//   partners beyond the face: those layers carry the stress but transmit a quarter of a spacing
//   less of it than the continuum (docs/validation.md, "Why free surfaces are soft").
// The scale is capped at 1.3, a flat face's: edges and corners (sums of 0.45-0.6) stay short.
// Scaled further, the pair forces are no longer the work-conjugates of the strain rates by
// enough to pump energy: a coarse jelly bean resting on the teeth gained kinetic energy without
// bound at a cap of 2 (1e-5 J by 0.24 s against 5e-8 J without the scaling) and grew slowly at
// 1.5.
// - k_a of torque_free_stress.hpp (torque_free), from B_a = sum_b m_b F r (x) r and, for Gray's
//   term, C_a = sum_b m_b F f r (x) r. With shepard_stress the pair's scale (S_a^-1 + S_b^-1) / 2
//   is left out of them (S_b is not known yet): the torque is then cancelled to the scale's
//   spread, not exactly.
constexpr double max_shepard_scale = 1.3;

// Every particle's bond record (bonded_pairs.hpp).
void write_bond_records(const std::vector<RateWorkspace::PairState>& state,
                        const std::vector<RateWorkspace::SolidState>& solid,
                        const std::vector<SymTensor3>& artificial, double anchor_spacing,
                        std::vector<RateWorkspace::BondRecord>& records) {
    records.resize(state.size());
    parallel_for(state.size(), [&](std::size_t i) {
        records[i] = bond_record(state[i], solid[i], artificial[i], anchor_spacing);
    });
}

// Calls bond(j, k) for each partner j of particle i in `list` that lies within the support and
// is bonded to i, its kernel terms in lane k of `blk`. Reads only the bond keys of `solid`.
template <bool Periodic, SmoothingKernel K, class Bond>
inline void for_each_bond(const K kernel, std::size_t i, std::span<const std::uint32_t> list,
                          const std::vector<RateWorkspace::PairState>& state,
                          const std::vector<RateWorkspace::SolidState>& solid,
                          const PeriodicBox& box, double support2, PairBlock& blk, Bond&& bond) {
    for (std::size_t start = 0; start < list.size(); start += PairBlock::size) {
        const std::size_t len = std::min(PairBlock::size, list.size() - start);
        kernel_terms<Periodic>(
            kernel, state[i].x, list.data() + start, len,
            [&state](std::uint32_t j) -> const Vec3& { return state[j].x; }, box, support2, blk);
        for (std::size_t k = 0; k < len; ++k) {
            if (blk.r2[k] >= support2) continue;
            const std::uint32_t j = list[start + k];
            if (bonded(solid[i], solid[j])) bond(j, k);
        }
    }
}

// With `within` (the full lists of SplitPairs) each particle sums its own side and is finished
// at once, in one pass; else from the half lists, each thread into its own buffers.
template <bool Periodic, SmoothingKernel K>
void bonded_neighbourhood_sums(const K kernel, const NeighbourLists& pairs,
                               const NeighbourLists* within,
                               const std::vector<RateWorkspace::PairState>& state,
                               const PeriodicBox& box, double support2, bool smoothed_stress,
                               const ArtificialStress& artificial_settings, bool shepard_stress,
                               bool torque_free, double inverse_w_dx, double anchor_spacing,
                               std::vector<RateWorkspace::SolidState>& solid,
                               std::vector<SymTensor3>& artificial, RateWorkspace& work) {
    const std::size_t n = solid.size();
    const int threads = omp_get_max_threads();
    const double coefficient = artificial_settings.coefficient;
    const int exponent = artificial_settings.exponent;
    const bool weights = smoothed_stress || shepard_stress;
    // Gray's term's moment C: for every particle where R is built below from the smoothed
    // stress, else only for those whose R is not zero.
    const bool with_artificial = torque_free && coefficient > 0;
    using Sums = RateWorkspace::NeighbourhoodSums;
    const double w0 = kernel.value(0.0);
    // R, the Shepard scale and k of particle i from its sums.
    auto finish = [&](std::size_t i, const Sums& total) {
        if (smoothed_stress) {
            artificial[i] = artificial_stress((1 / total.weight) * total.stress, coefficient);
            solid[i].tensile = !(artificial[i] == SymTensor3{});
        }
        if (shepard_stress) solid[i].shepard_scale = std::min(1 / total.weight, max_shepard_scale);
        if (torque_free) {
            Vec3 torque = stress_torque(solid[i].stress, total.moment);
            if (with_artificial && solid[i].tensile)
                torque += stress_torque(artificial[i], total.artificial_moment);
            solid[i].spin = torque_free_rotation(total.moment, torque);
        }
    };
    if (within) {
        // From the bond records' first lines, written before this pass (bonded_pairs.hpp,
        // neighbourhood_sums). finish() writes only i's R, tensile flag, Shepard scale and spin,
        // which no other particle's sums read; the records take them after the pass.
        NeighbourhoodSettings lanes;
        lanes.cutoff2 = support2;
        lanes.anchor_spacing = anchor_spacing;
        lanes.inverse_w_dx = inverse_w_dx;
        lanes.exponent = exponent;
        lanes.smoothed_stress = smoothed_stress;
        lanes.torque_free = torque_free;
        lanes.any_broken = std::any_of(solid.begin(), solid.end(),
                                       [](const auto& t) { return !t.fluid && !(t.bond >= 0); });
        const RateWorkspace::BondRecord* const records = work.bond_records.data();
        // A particle costs its partners and a fixed part; each thread one range of about equal
        // cost, so that the records a range reads stay in one core's cache.
        auto cost_before = [within](std::size_t i) {
            return static_cast<double>(within->listed_before(i)) + 8.0 * static_cast<double>(i);
        };
        parallel_for_balanced(n, cost_before, [&](std::size_t i) {
            const RateWorkspace::SolidState ti = solid[i];
            if (!(ti.bond >= 0)) return;
            NeighbourhoodSettings s_i = lanes;
            s_i.artificial_moment = with_artificial && (smoothed_stress || ti.tensile);
            Sums total = neighbourhood_sums(kernel, i, within->of(i), records, s_i);
            if (smoothed_stress) total.stress += (ti.volume * w0) * ti.stress;
            total.weight += ti.volume * w0;
            finish(i, total);
        });
        return;
    }
    work.neighbourhood_sums.resize(threads);
#pragma omp parallel
    {
        const int tid = omp_get_thread_num();
        std::vector<Sums>& sums = work.neighbourhood_sums[tid];
        sums.assign(n, Sums{});
        Sums* const sum = sums.data();
        PairBlock blk;
#pragma omp for schedule(static)
        for (long long ii = 0; ii < static_cast<long long>(n); ++ii) {
            const std::size_t i = static_cast<std::size_t>(ii);
            const RateWorkspace::SolidState ti = solid[i];
            if (!(ti.bond >= 0)) continue;
            if (smoothed_stress) sum[i].stress += (ti.volume * w0) * ti.stress;
            sum[i].weight += ti.volume * w0;
            const bool artificial_i = with_artificial && (smoothed_stress || ti.tensile);
            for_each_bond<Periodic>(
                kernel, i, pairs.of(i), state, solid, box, support2, blk,
                [&](std::uint32_t j, std::size_t k) {
                    const RateWorkspace::SolidState& tj = solid[j];
                    const double W = blk.W[k];
                    if (weights) {
                        if (smoothed_stress) {
                            sum[i].stress += (tj.volume * W) * tj.stress;
                            sum[j].stress += (ti.volume * W) * ti.stress;
                        }
                        sum[i].weight += tj.volume * W;
                        sum[j].weight += ti.volume * W;
                    }
                    if (torque_free) {
                        const double rx = blk.rx[k], ry = blk.ry[k], rz = blk.rz[k];
                        const SymTensor3 rr{rx * rx, ry * ry, rz * rz, rx * ry, rx * rz, ry * rz};
                        const double F = blk.F[k];
                        sum[i].moment += (state[j].m * F) * rr;
                        sum[j].moment += (state[i].m * F) * rr;
                        const bool artificial_j =
                            with_artificial && (smoothed_stress || tj.tensile);
                        if (artificial_i | artificial_j) {
                            const double f =
                                F * artificial_stress_factor(W, inverse_w_dx, exponent);
                            if (artificial_i) sum[i].artificial_moment += (state[j].m * f) * rr;
                            if (artificial_j) sum[j].artificial_moment += (state[i].m * f) * rr;
                        }
                    }
                });
        }
    }
    parallel_for(n, [&](std::size_t i) {
        if (!(solid[i].bond >= 0)) return;
        Sums total;
        for (int t = 0; t < threads; ++t) {
            const Sums& part = work.neighbourhood_sums[t][i];
            total.stress += part.stress;
            total.weight += part.weight;
            total.moment += part.moment;
            total.artificial_moment += part.artificial_moment;
        }
        finish(i, total);
    });
}

// v_ik . r_ik for lane k of a block of wall samples, sample kk[k] moving at velocity[kk[k]].
inline double wall_v_dot_r(const Vec3 v_i, const Vec3* velocity, const std::uint32_t* kk,
                           std::size_t k, const PairBlock& b) {
    const Vec3 vk = velocity[kk[k]];
    return (v_i.x - vk.x) * b.rx[k] + (v_i.y - vk.y) * b.ry[k] + (v_i.z - vk.z) * b.rz[k];
}

// Eq. 2's viscous term between a fluid particle (velocity v_i, density rho_i, rest density
// rho0_i) and a block of wall samples, each a particle of mass rho0_i A_k dx moving with the wall:
// the factor of r_ik in the acceleration, lane by lane (vectorised).
inline void wall_viscous_terms(const Vec3 v_i, double rho_i, double rho0_i, double dx, double xi_mu,
                               double eta2, const std::uint32_t* kk, std::size_t len,
                               const Vec3* velocity, const double* area, const PairBlock& b,
                               double* factor) {
#pragma omp simd
    for (std::size_t k = 0; k < len; ++k) {
        const double m_k = rho0_i * area[kk[k]] * dx;
        const double v_dot_r = wall_v_dot_r(v_i, velocity, kk, k, b);
        factor[k] = m_k * xi_mu * v_dot_r * b.F[k] / (rho_i * rho0_i * (b.r2[k] + eta2));
    }
}

// Monaghan's viscosity (eq. 6's Pi) between a solid particle and a block of wall samples, each a
// particle of the solid's rest density rho0_i moving with the wall (mass rho0_i A_k dx): the
// factor of r_ik in the acceleration, -m_k Pi_ik F, zero where the pair opens (v . r >= 0) and
// outside the support (F = 0). Lane by lane, without branches, so that it vectorises, as
// wall_viscous_terms does for the fluid.
inline void wall_artificial_viscosity_terms(const Vec3 v_i, double rho_i, double rho0_i, double dx,
                                            double h, double c, double eta2, ArtificialViscosity av,
                                            const std::uint32_t* kk, std::size_t len,
                                            const Vec3* velocity, const double* area,
                                            const PairBlock& b, double* factor) {
    const double rho_ab = 0.5 * (rho_i + rho0_i);
#pragma omp simd
    for (std::size_t k = 0; k < len; ++k) {
        const double m_k = rho0_i * area[kk[k]] * dx;
        const double v_dot_r = wall_v_dot_r(v_i, velocity, kk, k, b);
        const double mu = v_dot_r < 0 ? h * v_dot_r / (b.r2[k] + eta2) : 0.0;  // monaghan_viscosity
        const double pi = (-av.alpha * c * mu + av.beta * mu * mu) / rho_ab;
        factor[k] = -(m_k * pi * b.F[k]);
    }
}

// The same viscosity on the sample's normal alone (RateSettings::solid_wall_viscosity_normal):
// with d = r_ik . n_k, the pair's v . r is (v_ik . n_k) d and r is d n_k, so that Pi damps the
// approach and the rebound of the contact and leaves sliding to the wall friction. The factor of
// d n_k in the acceleration.
inline void wall_normal_viscosity_terms(const Vec3 v_i, double rho_i, double rho0_i, double dx,
                                        double h, double c, double eta2, ArtificialViscosity av,
                                        const std::uint32_t* kk, std::size_t len,
                                        const Vec3* velocity, const Vec3* normal,
                                        const double* area, const PairBlock& b, double* factor) {
    const double rho_ab = 0.5 * (rho_i + rho0_i);
#pragma omp simd
    for (std::size_t k = 0; k < len; ++k) {
        const double m_k = rho0_i * area[kk[k]] * dx;
        const Vec3 vk = velocity[kk[k]], nk = normal[kk[k]];
        const double d = b.rx[k] * nk.x + b.ry[k] * nk.y + b.rz[k] * nk.z;
        const double v_dot_r =
            ((v_i.x - vk.x) * nk.x + (v_i.y - vk.y) * nk.y + (v_i.z - vk.z) * nk.z) * d;
        const double mu = v_dot_r < 0 ? h * v_dot_r / (b.r2[k] + eta2) : 0.0;
        const double pi = (-av.alpha * c * mu + av.beta * mu * mu) / rho_ab;
        factor[k] = -(m_k * pi * b.F[k]);
    }
}

// The first eight values of a block of neighbours' pair states (position, velocity, P / rho^2,
// rho: RateWorkspace::PairState's leading 64 bytes), one array per value, so that the pair
// loop reads them as contiguous vectors instead of assembling each lane from a scalar load.
struct NeighbourBlock {
    static constexpr std::size_t size = PairBlock::size;
    alignas(64) double x[size], y[size], z[size], vx[size], vy[size], vz[size],
        p_over_rho2[size], rho[size];
};
static_assert(offsetof(RateWorkspace::PairState, rho) == 7 * sizeof(double));

inline void load_neighbours(const RateWorkspace::PairState* state, const std::uint32_t* jj,
                            std::size_t len, NeighbourBlock& b) {
    std::size_t k = 0;
#if defined(__AVX512F__)
    double* const columns[record_fields] = {b.x, b.y, b.z, b.vx, b.vy, b.vz, b.p_over_rho2, b.rho};
    // Eight neighbours at a time: each one's 64 bytes in one load, then a transpose (lanes.hpp).
    // With AVX2's four lanes the transposed loads measured 4 % slower than the loop below.
    for (; k + lane_count <= len; k += lane_count) {
        Lanes m[record_fields];
        load_transposed(state, sizeof *state, jj + k, m);
        for (int f = 0; f < record_fields; ++f) std::memcpy(columns[f] + k, &m[f], sizeof m[f]);
    }
#endif
#pragma omp simd
    for (std::size_t q = k; q < len; ++q) {
        const RateWorkspace::PairState& t = state[jj[q]];
        b.x[q] = t.x.x;
        b.y[q] = t.x.y;
        b.z[q] = t.x.z;
        b.vx[q] = t.v.x;
        b.vy[q] = t.v.y;
        b.vz[q] = t.v.z;
        b.p_over_rho2[q] = t.p_over_rho2;
        b.rho[q] = t.rho;
    }
}

// One particle's fluid pairs (eqs. 1-2, with the optional fluid artificial viscosity), in blocks:
// the first loop computes each pair's two scalars (its eq. 1 term and eq. 2 bracket times F)
// lane by lane, free of branches and of stores to other particles, so that it vectorises; the
// second adds them to i and j. The same sums as the pair-at-a-time loop, in the same order.
// The kernel and particle i come by value: read through a reference, GCC 12 cannot prove that
// the block's stores leave them alone and does not vectorise the loop ("no vectype").
template <bool Periodic, bool Plain, SmoothingKernel K>
inline void fluid_pairs_blocked(const K kern, const RateWorkspace::PairState si,
                                std::span<const std::uint32_t> list,
                                const RateWorkspace::PairState* state, const PeriodicBox& box,
                                double cutoff2, double eta2, double xi, double h,
                                double sound_speed, const ArtificialViscosity& fluid_av, Vec3& a_i,
                                double& drho_i, RateWorkspace::Accumulator::Sum* sum) {
    // Only the block's separations are used: r^2 and F are computed in the pair loop itself.
    // Taking them from kernel_terms (one copy of that code) measured 2-3 % slower, interleaved.
    PairBlock b;
    NeighbourBlock nb;
    double* const rx = b.rx;
    double* const ry = b.ry;
    double* const rz = b.rz;
    alignas(64) double continuity[PairBlock::size], push[PairBlock::size];
    const double av_alpha = fluid_av.alpha, av_beta = fluid_av.beta;
    const double r_min = 1e-9 * h;  // keeps 1 / r finite for coincident particles
    Lane4 sums_i{};                 // -a_i and d rho_i / dt, of these pairs
    for (std::size_t start = 0; start < list.size(); start += PairBlock::size) {
        const std::size_t len = std::min(PairBlock::size, list.size() - start);
        const std::uint32_t* const jj = list.data() + start;
        load_neighbours(state, jj, len, nb);
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
            const Vec3 xj{nb.x[k], nb.y[k], nb.z[k]};
            const Vec3 r = Periodic ? box.separation(si.x, xj) : si.x - xj;
            rx[k] = r.x;
            ry[k] = r.y;
            rz[k] = r.z;
        }
#pragma omp simd
        for (std::size_t k = 0; k < len; ++k) {
            const double rho_j = nb.rho[k];
            const double r2 = rx[k] * rx[k] + ry[k] * ry[k] + rz[k] * rz[k];
            const bool inside = r2 < cutoff2;
            // The divider limits this loop: one division serves both the kernel's 1 / r and
            // eq. 2's viscous denominator rho_a rho_b (r^2 + eta^2).
            const double r = std::max(std::sqrt(r2), r_min);
            const double denominator = si.rho * rho_j * (r2 + eta2);
            const double inverse = 1.0 / (r * denominator);
            const double F =
                inside ? kern.gradient_factor_branchless(r, inverse * denominator) : 0.0;
            const double v_dot_r = (si.v.x - nb.vx[k]) * rx[k] + (si.v.y - nb.vy[k]) * ry[k] +
                                   (si.v.z - nb.vz[k]) * rz[k];
            double mu_pair = 2 * si.mu;  // cleary_pair_viscosity of equal viscosities
            if constexpr (!Plain) {
                const double mu_j = state[jj[k]].mu;
                const double mu_sum = si.mu + mu_j;
                mu_pair = si.mu == mu_j ? 2 * si.mu
                          : mu_sum > 0  ? 4 * si.mu * mu_j / mu_sum
                                        : 0.0;  // cleary_pair_viscosity
            }
            double bracket = momentum_bracket_from_inverse(si.p_over_rho2, nb.p_over_rho2[k],
                                                           mu_pair, xi, v_dot_r, inverse * r);
            if constexpr (!Plain) {
                // Monaghan's term where the pair closes.
                const double mu_av = v_dot_r < 0 ? h * v_dot_r / (r2 + eta2) : 0.0;
                bracket += (-av_alpha * sound_speed * mu_av + av_beta * mu_av * mu_av) /
                           (0.5 * (si.rho + rho_j));
            }
            continuity[k] = v_dot_r * F;
            push[k] = bracket * F;
        }
        // The pair's four sums (d v / dt and d rho / dt) as one 4-lane vector: j's are then one
        // load, one multiply-add and one store of its 32-byte record, and i's one multiply-add
        // (i keeps -a_i in its first three lanes, so that one add serves all four).
        for (std::size_t k = 0; k < len; ++k) {
            const std::uint32_t j = jj[k];
            const double m_j = state[j].m;
            const Lane4 c{push[k] * rx[k], push[k] * ry[k], push[k] * rz[k], continuity[k]};
            sums_i += m_j * c;
            Lane4 s_j;
            std::memcpy(&s_j, &sum[j], sizeof s_j);
            s_j += si.m * c;
            std::memcpy(static_cast<void*>(&sum[j]), &s_j, sizeof s_j);
        }
    }
    a_i -= Vec3{sums_i[0], sums_i[1], sums_i[2]};
    drho_i += sums_i[3];
}

template <SmoothingKernel K, bool Periodic, bool Diffusion, bool Xsph, bool Solids>
void evaluate(const K kernel, const ParticleView& p, const SolidView& sv,
              const NeighbourLists& pairs, const WallView& w, const NeighbourLists& wall_pairs,
              const RateSettings& s, Rates& out, RateWorkspace& work, SplitPairs split) {
    // With the bonds apart, this pass takes only the pairs across bodies and phases; the bonds
    // are summed where the thread buffers are added (bonded_pairs.hpp).
    const bool apart = Solids && split.within != nullptr;
    const NeighbourLists& half = apart ? *split.across : pairs;
    const double support2 = kernel.support() * kernel.support();
    const double eta2 = viscous_eta2(s.h);
    const double xi = s.cleary_xi > 0 ? s.cleary_xi : K::cleary_xi;
    const double dx = s.spacing;
    const double diffusion = s.density_diffusion * s.h * s.sound_speed;
    // 1 / c^2: the density difference per unit of pressure difference at rest (Tait's slope),
    // times rho0 g . (x_b - x_a) below for the hydrostatic difference the diffusion leaves alone.
    const double inverse_c2 = 1 / (s.sound_speed * s.sound_speed);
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
    bool records_written = false;  // the bond records, written before the neighbourhood sums
    if constexpr (Solids) {
        prepare_solid_state(p, sv, s, work.solid, work.artificial_stress);
        const bool smoothed = s.artificial_stress.coefficient > 0 && s.artificial_stress.smoothed;
        if (smoothed || s.shepard_stress || s.torque_free_stress) {
            // With the bonds apart the sums read the bond records, written here; the fields the
            // sums give are added to them below.
            if (apart) {
                write_bond_records(state, work.solid, work.artificial_stress,
                                   bond_anchor_spacing(s.h), work.bond_records);
                records_written = true;
            }
            bonded_neighbourhood_sums<Periodic>(
                kernel, pairs, apart ? split.within : nullptr, state, s.box, support2, smoothed,
                s.artificial_stress, s.shepard_stress, s.torque_free_stress,
                1 / kernel.value(s.spacing), bond_anchor_spacing(s.h), work.solid,
                work.artificial_stress, work);
        }
    }
    const RateWorkspace::SolidState* const solid = work.solid.data();
    const SymTensor3* const artificial = work.artificial_stress.data();
    const ArtificialViscosity av = s.artificial_viscosity;
    const ArtificialViscosity fluid_av{s.fluid_alpha, 0.0};
    const bool artificial_stress = s.artificial_stress.coefficient > 0;
    const int stress_exponent = s.artificial_stress.exponent;
    const double inverse_w_dx = 1 / kernel.value(dx);
    const bool correct_gradient = s.gradient_correction;
    const bool tension_free_separation = s.tension_free_separation;
    const bool shepard_stress = s.shepard_stress;
    const bool torque_free = s.torque_free_stress;
    const bool total_lagrangian = s.total_lagrangian;
    const double solid_xsph = s.solid_xsph;
    const double h = s.h;
    // One viscosity for every particle and no fluid artificial viscosity: the fluid pairs then
    // skip the harmonic mean's and Monaghan's divisions.
    const auto [mu_min, mu_max] = std::minmax_element(p.viscosity.begin(), p.viscosity.end());
    const bool plain_pairs = s.fluid_alpha == 0 && (n == 0 || *mu_min == *mu_max);

    // A pair with a solid in it (rates.hpp): adds to a_i, a_j and the velocity gradients.
    auto solid_pair = [&](const RateWorkspace::SolidState& ti, const RateWorkspace::SolidState& tj,
                          const RateWorkspace::PairState& si, const RateWorkspace::PairState& sj,
                          std::uint32_t i, std::uint32_t j, const Vec3& r, double r2, double F,
                          double W, const Vec3& vij, double v_dot_r, Vec3& a_i, Vec3& a_j,
                          Mat3& grad_i, Mat3& grad_j, SymTensor3& moment_i, SymTensor3& moment_j,
                          double& heating) {
        if (bonded(ti, tj)) {
            // Bonded: eq. 6 with Gray's artificial stress and Monaghan's viscosity.
            SymTensor3 T = ti.stress + tj.stress;
            if (artificial_stress && (ti.tensile | tj.tensile)) {
                const double f = artificial_stress_factor(W, inverse_w_dx, stress_exponent);
                T += f * (artificial[i] + artificial[j]);
            }
            const double pi =
                monaghan_viscosity(v_dot_r, r2, eta2, h, 0.5 * (ti.sound_speed + tj.sound_speed),
                                   0.5 * (si.rho + sj.rho), av);
            if (shepard_stress) T *= 0.5 * (ti.shepard_scale + tj.shepard_scale);
            Vec3 push = F * (T * r - pi * r);                          // (T - Pi I) . grad_a W
            if (torque_free) push += F * cross(ti.spin + tj.spin, r);  // torque_free_stress.hpp
            heating += si.m * sj.m * pi * F * v_dot_r;  // minus the power of the Pi forces
            a_i += sj.m * push;
            a_j -= si.m * push;
            // eqs. 11-12: grad v_a = -sum_b V_b v_ab (x) grad_a W_ab, the same outer product
            // for b (v_ba (x) grad_b W_ba = v_ab (x) grad_a W_ab).
            const double wi = -tj.volume * F, wj = -ti.volume * F;
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) {
                    const double o = vij[x] * r[y];
                    grad_i(x, y) += wi * o;
                    grad_j(x, y) += wj * o;
                }
            if (correct_gradient) {
                // M_a = sum_b V_b (x_b - x_a) (x) grad_a W_ab, the same r (x) r for b.
                const SymTensor3 rr{r.x * r.x, r.y * r.y, r.z * r.z,
                                    r.x * r.y, r.x * r.z, r.y * r.z};
                moment_i += wi * rr;
                moment_j += wj * rr;
            }
            return;
        }
        // Unbonded: each side pushes with its pressure (tension dropped for solids).
        double bracket = ti.contact + tj.contact;
        if (!ti.fluid && !tj.fluid) {
            const double pi =
                monaghan_viscosity(v_dot_r, r2, eta2, h, 0.5 * (ti.sound_speed + tj.sound_speed),
                                   0.5 * (si.rho + sj.rho), av);
            bracket += pi;
            heating += si.m * sj.m * pi * F * v_dot_r;
        } else {
            const double mu_fluid = ti.fluid ? si.mu : sj.mu;  // eq. 2 with the fluid's mu
            bracket -= xi * 2 * mu_fluid * v_dot_r / (si.rho * sj.rho * (r2 + eta2));
        }
        const Vec3 push = (bracket * F) * r;
        a_i -= sj.m * push;
        a_j += si.m * push;
    };

#pragma omp parallel
    {
        const int tid = omp_get_thread_num();
        // Per-thread copies: the pair loop then keeps them in registers (the shared originals
        // would be reloaded after every store to another particle's sums).
        const K kern = kernel;
        const double cutoff2 = support2;
        PairBlock blk;                        // the kernel terms of a block of a particle's pairs
        std::vector<std::uint32_t> unbonded;  // a particle's listed pairs that are not bonds
        alignas(64) double wall_viscous[PairBlock::size];  // wall_viscous_terms of a block
        const WallViscousWeight wall_weight = s.wall_viscous_weight;
        const Vec3* const wall_x = w.position.data();
        const Vec3* const wall_v = w.velocity.data();
        const double* const wall_area = w.area.data();
        RateWorkspace::Accumulator& acc = sums[tid];
        acc.sum.assign(n, {});
        if constexpr (Xsph) acc.drift.assign(n, Vec3{});
        // Only bonds add to the velocity gradient and its moment.
        if constexpr (Solids)
            if (!apart) acc.velocity_gradient.assign(n, Mat3{});
        if constexpr (Solids)
            if (correct_gradient && !apart) acc.gradient_moment.assign(n, SymTensor3{});
        Mat3* const grad = acc.velocity_gradient.data();
        SymTensor3* const moment = acc.gradient_moment.data();
        Mat3 no_grad;
        SymTensor3 no_moment;
        acc.force.assign(w.body_count, Vec3{});
        acc.torque.assign(w.body_count, Vec3{});
        acc.contacts.assign(w.body_count, 0.0);
        acc.contact_force.assign(w.body_count, 0.0);
        acc.penalty_stiffness = 0;
        acc.heating = 0;
        RateWorkspace::Accumulator::Sum* const sum = acc.sum.data();

        // Each thread takes a range of about equal work, counted in listed pairs (equal shares
        // of the same index range left the fluid bench's second thread idle 20 % of the pair
        // pass: the first held the tank's floor). A wall pair costs about 4.5 particle pairs
        // (the best balance on that bench, of 1, 4, 5, 6 and 8), a particle's own work one (so
        // that particles without pairs are shared out too).
        constexpr double wall_pair_cost = 4.5;
        const std::size_t team = static_cast<std::size_t>(omp_get_num_threads());
        auto cost_before = [&](std::size_t i) {
            return static_cast<double>(half.listed_before(i)) +
                   wall_pair_cost * static_cast<double>(wall_pairs.listed_before(i)) +
                   static_cast<double>(i);
        };
        const std::size_t first =
            balanced_split(static_cast<std::size_t>(tid), team, n, cost_before);
        const std::size_t last =
            balanced_split(static_cast<std::size_t>(tid) + 1, team, n, cost_before);
        for (std::size_t i = first; i < last; ++i) {
            const RateWorkspace::PairState si = state[i];
            Vec3 a_i{}, drift_i{};
            double drho_i = 0;
            Mat3 grad_i{};
            SymTensor3 moment_i{};
            // A copy: the pair loop's stores cannot then alias it.
            RateWorkspace::SolidState ti{};
            if constexpr (Solids) ti = solid[i];

            if constexpr (!Solids && !Diffusion && !Xsph) {
                // The plain fluid (eqs. 1-2): the pair arithmetic in blocks that vectorise
                // (sqrt and divisions across SIMD lanes), then the scatter to j.
                if (plain_pairs)
                    fluid_pairs_blocked<Periodic, true>(kern, si, half.of(i), state.data(), s.box,
                                                        cutoff2, eta2, xi, h, s.sound_speed,
                                                        fluid_av, a_i, drho_i, sum);
                else
                    fluid_pairs_blocked<Periodic, false>(kern, si, half.of(i), state.data(), s.box,
                                                         cutoff2, eta2, xi, h, s.sound_speed,
                                                         fluid_av, a_i, drho_i, sum);
            } else {
                // The kernel terms of a block of pairs first (vectorised), then the pairs.
                std::span<const std::uint32_t> list = half.of(i);
                if constexpr (Solids)
                    if (total_lagrangian) {
                        // Bonds in total Lagrangian form are summed apart (SolidView): only the
                        // other pairs are left to this pass.
                        unbonded.clear();
                        for (const std::uint32_t j : list)
                            if (!bonded(ti, solid[j])) unbonded.push_back(j);
                        list = unbonded;
                    }
                for (std::size_t start = 0; start < list.size(); start += PairBlock::size) {
                    const std::size_t len = std::min(PairBlock::size, list.size() - start);
                    kernel_terms<Periodic>(
                        kern, si.x, list.data() + start, len,
                        [&state](std::uint32_t j) -> const Vec3& { return state[j].x; }, s.box,
                        cutoff2, blk);
                    for (std::size_t k = 0; k < len; ++k) {
                        const std::uint32_t j = list[start + k];
                        const RateWorkspace::PairState& sj = state[j];
                        const double r2 = blk.r2[k];
                        if (r2 >= cutoff2) continue;
                        const Vec3 r{blk.rx[k], blk.ry[k], blk.rz[k]};
                        const double F = blk.F[k];  // grad_a W = r F
                        const double W = blk.W[k];
                        const Vec3 vij = si.v - sj.v;
                        const double v_dot_r = dot(vij, r);
                        // eq. 1, for both: v_ji . grad_b W_ba = v_ij . grad_a W_ab
                        const double continuity = v_dot_r * F;
                        bool i_takes = true, j_takes = true;
                        // Without solids, ti (unused) stands in and `solid` is not read.
                        const RateWorkspace::SolidState& tj = Solids ? solid[j] : ti;
                        if constexpr (Solids) {
                            // Two solid particles that are not bonded (two bodies, or a broken
                            // bond) and move apart: the opening gap relieves compression but puts
                            // neither in tension, as the faces of a crack or two separating bodies.
                            if (tension_free_separation && continuity < 0 &&
                                !(ti.fluid | tj.fluid) && !bonded(ti, tj)) {
                                i_takes = si.rho > p.rest_density[i];
                                j_takes = sj.rho > p.rest_density[j];
                            }
                        }
                        if (i_takes) drho_i += sj.m * continuity;
                        if (j_takes) sum[j].density_rate += si.m * continuity;
                        if constexpr (Diffusion) {
                            // delta-SPH (Antuono et al. 2010): delta h c sum_b V_b psi_ab . grad_a
                            // W, psi_ab = 2 (rho_b - rho_a - rho^H_ba) (x_b - x_a) / (r^2 +
                            // eta^2): it diffuses, lowering the denser particle of a pair (F < 0),
                            // all but the hydrostatic difference rho^H_ba = rho0 g . (x_b - x_a)
                            // / c^2 (Fourtakas et al. 2019), which a fluid at rest under g keeps.
                            const double hydrostatic =
                                -p.rest_density[i] * inverse_c2 * dot(s.gravity, r);
                            const double d = -2 * diffusion * (sj.rho - si.rho - hydrostatic) * r2 *
                                             F / (r2 + eta2);
                            drho_i += sj.m / sj.rho * d;
                            sum[j].density_rate -= si.m / si.rho * d;
                        }
                        if constexpr (Solids) {
                            if (!(ti.fluid & tj.fluid)) {
                                solid_pair(ti, tj, si, sj, static_cast<std::uint32_t>(i), j, r, r2,
                                           F, W, vij, v_dot_r, a_i, sum[j].acceleration, grad_i,
                                           apart ? no_grad : grad[j], moment_i,
                                           correct_gradient && !apart ? moment[j] : no_moment,
                                           acc.heating);
                                if constexpr (Xsph) {
                                    // XSPH within a body (Monaghan 1989; Gray et al. 2001).
                                    if (solid_xsph > 0 && bonded(ti, tj)) {
                                        const double wgt = solid_xsph * 2 * W / (si.rho + sj.rho);
                                        drift_i -= (sj.m * wgt) * vij;
                                        acc.drift[j] += (si.m * wgt) * vij;
                                    }
                                }
                                continue;
                            }
                        }
                        // eq. 2: the bracket is symmetric in a and b, grad_b W_ba = -grad_a W_ab.
                        const double mu_pair =
                            si.mu == sj.mu ? 2 * si.mu : cleary_pair_viscosity(si.mu, sj.mu);
                        double bracket = momentum_bracket(si.p_over_rho2, sj.p_over_rho2, si.rho,
                                                          sj.rho, mu_pair, xi, v_dot_r, r2, eta2);
                        if (fluid_av.alpha > 0)
                            bracket += monaghan_viscosity(v_dot_r, r2, eta2, h, s.sound_speed,
                                                          0.5 * (si.rho + sj.rho), fluid_av);
                        const Vec3 push = (bracket * F) * r;
                        a_i -= sj.m * push;
                        sum[j].acceleration += si.m * push;
                        if constexpr (Xsph) {
                            const double wgt = s.xsph * 2 * W / (si.rho + sj.rho);
                            drift_i -= (sj.m * wgt) * vij;
                            acc.drift[j] += (si.m * wgt) * vij;
                        }
                    }
                }
            }

            // Walls: penalty for the pressure term, eq. 2's viscous term with the wall's velocity.
            const double rho0_i = p.rest_density[i];
            double wall_viscosity = 2 * si.mu;  // 4 mu mu / (mu + mu)
            PenaltyParams penalty = s.penalty;
            bool solid_wall_av = false;
            double friction = 0;  // mu against walls (wall_friction.hpp)
            if constexpr (Solids) {
                solid_wall_av = !ti.fluid && s.solid_wall_viscosity;
                if (!ti.fluid) {
                    // The penalty at the solid's own sound speed; friction if its material has it.
                    wall_viscosity = 0;
                    const double c = ti.sound_speed;
                    penalty.strength =
                        s.penalty.strength * (c * c) / (s.sound_speed * s.sound_speed);
                    friction = sv.materials[sv.material[i]].wall_friction;
                }
            }
            // This particle's reaction on the current wall body: the force F = -m_i sum_k a_k
            // and its moment about the origin, sum_k x_k x F_k = x_i x F - sum_k r_ik x F_k
            // (moved to the body's torque point when added). Only the penalty's, the friction's
            // and the normal wall viscosity's F_k are off the line r_ik, so body_moment sums
            // - r_ik x F_k = r_ik x m_i a_k over them alone. It is
            // added to the thread's totals once per body and particle: a write per pair would
            // bounce the totals' cache line between the threads.
            std::uint32_t body = UINT32_MAX;
            Vec3 body_acceleration{}, body_moment{};
            bool touching = false;
            // With friction, the body's normal push N and its weighted sums of the tangential
            // relative velocity and of r_ik (wall_friction.hpp).
            double push = 0;
            Vec3 push_slip{}, push_r{};
            auto close_body = [&] {
                if (body == UINT32_MAX) return;
                if (push > 0) {
                    const Vec3 slip = push_slip / push;
                    const Vec3 a_f = wall_friction_acceleration(slip, push, friction, s.time_step);
                    body_acceleration += a_f;
                    body_moment += cross(push_r / push, si.m * a_f);
                    acc.heating -= si.m * dot(a_f, slip);
                }
                a_i += body_acceleration;
                const Vec3 force = -si.m * body_acceleration;
                add_reaction(acc, body, force, cross(si.x, force) + body_moment, touching,
                             w.torque_points);
            };
            double stiffness_i = 0;  // sum_k w_k (-dR/dd)
            const std::span<const std::uint32_t> wall_list = wall_pairs.of(i);
            for (std::size_t start = 0; start < wall_list.size(); start += PairBlock::size) {
                const std::size_t len = std::min(PairBlock::size, wall_list.size() - start);
                const std::uint32_t* const kk = wall_list.data() + start;
                kernel_terms<Periodic, false>(
                    kern, si.x, kk, len,
                    [wall_x](std::uint32_t k) -> const Vec3& { return wall_x[k]; }, s.box, cutoff2,
                    blk);
                if (wall_viscosity > 0)
                    wall_viscous_terms(si.v, si.rho, rho0_i, dx, xi * wall_viscosity, eta2, kk, len,
                                       wall_v, wall_area, blk, wall_viscous);
                if (solid_wall_av && s.solid_wall_viscosity_normal)
                    wall_normal_viscosity_terms(si.v, si.rho, rho0_i, dx, h, ti.sound_speed, eta2,
                                                av, kk, len, wall_v, w.normal.data(), wall_area,
                                                blk, wall_viscous);
                else if (solid_wall_av)
                    wall_artificial_viscosity_terms(si.v, si.rho, rho0_i, dx, h, ti.sound_speed,
                                                    eta2, av, kk, len, wall_v, wall_area, blk,
                                                    wall_viscous);
                for (std::size_t kb = 0; kb < len; ++kb) {
                    const std::uint32_t k = kk[kb];
                    const double r2 = blk.r2[kb];
                    if (r2 >= cutoff2) continue;
                    if (const std::uint32_t b = w.body[k]; b != body) {
                        close_body();
                        body = b;
                        body_acceleration = body_moment = Vec3{};
                        touching = false;
                        push = 0;
                        push_slip = push_r = Vec3{};
                    }
                    const Vec3 r{blk.rx[kb], blk.ry[kb], blk.rz[kb]};
                    const Vec3 nk = w.normal[k];
                    const double d = dot(r, nk);
                    Vec3 a_wall{};  // the penalty's part, then the whole
                    const double t2 = std::max(r2 - d * d, 0.0);
                    // Only the first layer is in the penalty's range: test that before any root.
                    if (d < s.penalty.range && d > -0.5 * s.penalty.range &&
                        t2 < tangential_reach2) {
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
                        const PenaltyValue pv = penalty_value(distance, penalty);
                        a_wall = (pv.acceleration * weight) * away;
                        touching = touching || (pv.acceleration != 0 && weight > 0);
                        stiffness_i += pv.stiffness * weight;
                        if (friction > 0 && pv.acceleration > 0 && weight > 0) {
                            const double push_k = pv.acceleration * weight;
                            push += push_k;
                            push_slip += push_k * tangential_part(si.v - wall_v[k], away);
                            push_r += push_k * r;
                        }
                        // The tangential part of the potential's gradient (wall_penalty.hpp).
                        if (t > 1e-12 * dx) {
                            const Vec3 t_hat = (r - d * nk) / t;
                            a_wall -= (pv.potential * w.area[k] * w2_slope) * t_hat;
                        }
                        body_moment += cross(r, si.m * a_wall);
                    }
                    // Eq. 2's viscous term against the wall (fluid), or the paper's solid-wall
                    // pairs in eq. 6's viscous sum (solid): Monaghan's artificial viscosity. Pi
                    // acts on every sample the particle moves towards (v . r < 0), the ones ahead
                    // of a sliding particle as well as the ones below an approaching one, so it
                    // damps the approach (a food does not bounce off a tooth) and drags against
                    // sliding: a viscous no-slip, the paper's intent (a gel block stays on a 30
                    // degree slope: validation, sliding-block).
                    // The fluid's is weighted by the sample's normal distance: the sheet then pulls
                    // as the half space behind it (physics/viscous_normalisation.hpp).
                    if (wall_viscosity > 0) a_wall += (wall_viscous[kb] * wall_weight(d)) * r;
                    if (solid_wall_av) {
                        // Along r, or along d n_k on the normal alone; its heat is minus its power
                        // in the relative motion.
                        const Vec3 along = s.solid_wall_viscosity_normal ? d * nk : r;
                        a_wall += wall_viscous[kb] * along;
                        acc.heating -= si.m * wall_viscous[kb] * dot(si.v - wall_v[k], along);
                        // Off the line r_ik on the normal alone: its moment, as the penalty's.
                        if (s.solid_wall_viscosity_normal)
                            body_moment += cross(r, (si.m * wall_viscous[kb]) * along);
                    }
                    body_acceleration += a_wall;
                }
            }
            close_body();
            acc.penalty_stiffness = std::max(acc.penalty_stiffness, stiffness_i);
            sum[i].acceleration += a_i;
            sum[i].density_rate += drho_i;
            if constexpr (Solids)
                if (!apart) {
                    grad[i] += grad_i;
                    if (correct_gradient) moment[i] += moment_i;
                }
            if constexpr (Xsph) acc.drift[i] += drift_i;
        }
    }

    // The bond pass's settings, and what this state holds that it must read.
    BondSettings bond;
    if (apart) {
        constexpr double none = -1e300;
        const auto [tensile, broken, c_max, minus_c_min] =
            parallel_max_each<4>(n, {0.0, 0.0, none, none}, [&](std::size_t i) {
                const RateWorkspace::SolidState& t = solid[i];
                if (t.fluid) return std::array<double, 4>{0.0, 0.0, none, none};
                return std::array<double, 4>{t.tensile ? 1.0 : 0.0, t.bond < 0 ? 1.0 : 0.0,
                                             t.sound_speed, -t.sound_speed};
            });
        bond.cutoff2 = support2;
        bond.eta2 = eta2;
        bond.h = h;
        bond.viscosity = av;
        bond.artificial_stress = artificial_stress && tensile > 0;
        bond.inverse_w_dx = inverse_w_dx;
        bond.exponent = stress_exponent;
        bond.uniform_sound_speed = c_max == -minus_c_min;
        bond.any_broken = broken > 0;
        bond.shepard_stress = shepard_stress;
        bond.torque_free = torque_free;
        bond.gradient_correction = correct_gradient;
        bond.tension_free_separation = tension_free_separation;
        bond.anchor_spacing = bond_anchor_spacing(h);
        work.bond_heating.assign(n, 0.0);
        if (records_written)
            parallel_for(n, [&](std::size_t i) {
                set_neighbourhood_fields(work.bond_records[i], solid[i], artificial[i]);
            });
        else
            write_bond_records(state, work.solid, work.artificial_stress, bond.anchor_spacing,
                               work.bond_records);
    }

    // Add the thread buffers in thread order (and with the bonds apart, each particle's bonds).
    auto combine = [&](std::size_t i) {
        Vec3 a = s.gravity;
        double d = 0;
        Vec3 drift{};
        for (int t = 0; t < threads; ++t) {
            a += sums[t].sum[i].acceleration;
            d += sums[t].sum[i].density_rate;
            if constexpr (Xsph) drift += sums[t].drift[i];
        }
        out.acceleration[i] = a;
        out.density_rate[i] = d;
        if constexpr (Solids) {
            const std::int32_t mat = sv.material[i];
            if (mat >= 0) {
                Mat3 g{};
                if (total_lagrangian) {
                    // The bonds' share: their force, and L for eq. 10 and the density rate
                    // (d rho / dt = -rho tr L, the rate of rho0 / det F).
                    g = sv.bond_velocity_gradient[i];
                    out.acceleration[i] += sv.bond_acceleration[i];
                    out.density_rate[i] -= p.density[i] * (g(0, 0) + g(1, 1) + g(2, 2));
                } else if (apart) {
                    const BondSums b =
                        bond_sums(kernel, i, split.within->of(i), work.bond_records.data(),
                                  state.data(), solid, p.rest_density[i], bond);
                    out.acceleration[i] += b.acceleration;
                    out.density_rate[i] += b.density_rate;
                    work.bond_heating[i] = b.heating;
                    g = correct_gradient ? corrected_gradient(b.velocity_gradient, b.moment)
                                         : b.velocity_gradient;
                } else {
                    for (int t = 0; t < threads; ++t) g += sums[t].velocity_gradient[i];
                    if (correct_gradient) {
                        SymTensor3 M{};
                        for (int t = 0; t < threads; ++t) M += sums[t].gradient_moment[i];
                        g = corrected_gradient(g, M);
                    }
                }
                out.stress_rate[i] = to_mat3(jaumann_stress_rate(
                    symmetric_part(sv.deviatoric_stress[i]), g, sv.materials[mat].shear_modulus));
            } else {
                out.stress_rate[i] = Mat3{};
            }
        }
        if constexpr (Xsph) out.xsph_drift[i] = drift;
    };
    if (apart) {
        // A particle's bonds cost as many as it has, its own part about 16: each thread takes
        // one range of about equal cost, so that the bond records a range reads stay in one
        // core's cache (chunks handed out in turn ran the bond pass 30 % slower on two threads).
        const NeighbourLists& within = *split.within;
        parallel_for_balanced(
            n,
            [&within](std::size_t i) {
                return static_cast<double>(within.listed_before(i)) + 16.0 * static_cast<double>(i);
            },
            combine);
    } else
        parallel_for(n, combine);
    out.wall_force.assign(w.body_count, Vec3{});
    out.wall_torque.assign(w.body_count, Vec3{});
    out.wall_contacts.assign(w.body_count, 0.0);
    out.wall_contact_force.assign(w.body_count, 0.0);
    out.penalty_stiffness = 0;
    for (int t = 0; t < threads; ++t)
        out.penalty_stiffness = std::max(out.penalty_stiffness, sums[t].penalty_stiffness);
    out.artificial_viscosity_heating = 0;
    for (int t = 0; t < threads; ++t) out.artificial_viscosity_heating += sums[t].heating;
    if (apart)
        for (const double q : work.bond_heating) out.artificial_viscosity_heating += q;
    for (int t = 0; t < threads; ++t)
        for (std::size_t b = 0; b < w.body_count; ++b) {
            out.wall_force[b] += sums[t].force[b];
            out.wall_torque[b] += sums[t].torque[b];
            out.wall_contacts[b] += sums[t].contacts[b];
            out.wall_contact_force[b] += sums[t].contact_force[b];
        }
}

template <SmoothingKernel K, bool... B>
void dispatch(const K& kernel, Flags f, auto&&... args) {
    if constexpr (sizeof...(B) == 4) {
        evaluate<K, B...>(kernel, args...);
    } else {
        const bool flags[4] = {f.periodic, f.diffusion, f.xsph, f.solids};
        const bool flag = flags[sizeof...(B)];
        if (flag)
            dispatch<K, B..., true>(kernel, f, args...);
        else
            dispatch<K, B..., false>(kernel, f, args...);
    }
}

}  // namespace

void evaluate_rates(const ParticleView& particles, const SolidView& solids,
                    const NeighbourLists& pairs, const WallView& walls,
                    const NeighbourLists& wall_pairs, const RateSettings& settings, Rates& rates,
                    RateWorkspace& work, SplitPairs split) {
    const Flags flags{settings.box.any(), settings.density_diffusion > 0,
                      settings.xsph > 0 || (settings.solid_xsph > 0 && solids.any()), solids.any()};
    visit_kernel(settings.kernel, settings.h, [&](const auto kernel) {
        dispatch(kernel, flags, particles, solids, pairs, walls, wall_pairs, settings, rates, work,
                 split);
    });
}

}  // namespace bolus
