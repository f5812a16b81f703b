// Hops (thesis L4028-4041, MODEL.md §5): "each time a particle crosses a certain height
// approximately above the surface of the particle bed, we save the highest position the particle
// reached and how long it took until the particle crossed the same height with a descending
// velocity. When the particle returns to the particle bed, we reset the counter". The reference
// height is h0 + [measure] hop_reference_D (1 D: above the bed's top grains, whose centres rock
// about h0); a hop starts when a grain's centre is found above it after being below, and ends
// when it is found below again: its maximum height (above h0, the largest centre height seen)
// and its flight time go into histograms. Grains are checked every [measure] hops_interval_s
// (asked for by a value > 0; otherwise no observer exists: no cost), from profiles_from_s on; a
// hop under way at the first check is not counted (its start is unknown). Checking at an interval
// dt_h instead of every step misses the apex by at most g dt_h^2 / 8 in height (5e-4 D at
// dt_h = 2e-4 s, D = 0.2 mm) and the crossings by dt_h in time; hops shorter than dt_h are missed.
// Grains are told apart by id, so the pair search's reordering does not matter.
#pragma once

#include <cstdint>
#include <vector>

#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

class HopTracker : public Observer {
 public:
  // Histogram bins of the maximum height above h0, D_mean.
  static constexpr double bin_D = 0.5;

  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  // Table `hops`: max_height_D (bin centres above h0), hops, flight_time_sum_s,
  // flight_time_sq_sum_s2; scalars hops_counted, hop_reference_D.
  void record(RunRecord& r) const;

  // One check of every grain at time t (s) with bed height h0 (D): what after_step does at its
  // interval; public for the tests.
  void check(const Grains& g, double t, double h0);

 private:
  enum Phase : int { unknown = 0, below = 1, flying = 2, flying_uncounted = 3 };
  std::uint64_t from_ = 0, every_ = 1;
  double reference_D_ = 1.0;
  std::vector<double> phase_, start_s_, top_D_;  // by grain id (doubles: they go into the checkpoint)
  std::vector<double> hops_, time_sum_, time_sq_sum_;  // by height bin
  void count(double height, double flight);
};

}  // namespace saltation
