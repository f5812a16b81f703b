// Tests that compare thread counts: while it lives, every loop of the core is shared among the
// threads however few grains there are; it restores the thread count and the threshold after.
#pragma once

#include <omp.h>

#include <cstddef>

#include "threads.hpp"

namespace saltation::test {

struct SplitAmongThreads {
  int threads_before = omp_get_max_threads();
  std::size_t threshold_before = parallel_threshold();
  SplitAmongThreads() { parallel_threshold() = 0; }
  ~SplitAmongThreads() { omp_set_num_threads(threads_before), parallel_threshold() = threshold_before; }
};

}  // namespace saltation::test
