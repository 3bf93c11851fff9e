// One SIMD register of doubles (GCC's vector extension): the lanes of the pair loops that take
// several neighbours at a time, eight with AVX-512 and four with AVX2. The arithmetic operators,
// comparisons (which give a LaneBits of -1 or 0 per lane) and `mask ? a : b` selects are GCC's
// own; this header adds what the extension lacks: a broadcast, the square root, a sum across
// the lanes and the transpose that turns the neighbours' 64-byte records into one vector per
// field.
//
// GCC 12 on this machine (a Zen 4 EPYC, which it takes for znver3) emits no gather
// instructions and builds a gathered lane from a scalar load and an insert; one 64-byte load
// per neighbour and a transpose by shuffles takes about 30 % less time for eight values
// (docs/performance.md).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

namespace bolus {

// The element type of a lane vector, or T itself for a scalar: what the templates that take
// either (the kernels' branchless forms) cast their constants to.
template <class T>
struct lane_scalar {
    using type = T;
};
template <class T>
requires requires(T t) {
    t[0];
}
struct lane_scalar<T> {
    using type = std::remove_cvref_t<decltype(std::declval<T>()[0])>;
};
template <class T>
using lane_scalar_t = typename lane_scalar<T>::type;

// A neighbour's record: eight doubles, 64 bytes (RateWorkspace::PairState's first line, each
// line of SolidState, a padded SymTensor3).
inline constexpr int record_fields = 8;

#if defined(__AVX512F__)
inline constexpr int lane_count = 8;
#else
inline constexpr int lane_count = 4;
#endif
using Lanes = double __attribute__((vector_size(8 * lane_count)));
using LaneBits = long long __attribute__((vector_size(8 * lane_count)));

// Whether the lanes are the machine's own registers. Without AVX2 or AVX-512 GCC 12 emulates
// the vector arithmetic, shuffles and selects element by element (the solid bench read 0.52e6
// particle-steps/s with the bond pass when an x86-64-v3 build still emulated 64-byte vectors),
// so there the callers keep their scalar loops.
#if defined(__AVX512F__) || defined(__AVX2__)
inline constexpr bool native_lanes = true;
#else
inline constexpr bool native_lanes = false;
#endif

// x in every lane.
inline Lanes broadcast(double x) {
    return Lanes{} + x;
}

// 0, 1, 2, ... lane_count - 1.
inline LaneBits lane_indices() {
    LaneBits k{};
    for (int q = 0; q < lane_count; ++q) k[q] = q;
    return k;
}

// The lane_count doubles at p (no alignment needed).
inline Lanes load_lanes(const void* p) {
    Lanes v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

inline Lanes lane_sqrt(Lanes x) {
#if defined(__AVX512F__)
    return _mm512_mask_sqrt_pd(x, 0xFF, x);  // the unmasked form trips -Wmaybe-uninitialized
#elif defined(__AVX2__)
    return _mm256_sqrt_pd(x);
#else
    for (int k = 0; k < lane_count; ++k) x[k] = std::sqrt(x[k]);
    return x;
#endif
}

// Whether any lane of a comparison's result is true.
inline bool any(LaneBits m) {
#if defined(__AVX512F__)
    return _mm512_test_epi64_mask(m, m) != 0;
#elif defined(__AVX2__)
    return !_mm256_testz_si256(m, m);
#else
    for (int k = 1; k < lane_count; ++k) m[0] |= m[k];
    return m[0] != 0;
#endif
}

// The sum of the lanes, always in the same order: ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7))
// with eight, (0 + 2) + (1 + 3) with four.
inline double lane_sum(Lanes x) {
#if defined(__AVX512F__)
    x += __builtin_shuffle(x, LaneBits{4, 5, 6, 7, 0, 1, 2, 3});
    x += __builtin_shuffle(x, LaneBits{2, 3, 0, 1, 6, 7, 4, 5});
    x += __builtin_shuffle(x, LaneBits{1, 0, 3, 2, 5, 4, 7, 6});
#else
    x += __builtin_shuffle(x, LaneBits{2, 3, 0, 1});
    x += __builtin_shuffle(x, LaneBits{1, 0, 3, 2});
#endif
    return x[0];
}

#if defined(__AVX512F__)
// Rows to columns in place: afterwards m[f][q] is the old m[q][f]. Three rounds of two-input
// shuffles, each one permute, unpack or lane shuffle instruction with AVX-512.
inline void transpose(Lanes (&m)[record_fields]) {
    constexpr LaneBits even{0, 8, 2, 10, 4, 12, 6, 14}, odd{1, 9, 3, 11, 5, 13, 7, 15};
    const Lanes a0 = __builtin_shuffle(m[0], m[1], even), a1 = __builtin_shuffle(m[0], m[1], odd),
                a2 = __builtin_shuffle(m[2], m[3], even), a3 = __builtin_shuffle(m[2], m[3], odd),
                a4 = __builtin_shuffle(m[4], m[5], even), a5 = __builtin_shuffle(m[4], m[5], odd),
                a6 = __builtin_shuffle(m[6], m[7], even), a7 = __builtin_shuffle(m[6], m[7], odd);
    constexpr LaneBits pairs_lo{0, 1, 8, 9, 4, 5, 12, 13}, pairs_hi{2, 3, 10, 11, 6, 7, 14, 15};
    const Lanes b0 = __builtin_shuffle(a0, a2, pairs_lo), b2 = __builtin_shuffle(a0, a2, pairs_hi),
                b1 = __builtin_shuffle(a1, a3, pairs_lo), b3 = __builtin_shuffle(a1, a3, pairs_hi),
                b4 = __builtin_shuffle(a4, a6, pairs_lo), b6 = __builtin_shuffle(a4, a6, pairs_hi),
                b5 = __builtin_shuffle(a5, a7, pairs_lo), b7 = __builtin_shuffle(a5, a7, pairs_hi);
    constexpr LaneBits quads_lo{0, 1, 2, 3, 8, 9, 10, 11}, quads_hi{4, 5, 6, 7, 12, 13, 14, 15};
    m[0] = __builtin_shuffle(b0, b4, quads_lo);
    m[1] = __builtin_shuffle(b1, b5, quads_lo);
    m[2] = __builtin_shuffle(b2, b6, quads_lo);
    m[3] = __builtin_shuffle(b3, b7, quads_lo);
    m[4] = __builtin_shuffle(b0, b4, quads_hi);
    m[5] = __builtin_shuffle(b1, b5, quads_hi);
    m[6] = __builtin_shuffle(b2, b6, quads_hi);
    m[7] = __builtin_shuffle(b3, b7, quads_hi);
}
#else
// Four rows to four columns in place (m[f][q] becomes the old m[q][f]), in two rounds of
// two-input shuffles: unpacks, then 128-bit lane permutes with AVX2.
inline void transpose4(Lanes& m0, Lanes& m1, Lanes& m2, Lanes& m3) {
    constexpr LaneBits even{0, 4, 2, 6}, odd{1, 5, 3, 7};
    const Lanes a0 = __builtin_shuffle(m0, m1, even), a1 = __builtin_shuffle(m0, m1, odd),
                a2 = __builtin_shuffle(m2, m3, even), a3 = __builtin_shuffle(m2, m3, odd);
    constexpr LaneBits lo{0, 1, 4, 5}, hi{2, 3, 6, 7};
    m0 = __builtin_shuffle(a0, a2, lo);
    m1 = __builtin_shuffle(a1, a3, lo);
    m2 = __builtin_shuffle(a0, a2, hi);
    m3 = __builtin_shuffle(a1, a3, hi);
}
#endif

// The 64-byte records at base + index[q] * stride (bytes), q < lane_count, one vector per
// field: m[f][q] is field f of record q.
inline void load_transposed(const void* base, std::size_t stride, const std::uint32_t* index,
                            Lanes (&m)[record_fields]) {
    const char* const b = static_cast<const char*>(base);
#if defined(__AVX512F__)
    for (int q = 0; q < lane_count; ++q) m[q] = load_lanes(b + index[q] * stride);
    transpose(m);
#else
    // Each record's two halves, fields 0-3 and 4-7, transposed apart.
    static_assert(2 * lane_count == record_fields);
    for (int q = 0; q < lane_count; ++q) {
        m[q] = load_lanes(b + index[q] * stride);
        m[q + 4] = load_lanes(b + index[q] * stride + sizeof(Lanes));
    }
    transpose4(m[0], m[1], m[2], m[3]);
    transpose4(m[4], m[5], m[6], m[7]);
#endif
}

// The lanes of the solid bond pass (physics/bonded_pairs.hpp), whose pair arithmetic runs in
// single precision: sixteen floats in one 64-byte register with AVX-512, eight in a 32-byte one
// with AVX2. A float operation does twice the pairs of a double one for the same instruction;
// the records they are loaded from are 32 bytes (eight floats).
#if defined(__AVX512F__)
inline constexpr int float_lane_count = 16;
#else
inline constexpr int float_lane_count = 8;
#endif
using FloatLanes = float __attribute__((vector_size(4 * float_lane_count)));
using FloatLaneBits = int __attribute__((vector_size(4 * float_lane_count)));
inline constexpr int float_record_fields = 8;

// Whether the float lanes are the machine's own registers. Without AVX2 the bond pass is off
// (bonds_apart), and the functions below only keep its code compiling.
#if defined(__AVX2__)
inline constexpr bool native_float_lanes = true;
#else
inline constexpr bool native_float_lanes = false;
#endif

inline FloatLanes broadcast_float(double x) {
    return FloatLanes{} + static_cast<float>(x);
}

inline FloatLaneBits float_lane_indices() {
    FloatLaneBits k{};
    for (int q = 0; q < float_lane_count; ++q) k[q] = q;
    return k;
}

#if defined(__AVX2__)
inline FloatLanes lane_sqrt(FloatLanes x) {
#if defined(__AVX512F__)
    return _mm512_mask_sqrt_ps(x, 0xFFFF, x);  // the unmasked form trips -Wmaybe-uninitialized
#else
    return _mm256_sqrt_ps(x);
#endif
}

// Whether any lane of a float comparison's result is true (a name of its own: with AVX-512 the
// float and double lanes' masks are the same size, and GCC converts one to the other).
inline bool any_float_lane(FloatLaneBits m) {
#if defined(__AVX512F__)
    return _mm512_test_epi32_mask(__m512i(m), __m512i(m)) != 0;
#else
    return !_mm256_testz_si256(__m256i(m), __m256i(m));
#endif
}

// The float lanes' two halves in double, added: lanes q and q + lane_count.
// (With AVX-512, the intrinsics: GCC 12 splits __builtin_convertvector of eight floats into
// four 128-bit conversions and their inserts. The masked form, all lanes set: the unmasked one
// trips -Wmaybe-uninitialized.)
inline Lanes widened_halves(FloatLanes x) {
#if defined(__AVX512F__)
    using Float8 = float __attribute__((vector_size(32)));
    const __m256 lo = Float8(__builtin_shufflevector(x, x, 0, 1, 2, 3, 4, 5, 6, 7)),
                 hi = Float8(__builtin_shufflevector(x, x, 8, 9, 10, 11, 12, 13, 14, 15));
    return Lanes(_mm512_mask_cvtps_pd(_mm512_setzero_pd(), 0xFF, lo)) +
           Lanes(_mm512_mask_cvtps_pd(_mm512_setzero_pd(), 0xFF, hi));
#else
    const __m256 v = x;
    return Lanes(_mm256_cvtps_pd(_mm256_castps256_ps128(v))) +
           Lanes(_mm256_cvtps_pd(_mm256_extractf128_ps(v, 1)));
#endif
}

// The sum of the lanes in double precision, always in the same order: lanes q and q + 8 first
// (with sixteen), then eight as ((0 + 4) + (2 + 6)) + ((1 + 5) + (3 + 7)).
inline double lane_sum(FloatLanes x) {
    return lane_sum(widened_halves(x));
}

// out[q] = lane_sum(v[q]) for q < n, bitwise: the same additions in the same order, but the
// vectors reduced lane_count at a time by a transpose-like tree, each round adding two
// two-input shuffles of a pair of vectors. With AVX-512, eight sums then take 7 adds and 14
// shuffles after widening, against 24 and 24 one at a time (docs/performance.md: one at a time,
// the horizontal sums had about 17 % of the bond pass's samples).
[[gnu::always_inline]] inline void lane_sums(const FloatLanes* v, std::size_t n, double* out) {
    constexpr std::size_t group = lane_count;
    for (std::size_t first = 0; first < n; first += group) {
        Lanes d[group];
        for (std::size_t k = 0; k < group; ++k)
            d[k] = first + k < n ? widened_halves(v[first + k]) : Lanes{};
#if defined(__AVX512F__)
        // Round 1, pairs (2p, 2p + 1): lanes 0-3 hold x_i + x_{i+4} of the first, 4-7 of the
        // second. Round 2 then takes i and i + 2, round 3 i and i + 1, as lane_sum does.
        Lanes u[4];
        for (std::size_t p = 0; p < 4; ++p)
            u[p] = __builtin_shuffle(d[2 * p], d[2 * p + 1], LaneBits{0, 1, 2, 3, 8, 9, 10, 11}) +
                   __builtin_shuffle(d[2 * p], d[2 * p + 1], LaneBits{4, 5, 6, 7, 12, 13, 14, 15});
        Lanes z[2];
        for (std::size_t p = 0; p < 2; ++p)
            z[p] = __builtin_shuffle(u[2 * p], u[2 * p + 1], LaneBits{0, 1, 8, 9, 4, 5, 12, 13}) +
                   __builtin_shuffle(u[2 * p], u[2 * p + 1], LaneBits{2, 3, 10, 11, 6, 7, 14, 15});
        const Lanes r = __builtin_shuffle(z[0], z[1], LaneBits{0, 8, 2, 10, 4, 12, 6, 14}) +
                        __builtin_shuffle(z[0], z[1], LaneBits{1, 9, 3, 11, 5, 13, 7, 15});
        constexpr std::size_t source[group] = {0, 4, 2, 6, 1, 5, 3, 7};  // r's lanes: bits reversed
#else
        // Round 1, pairs (0, 1) and (2, 3): x_i + x_{i+2}; round 2: i and i + 1.
        Lanes u[2];
        for (std::size_t p = 0; p < 2; ++p)
            u[p] = __builtin_shuffle(d[2 * p], d[2 * p + 1], LaneBits{0, 1, 4, 5}) +
                   __builtin_shuffle(d[2 * p], d[2 * p + 1], LaneBits{2, 3, 6, 7});
        const Lanes r = __builtin_shuffle(u[0], u[1], LaneBits{0, 4, 2, 6}) +
                        __builtin_shuffle(u[0], u[1], LaneBits{1, 5, 3, 7});
        constexpr std::size_t source[group] = {0, 2, 1, 3};
#endif
        for (std::size_t k = 0; k < group; ++k)
            if (first + source[k] < n) out[first + source[k]] = r[k];
    }
}

// Eight 32-byte rows to eight columns: the 8 x 8 transpose of AVX's unpacks, shuffles and
// 128-bit permutes (24 one-cycle instructions).
inline void transpose8(const __m256 (&r)[8], __m256 (&m)[8]) {
    const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]),
                 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]),
                 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]),
                 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
    const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE),
                 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE),
                 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE),
                 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
    m[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
    m[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
    m[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
    m[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
    m[4] = _mm256_permute2f128_ps(u0, u4, 0x31);
    m[5] = _mm256_permute2f128_ps(u1, u5, 0x31);
    m[6] = _mm256_permute2f128_ps(u2, u6, 0x31);
    m[7] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

// The 32-byte records (eight floats) at base + index[q] * stride (bytes), q < float_lane_count,
// one vector per field: m[f][q] is field f of record q.
inline void load_transposed(const void* base, std::size_t stride, const std::uint32_t* index,
                            FloatLanes (&m)[float_record_fields]) {
    const char* const b = static_cast<const char*>(base);
    auto load8 = [&](int first, __m256(&out)[8]) {
        __m256 r[8];
        for (int q = 0; q < 8; ++q)
            r[q] = _mm256_loadu_ps(reinterpret_cast<const float*>(b + index[first + q] * stride));
        transpose8(r, out);
    };
#if defined(__AVX512F__)
    // Records 0-7 and 8-15 transposed apart and joined. (One 64-byte row per pair of records,
    // transposed by 64-byte unpacks, shuffles and two-input permutes, takes fewer instructions
    // and measured the same: 2.405e6 - 2.417e6 particle-steps/s against 2.36e6 - 2.419e6.)
    using Float8 = float __attribute__((vector_size(32)));
    __m256 lo[8], hi[8];
    load8(0, lo);
    load8(8, hi);
    for (int f = 0; f < 8; ++f)
        m[f] = __builtin_shufflevector(Float8(lo[f]), Float8(hi[f]), 0, 1, 2, 3, 4, 5, 6, 7, 8, 9,
                                       10, 11, 12, 13, 14, 15);
#else
    __m256 cols[8];
    load8(0, cols);
    for (int f = 0; f < 8; ++f) m[f] = cols[f];
#endif
}
#else
inline FloatLanes lane_sqrt(FloatLanes x) {
    for (int q = 0; q < float_lane_count; ++q) x[q] = std::sqrt(x[q]);
    return x;
}

inline bool any_float_lane(FloatLaneBits m) {
    for (int q = 0; q < float_lane_count; ++q)
        if (m[q]) return true;
    return false;
}

inline double lane_sum(FloatLanes x) {
    double d[8];
    for (int q = 0; q < 8; ++q) d[q] = x[q];
    return ((d[0] + d[4]) + (d[2] + d[6])) + ((d[1] + d[5]) + (d[3] + d[7]));
}

inline void lane_sums(const FloatLanes* v, std::size_t n, double* out) {
    for (std::size_t q = 0; q < n; ++q) out[q] = lane_sum(v[q]);
}

inline void load_transposed(const void* base, std::size_t stride, const std::uint32_t* index,
                            FloatLanes (&m)[float_record_fields]) {
    const char* const b = static_cast<const char*>(base);
    for (int q = 0; q < float_lane_count; ++q) {
        float row[float_record_fields];
        std::memcpy(row, b + index[q] * stride, sizeof row);
        for (int f = 0; f < float_record_fields; ++f) m[f][q] = row[f];
    }
}
#endif

}  // namespace bolus
