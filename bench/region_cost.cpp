// What one OpenMP parallel region and one barrier cost on this machine, in microseconds: the
// overhead that decides whether a loop is worth splitting among threads (core/threads.hpp,
// parallel_threshold) and whether a step should be one region with barriers instead of one region
// per loop (bench/JOURNAL.md, "Not there yet"). Each thread touches its own cache line, so nothing
// but the fork, join or barrier is timed. Run it under OMP_WAIT_POLICY=active or passive to see
// what spinning and sleeping threads cost. With two threads or more it also times a cache line
// passed back and forth between threads 0 and 1 (ping-pong on one atomic): what every line
// written by one core and read by the other costs. On this project's VM it was 230-245 ns at
// some moments and 65 ns at others, as the host moved the vCPUs (bench/JOURNAL.md).
// It also times the barrier that the grains' steps meet at (core/backoff_barrier.hpp), while it spins.
// Usage: build/bench/region_cost [threads] [repetitions]
#include <omp.h>

#include <atomic>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "backoff_barrier.hpp"

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 200000;
  if (threads < 1 || reps < 1) {
    std::fprintf(stderr, "region_cost: threads = %d and repetitions = %d must be >= 1\n", threads, reps);
    return 2;
  }
  std::vector<double> lines(static_cast<std::size_t>(threads) * 8, 0.0);  // one 64-byte line each
  using clock = std::chrono::steady_clock;
  const auto us_per_rep = [&](clock::time_point a, clock::time_point b) {
    return std::chrono::duration<double, std::micro>(b - a).count() / reps;
  };
  const auto t0 = clock::now();
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel num_threads(threads)
    lines[static_cast<std::size_t>(omp_get_thread_num()) * 8] += 1.0;
  }
  const auto t1 = clock::now();
#pragma omp parallel num_threads(threads)
  for (int r = 0; r < reps; ++r) {
    lines[static_cast<std::size_t>(omp_get_thread_num()) * 8] += 1.0;
#pragma omp barrier
  }
  const auto t2 = clock::now();
  saltation::BackoffBarrier steps_barrier;  // the steps' barrier (core/backoff_barrier.hpp)
#pragma omp parallel num_threads(threads)
  for (int r = 0; r < reps; ++r) {
    lines[static_cast<std::size_t>(omp_get_thread_num()) * 8] += 1.0;
    steps_barrier.wait(static_cast<unsigned>(omp_get_num_threads()));
  }
  const auto t2s = clock::now();
  std::printf("threads: %d  region (fork and join): %.2f us  barrier inside one region: %.2f us  steps' barrier: %.2f us\n",
              threads, us_per_rep(t0, t1), us_per_rep(t1, t2), us_per_rep(t2, t2s));
  if (threads >= 2) {
    alignas(64) std::atomic<long> turn{0};
    const long passes = 200000;
#pragma omp parallel num_threads(2)
    {
      const long me = omp_get_thread_num();
      for (long k = me; k < 2 * passes; k += 2) {
        while (turn.load(std::memory_order_acquire) != k) {
        }
        turn.store(k + 1, std::memory_order_release);
      }
    }
    const auto t3 = clock::now();
    std::printf("cache line from one thread to the other: %.0f ns\n",
                std::chrono::duration<double, std::nano>(t3 - t2s).count() / (2.0 * passes));
  }
}
