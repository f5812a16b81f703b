// The measurements of a saltation run (MODEL.md §5) as observers of its steps (scene_steps.hpp),
// each writing named columns and scalars into a RunRecord:
//  - FluxSeries: q~(t) every [measure] flux_interval_s (table `flux`: t_s, q, and q_above when
//    [measure] flux_above_bed_D is set), and the stop test
//    (SaltationStop: scalars `stopped`, `stopped_since_s`), which ends the run when the scene asks;
//  - ProfileMean: slice profiles averaged from [measure] profiles_from_s on (table `profiles`),
//    and h0 averaged over the same samples (scalar `bed_height_D`; the last h0 without profiles).
// The core's own tallies (max_overlap, lid_hits, particle_steps) come from record_tallies.
#pragma once

#include <cstdint>

#include "../wind/flux.hpp"
#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

class FluxSeries : public Observer {
 public:
  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  bool done() const override { return stop_when_settled_ && stop_.stopped(); }
  bool reads_after(std::uint64_t step) const override { return step % every_ == 0; }  // done only at a sample
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  void record(RunRecord& r) const;

 private:
  void sample(const SceneSteps& s);
  std::uint64_t every_ = 1;
  double area_ = 0.0;
  bool stop_when_settled_ = false;
  SaltationStop stop_;
  double above_D_ = 0.0;
  bool airborne_ = false;  // [measure] flux_above_bed_D set: the series q_above too
  std::vector<double> t_s_, q_, q_above_;
};

class ProfileMean : public Observer {
 public:
  void start(const SceneSteps& s) override;
  bool reads_after(std::uint64_t step) const override { return step >= from_ && step % every_ == 0; }
  void after_step(const SceneSteps& s) override;
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  void record(RunRecord& r) const;

 private:
  std::uint64_t from_ = 0, every_ = 1;
  SliceProfiles sum_;
  double bed_height_sum_ = 0.0, last_bed_height_ = 0.0;
  std::size_t samples_ = 0;
};

// max_overlap (D_mean), lid_hits and particle_steps of the simulation so far.
void record_tallies(const Simulation& sim, RunRecord& r);

}  // namespace saltation
