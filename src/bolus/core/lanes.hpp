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

#if defined(__AVX512F__) || defined(__AVX2__)
#include <immintrin.h>
#endif

namespace bolus {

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

}  // namespace bolus
