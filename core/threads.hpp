// Sharing work among OpenMP threads so that results never depend on the thread count: every
// parallel loop in the core writes per-grain or per-pair results only, and each thread takes a
// contiguous block of indices (a cache-friendly split; the order of any sum is fixed elsewhere).
//
// The loops go through `for_blocks`, which calls the loop body directly, with no OpenMP region,
// when the run has one thread. libgomp ends every region, even one of a single thread, with a
// futex wake-up system call; in this project's VM a system call costs about a microsecond, and a
// step of a 500-grain scene has five regions in about 30 microseconds.
#pragma once

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <utility>
#include <vector>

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

// Below this many items a loop runs on one thread whatever the thread count: on this project's VM
// a parallel region of two threads costs 3.3 us of fork and join while the threads spin (libgomp's
// default between close regions) and 25 us once they sleep (`build/bench/region_cost`), and a
// 500-disk bed ran 4 times slower on two threads than on one (bench/JOURNAL.md). Tests that check
// the thread independence set it to 0.
inline std::size_t& parallel_threshold() {
  static std::size_t items = 4096;
  return items;
}

// body(begin, end) on every thread of one parallel region, each with its block of the n items
// (thread_share(n, align)), or on [0, n) directly when there is one thread or fewer than
// parallel_threshold() items. The body may hold barriers and single directives: they bind to the
// region, and outside one they are a no-op and a plain block.
template <class Body>
void on_team(std::size_t n, std::size_t align, Body body) {
  const int threads = omp_get_max_threads();
  if (threads == 1 || n < parallel_threshold()) return body(std::size_t{0}, n);
#pragma omp parallel num_threads(threads)
  {
    const auto [begin, end] = thread_share(n, align);
    body(begin, end);
  }
}

// on_team for a loop body: a body that returns a value (a tally) has the blocks' values folded
// with combine(a, b) in thread order, starting from the first block's, so that the fold is the
// same on every run with that thread count; the tallies folded here (maxima, counts) do not
// depend on the thread count at all.
template <class Body, class Combine = std::nullptr_t>
auto for_blocks(std::size_t n, std::size_t align, Body body, Combine combine = nullptr) {
  using Tally = decltype(body(std::size_t{0}, std::size_t{0}));
  if constexpr (std::is_void_v<Tally>) {
    on_team(n, align, body);
  } else {
    if (omp_get_max_threads() == 1 || n < parallel_threshold()) return body(std::size_t{0}, n);
    std::vector<Tally> tallies(static_cast<std::size_t>(omp_get_max_threads()));
    int team = 1;
    on_team(n, align, [&](std::size_t begin, std::size_t end) {
      tallies[static_cast<std::size_t>(omp_get_thread_num())] = body(begin, end);
#pragma omp single nowait
      team = omp_get_num_threads();
    });
    Tally total = tallies[0];
    for (int t = 1; t < team; ++t) total = combine(total, tallies[static_cast<std::size_t>(t)]);
    return total;
  }
}

// The processors this process may run on, asked once: omp_get_num_procs() reads the affinity
// mask with a system call, ~1 us on this VM, and a saltation step (which asks for every step)
// takes ~10 us.
inline int processors() {
  static const int count = omp_get_num_procs();
  return count;
}

// The grains, in memory order, fall into work blocks of this many grains (the last one shorter).
// Threads share the grains in whole blocks, in every loop over the grains alike, so that a thread
// finds its grains in its own cache from one loop to the next: a cache line that moves between the
// two vCPUs of this project's VM costs ~230 ns (bench/JOURNAL.md). The pair kernel sums the forces
// within a block in a fixed order (contact/pair_forces.hpp), so the blocks, not the threads, fix
// the rounding: the size is a constant, not a function of the thread count. 256 grains are two to
// three x-columns of cells of the standard bed, so most pairs lie within one block; it is a
// multiple of 8, the widest SIMD pack.
inline constexpr std::size_t work_block = 256;
inline std::size_t work_blocks(std::size_t grains) { return (grains + work_block - 1) / work_block; }

// on_team over the grains in whole work blocks.
template <class Body>
void on_grain_team(std::size_t grains, Body body) {
  on_team(grains, work_block, body);
}

// for_blocks over the grains in whole work blocks.
template <class Body, class Combine = std::nullptr_t>
auto for_grains(std::size_t grains, Body body, Combine combine = nullptr) {
  return for_blocks(grains, work_block, body, combine);
}

}  // namespace saltation
