// The steps' barrier (core/backoff_barrier.hpp): no thread passes it before every thread of the
// team has arrived, in each of its phases (spinning, yielding, sleeping), and it opens again and
// again.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "backoff_barrier.hpp"

namespace {

// `team` threads meet `rounds` times. Before each meeting a thread writes the round into its slot;
// after it, every slot must hold that round: the one before would be a thread let through early
// (and a second meeting keeps the next round's writes out until every thread has read). Every
// `late_every` rounds one thread (in turn) arrives 1 ms late, far longer than the spin and the
// yields (~20 us and a few system calls), so that the others wait for it asleep.
int early_passes(unsigned team, int rounds, int late_every) {
  saltation::BackoffBarrier barrier;
  std::vector<std::atomic<int>> slot(team);
  for (auto& s : slot) s = -1;
  std::atomic<int> early{0};
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < team; ++t)
    threads.emplace_back([&, t] {
      for (int round = 0; round < rounds; ++round) {
        if (late_every > 0 && round % late_every == 0 && static_cast<unsigned>(round / late_every) % team == t)
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        slot[t].store(round, std::memory_order_relaxed);  // the barrier itself must order it
        barrier.wait(team);
        for (const auto& s : slot) {
          const int seen = s.load(std::memory_order_relaxed);
          if (seen != round) ++early;
        }
        barrier.wait(team);
      }
    });
  for (auto& t : threads) t.join();
  return early;
}

}  // namespace

TEST(BackoffBarrier, NoThreadPassesEarlyWhileTheOthersSpin) {
  EXPECT_EQ(early_passes(2, 4000, 0), 0);
  EXPECT_EQ(early_passes(3, 2000, 0), 0);
}

TEST(BackoffBarrier, NoThreadPassesEarlyOrSleepsForeverWhenOneIsLate) {
  EXPECT_EQ(early_passes(2, 200, 4), 0);  // returns: every sleeper was woken
  EXPECT_EQ(early_passes(3, 150, 3), 0);
}
