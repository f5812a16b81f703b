// The bursts of runs' airborne flux, and of a plan's points with their runs pooled (thesis ch. 6,
// the bursts paper, Sci. Rep. 5, 11109): the detector of bursts.hpp on the flux of the grains more
// than flux_above_bed_D above h0, in kg/(m s), defined by the preset's keys
//   burst_level (in q~), burst_min_duration_s, burst_min_gap_s, transient_s (the series from there),
//   regime_none_below, regime_continuous_from, fit_min_samples (the fewest bursts a tail fit takes).
// Per run: its statistics, its series file (series/<label>.tsv), its rows of bursts.tsv and
// burst_events.tsv. Per point: its runs of every seed pooled (pool_bursts: independent series of
// one setting as one sample), its values (regime_<tag>, active_fraction_, q_kg_m_s_, q_error_kg_m_s_,
// bursts_, seeds_) and, with enough bursts, the exponential and power-law fits of its burst sizes
// and waiting times with Vuong's test (heavy_tail_fits.hpp) in fits.tsv.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "bursts.hpp"
#include "case_runner.hpp"
#include "io/atomic_file.hpp"

namespace saltation::cases {

struct FluxBursts {
  BurstStatistics bursts;
  double q = 0.0, q_error = 0.0;  // time mean after the transient and its block standard error, kg/(m s)
  int runs = 1;                   // the seeds pooled
};

class FluxBurstTables {
 public:
  // Opens bursts.tsv, burst_events.tsv and fits.tsv in c.out, headed by header().
  explicit FluxBurstTables(const CaseContext& c);
  // The definition of a burst and of the regimes as the tables' heading lines.
  const std::string& header() const { return how_; }

  // A run (its record's table `flux` with q_above; std::invalid_argument without): its bursts, its
  // series file and its rows; the airborne flux in kg/(m s) in q_si, for other instruments.
  const FluxBursts& add_run(const PlannedRun& r, std::vector<double>& q_si);
  // The point `tag` of the runs added under these labels: pooled, its values and its fits.
  const FluxBursts& add_point(const std::string& tag, const std::vector<std::string>& labels,
                              std::map<std::string, double>& values);
  void commit();

 private:
  const CaseContext& c_;
  BurstDefinition definition_;  // in q~, as the preset gives it
  RegimeBounds bounds_;
  double transient_s_;
  std::size_t fit_min_samples_;
  std::string how_;
  std::map<std::string, FluxBursts> runs_, points_;
  AtomicTextFile table_, events_, fits_;
};

}  // namespace saltation::cases
