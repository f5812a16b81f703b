// Tests that compare thread counts: while it lives, every loop of the core is shared among the
// threads however few grains there are, and a run keeps the whole team (it never falls back to
// one thread, team_size.hpp, however the machine's load makes its windows compare); it restores
// the thread count, the threshold and the windows after.
#pragma once

#include <omp.h>

#include <cstddef>
#include <cstdint>
#include <limits>

#include "simulation.hpp"
#include "team_size.hpp"
#include "threads.hpp"

namespace saltation::test {

struct SplitAmongThreads {
  int threads_before = omp_get_max_threads();
  std::size_t threshold_before = parallel_threshold();
  double window_before = TeamSize::window_seconds();
  SplitAmongThreads() { parallel_threshold() = 0, TeamSize::window_seconds() = std::numeric_limits<double>::infinity(); }
  ~SplitAmongThreads() {
    omp_set_num_threads(threads_before), parallel_threshold() = threshold_before, TeamSize::window_seconds() = window_before;
  }
};

// `steps` steps of run() from `start`, with OpenMP allowing `threads` threads.
inline Simulation run_on_threads(int threads, const SimulationSetup& setup, const Grains& start, std::uint64_t steps) {
  omp_set_num_threads(threads);
  Simulation sim(setup, start);
  sim.run(steps);
  return sim;
}

}  // namespace saltation::test
