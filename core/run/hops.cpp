#include "hops.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace saltation {

void HopTracker::start(const SceneSteps& s) {
  const MeasureSetup& m = s.scene().measure;
  every_ = s.steps_in(m.hops_interval_s);
  from_ = s.steps_in(std::max(0.0, m.profiles_from_s));
  reference_D_ = m.hop_reference_D;
  launches_ = launches_ || m.hop_launches;
  const double t_c = s.sim().setup().contact.contact_time * s.scene().material.time_scale();
  contacts_every_ = std::max<std::uint64_t>(1, std::uint64_t(std::floor(t_c / (2.0 * s.dt_s()))));
  if (hops_.empty()) hops_.assign(std::size_t(std::ceil(s.sim().box().height / bin_D)), 0.0);
  time_sum_.resize(hops_.size(), 0.0), time_sq_sum_.resize(hops_.size(), 0.0);
  if (launches_) launched_midair_.resize(hops_.size(), 0.0), launched_from_flight_.resize(hops_.size(), 0.0);
}

void HopTracker::after_step(const SceneSteps& s) {
  const std::uint64_t step = s.sim().steps();
  // The contacts are looked at from just before the first check on, so that the first hops have
  // their launches too.
  if (launches_ && step + contacts_every_ >= from_ && step % contacts_every_ == 0) see_contacts(s.sim(), s.bed_height());
  if (step < from_ || step % every_ != 0) return;
  check(s.sim().grains(), s.time_s(), s.bed_height());
}

void HopTracker::count(double height, double flight, double launch) {
  const auto k = std::min(hops_.size() - 1, static_cast<std::size_t>(std::max(0.0, height) / bin_D));
  hops_[k] += 1.0, time_sum_[k] += flight, time_sq_sum_[k] += flight * flight;
  if (launch >= double(midair)) launched_midair_[k] += 1.0;
  if (launch == double(from_flight)) launched_from_flight_[k] += 1.0;
}

void HopTracker::ensure_grains(std::size_t ids) {
  if (phase_.size() < ids) phase_.resize(ids, double(unknown)), start_s_.resize(ids, 0.0), top_D_.resize(ids, 0.0);
  if (launches_ && last_contact_.size() < ids) last_contact_.resize(ids, double(none)), launch_.resize(ids, double(none));
}

void HopTracker::see_contacts(const Simulation& sim, double h0) {
  launches_ = true;
  if (launched_midair_.size() < hops_.size()) launched_midair_.resize(hops_.size(), 0.0), launched_from_flight_.resize(hops_.size(), 0.0);
  const Grains& g = sim.grains();
  const Box& box = sim.box();
  std::uint32_t most = 0;
  for (std::size_t i = 0; i < g.size(); ++i) most = std::max(most, g.id[i]);
  ensure_grains(std::size_t(most) + 1);
  seen_now_.assign(phase_.size(), 0);
  const auto mark = [&](std::uint32_t id, Contact kind) {
    double& last = last_contact_[id];
    last = seen_now_[id] ? std::max(last, double(kind)) : double(kind);
    seen_now_[id] = 1;
  };
  const NeighbourList& list = sim.neighbours();
  const double reference = h0 + reference_D_;
  for (std::size_t i = 0; i + 1 < list.start.size(); ++i) {
    const bool up_i = g.y[i] > h0;
    for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) {
      const std::uint32_t j = list.partners[p];
      const bool up_j = g.y[j] > h0;
      if (!up_i && !up_j) continue;  // a pair of the bed: neither grain can launch a hop from it
      const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length());
      const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
      const double dy = g.y[i] - g.y[j], reach = g.radius[i] + g.radius[j];
      if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
      if (!(up_i && up_j)) {
        mark(g.id[up_i ? i : j], bed);
      } else {
        mark(g.id[i], g.y[j] > reference ? from_flight : midair);
        mark(g.id[j], g.y[i] > reference ? from_flight : midair);
      }
    }
  }
}

void HopTracker::check(const Grains& g, double t, double h0) {
  if (hops_.empty()) hops_.assign(2000, 0.0), time_sum_.assign(2000, 0.0), time_sq_sum_.assign(2000, 0.0);
  if (launches_ && launched_midair_.size() < hops_.size()) launched_midair_.resize(hops_.size(), 0.0), launched_from_flight_.resize(hops_.size(), 0.0);
  std::uint32_t most = 0;
  for (std::size_t i = 0; i < g.size(); ++i) most = std::max(most, g.id[i]);
  ensure_grains(std::size_t(most) + 1);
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
        if (above) {
          phase_[id] = double(flying), start_s_[id] = t, top_D_[id] = y;
          if (launches_) launch_[id] = last_contact_[id];
        }
        break;
      case flying:
      case flying_uncounted:
        if (above) {
          top_D_[id] = std::max(top_D_[id], y);
        } else {
          if (phase_[id] == double(flying)) count(top_D_[id] - h0, t - start_s_[id], launches_ ? launch_[id] : double(none));
          phase_[id] = double(below);
        }
        break;
    }
  }
}

// {bins n, grains m, hops (n), time sums (n), squares (n), phase (m), start (m), top (m)} and, with
// launches, {launched mid-air (n), from flight (n), last contact (m), launch (m)}: without them the
// shape it always had.
std::vector<double> HopTracker::state() const {
  std::vector<double> s = {double(hops_.size()), double(phase_.size())};
  for (const auto* v : {&hops_, &time_sum_, &time_sq_sum_, &phase_, &start_s_, &top_D_}) s.insert(s.end(), v->begin(), v->end());
  if (launches_) {
    std::vector<double> midair_bins = launched_midair_, flight_bins = launched_from_flight_, last = last_contact_, launch = launch_;
    midair_bins.resize(hops_.size(), 0.0), flight_bins.resize(hops_.size(), 0.0);
    last.resize(phase_.size(), double(none)), launch.resize(phase_.size(), double(none));
    for (const auto* v : {&midair_bins, &flight_bins, &last, &launch}) s.insert(s.end(), v->begin(), v->end());
  }
  return s;
}

void HopTracker::restore(const std::vector<double>& s) {
  const auto n = static_cast<std::size_t>(s.at(0)), m = static_cast<std::size_t>(s.at(1));
  const bool with_launches = s.size() == 2 + 5 * n + 5 * m;
  if (s.size() != 2 + 3 * n + 3 * m && !with_launches) throw std::runtime_error("HopTracker::restore: a state of another shape");
  auto at = s.begin() + 2;
  for (auto* v : {&hops_, &time_sum_, &time_sq_sum_}) v->assign(at, at + long(n)), at += long(n);
  for (auto* v : {&phase_, &start_s_, &top_D_}) v->assign(at, at + long(m)), at += long(m);
  if (with_launches) {
    launches_ = true;
    for (auto* v : {&launched_midair_, &launched_from_flight_}) v->assign(at, at + long(n)), at += long(n);
    for (auto* v : {&last_contact_, &launch_}) v->assign(at, at + long(m)), at += long(m);
  }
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
  if (launches_) {
    for (const auto& [name, bins] : {std::pair{"midair", &launched_midair_}, std::pair{"from_flight", &launched_from_flight_}}) {
      std::vector<double> by_bin = *bins;
      by_bin.resize(hops_.size(), 0.0);
      t.add(std::string("launched_") + name).assign(by_bin.begin(), by_bin.begin() + long(top));
      double launched = 0;
      for (double n : by_bin) launched += n;
      r.scalars[std::string("hops_launched_") + name] = launched;
    }
  }
}

}  // namespace saltation
