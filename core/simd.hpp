// SIMD lanes for the pair kernel: GCC vector types, so that the contact law is written once, as
// ordinary arithmetic, and runs on one pair (double) or on a pack of pairs (Pack).
//
// Width follows the build's instruction set: 8 lanes with AVX-512, 4 with AVX2 (a Zen 3, the AVX2
// nodes of a cluster), none otherwise (the kernel then runs its scalar loop only).
// IEEE arithmetic in every lane, so a pair gets the same force in a lane as in the scalar loop.
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstdint>

namespace saltation::simd {

#if defined(__AVX512F__)
inline constexpr std::uint32_t width = 8;
using Pack = double __attribute__((vector_size(64)));
using Mask = std::int64_t __attribute__((vector_size(64)));  // all ones or all zeros per lane
inline Pack sqrt(Pack v) { return reinterpret_cast<Pack>(_mm512_sqrt_pd(reinterpret_cast<__m512d>(v))); }
inline Pack widen(const std::int8_t* p) {  // 8 small integers to doubles
  return reinterpret_cast<Pack>(_mm512_cvtepi32_pd(_mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)))));
}
#elif defined(__AVX2__)
inline constexpr std::uint32_t width = 4;
using Pack = double __attribute__((vector_size(32)));
using Mask = std::int64_t __attribute__((vector_size(32)));  // all ones or all zeros per lane
inline Pack sqrt(Pack v) { return reinterpret_cast<Pack>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v))); }
inline Pack widen(const std::int8_t* p) {  // 4 small integers to doubles
  std::int32_t four;
  __builtin_memcpy(&four, p, sizeof four);
  return reinterpret_cast<Pack>(_mm256_cvtepi32_pd(_mm_cvtepi8_epi32(_mm_cvtsi32_si128(four))));
}
#else
inline constexpr std::uint32_t width = 1;
#endif
// The image along x of a padding entry of the pair tables (pair_tables.hpp), a grain paired
// with itself: 100 box lengths apart is out of contact for any grain (a box is at least three
// diameters long), and far from overflowing a square.
inline constexpr std::int8_t padding_image = 100;

// One grain as the pair kernel reads it, x y z R vx vy vz 1/m, in one cache line.
struct alignas(64) Record {
  double v[8];
};
inline Record make_record(double x, double y, double z, double radius, double vx, double vy, double vz,
                          double inv_mass) {
  return {{x, y, z, radius, vx, vy, vz, inv_mass}};
}
// One pair force on one grain, fx fy fz 0.
struct alignas(32) Slot {
  double v[4];
};

// sum -= slot.
inline void subtract_slot(Slot& sum, const Slot& slot) {
#if defined(__AVX2__)
  _mm256_store_pd(sum.v, _mm256_sub_pd(_mm256_load_pd(sum.v), _mm256_load_pd(slot.v)));
#else
  sum.v[0] -= slot.v[0], sum.v[1] -= slot.v[1], sum.v[2] -= slot.v[2];
#endif
}

#if defined(__AVX512F__)
// vunpcklpd / vunpckhpd: the even (odd) elements of a and b interleaved within each 128-bit lane.
// As vector shuffles rather than the intrinsics, whose "undefined" pass-through operand GCC 12
// reports as uninitialised where they are inlined (the same instructions).
inline __m512d unpack_low(__m512d a, __m512d b) { return __builtin_shufflevector(a, b, 0, 8, 2, 10, 4, 12, 6, 14); }
inline __m512d unpack_high(__m512d a, __m512d b) { return __builtin_shufflevector(a, b, 1, 9, 3, 11, 5, 13, 7, 15); }

// The records of 8 grains index[l], l = 0..7, as columns, by an 8 x 8 transpose: column c holds
// field c (x y z R vx vy vz 1/m) of the 8 grains, lane l that of grain index[l].
inline void record_columns(const Record* records, const std::uint32_t* index, Pack column[8]) {
  __m512d r[8];
  for (int l = 0; l < 8; ++l) r[l] = _mm512_load_pd(records[index[l]].v);
  __m512d t[8];
  for (int l = 0; l < 4; ++l) {
    t[2 * l] = unpack_low(r[2 * l], r[2 * l + 1]);
    t[2 * l + 1] = unpack_high(r[2 * l], r[2 * l + 1]);
  }
  const __m512i lo2 = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi2 = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  const __m512i lo4 = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), hi4 = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  // s[c] holds field c (and c + 4) of rows 0-3 (s[c]) or rows 4-7 (s[4 + c]).
  const __m512d s0 = _mm512_permutex2var_pd(t[0], lo2, t[2]), s4 = _mm512_permutex2var_pd(t[4], lo2, t[6]);
  const __m512d s1 = _mm512_permutex2var_pd(t[1], lo2, t[3]), s5 = _mm512_permutex2var_pd(t[5], lo2, t[7]);
  const __m512d s2 = _mm512_permutex2var_pd(t[0], hi2, t[2]), s6 = _mm512_permutex2var_pd(t[4], hi2, t[6]);
  const __m512d s3 = _mm512_permutex2var_pd(t[1], hi2, t[3]), s7 = _mm512_permutex2var_pd(t[5], hi2, t[7]);
  const __m512d c[8] = {_mm512_permutex2var_pd(s0, lo4, s4), _mm512_permutex2var_pd(s1, lo4, s5),
                        _mm512_permutex2var_pd(s2, lo4, s6), _mm512_permutex2var_pd(s3, lo4, s7),
                        _mm512_permutex2var_pd(s0, hi4, s4), _mm512_permutex2var_pd(s1, hi4, s5),
                        _mm512_permutex2var_pd(s2, hi4, s6), _mm512_permutex2var_pd(s3, hi4, s7)};
  for (int f = 0; f < 8; ++f) column[f] = reinterpret_cast<Pack>(c[f]);
}

// For W = 8 pairs: their forces F_l = (fx, fy, fz)[l] as 256-bit vectors (fx fy fz 0), two to
// a 512-bit register: f[0] holds F_0 F_1, f[1] F_2 F_3, f[2] F_4 F_5, f[3] F_6 F_7.
inline void pair_forces_by_pair(Pack fx, Pack fy, Pack fz, __m512d f[4]) {
  const __m512d x = reinterpret_cast<__m512d>(fx), y = reinterpret_cast<__m512d>(fy);
  const __m512d z = reinterpret_cast<__m512d>(fz), zero = _mm512_setzero_pd();
  const __m512d a = _mm512_unpacklo_pd(x, y), b = _mm512_unpackhi_pd(x, y);  // pairs 0 2 4 6 | 1 3 5 7
  const __m512d c = _mm512_unpacklo_pd(z, zero), d = _mm512_unpackhi_pd(z, zero);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), hi = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
  const __m512d p02 = _mm512_permutex2var_pd(a, lo, c), p13 = _mm512_permutex2var_pd(b, lo, d);
  const __m512d p46 = _mm512_permutex2var_pd(a, hi, c), p57 = _mm512_permutex2var_pd(b, hi, d);
  const __m512i first = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), second = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
  f[0] = _mm512_permutex2var_pd(p02, first, p13), f[1] = _mm512_permutex2var_pd(p02, second, p13);
  f[2] = _mm512_permutex2var_pd(p46, first, p57), f[3] = _mm512_permutex2var_pd(p46, second, p57);
}

// Pair l's force, l = 0..7, from pair_forces_by_pair.
inline __m256d pair_force_of(const __m512d f[4], int l) {
  return l % 2 ? _mm512_extractf64x4_pd(f[l / 2], 1) : _mm512_castpd512_pd256(f[l / 2]);
}

// sums[index[l]] += F_l (`add`) or -= F_l, l = 0..7, in lane order (two lanes may name the same
// grain), for forces f from pair_forces_by_pair.
template <bool add>
inline void add_by_lane(Slot* sums, const std::uint32_t* index, const __m512d f[4]) {
  for (int l = 0; l < 8; ++l) {
    double* s = sums[index[l]].v;
    const __m256d v = _mm256_load_pd(s), force = pair_force_of(f, l);
    _mm256_store_pd(s, add ? _mm256_add_pd(v, force) : _mm256_sub_pd(v, force));
  }
}

// For W = 8 pairs (i[l], j[l]) with forces f: sums[j[l]] -= F_l.
inline void subtract_pair_forces(Slot* sums, const std::uint32_t* j, const __m512d f[4]) { add_by_lane<false>(sums, j, f); }

// For the 8 first grains i[l] of a group of packs (pair_tables.hpp) with their summed forces
// f: sums[i[l]] += F_l (padding lanes repeat lane 0's grain with a zero force).
inline void add_lane_sums(Slot* sums, const std::uint32_t* i, const __m512d f[4]) { add_by_lane<true>(sums, i, f); }

// For W = 8 pairs: their forces to slots[l], l = 0..7, two slots per 512-bit store.
inline void store_slots(Slot* slots, const __m512d f[4]) {
  for (int q = 0; q < 4; ++q) _mm512_storeu_pd(slots[2 * q].v, f[q]);
}
// The forces of one pack of pairs as pair_forces_by_pair leaves them.
using PackForces = __m512d[4];
#elif defined(__AVX2__)
// The rows a, b, c, d of a 4 x 4 block as its columns (in place).
inline void transpose_4x4(__m256d& a, __m256d& b, __m256d& c, __m256d& d) {
  const __m256d ab_low = _mm256_unpacklo_pd(a, b), ab_high = _mm256_unpackhi_pd(a, b);  // a0 b0 a2 b2 | a1 b1 a3 b3
  const __m256d cd_low = _mm256_unpacklo_pd(c, d), cd_high = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(ab_low, cd_low, 0x20), b = _mm256_permute2f128_pd(ab_high, cd_high, 0x20);
  c = _mm256_permute2f128_pd(ab_low, cd_low, 0x31), d = _mm256_permute2f128_pd(ab_high, cd_high, 0x31);
}

// The records of 4 grains index[l], l = 0..3, as columns, by two 4 x 4 transposes: column c holds
// field c (x y z R vx vy vz 1/m) of the 4 grains, lane l that of grain index[l].
inline void record_columns(const Record* records, const std::uint32_t* index, Pack column[8]) {
  __m256d low[4], high[4];
  for (int l = 0; l < 4; ++l) low[l] = _mm256_load_pd(records[index[l]].v), high[l] = _mm256_load_pd(records[index[l]].v + 4);
  transpose_4x4(low[0], low[1], low[2], low[3]);
  transpose_4x4(high[0], high[1], high[2], high[3]);
  for (int f = 0; f < 4; ++f) column[f] = reinterpret_cast<Pack>(low[f]), column[4 + f] = reinterpret_cast<Pack>(high[f]);
}

// For W = 4 pairs: their forces F_l = (fx fy fz 0)[l], one 256-bit vector each.
inline void pair_forces_by_pair(Pack fx, Pack fy, Pack fz, __m256d f[4]) {
  f[0] = reinterpret_cast<__m256d>(fx), f[1] = reinterpret_cast<__m256d>(fy), f[2] = reinterpret_cast<__m256d>(fz);
  f[3] = _mm256_setzero_pd();
  transpose_4x4(f[0], f[1], f[2], f[3]);
}

// sums[index[l]] += F_l (`add`) or -= F_l, l = 0..3, in lane order (two lanes may name the same
// grain), for forces f from pair_forces_by_pair.
template <bool add>
inline void add_by_lane(Slot* sums, const std::uint32_t* index, const __m256d f[4]) {
  for (int l = 0; l < 4; ++l) {
    double* s = sums[index[l]].v;
    const __m256d v = _mm256_load_pd(s);
    _mm256_store_pd(s, add ? _mm256_add_pd(v, f[l]) : _mm256_sub_pd(v, f[l]));
  }
}
inline void subtract_pair_forces(Slot* sums, const std::uint32_t* j, const __m256d f[4]) { add_by_lane<false>(sums, j, f); }
inline void add_lane_sums(Slot* sums, const std::uint32_t* i, const __m256d f[4]) { add_by_lane<true>(sums, i, f); }
inline void store_slots(Slot* slots, const __m256d f[4]) {
  for (int l = 0; l < 4; ++l) _mm256_store_pd(slots[l].v, f[l]);
}
using PackForces = __m256d[4];
#endif

#if defined(__AVX512F__) || defined(__AVX2__)
inline Pack select(Mask m, Pack a, Pack b) { return m ? a : b; }
inline Pack max(Pack a, Pack b) { return a > b ? a : b; }
inline int count(Mask m) {  // lanes set: one mask extraction and a popcount, not a loop over lanes
#if defined(__AVX512F__)
  return __builtin_popcount(_mm512_test_epi64_mask(reinterpret_cast<__m512i>(m), reinterpret_cast<__m512i>(m)));
#else
  return __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(reinterpret_cast<__m256d>(m))));
#endif
}
inline double max_lane(Pack v) {
  double m = v[0];
  for (std::uint32_t l = 1; l < width; ++l) m = v[l] > m ? v[l] : m;
  return m;
}
#endif

// The scalar counterparts, so that the same templated code serves one pair.
inline double sqrt(double v) { return std::sqrt(v); }
inline double select(bool m, double a, double b) { return m ? a : b; }

}  // namespace saltation::simd
