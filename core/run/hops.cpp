#include "hops.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saltation {

void HopTracker::start(const SceneSteps& s) {
  const MeasureSetup& m = s.scene().measure;
  every_ = s.steps_in(m.hops_interval_s);
  from_ = s.steps_in(std::max(0.0, m.profiles_from_s));
  reference_D_ = m.hop_reference_D;
  if (hops_.empty()) hops_.assign(std::size_t(std::ceil(s.sim().box().height / bin_D)), 0.0);
  time_sum_.resize(hops_.size(), 0.0), time_sq_sum_.resize(hops_.size(), 0.0);
}

void HopTracker::after_step(const SceneSteps& s) {
  const std::uint64_t step = s.sim().steps();
  if (step < from_ || step % every_ != 0) return;
  check(s.sim().grains(), s.time_s(), s.bed_height());
}

void HopTracker::count(double height, double flight) {
  const auto k = std::min(hops_.size() - 1, static_cast<std::size_t>(std::max(0.0, height) / bin_D));
  hops_[k] += 1.0, time_sum_[k] += flight, time_sq_sum_[k] += flight * flight;
}

void HopTracker::check(const Grains& g, double t, double h0) {
  if (hops_.empty()) hops_.assign(2000, 0.0), time_sum_.assign(2000, 0.0), time_sq_sum_.assign(2000, 0.0);
  std::uint32_t most = 0;
  for (std::size_t i = 0; i < g.size(); ++i) most = std::max(most, g.id[i]);
  if (phase_.size() <= most) phase_.resize(most + 1, double(unknown)), start_s_.resize(most + 1, 0.0), top_D_.resize(most + 1, 0.0);
  const double reference = h0 + reference_D_;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::uint32_t id = g.id[i];
    const double y = g.y[i];
    const bool above = y > reference;
    switch (static_cast<Phase>(static_cast<int>(phase_[id]))) {
      case unknown:  // the first check: a grain already up is mid-hop from before
        phase_[id] = above ? double(flying_uncounted) : double(below);
        top_D_[id] = y;
        break;
      case below:
        if (above) phase_[id] = double(flying), start_s_[id] = t, top_D_[id] = y;
        break;
      case flying:
      case flying_uncounted:
        if (above) {
          top_D_[id] = std::max(top_D_[id], y);
        } else {
          if (phase_[id] == double(flying)) count(top_D_[id] - h0, t - start_s_[id]);
          phase_[id] = double(below);
        }
        break;
    }
  }
}

// {bins n, grains m, hops (n), time sums (n), squares (n), phase (m), start (m), top (m)}
std::vector<double> HopTracker::state() const {
  std::vector<double> s = {double(hops_.size()), double(phase_.size())};
  for (const auto* v : {&hops_, &time_sum_, &time_sq_sum_, &phase_, &start_s_, &top_D_}) s.insert(s.end(), v->begin(), v->end());
  return s;
}

void HopTracker::restore(const std::vector<double>& s) {
  const auto n = static_cast<std::size_t>(s.at(0)), m = static_cast<std::size_t>(s.at(1));
  if (s.size() != 2 + 3 * n + 3 * m) throw std::runtime_error("HopTracker::restore: a state of another shape");
  auto at = s.begin() + 2;
  for (auto* v : {&hops_, &time_sum_, &time_sq_sum_}) v->assign(at, at + long(n)), at += long(n);
  for (auto* v : {&phase_, &start_s_, &top_D_}) v->assign(at, at + long(m)), at += long(m);
}

void HopTracker::record(RunRecord& r) const {
  Table& t = r.tables["hops"];
  t = Table{};
  const std::size_t top = filled_bins(hops_);
  double total = 0;
  for (double n : hops_) total += n;
  t.add("max_height_D") = bin_centres(top, bin_D);
  t.add("hops").assign(hops_.begin(), hops_.begin() + long(top));
  t.add("flight_time_sum_s").assign(time_sum_.begin(), time_sum_.begin() + long(top));
  t.add("flight_time_sq_sum_s2").assign(time_sq_sum_.begin(), time_sq_sum_.begin() + long(top));
  r.scalars["hops_counted"] = total;
  r.scalars["hop_reference_D"] = reference_D_;
}

}  // namespace saltation
