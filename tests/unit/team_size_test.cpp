// The team a run's steps take (core/team_size.hpp): the faster of the whole team and one thread,
// found by probes that grow rare while the choice stands; and a run whose team changes between
// its steps ends as the run on one thread does, to the bit.
#include <gtest/gtest.h>
#include <omp.h>

#include "simulation.hpp"
#include "support/gas.hpp"
#include "support/same_grains.hpp"
#include "support/threads.hpp"
#include "team_size.hpp"

namespace saltation {
namespace {

// `windows` windows, each one full (took() with seconds of a whole window): the team's windows take
// `team_seconds`, one thread's `one_seconds`, per window of 100 steps.
void run_windows(TeamSize& size, int windows, double team_seconds, double one_seconds) {
  for (int w = 0; w < windows; ++w) {
    const int threads = size.threads(2);
    ASSERT_TRUE(threads == 1 || threads == 2);
    size.took(100, threads == 2 ? team_seconds : one_seconds);
  }
}

// Seconds per window: whole windows (at least TeamSize::window_seconds()), one rate twice the other.
const double fast = 0.02, slow = 0.04;

// The first probe after one window, then the hold doubles from 8 to 64 windows: 4 probes in the
// first 61 windows, then one in 65.
std::uint64_t most_probes(int windows) { return 5 + static_cast<std::uint64_t>(windows) / 65; }

TEST(TeamSize, KeepsTheWholeTeamWhileItIsTheFaster) {
  TeamSize size;
  run_windows(size, 1000, fast, slow);
  EXPECT_LE(size.windows_on_one(), most_probes(1000));
}

TEST(TeamSize, FallsBackToOneThreadWhenItIsTheFaster) {
  TeamSize size;
  run_windows(size, 1000, slow, fast);
  EXPECT_LE(size.windows_on_team(), 1 + most_probes(1000));  // the first window, then probes
}

TEST(TeamSize, ComesBackToTheTeamWithinAHoldOfTheMachineQuieteningDown) {
  TeamSize size;
  run_windows(size, 1000, slow, fast);  // the hold is at its longest, 64 windows
  run_windows(size, 65, fast, slow);    // within them the next probe, which the team wins
  const std::uint64_t before = size.windows_on_one();
  run_windows(size, 200, fast, slow);
  EXPECT_LE(size.windows_on_one() - before, most_probes(200));  // back on the team, one thread probed
}

// The team chosen long ago (a hold of 64 windows) falls to a quarter of its rate: the next window is
// a probe, not the rest of the hold.
TEST(TeamSize, ProbesAtOnceWhenTheChosenTeamFallsToLessThanHalfItsRate) {
  TeamSize size;
  run_windows(size, 1000, fast, slow);
  while (size.threads(2) == 1) size.took(100, slow);  // to the end of a probe, if in one
  size.took(100, fast);                               // a window of the team as before
  ASSERT_EQ(size.threads(2), 2);
  size.took(100, 4 * fast);
  EXPECT_EQ(size.threads(2), 1);
}

// After two threads, libgomp's idle thread spins on for a few milliseconds beside the one thread:
// the first half window on one thread is not measured. Counted, its 5 slow steps would make the
// probe's 155 steps in 30 ms slower than the team's 125 in 20 ms; left out, 150 in 20 ms win (twice:
// a win is confirmed by the next probe, one window of the team later).
TEST(TeamSize, TheStartOfAWindowOnAnotherTeamIsNotMeasured) {
  TeamSize size;
  ASSERT_EQ(size.threads(2), 2);
  size.took(125, 0.02);
  for (int probe = 0; probe < 2; ++probe) {
    ASSERT_EQ(size.threads(2), 1);  // the probe
    size.took(5, 0.01);             // beside the spinning thread
    size.took(150, 0.02);
    if (probe == 0) {
      ASSERT_EQ(size.threads(2), 2);  // one more window of the team
      size.took(125, 0.01), size.took(125, 0.02);  // its unmeasured start, then the window
    }
  }
  EXPECT_EQ(size.threads(2), 1);  // one thread chosen
  EXPECT_EQ(size.windows_on_one(), 2u);
}

// One window of the team that dips below one thread's rate (a moment's hiccup of the machine) does
// not change the choice: the probe that wins against it is repeated, and loses.
TEST(TeamSize, AMomentsDipOfTheTeamDoesNotChangeTheChoice) {
  TeamSize size;
  run_windows(size, 200, fast, slow);
  while (size.threads(2) == 1) size.took(100, slow);  // to the end of a probe, if in one
  size.took(100, fast);
  size.took(100, 3 * fast);  // the dip: the next window is a probe, which wins
  ASSERT_EQ(size.threads(2), 1);
  size.took(100, slow), size.took(100, slow);  // its unmeasured start, then the probe
  run_windows(size, 10, fast, slow);           // the team as before: the repeated probe loses
  EXPECT_EQ(size.threads(2), 2);
  const std::uint64_t before = size.windows_on_one();
  run_windows(size, 60, fast, slow);
  EXPECT_EQ(size.windows_on_one(), before);  // and the hold is the longest again
}

// A probe within 1.25x of the chosen team is repeated sooner than one far slower: the hold doubles
// from 8, where a probe 2x slower sets it to 64 at once. In 61 calls (each a window, or the
// unmeasured start after a change of team): the first probe and those after holds of 8 and 16,
// against the first alone.
TEST(TeamSize, AProbeThatWinsOrLosesByLittleIsRepeatedSooner) {
  TeamSize close, decisive;
  run_windows(close, 61, fast, 1.1 * fast);
  run_windows(decisive, 61, fast, slow);
  EXPECT_EQ(close.windows_on_one(), 3u);
  EXPECT_EQ(decisive.windows_on_one(), 1u);
}

TEST(TeamSize, IsOneThreadWhenOneIsAllowed) {
  TeamSize size;
  for (int w = 0; w < 10; ++w) {
    EXPECT_EQ(size.threads(1), 1);
    size.took(100, fast);
  }
}

TEST(TeamSize, MeasuresAnotherTeamAfresh) {
  TeamSize size;
  run_windows(size, 100, slow, fast);
  // The first window, the one between the two probes that chose one thread, and probes after holds
  // of 8 and 64.
  ASSERT_EQ(size.windows_on_team(), 4u);
  EXPECT_EQ(size.threads(4), 4);  // the count changed (omp_set_num_threads): the team first
  EXPECT_EQ(size.windows_on_team(), 0u);
}

// Windows of no length: every step is a window, so the run's team changes between its steps
// (the first window on two threads, the second a probe on one, then as the timings fall). The
// dense gas rebuilds its pair list often, so the changes come at rebuilds too.
TEST(TeamSize, ARunWhoseTeamChangesBetweenStepsEndsAsOnOneThread) {
  const test::DenseGas gas = test::dense_gas(21);
  const test::SplitAmongThreads split;
  TeamSize::window_seconds() = 0.0;
  const Simulation one = test::run_on_threads(1, gas.setup, gas.start, 300);
  const Simulation changing = test::run_on_threads(2, gas.setup, gas.start, 300);
  EXPECT_GT(changing.team_size().windows_on_team(), 0u);
  EXPECT_GT(changing.team_size().windows_on_one(), 0u);
  test::expect_same_grains(one.grains(), changing.grains(), "one thread against a team that changes");
  EXPECT_EQ(one.grains().fx, changing.grains().fx);
}

}  // namespace
}  // namespace saltation
