// How many threads a run's next steps take: the whole team OpenMP allows, or one thread when one
// has been the faster lately. On a machine that other processes share, a team's threads wait at
// every meeting (three a step) for a thread that has no core: with a busy process or two on this
// project's 2-vCPU VM, two threads ran at 0.13-0.6x the rate of one (issue #17, bench/JOURNAL.md).
// No barrier can give back a core that another process holds; a team of one waits for nobody.
// Results do not depend on the thread count (threads.hpp), so a run may change it between any two
// steps.
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

namespace saltation {

// The steps are measured in windows of ~20 ms of wall time (several of the scheduler's time
// slices, so one window sees what the machine gives, not one slice's luck), each after ~10 ms
// unmeasured when the team has just changed. A window on the team that is not the current choice
// is a probe: after the first window on the whole team, one window on one thread, and the faster
// per step is kept; then a probe after every `hold` windows, the hold doubling from 8 (~0.16 s)
// to 64 (~1.3 s) while the choice stands, straight to 64 when the probe is more than 1.25x
// slower (two threads on a quiet machine are 1.4-1.7x faster than one, one thread on a busy one
// up to 10x). A probe that wins is repeated after one more window of the chosen team, and the
// choice changes when it wins again (two threads on a quiet machine dip to 0.6x their rate for a
// window now and then, below one thread's), then is checked again after 8; a window of the
// chosen team at less than half the rate
// of its last one calls a probe at once (another process has taken a core: two threads have been
// seen to fall from 5e7 to 3e5 particle-steps/s from one window to the next, and a hold of 64
// such windows would lose 1.3 s). On a quiet machine the probes cost ~0.8% (30 ms in 1.3 s at
// 0.6-0.7x the speed of two threads), and on a busy one as much of one thread's rate.
class TeamSize {
 public:
  // The team for the next steps: `most` (omp_get_max_threads()) or 1.
  int threads(int most) {
    if (most <= 1) return 1;
    if (most != most_) *this = TeamSize(), most_ = most;  // another team: measure afresh
    return probing_ != one_chosen_ ? 1 : most;
  }

  // How many steps fill the rest of this window (at least one), at the rate of this window so far,
  // or of the last one on this team, or on the other: the most a run() should put in one parallel
  // region before asking threads() again.
  std::uint64_t window_steps() const {
    const bool on_one = probing_ != one_chosen_;
    double per_step = steps_ > 0 ? seconds_ / static_cast<double>(steps_) : seconds_per_step_[on_one];
    if (!(per_step > 0)) per_step = seconds_per_step_[!on_one];
    if (!(per_step > 0)) return 1;  // nothing measured yet: one step, to measure it
    const double left = settling_ > 0 ? settling_ : window_seconds() - seconds_;
    const double steps = left / per_step;  // inf for a window without end
    return steps >= 1e9 ? 1'000'000'000 : steps >= 1 ? static_cast<std::uint64_t>(steps) : 1;
  }

  // `steps` steps took `seconds` on the team threads() gave.
  void took(std::uint64_t steps, double seconds) {
    if (settling_ > 0) {
      settling_ -= seconds;
      return;
    }
    steps_ += steps, seconds_ += seconds;
    if (seconds_ < window_seconds()) return;
    const bool on_one = probing_ != one_chosen_;
    const double before = seconds_per_step_[on_one];
    seconds_per_step_[on_one] = seconds_ / static_cast<double>(steps_);
    ++windows_[on_one];
    steps_ = 0, seconds_ = 0.0;
    if (probing_) {
      probing_ = false;
      const double probe = seconds_per_step_[on_one], chosen = seconds_per_step_[!on_one];
      if (probe >= chosen) {
        won_once_ = false;
        hold_ = probe > 1.25 * chosen ? max_hold : std::clamp(2 * hold_, min_hold, max_hold);
      } else if (won_once_) {
        one_chosen_ = on_one, won_once_ = false, hold_ = min_hold;  // a change: checked again soon
      } else {
        won_once_ = true, hold_ = 1;  // a win counts when the next probe, one window on, wins too
      }
      held_ = 0;
    } else if (++held_ >= hold_ || seconds_per_step_[on_one] > 2 * before) {
      probing_ = true;  // due, or the chosen team at half its last rate: the machine has changed
    }
    if ((probing_ != one_chosen_) != on_one) settling_ = window_seconds() / 2;
  }

  // Windows measured on the whole team and on one thread: what a benchmark reports.
  std::uint64_t windows_on_team() const { return windows_[0]; }
  std::uint64_t windows_on_one() const { return windows_[1]; }

  // Tests that make the team change at every step set it to 0.
  static double& window_seconds() {
    static double seconds = 0.02;
    return seconds;
  }

 private:
  static constexpr unsigned min_hold = 8, max_hold = 64;
  int most_ = 0;
  bool one_chosen_ = false, probing_ = false, won_once_ = false;
  unsigned hold_ = 1, held_ = 0;  // the first probe after the first window
  std::uint64_t steps_ = 0;  // in this window
  double seconds_ = 0.0;
  // Left of the unmeasured start of a window on the other team: after a region of two threads
  // libgomp's idle thread spins on for 6-9 ms of CPU, and a window on one thread that counted them
  // ran at half its rate beside it on a busy machine.
  double settling_ = 0.0;
  double seconds_per_step_[2] = {0.0, 0.0};  // the last window's, on the whole team [0] and on one [1]
  std::uint64_t windows_[2] = {0, 0};
};

// The steps of one call of Simulation::step() or one window of run(), on the team that TeamSize
// chooses: OpenMP's thread count set to it for their parallel regions (and for every loop in
// them, threads.hpp), their wall time given to TeamSize, the count set back after. With one
// thread allowed, nothing: no clock is read.
class OnChosenTeam {
 public:
  OnChosenTeam(TeamSize& size, std::uint64_t steps) : size_(size), steps_(steps), most_(omp_get_max_threads()) {
    if (most_ <= 1) return;
    omp_set_num_threads(size_.threads(most_));
    start_ = clock::now();
  }
  ~OnChosenTeam() {
    if (most_ <= 1) return;
    size_.took(steps_, std::chrono::duration<double>(clock::now() - start_).count());
    omp_set_num_threads(most_);
  }
  OnChosenTeam(const OnChosenTeam&) = delete;
  OnChosenTeam& operator=(const OnChosenTeam&) = delete;

 private:
  using clock = std::chrono::steady_clock;
  TeamSize& size_;
  std::uint64_t steps_;
  int most_;
  clock::time_point start_{};
};

}  // namespace saltation
