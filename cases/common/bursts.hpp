// Bursts of a flux series: when transport is on, how long, how much it carried, how long it
// waited for the next one (thesis ch. 5-6, the bursts paper, Sci. Rep. 5, 11109).
//
// The tunnel's burst is a change of the video signal by more than a count between samples
// (MODEL.md §7); a simulated series has no camera noise, so a burst is defined on the flux itself:
//   a sample q_k stands for the interval [t_k, t_{k+1}) (the last one for the median interval);
//   transport is on in a sample when q_k > level;
//   on-intervals separated by less than min_gap_s are one burst (a grain's landing can dip the
//   flux for a sample or two in the middle of a burst);
//   a burst is such an interval lasting at least min_duration_s (shorter ones are the bed's
//   shaking, not saltation);
//   its size is the integral of q over it (rectangle rule: exact for a series constant per sample),
//   its waiting time the time from its end to the next burst's start.
// A burst cut by the start or the end of the series is censored: it counts in the fraction of
// time with transport, but not in sizes, durations or waiting times (its true extent is unknown).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace saltation::cases {

struct BurstDefinition {
  double level = 0.0;           // q above this is transport (the series' own units)
  double min_duration_s = 0.0;  // shorter excursions are not bursts
  double min_gap_s = 0.0;       // shorter dips below the level do not end a burst
  void validate() const;        // throws std::invalid_argument naming the parameter and its range
};

struct Burst {
  double start_s = 0.0, end_s = 0.0;  // [start, end)
  double size = 0.0;                  // integral of q over [start, end)
  double peak = 0.0;                  // the largest sample
  bool censored = false;              // touches the series' start or end
  double duration() const { return end_s - start_s; }
};

// What the intermittency of a series is, in three words: "none" when transport is on for less
// than none_below of the time, "continuous" for at least continuous_from, "intermittent" between.
enum class Regime { none = 0, intermittent = 1, continuous = 2 };
std::string regime_name(Regime r);

struct BurstStatistics {
  std::vector<Burst> bursts;               // in time order, censored ones included
  std::vector<double> sizes, durations;    // of the uncensored bursts
  std::vector<double> waiting_times;       // between consecutive bursts (end to next start)
  double observed_s = 0.0;                 // the series' span, sum of the samples' intervals
  double active_fraction = 0.0;            // time in bursts / observed_s
  double mean_flux = 0.0;                  // time mean of q over the span
  Regime regime = Regime::none;
};

struct RegimeBounds {
  double none_below = 0.05, continuous_from = 0.9;
  void validate() const;
};

// The bursts of q(t) from t_from_s on. t must rise strictly; throws std::invalid_argument on
// series of different lengths, fewer than two samples after t_from_s, or a t that does not rise.
BurstStatistics find_bursts(const std::vector<double>& t_s, const std::vector<double>& q, const BurstDefinition& d,
                            double t_from_s = -1e300, const RegimeBounds& bounds = {});

// The regime of a fraction of time in bursts.
Regime regime_of(double active_fraction, const RegimeBounds& bounds);

// Several independent series of one setting (runs with different seeds) as one sample: their
// bursts, sizes, durations and waiting times side by side (a waiting time never spans two series:
// each ends with its series), the observed spans summed, the fraction of time in bursts and the
// mean flux weighted by span, the regime of the pooled fraction. One series: itself. None: throws.
BurstStatistics pool_bursts(const std::vector<const BurstStatistics*>& series, const RegimeBounds& bounds = {});

}  // namespace saltation::cases
