#include "bursts.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace saltation::cases {

namespace {
[[noreturn]] void bad(const std::string& name, double value, const std::string& range) {
  std::ostringstream s;
  s << "burst definition: " << name << " = " << value << " is out of range (" << range << ")";
  throw std::invalid_argument(s.str());
}
}  // namespace

void BurstDefinition::validate() const {
  if (!std::isfinite(level)) bad("level", level, "a finite flux");
  if (!(min_duration_s >= 0.0) || !std::isfinite(min_duration_s)) bad("min_duration_s", min_duration_s, ">= 0 s");
  if (!(min_gap_s >= 0.0) || !std::isfinite(min_gap_s)) bad("min_gap_s", min_gap_s, ">= 0 s");
}

void RegimeBounds::validate() const {
  if (!(none_below >= 0.0 && none_below <= 1.0)) bad("none_below", none_below, "0 to 1");
  if (!(continuous_from > none_below && continuous_from <= 1.0))
    bad("continuous_from", continuous_from, "above none_below, at most 1");
}

std::string regime_name(Regime r) {
  switch (r) {
    case Regime::none: return "none";
    case Regime::intermittent: return "intermittent";
    case Regime::continuous: return "continuous";
  }
  return "?";
}

BurstStatistics find_bursts(const std::vector<double>& t_s, const std::vector<double>& q, const BurstDefinition& d,
                            double t_from_s, const RegimeBounds& bounds) {
  d.validate(), bounds.validate();
  if (t_s.size() != q.size())
    throw std::invalid_argument("find_bursts: t has " + std::to_string(t_s.size()) + " samples, q " +
                                std::to_string(q.size()));
  const auto first = static_cast<std::size_t>(std::lower_bound(t_s.begin(), t_s.end(), t_from_s) - t_s.begin());
  const std::size_t n = t_s.size() - first;
  if (n < 2) throw std::invalid_argument("find_bursts: fewer than two samples from t = " + std::to_string(t_from_s) + " s on");
  std::vector<double> t(t_s.begin() + static_cast<std::ptrdiff_t>(first), t_s.end());
  std::vector<double> x(q.begin() + static_cast<std::ptrdiff_t>(first), q.end());
  std::vector<double> dt(n);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    dt[k] = t[k + 1] - t[k];
    if (!(dt[k] > 0.0)) throw std::invalid_argument("find_bursts: t does not rise at sample " + std::to_string(first + k + 1));
  }
  {  // the last sample stands for the median interval
    std::vector<double> sorted(dt.begin(), dt.end() - 1);
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
    dt[n - 1] = sorted[sorted.size() / 2];
  }
  const double end_of_series = t[n - 1] + dt[n - 1];

  // Runs of samples above the level, as [first sample, last sample], merged across short dips.
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 0; k < n; ++k) {
    if (!(x[k] > d.level)) continue;
    if (!runs.empty()) {
      const std::size_t last = runs.back().second;
      const double gap = t[k] - (t[last] + dt[last]);
      if (last + 1 == k || gap < d.min_gap_s) {
        runs.back().second = k;
        continue;
      }
    }
    runs.push_back({k, k});
  }

  BurstStatistics s;
  s.observed_s = end_of_series - t[0];
  double integral = 0.0;
  for (std::size_t k = 0; k < n; ++k) integral += x[k] * dt[k];
  s.mean_flux = integral / s.observed_s;
  double active = 0.0;
  for (const auto& [a, b] : runs) {
    Burst burst;
    burst.start_s = t[a], burst.end_s = t[b] + dt[b];
    if (burst.duration() < d.min_duration_s) continue;
    for (std::size_t k = a; k <= b; ++k) burst.size += x[k] * dt[k], burst.peak = std::max(burst.peak, x[k]);
    burst.censored = a == 0 || b == n - 1;
    active += burst.duration();
    if (!s.bursts.empty()) s.waiting_times.push_back(burst.start_s - s.bursts.back().end_s);
    if (!burst.censored) s.sizes.push_back(burst.size), s.durations.push_back(burst.duration());
    s.bursts.push_back(burst);
  }
  s.active_fraction = active / s.observed_s;
  s.regime = regime_of(s.active_fraction, bounds);
  return s;
}

Regime regime_of(double active_fraction, const RegimeBounds& bounds) {
  return active_fraction < bounds.none_below        ? Regime::none
         : active_fraction >= bounds.continuous_from ? Regime::continuous
                                                     : Regime::intermittent;
}

BurstStatistics pool_bursts(const std::vector<const BurstStatistics*>& series, const RegimeBounds& bounds) {
  bounds.validate();
  if (series.empty()) throw std::invalid_argument("pool_bursts: no series to pool");
  BurstStatistics p;
  double active = 0.0, carried = 0.0;
  for (const BurstStatistics* s : series) {
    const auto append = [](std::vector<double>& to, const std::vector<double>& from) { to.insert(to.end(), from.begin(), from.end()); };
    p.bursts.insert(p.bursts.end(), s->bursts.begin(), s->bursts.end());
    append(p.sizes, s->sizes), append(p.durations, s->durations), append(p.waiting_times, s->waiting_times);
    p.observed_s += s->observed_s;
    active += s->active_fraction * s->observed_s, carried += s->mean_flux * s->observed_s;
  }
  p.active_fraction = active / p.observed_s, p.mean_flux = carried / p.observed_s;
  p.regime = regime_of(p.active_fraction, bounds);
  return p;
}

}  // namespace saltation::cases
