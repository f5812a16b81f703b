// Sharing work among OpenMP threads so that results never depend on the thread count: every
// parallel loop in the core writes per-grain or per-pair results only, and each thread takes a
// contiguous block of indices (a cache-friendly split; the order of any sum is fixed elsewhere).
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <utility>

namespace saltation {

// This thread's block [begin, end) of n items, called inside a parallel region. Block edges fall
// on multiples of `align` (except the last), so that with align = SIMD width an item is computed
// in the same SIMD lane position, or in the scalar remainder, whatever the number of threads.
inline std::pair<std::size_t, std::size_t> thread_share(std::size_t n, std::size_t align = 1) {
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const std::size_t blocks = (n + align - 1) / align;
  const std::size_t begin = blocks * t / threads * align, end = blocks * (t + 1) / threads * align;
  return {std::min(begin, n), std::min(end, n)};
}

}  // namespace saltation
