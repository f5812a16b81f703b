// Mid-air collisions per grain and second against height (thesis ch. 7; issue: collision counts),
// asked for by [measure] midair_collision_counts = true (otherwise no observer exists: no cost).
//
// Counting every collision would need a test in the pair kernel at every step. Instead, at the
// samples of the slice profiles (profiles_from_s, profiles_interval_s, slice_D), the observer
// counts the listed pairs in contact (overlap > 0) with both centres above h0 (the mid-air class,
// restitution_classes.hpp), and each of the two grains of such a pair is counted in the slice of
// its centre. A collision lasts the contact time t_c (every pair has the same t_c, MODEL.md §2),
// so a grain is found in a mid-air contact with probability (its collision rate) x t_c: the rate
// per grain and second in a slice is (contacts counted there) / (grains counted there) / t_c.
// The estimate is unbiased for any sampling interval, and its statistical error is that of the
// counts. It counts collisions only where contacts are brief: at the bed's surface the top grains
// rest on each other in lasting contacts, which it would count as many collisions (the case
// summarises the layer from h0 + 1 D up). With mid-air collisions off the pairs overlap while
// they pass through each other, for D / v_rel rather than t_c: the count is then no rate (the
// case reports none for those runs).
#pragma once

#include <cstdint>
#include <vector>

#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

class MidairCollisionCount : public Observer {
 public:
  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  bool reads_after(std::uint64_t step) const override { return step >= from_ && step % every_ == 0; }
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  // Table `midair_collisions`: y_D (slice centres), contacts, grains (both summed over samples),
  // rate_per_grain_s; scalars midair_contacts_counted, contact_time_s, and the overlap of the
  // mid-air pairs found in contact: midair_overlap_max_D, midair_overlap_mean_D (D_mean; sampled,
  // so the maximum is a lower bound of the run's, which max_overlap_D bounds from above).
  void record(RunRecord& r) const;

  // One sample of the simulation's listed pairs, with bed height h0; public for the tests.
  void sample(const Simulation& sim, double h0);

 private:
  std::uint64_t from_ = 0, every_ = 1;
  double slice_D_ = 1.0, contact_time_s_ = 0.0;
  std::vector<double> contacts_, grains_;  // by slice
  double overlap_sum_ = 0.0, overlap_max_ = 0.0;
  void ensure_slices(double height_D);
};

}  // namespace saltation
