// The barrier the threads of a step's team meet at (thread_team.hpp): it spins while the wait is
// short, and gets out of the way when it is long.
#pragma once

#include <atomic>
#include <thread>

namespace saltation {

// A barrier for the threads of one parallel region: one object, declared outside the region and
// shared by its team, each thread calling wait(team). The last thread to arrive opens the next
// generation; the others wait for it in three phases:
// 1. spin, ~20 us of x86 `pause`: a step's stages are tens of microseconds, so on a machine whose
//    cores are free the late thread comes within this. libgomp's `#pragma omp barrier` costs
//    1.4-1.7 us for two threads on this project's VM and this spin 0.3 us (bench/JOURNAL.md), and
//    the grains' steps meet at two a step;
// 2. yield the core a few times: a thread of another process that was waiting for it runs;
// 3. sleep on the generation (a futex, through C++20's atomic wait) until the last thread wakes
//    it. When another process holds the core that the late thread needs, spinning or yielding
//    here keeps this thread's own core busy, and the scheduler cannot move the late thread onto
//    it: two threads of the 3D bed ran at half the rate of one (issue #17). A sleeping thread
//    frees its core, and the late thread is moved to it.
// The last thread makes the wake-up system call only when a thread sleeps (`sleepers_`), so that a
// quiet machine's barrier is the spinning one. It orders memory as an OpenMP barrier does: what a
// thread wrote before wait() is visible to every thread of the team after it. With one thread it
// returns at once.
class BackoffBarrier {
 public:
  void wait(unsigned team) {
    if (team <= 1) return;
    const unsigned generation = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == team) {
      arrived_.store(0, std::memory_order_relaxed);  // before the release below, so seen by all
      // Sequentially consistent, as the sleepers' count is: either the last thread sees a
      // sleeper's count, or that sleeper sees the new generation before it sleeps.
      generation_.store(generation + 1, std::memory_order_seq_cst);
      if (sleepers_.load(std::memory_order_seq_cst) > 0) generation_.notify_all();
      return;
    }
    for (unsigned round = 0; generation_.load(std::memory_order_acquire) == generation; ++round) {
      if (round < spins) {
#if defined(__x86_64__)
        __builtin_ia32_pause();  // the x86 `pause` hint, without the intrinsics' header
#endif
      } else if (round < spins + yields) {
        std::this_thread::yield();
      } else {
        sleepers_.fetch_add(1, std::memory_order_seq_cst);
        generation_.wait(generation, std::memory_order_seq_cst);  // returns at once if it moved on
        sleepers_.fetch_sub(1, std::memory_order_relaxed);
      }
    }
  }

 private:
  static constexpr unsigned spins = 1u << 10;  // ~20 us of pauses
  static constexpr unsigned yields = 8;
  alignas(64) std::atomic<unsigned> arrived_{0};  // each on a cache line of its own
  alignas(64) std::atomic<unsigned> generation_{0};
  alignas(64) std::atomic<unsigned> sleepers_{0};
};

}  // namespace saltation
