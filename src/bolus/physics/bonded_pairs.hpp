// The bonds of a solid particle (paper eqs. 1, 6 and 11-12 over the pairs of one body), summed
// from its side only, float_lane_count partners at a time (sixteen with AVX-512, eight with
// AVX2), in single precision:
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
// separations); each particle's sums depend on its own list alone, not on how the particles are
// shared among threads.
//
// Single precision: each particle's positions, velocities and states stay in double; the pass
// reads a float copy (RateWorkspace::BondRecord, written once per evaluation) and adds each
// sum's lanes in double at the end. A separation is taken from integer anchors and small
// offsets, so it carries a float's rounding of itself (about 6e-8 of r), not of the position;
// a velocity difference carries the roundings of the two velocities (6e-8 of |v|: for a food
// moving at 0.05 m/s and 0.2 mm spacing a spurious strain rate of about 2e-5 per second). The
// rates then agree with the double-precision half-list pass to about 3e-7 of their largest
// (tests/physics_test.cpp), far inside the discretisation's error. The pair forces are still
// equal and opposite to the last bit, but each side's sum is rounded as a float, so momentum
// (and with torque_free_stress angular momentum) is kept to a float's round-off of the sums.
//
// A pair of the body with a broken particle (D = 1) is not bonded: it only pushes (each side's
// compressive pressure and Monaghan's viscosity, rates.hpp), through broken_bond below, one
// lane at a time.
#pragma once

#include <cmath>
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
    double inverse_w_dx = 0;    // 1 / W(dx)
    double anchor_spacing = 0;  // L of RateWorkspace::BondRecord (bond_anchor_spacing)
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

// The power of two at or below h: the anchors' spacing L of RateWorkspace::BondRecord. An
// offset is then at most L / 2 < h / 2, held to a float's 6e-8 of that, and the anchors are
// exact floats while |x| < 2^24 L (over 2 km at h = 0.1 mm).
inline double bond_anchor_spacing(double h) {
    return std::ldexp(1.0, std::ilogb(h));
}

// The fields of a bond record that rates.cpp's bonded neighbourhood sums write: R, the Shepard
// scale and the spin k.
inline void set_neighbourhood_fields(RateWorkspace::BondRecord& b,
                                     const RateWorkspace::SolidState& so, const SymTensor3& R) {
    const double artificial[6] = {R.xx, R.yy, R.zz, R.xy, R.xz, R.yz};
    for (int k = 0; k < 6; ++k) b.artificial[k] = static_cast<float>(artificial[k]);
    b.shepard_scale = static_cast<float>(so.shepard_scale);
    b.spin[0] = static_cast<float>(so.spin.x), b.spin[1] = static_cast<float>(so.spin.y);
    b.spin[2] = static_cast<float>(so.spin.z);
}

// Particle i's bond record from its pair and solid state and its R.
inline RateWorkspace::BondRecord bond_record(const RateWorkspace::PairState& st,
                                             const RateWorkspace::SolidState& so,
                                             const SymTensor3& R, double anchor_spacing) {
    RateWorkspace::BondRecord b{};
    const double x[3] = {st.x.x, st.x.y, st.x.z};
    for (int k = 0; k < 3; ++k) {
        const double anchor = std::nearbyint(x[k] / anchor_spacing);
        b.anchor[k] = static_cast<float>(anchor);
        b.offset[k] = static_cast<float>(x[k] - anchor * anchor_spacing);
    }
    b.rho = static_cast<float>(st.rho);
    b.mass = static_cast<float>(st.m);
    b.v[0] = static_cast<float>(st.v.x), b.v[1] = static_cast<float>(st.v.y);
    b.v[2] = static_cast<float>(st.v.z);
    b.volume = static_cast<float>(so.volume);
    b.bond = static_cast<float>(so.bond);
    b.sound_speed = static_cast<float>(so.sound_speed);
    const double stress[6] = {so.stress.xx, so.stress.yy, so.stress.zz,
                              so.stress.xy, so.stress.xz, so.stress.yz};
    for (int k = 0; k < 6; ++k) b.stress[k] = static_cast<float>(stress[k]);
    set_neighbourhood_fields(b, so, R);
    return b;
}

// Particle i's position in lanes, from its bond record, and its separations r_ib = x_i - x_b
// from a block of partners' first record lines (anchors a[0..2], offsets a[3..5]).
struct AnchoredPosition {
    FloatLanes ax, ay, az, ox, oy, oz, spacing;
    AnchoredPosition(const RateWorkspace::BondRecord& b, double anchor_spacing)
        : ax(broadcast_float(b.anchor[0])),
          ay(broadcast_float(b.anchor[1])),
          az(broadcast_float(b.anchor[2])),
          ox(broadcast_float(b.offset[0])),
          oy(broadcast_float(b.offset[1])),
          oz(broadcast_float(b.offset[2])),
          spacing(broadcast_float(anchor_spacing)) {}
    void separation(const FloatLanes (&a)[float_record_fields], FloatLanes& rx, FloatLanes& ry,
                    FloatLanes& rz) const {
        rx = (ax - a[0]) * spacing + (ox - a[3]);
        ry = (ay - a[1]) * spacing + (oy - a[4]);
        rz = (az - a[2]) * spacing + (oz - a[5]);
    }
};

// The partners of the block of `list` from `start`: the list itself, or where fewer than
// float_lane_count are left, `tail` holding them and i in the lanes left out.
inline const std::uint32_t* block_partners(std::span<const std::uint32_t> list, std::size_t start,
                                           std::size_t i, std::uint32_t (&tail)[float_lane_count]) {
    const std::size_t len = std::min<std::size_t>(float_lane_count, list.size() - start);
    if (len == float_lane_count) return list.data() + start;
    for (std::size_t q = 0; q < float_lane_count; ++q)
        tail[q] = q < len ? list[start + q] : static_cast<std::uint32_t>(i);
    return tail;
}

// The record lines of a block of partners, each transposed into one vector per field
// (core/lanes.hpp): the first two always, the third and the fourth where asked.
inline void load_bond_lines(const RateWorkspace::BondRecord* record, const std::uint32_t* jj,
                            bool third, bool fourth, FloatLanes (&a)[float_record_fields],
                            FloatLanes (&b)[float_record_fields],
                            FloatLanes (&t)[float_record_fields],
                            FloatLanes (&e)[float_record_fields]) {
    constexpr std::size_t line = 32;  // bytes: the records' lines
    constexpr std::size_t stride = sizeof(RateWorkspace::BondRecord);
    const char* const base = reinterpret_cast<const char*>(record);
    load_transposed(base, stride, jj, a);                         // anchor, offset, rho, m
    load_transposed(base + line, stride, jj, b);                  // v, V, sigma / rho^2
    if (third) load_transposed(base + 2 * line, stride, jj, t);   // sigma / rho^2, R
    if (fourth) load_transposed(base + 3 * line, stride, jj, e);  // bond, c, Shepard, spin
}

// The sums of particle i over `list` (its partners of the same body), i intact or not, from
// the bond records (and, for a broken pair, the double-precision states).
template <SmoothingKernel K>
BondSums bond_sums(const K kernel, std::size_t i, std::span<const std::uint32_t> list,
                   const RateWorkspace::BondRecord* record, const RateWorkspace::PairState* state,
                   const RateWorkspace::SolidState* solid, double rest_density_i,
                   const BondSettings& s) {
    using BondRecord = RateWorkspace::BondRecord;
    using L = FloatLanes;
    constexpr std::size_t lanes = float_lane_count;
    const RateWorkspace::SolidState ti = solid[i];
    BondSums out;
    if (!(ti.bond >= 0)) {  // i is broken: none of its pairs is a bond
        for (const std::uint32_t j : list)
            broken_bond(kernel, state[i], ti, state[j], solid[j], rest_density_i, s, out);
        return out;
    }
    const BondRecord& bi = record[i];
    const AnchoredPosition x_i(bi, s.anchor_spacing);
    const L vx_i = broadcast_float(bi.v[0]), vy_i = broadcast_float(bi.v[1]),
            vz_i = broadcast_float(bi.v[2]);
    const L rho_i = broadcast_float(bi.rho), c_i = broadcast_float(bi.sound_speed);
    const L cutoff2 = broadcast_float(s.cutoff2), eta2 = broadcast_float(s.eta2);
    const L r_min = broadcast_float(1e-9 * s.h);  // keeps 1 / r finite for coincident particles
    const float h = static_cast<float>(s.h), alpha = static_cast<float>(s.viscosity.alpha),
                beta = static_cast<float>(s.viscosity.beta);
    const L zero{}, bond_i = broadcast_float(bi.bond);
    const bool artificial = s.artificial_stress, moment = s.gradient_correction;
    const bool fourth_line =
        !s.uniform_sound_speed || s.any_broken || s.shepard_stress || s.torque_free;
    const bool any_broken = s.any_broken, shepard = s.shepard_stress, torque_free = s.torque_free,
               uniform_sound_speed = s.uniform_sound_speed;
    const float inverse_w_dx = static_cast<float>(s.inverse_w_dx);
    const int exponent = s.exponent;
    const FloatLaneBits lane_index = float_lane_indices();
    // The sums, lane by lane, added across the lanes (in double) at the end: the force terms in
    // the first loop over a chunk of the list, the velocity gradient and its moment from the
    // products the first loop keeps, in a second (with all twenty sums in one loop they did not
    // fit the registers).
    L ax{}, ay{}, az{}, drho{}, heat{};
    L g[3][3] = {};
    L mxx{}, myy{}, mzz{}, mxy{}, mxz{}, myz{};
    constexpr std::size_t chunk_blocks = 16;
    struct Products {
        L wv[3], wr[3], r[3];  // w v_ab, w r_ab and r_ab, w = -V_b F
    };
    alignas(32) Products kept[chunk_blocks];
    std::size_t blocks = 0;
    auto add_gradients = [&] {
        for (std::size_t k = 0; k < blocks; ++k) {
            const Products& p = kept[k];
            for (int x = 0; x < 3; ++x)
                for (int y = 0; y < 3; ++y) g[x][y] += p.wv[x] * p.r[y];
            if (moment) {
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
    for (std::size_t start = 0; start < list.size(); start += lanes) {
        const std::size_t len = std::min(lanes, list.size() - start);
        std::uint32_t tail[lanes];
        const std::uint32_t* const jj = block_partners(list, start, i, tail);
        // The fourth line is read only under the flags that load it, which GCC cannot tell (a
        // false -Wmaybe-uninitialized).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
        L a[float_record_fields], b[float_record_fields], t[float_record_fields],
            e[float_record_fields];
        load_bond_lines(record, jj, true, fourth_line, a, b, t, e);
        L rx, ry, rz;
        x_i.separation(a, rx, ry, rz);
        const L vx = vx_i - b[0], vy = vy_i - b[1], vz = vz_i - b[2];
        const L rho_j = a[6];
        const L r2 = rx * rx + ry * ry + rz * rz;
        FloatLaneBits bonded = lane_index < static_cast<int>(len);
        if (any_broken) {
            const FloatLaneBits broken = bonded & (e[0] != bond_i) & (r2 < cutoff2);
            for (std::size_t q = 0; q < len; ++q)
                if (broken[q])
                    broken_bond(kernel, state[i], ti, state[jj[q]], solid[jj[q]], rest_density_i, s,
                                out);
            bonded &= e[0] == bond_i;
        }
        const FloatLaneBits inside = bonded & (r2 < cutoff2);
        if (!any_float_lane(inside)) continue;
        // One division serves the kernel's 1 / r, Monaghan's 1 / (r^2 + eta^2) and 1 / rho_ab.
        const L root = lane_sqrt(r2);
        const L r = root > r_min ? root : r_min;
        const L rho_ab = 0.5f * (rho_i + rho_j), r2_eta2 = r2 + eta2;
        const L inverse = 1.0f / (r * r2_eta2 * rho_ab);
        const L F =
            inside ? kernel.gradient_factor_branchless(r, inverse * r2_eta2 * rho_ab) : zero;
        const L v_dot_r = vx * rx + vy * ry + vz * rz;
        // Monaghan's Pi where the pair closes.
        const L c_ab = uniform_sound_speed ? c_i : 0.5f * (c_i + e[1]);
        const L mu = v_dot_r < zero ? h * v_dot_r * (inverse * r * rho_ab) : zero;
        const L pi = (-alpha * c_ab * mu + beta * mu * mu) * (inverse * r * r2_eta2);
        L Txx = bi.stress[0] + b[4], Tyy = bi.stress[1] + b[5], Tzz = bi.stress[2] + b[6],
          Txy = bi.stress[3] + b[7], Txz = bi.stress[4] + t[0], Tyz = bi.stress[5] + t[1];
        if (artificial) {
            const L fn =
                artificial_stress_factor(kernel.value_branchless(r), inverse_w_dx, exponent);
            Txx += fn * (bi.artificial[0] + t[2]);
            Tyy += fn * (bi.artificial[1] + t[3]);
            Tzz += fn * (bi.artificial[2] + t[4]);
            Txy += fn * (bi.artificial[3] + t[5]);
            Txz += fn * (bi.artificial[4] + t[6]);
            Tyz += fn * (bi.artificial[5] + t[7]);
        }
        if (shepard) {
            const L scale = 0.5f * (bi.shepard_scale + e[2]);
            Txx *= scale, Tyy *= scale, Tzz *= scale, Txy *= scale, Txz *= scale, Tyz *= scale;
        }
        // (T - Pi I) . r F, then the torque-free term (k_a + k_b) x r F.
        L px = F * (Txx * rx + Txy * ry + Txz * rz - pi * rx);
        L py = F * (Txy * rx + Tyy * ry + Tyz * rz - pi * ry);
        L pz = F * (Txz * rx + Tyz * ry + Tzz * rz - pi * rz);
        if (torque_free) {
            const L kx = bi.spin[0] + e[3], ky = bi.spin[1] + e[4], kz = bi.spin[2] + e[5];
            px += F * (ky * rz - kz * ry);
            py += F * (kz * rx - kx * rz);
            pz += F * (kx * ry - ky * rx);
        }
        const L m_j = a[7];
        ax += m_j * px;
        ay += m_j * py;
        az += m_j * pz;
        const L continuity = v_dot_r * F;
        drho += m_j * continuity;
        heat += m_j * pi * continuity;
        const L w = -(b[3] * F);  // -V_b F
        Products& p = kept[blocks];
        p.wv[0] = w * vx, p.wv[1] = w * vy, p.wv[2] = w * vz;
        p.wr[0] = w * rx, p.wr[1] = w * ry, p.wr[2] = w * rz;
        p.r[0] = rx, p.r[1] = ry, p.r[2] = rz;
        if (++blocks == chunk_blocks) add_gradients();
    }
#pragma GCC diagnostic pop
    add_gradients();
    // The twenty sums across their lanes together (lane_sums; the moment's six only with it).
    const L lane_totals[20] = {ax,      ay,      az,      drho,    heat,    g[0][0], g[0][1],
                               g[0][2], g[1][0], g[1][1], g[1][2], g[2][0], g[2][1], g[2][2],
                               mxx,     myy,     mzz,     mxy,     mxz,     myz};
    double total[20] = {};
    lane_sums(lane_totals, moment ? 20 : 14, total);
    out.acceleration += Vec3{total[0], total[1], total[2]};
    out.density_rate += total[3];
    out.heating += 0.5 * state[i].m * total[4];
    for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y) out.velocity_gradient(x, y) = total[5 + 3 * x + y];
    out.moment = {total[14], total[15], total[16], total[17], total[18], total[19]};
    return out;
}

// What neighbourhood_sums reads of the pass and of this evaluation.
struct NeighbourhoodSettings {
    double cutoff2 = 0, anchor_spacing = 0, inverse_w_dx = 0;
    int exponent = 4;
    bool smoothed_stress = false;    // sum_b V_b W_ab sigma_b / rho_b^2
    bool torque_free = false;        // B_a = sum_b m_b F r (x) r
    bool artificial_moment = false;  // C_a = sum_b m_b F f r (x) r, for i (torque_free)
    bool any_broken = false;         // else every listed partner of an intact particle is bonded
};

// The sums of rates.cpp's bonded_neighbourhood_sums for intact particle i over its bonded
// partners in `list` (the same body), its own term left out: the Shepard weight sum_b V_b W_ab,
// with smoothed_stress the weighted sum of sigma_b / rho_b^2, with torque_free the moments B and
// C of torque_free_stress.hpp. From the bond records' first lines (the position, mass, volume
// and sigma / rho^2; the bond key where a particle is broken), float_lane_count partners at a
// time, in single precision as bond_sums, added across the lanes in double.
template <SmoothingKernel K>
RateWorkspace::NeighbourhoodSums neighbourhood_sums(const K kernel, std::size_t i,
                                                    std::span<const std::uint32_t> list,
                                                    const RateWorkspace::BondRecord* record,
                                                    const NeighbourhoodSettings& s) {
    using BondRecord = RateWorkspace::BondRecord;
    using L = FloatLanes;
    constexpr std::size_t lanes = float_lane_count;
    const BondRecord& bi = record[i];
    const AnchoredPosition x_i(bi, s.anchor_spacing);
    const L cutoff2 = broadcast_float(s.cutoff2);
    const L zero{}, bond_i = broadcast_float(bi.bond);
    const L r_min = broadcast_float(1e-9 * kernel.support());  // 1 / r finite for a coincidence
    const bool smoothed = s.smoothed_stress, torque_free = s.torque_free,
               artificial = s.artificial_moment, any_broken = s.any_broken;
    const FloatLaneBits lane_index = float_lane_indices();
    L weight{}, stress[6] = {}, moment[6] = {}, artificial_moment[6] = {};
    for (std::size_t start = 0; start < list.size(); start += lanes) {
        const std::size_t len = std::min(lanes, list.size() - start);
        std::uint32_t tail[lanes];
        const std::uint32_t* const jj = block_partners(list, start, i, tail);
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
        L a[float_record_fields], b[float_record_fields], t[float_record_fields],
            e[float_record_fields];
        load_bond_lines(record, jj, smoothed, any_broken, a, b, t, e);
        L rx, ry, rz;
        x_i.separation(a, rx, ry, rz);
        const L r2 = rx * rx + ry * ry + rz * rz;
        FloatLaneBits inside = (lane_index < static_cast<int>(len)) & (r2 < cutoff2);
        if (any_broken) inside &= e[0] == bond_i;
        if (!any_float_lane(inside)) continue;
        const L root = lane_sqrt(r2);
        const L r = root > r_min ? root : r_min;
        const L W = inside ? kernel.value_branchless(r) : zero;
        const L vw = b[3] * W;  // V_b W_ab
        weight += vw;
        if (smoothed) {
            const L sb[6] = {b[4], b[5], b[6], b[7], t[0], t[1]};
            for (int k = 0; k < 6; ++k) stress[k] += vw * sb[k];
        }
        if (torque_free) {
            const L mF = inside ? a[7] * kernel.gradient_factor_branchless(r) : zero;
            const L rr[6] = {rx * rx, ry * ry, rz * rz, rx * ry, rx * rz, ry * rz};
            for (int k = 0; k < 6; ++k) moment[k] += mF * rr[k];
            if (artificial) {
                const L mFf = mF * artificial_stress_factor(W, s.inverse_w_dx, s.exponent);
                for (int k = 0; k < 6; ++k) artificial_moment[k] += mFf * rr[k];
            }
        }
#pragma GCC diagnostic pop
    }
    // The sums across their lanes together (lane_sums), those that were taken.
    L lane_totals[19];
    std::size_t taken = 0;
    lane_totals[taken++] = weight;
    auto take = [&](bool on, const L(&c)[6]) {
        if (on)
            for (int k = 0; k < 6; ++k) lane_totals[taken++] = c[k];
    };
    take(smoothed, stress);
    take(torque_free, moment);
    take(artificial, artificial_moment);
    double total[19] = {};
    lane_sums(lane_totals, taken, total);
    std::size_t next = 1;
    auto tensor = [&](bool on, SymTensor3& t) {
        if (!on) return;
        t = {total[next],     total[next + 1], total[next + 2],
             total[next + 3], total[next + 4], total[next + 5]};
        next += 6;
    };
    RateWorkspace::NeighbourhoodSums out;
    out.weight = total[0];
    tensor(smoothed, out.stress);
    tensor(torque_free, out.moment);
    tensor(artificial, out.artificial_moment);
    return out;
}

}  // namespace bolus
