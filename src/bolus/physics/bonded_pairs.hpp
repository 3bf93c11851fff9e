// The bonds of a solid particle (paper eqs. 1, 6 and 11-12 over the pairs of one body), summed
// from its side only, lane_count partners at a time (eight with AVX-512, four with AVX2):
//
//   d rho_a / dt  = sum_b m_b v_ab . grad_a W_ab                                           (1)
//   d v_a / dt    = sum_b m_b (T_ab - Pi_ab I) . grad_a W_ab,
//                   T_ab = sigma_a / rho_a^2 + sigma_b / rho_b^2 + f_ab^n (R_a + R_b)       (6)
//   grad v_a      = -sum_b V_b v_ab (x) grad_a W_ab                                       (11-12)
//   M_a           = -sum_b V_b r_ab (x) grad_a W_ab            (with gradient_correction)
//
// grad_a W_ab = r_ab F(r_ab); Pi_ab is Monaghan's viscosity (solid/artificial_viscosity.hpp),
// f_ab^n and R Gray's artificial stress (solid/artificial_stress.hpp); with shepard_stress T_ab
// is scaled by (S_a^-1 + S_b^-1) / 2 and with torque_free_stress (k_a + k_b) x r_ab F is added
// (rates.cpp, torque_free_stress.hpp). These are the bonded pairs of rates.cpp's half-list pass,
// the same terms, from full lists of the pairs within each body (NeighbourLists::split_by_group):
// each pair is computed from both sides, and nothing is added to the partner. The two sides'
// pair forces are equal and opposite to the last bit (the same operations on negated
// separations), so momentum is kept as with half lists; each particle's sums depend on its own
// list alone, not on how the particles are shared among threads.
//
// A pair of the body with a broken particle (D = 1) is not bonded: it only pushes (each side's
// compressive pressure and Monaghan's viscosity, rates.hpp), through broken_bond below, one
// lane at a time.
#pragma once

#include <cstdint>
#include <span>

#include "bolus/core/lanes.hpp"
#include "bolus/core/mat3.hpp"
#include "bolus/core/sym_tensor3.hpp"
#include "bolus/core/vec3.hpp"
#include "bolus/kernels/kernel.hpp"
#include "bolus/physics/rates.hpp"

namespace bolus {

struct BondSettings {
    double cutoff2, eta2, h;
    ArtificialViscosity viscosity;
    // Gray's term: read where some particle's R is not zero (R_b from `artificial`).
    bool artificial_stress = false;
    double inverse_w_dx = 0;  // 1 / W(dx)
    int exponent = 4;
    bool uniform_sound_speed = true;  // else each partner's sound speed is read
    bool any_broken = false;          // else every listed pair of an intact particle is bonded
    bool shepard_stress = false, torque_free = false, gradient_correction = false;
    bool tension_free_separation = false;
};

// One particle's sums over its bonds (and its body's broken pairs).
struct BondSums {
    Vec3 acceleration;
    double density_rate = 0;
    Mat3 velocity_gradient;  // sum -V_b v_ab (x) grad_a W_ab
    SymTensor3 moment;       // M_a, with gradient_correction
    double heating = 0;      // this side's half of m_a m_b Pi_ab F v_ab . r_ab
};

// A pair of one body where a particle is broken, from a's side: it pushes with each side's
// compressive pressure and Monaghan's viscosity, and (tension_free_separation) while it opens
// it enters eq. 1 only to relieve a compressed a (rates.hpp).
template <SmoothingKernel K>
inline void broken_bond(const K kernel, const RateWorkspace::PairState& si,
                        const RateWorkspace::SolidState& ti, const RateWorkspace::PairState& sj,
                        const RateWorkspace::SolidState& tj, double rest_density_i,
                        const BondSettings& s, BondSums& out) {
    const Vec3 r = si.x - sj.x;
    const double r2 = norm2(r);
    if (r2 >= s.cutoff2) return;
    const double F = kernel.gradient_factor(std::sqrt(r2));
    const Vec3 vij = si.v - sj.v;
    const double v_dot_r = dot(vij, r);
    const double continuity = v_dot_r * F;
    if (!(s.tension_free_separation && continuity < 0) || si.rho > rest_density_i)
        out.density_rate += sj.m * continuity;
    const double pi =
        monaghan_viscosity(v_dot_r, r2, s.eta2, s.h, 0.5 * (ti.sound_speed + tj.sound_speed),
                           0.5 * (si.rho + sj.rho), s.viscosity);
    out.heating += 0.5 * si.m * sj.m * pi * F * v_dot_r;
    out.acceleration -= (sj.m * (ti.contact + tj.contact + pi) * F) * r;
}

// The sums of particle i over `list` (its partners of the same body), i intact or not.
// `artificial` holds R of every particle and is readable 64 bytes from each element (padded).
template <SmoothingKernel K>
BondSums bond_sums(const K kernel, std::size_t i, std::span<const std::uint32_t> list,
                   const RateWorkspace::PairState* state, const RateWorkspace::SolidState* solid,
                   const SymTensor3* artificial, double rest_density_i, const BondSettings& s) {
    using PairState = RateWorkspace::PairState;
    using SolidState = RateWorkspace::SolidState;
    const PairState si = state[i];
    const SolidState ti = solid[i];
    BondSums out;
    if (!(ti.bond >= 0)) {  // i is broken: none of its pairs is a bond
        for (const std::uint32_t j : list)
            broken_bond(kernel, si, ti, state[j], solid[j], rest_density_i, s, out);
        return out;
    }
    const bool second_line =
        !s.uniform_sound_speed || s.any_broken || s.shepard_stress || s.torque_free;
    const SymTensor3 Ri = artificial[i];
    const Lanes xi = broadcast(si.x.x), yi = broadcast(si.x.y), zi = broadcast(si.x.z);
    const Lanes vxi = broadcast(si.v.x), vyi = broadcast(si.v.y), vzi = broadcast(si.v.z);
    const Lanes rho_i = broadcast(si.rho), c_i = broadcast(ti.sound_speed);
    const Lanes cutoff2 = broadcast(s.cutoff2), eta2 = broadcast(s.eta2);
    const Lanes r_min = broadcast(1e-9 * s.h);  // keeps 1 / r finite for coincident particles
    const Lanes zero{}, bond_i = broadcast(ti.bond);
    const LaneBits lane_index = lane_indices();
    // The sums, lane by lane, added across the lanes at the end: the force terms in the first
    // loop over a chunk of the list, the velocity gradient and its moment from the products the
    // first loop keeps, in a second (with all twenty sums in one loop they did not fit the
    // registers: 65 of the loop's 450 sampled instructions were vector moves to and from the
    // stack).
    Lanes ax{}, ay{}, az{}, drho{}, heat{};
    Lanes g[3][3] = {};
    Lanes mxx{}, myy{}, mzz{}, mxy{}, mxz{}, myz{};
    constexpr std::size_t chunk_blocks = 16;
    struct Products {
        Lanes wv[3], wr[3], r[3];  // w v_ab, w r_ab and r_ab, w = -V_b F
    };
    alignas(64) Products kept[chunk_blocks];
    std::size_t blocks = 0;
    auto add_gradients = [&] {
        for (std::size_t k = 0; k < blocks; ++k) {
            const Products& p = kept[k];
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) g[x][y] += p.wv[x] * p.r[y];
            if (s.gradient_correction) {
                mxx += p.wr[0] * p.r[0];
                myy += p.wr[1] * p.r[1];
                mzz += p.wr[2] * p.r[2];
                mxy += p.wr[0] * p.r[1];
                mxz += p.wr[0] * p.r[2];
                myz += p.wr[1] * p.r[2];
            }
        }
        blocks = 0;
    };
    for (std::size_t start = 0; start < list.size(); start += lane_count) {
        const std::size_t len = std::min<std::size_t>(lane_count, list.size() - start);
        std::uint32_t tail[lane_count];
        const std::uint32_t* jj = list.data() + start;
        if (len < lane_count) {
            for (std::size_t q = 0; q < lane_count; ++q)
                tail[q] = q < len ? jj[q] : static_cast<std::uint32_t>(i);  // i: a lane left out
            jj = tail;
        }
        // c and R are read only under the flags that load them, which GCC cannot tell (a false
        // -Wmaybe-uninitialized).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
        Lanes a[record_fields], b[record_fields], c[record_fields], R[record_fields];
        load_transposed(state, sizeof(PairState), jj, a);   // x, v, P / rho^2, rho
        load_transposed(solid, sizeof(SolidState), jj, b);  // sigma / rho^2, V, m
        if (second_line)                                    // c, bond, S^-1, k, contact
            load_transposed(reinterpret_cast<const char*>(solid) + 64, sizeof(SolidState), jj, c);
        if (s.artificial_stress) load_transposed(artificial, sizeof(SymTensor3), jj, R);
        const Lanes rx = xi - a[0], ry = yi - a[1], rz = zi - a[2];
        const Lanes vx = vxi - a[3], vy = vyi - a[4], vz = vzi - a[5];
        const Lanes rho_j = a[7];
        const Lanes r2 = rx * rx + ry * ry + rz * rz;
        LaneBits bonded = lane_index < static_cast<long long>(len);
        if (s.any_broken) {
            const LaneBits broken = bonded & (c[1] != bond_i) & (r2 < cutoff2);
            for (std::size_t q = 0; q < len; ++q)
                if (broken[q])
                    broken_bond(kernel, si, ti, state[jj[q]], solid[jj[q]], rest_density_i, s, out);
            bonded &= c[1] == bond_i;
        }
        const LaneBits inside = bonded & (r2 < cutoff2);
        if (!any(inside)) continue;
        // One division serves the kernel's 1 / r, Monaghan's 1 / (r^2 + eta^2) and 1 / rho_ab.
        const Lanes root = lane_sqrt(r2);
        const Lanes r = root > r_min ? root : r_min;
        const Lanes rho_ab = 0.5 * (rho_i + rho_j), r2_eta2 = r2 + eta2;
        const Lanes inverse = 1.0 / (r * r2_eta2 * rho_ab);
        const Lanes F =
            inside ? kernel.gradient_factor_branchless(r, inverse * r2_eta2 * rho_ab) : zero;
        const Lanes v_dot_r = vx * rx + vy * ry + vz * rz;
        // Monaghan's Pi where the pair closes.
        const Lanes c_ab = s.uniform_sound_speed ? c_i : 0.5 * (c_i + c[0]);
        const Lanes mu = v_dot_r < zero ? s.h * v_dot_r * (inverse * r * rho_ab) : zero;
        const Lanes pi =
            (-s.viscosity.alpha * c_ab * mu + s.viscosity.beta * mu * mu) * (inverse * r * r2_eta2);
        Lanes Txx = ti.stress.xx + b[0], Tyy = ti.stress.yy + b[1], Tzz = ti.stress.zz + b[2],
              Txy = ti.stress.xy + b[3], Txz = ti.stress.xz + b[4], Tyz = ti.stress.yz + b[5];
        if (s.artificial_stress) {
            const Lanes fn =
                artificial_stress_factor(kernel.value_branchless(r), s.inverse_w_dx, s.exponent);
            Txx += fn * (Ri.xx + R[0]);
            Tyy += fn * (Ri.yy + R[1]);
            Tzz += fn * (Ri.zz + R[2]);
            Txy += fn * (Ri.xy + R[3]);
            Txz += fn * (Ri.xz + R[4]);
            Tyz += fn * (Ri.yz + R[5]);
        }
        if (s.shepard_stress) {
            const Lanes scale = 0.5 * (ti.shepard_scale + c[2]);
            Txx *= scale, Tyy *= scale, Tzz *= scale, Txy *= scale, Txz *= scale, Tyz *= scale;
        }
        // (T - Pi I) . r F, then the torque-free term (k_a + k_b) x r F.
        Lanes px = F * (Txx * rx + Txy * ry + Txz * rz - pi * rx);
        Lanes py = F * (Txy * rx + Tyy * ry + Tyz * rz - pi * ry);
        Lanes pz = F * (Txz * rx + Tyz * ry + Tzz * rz - pi * rz);
        if (s.torque_free) {
            const Lanes kx = ti.spin.x + c[3], ky = ti.spin.y + c[4], kz = ti.spin.z + c[5];
            px += F * (ky * rz - kz * ry);
            py += F * (kz * rx - kx * rz);
            pz += F * (kx * ry - ky * rx);
        }
        const Lanes m_j = b[7];
        ax += m_j * px;
        ay += m_j * py;
        az += m_j * pz;
        const Lanes continuity = v_dot_r * F;
        drho += m_j * continuity;
        heat += m_j * pi * continuity;
        const Lanes w = -(b[6] * F);  // -V_b F
        Products& p = kept[blocks];
        p.wv[0] = w * vx, p.wv[1] = w * vy, p.wv[2] = w * vz;
        p.wr[0] = w * rx, p.wr[1] = w * ry, p.wr[2] = w * rz;
        p.r[0] = rx, p.r[1] = ry, p.r[2] = rz;
        if (++blocks == chunk_blocks) add_gradients();
    }
#pragma GCC diagnostic pop
    add_gradients();
    out.acceleration += Vec3{lane_sum(ax), lane_sum(ay), lane_sum(az)};
    out.density_rate += lane_sum(drho);
    out.heating += 0.5 * si.m * lane_sum(heat);
    for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) out.velocity_gradient(x, y) = lane_sum(g[x][y]);
    out.moment = {lane_sum(mxx), lane_sum(myy), lane_sum(mzz),
                  lane_sum(mxy), lane_sum(mxz), lane_sum(myz)};
    return out;
}

}  // namespace bolus
