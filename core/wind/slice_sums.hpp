// The grains' drag x-force (the grain stress, eq. 2.34) and volume (the packing rule for h0)
// summed by the height slice [k, k+1) of their centres, in an order fixed by the grains' order
// alone, so that the sums never depend on the thread count or on how they were computed.
//
// The order: in the slices of the bed, k < dense_slices, grain i adds to lane i mod 8 of its
// slice, each lane summing its grains in index order from +0.0, and a slice's eight lanes are
// then combined as ((0+2)+(4+6))+((8+10)+(12+14)) of the slots (slice_total). Eight lanes,
// because consecutive grains often share a slice, and a single running sum per slice would wait
// for each store to reach the next load. Higher up, where only airborne grains pass, one sum per
// slice in index order: eight lanes there were sixteen doubles per slice to clear and combine
// each step, up to the highest grain (2% of a saltation step in a 250 D column).
//
// How (the same sums either way, to the last bit):
// - the slices of the bed, where nearly every grain sits, in `windows` passes over the grains
//   with eight slices each, [8w, 8w + 8): eight grains at a time, each slice's lane sums in a
//   SIMD register to which a grain adds under the mask of "in this slice" (a masked-off lane
//   keeps its sum as it is; a sum that starts at +0.0 never becomes -0.0, so adding nothing and
//   adding +0.0 agree too);
// - the grains above the windows (the airborne few) and the last n mod 8, one by one.
// One by one, every grain was a load and a store into memory that the next grain's load might
// depend on: 5% of a saltation step (perf, 2026-12-15); in the windows, 8 compares and 16 masked
// adds for eight grains.
#pragma once

#include <immintrin.h>

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace saltation {

inline constexpr std::size_t slice_lanes = 8, dense_slices = 32;

// The partial sums' layout: the drag of grain i's sum in slice k, at slice_slot(k, i); the next
// double holds its volume. Eight lanes a slice below dense_slices, one above.
inline std::size_t slice_slot(std::size_t slice, std::size_t grain) {
  return slice < dense_slices ? 2 * (slice_lanes * slice + (grain & (slice_lanes - 1)))
                              : 2 * (slice_lanes * dense_slices + slice - dense_slices);
}
// Above the dense slices, slice k's drag at sparse_slots(partial)[2 k], its volume next to it.
inline const double* sparse_slots(const double* partial) {
  return partial + slice_slot(dense_slices, 0) - 2 * dense_slices;
}
// The length of the partial sums that slices [0, slices) take.
inline std::size_t slice_slots(std::size_t slices) { return slices == 0 ? 0 : slice_slot(slices - 1, slice_lanes - 1) + 2; }

// Slice k's total of quantity q (0 drag, 1 volume) from its lanes.
inline double slice_total(const double* partial, std::size_t slice, int q) {
  const double* p = partial + slice_slot(slice, 0) + q;
  if (slice >= dense_slices) return p[0];
  return ((p[0] + p[2]) + (p[4] + p[6])) + ((p[8] + p[10]) + (p[12] + p[14]));
}

// Adds grains [0, n) to the partial sums, which the caller has zeroed for every slice that a
// grain is in; `slices` is the length of the partial sums in slices, `windows` at most
// dense_slices / 8. A grain's volume weight is r^2 (a r + b): r^3 for spheres (a = 1, b = 0),
// r^2 for 2D disks (a = 0, b = 1), added as sum = fma(r^2, a r + b, sum) on both paths (written
// out, so that the compiler's contraction of a product into a sum cannot tell them apart).
template <bool with_volumes>
void add_to_slices(const std::uint32_t* slice, const double* drag, const double* radius, double a, double b,
                   std::size_t n, std::size_t slices, std::size_t windows, double* partial) {
  const auto one_by_one = [&](std::size_t i) {
    double* p = partial + slice_slot(slice[i], i);
    p[0] += drag[i];
    if constexpr (with_volumes) p[1] = std::fma(radius[i] * radius[i], std::fma(a, radius[i], b), p[1]);
  };
  std::size_t first_left = 0;  // grains from here on go one by one
#if defined(__AVX512F__)
  const std::size_t packs_end = windows > 0 ? n - n % slice_lanes : 0;
  const auto above_windows = static_cast<int>(slice_lanes * windows);
  for (std::size_t w = 0; w < windows; ++w) {
    __m512d drag_sum[slice_lanes], volume_sum[slice_lanes];
    for (std::size_t s = 0; s < slice_lanes; ++s) drag_sum[s] = volume_sum[s] = _mm512_setzero_pd();
    const __m256i window_base = _mm256_set1_epi32(static_cast<int>(slice_lanes * w));
    for (std::size_t i = 0; i < packs_end; i += slice_lanes) {
      const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(slice + i));
      const __m256i in_window = _mm256_sub_epi32(k, window_base);  // 0..7 in this window
      const __m512d d = _mm512_loadu_pd(drag + i);
      __m512d r2 = _mm512_setzero_pd(), weight = r2;  // the volume is r2 weight
      if constexpr (with_volumes) {
        const __m512d r = _mm512_loadu_pd(radius + i);
        r2 = _mm512_mul_pd(r, r), weight = _mm512_fmadd_pd(_mm512_set1_pd(a), r, _mm512_set1_pd(b));
      }
      for (std::size_t s = 0; s < slice_lanes; ++s) {
        const __mmask8 here = _mm256_cmpeq_epi32_mask(in_window, _mm256_set1_epi32(static_cast<int>(s)));
        drag_sum[s] = _mm512_mask_add_pd(drag_sum[s], here, drag_sum[s], d);
        if constexpr (with_volumes) volume_sum[s] = _mm512_mask3_fmadd_pd(r2, weight, volume_sum[s], here);
      }
      if (w == 0)  // the grains above every window, in index order
        for (unsigned above = _mm256_cmpge_epu32_mask(k, _mm256_set1_epi32(above_windows)); above != 0;
             above &= above - 1)
          one_by_one(i + static_cast<std::size_t>(__builtin_ctz(above)));
    }
    for (std::size_t s = 0; s < slice_lanes && slice_lanes * w + s < slices; ++s) {
      alignas(64) double d[slice_lanes], v[slice_lanes];
      _mm512_store_pd(d, drag_sum[s]), _mm512_store_pd(v, volume_sum[s]);
      double* p = partial + slice_slot(slice_lanes * w + s, 0);
      for (std::size_t l = 0; l < slice_lanes; ++l) p[2 * l] = d[l], p[2 * l + 1] = with_volumes ? v[l] : p[2 * l + 1];
    }
  }
  first_left = packs_end;
#else
  (void)windows, (void)slices;
#endif
  for (std::size_t i = first_left; i < n; ++i) one_by_one(i);
}

}  // namespace saltation
