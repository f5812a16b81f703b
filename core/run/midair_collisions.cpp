#include "midair_collisions.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saltation {

void MidairCollisionCount::start(const SceneSteps& s) {
  const MeasureSetup& m = s.scene().measure;
  every_ = s.steps_in(m.profiles_interval_s);
  from_ = m.profiles_from_s >= 0 ? s.steps_in(m.profiles_from_s) : UINT64_MAX;
  slice_D_ = m.slice_D;
  contact_time_s_ = s.sim().setup().contact.contact_time * s.scene().material.time_scale();
  ensure_slices(s.sim().box().height);
}

void MidairCollisionCount::ensure_slices(double height_D) {
  const auto n = static_cast<std::size_t>(std::ceil(height_D / slice_D_));
  if (contacts_.size() < n) contacts_.resize(n, 0.0), grains_.resize(n, 0.0);
}

void MidairCollisionCount::after_step(const SceneSteps& s) {
  const std::uint64_t step = s.sim().steps();
  if (step < from_ || step % every_ != 0) return;
  sample(s.sim(), s.bed_height());
}

void MidairCollisionCount::sample(const Simulation& sim, double h0) {
  const Grains& g = sim.grains();
  const Box& box = sim.box();
  ensure_slices(box.height);
  const auto slice = [&](double y) { return std::min(contacts_.size() - 1, static_cast<std::size_t>(std::max(0.0, y) / slice_D_)); };
  for (std::size_t i = 0; i < g.size(); ++i) grains_[slice(g.y[i])] += 1.0;
  const NeighbourList& list = sim.neighbours();
  for (std::size_t i = 0; i + 1 < list.start.size(); ++i) {
    if (!(g.y[i] > h0)) continue;
    for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) {
      const std::uint32_t j = list.partners[p];
      if (!(g.y[j] > h0)) continue;
      const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length());
      const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
      const double dy = g.y[i] - g.y[j], reach = g.radius[i] + g.radius[j];
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= reach * reach) continue;
      contacts_[slice(g.y[i])] += 1.0, contacts_[slice(g.y[j])] += 1.0;
      const double overlap = reach - std::sqrt(d2);
      overlap_sum_ += overlap, overlap_max_ = std::max(overlap_max_, overlap);
    }
  }
}

// {slice_D, slices n, overlap sum, overlap max, contacts (n), grains (n)}
std::vector<double> MidairCollisionCount::state() const {
  std::vector<double> s = {slice_D_, double(contacts_.size()), overlap_sum_, overlap_max_};
  s.insert(s.end(), contacts_.begin(), contacts_.end());
  s.insert(s.end(), grains_.begin(), grains_.end());
  return s;
}

void MidairCollisionCount::restore(const std::vector<double>& s) {
  const auto n = static_cast<std::size_t>(s.at(1));
  if (s.size() != 4 + 2 * n) throw std::runtime_error("MidairCollisionCount::restore: a state of another shape");
  slice_D_ = s[0], overlap_sum_ = s[2], overlap_max_ = s[3];
  contacts_.assign(s.begin() + 4, s.begin() + 4 + long(n)), grains_.assign(s.begin() + 4 + long(n), s.end());
}

void MidairCollisionCount::record(RunRecord& r) const {
  Table& t = r.tables["midair_collisions"];
  t = Table{};
  const std::size_t top = filled_bins(grains_);
  double total = 0;
  for (double c : contacts_) total += c;
  t.add("y_D") = bin_centres(top, slice_D_);
  t.add("contacts").assign(contacts_.begin(), contacts_.begin() + long(top));
  t.add("grains").assign(grains_.begin(), grains_.begin() + long(top));
  std::vector<double>& rate = t.add("rate_per_grain_s");
  for (std::size_t k = 0; k < top; ++k) rate.push_back(grains_[k] > 0 ? contacts_[k] / grains_[k] / contact_time_s_ : 0.0);
  r.scalars["midair_contacts_counted"] = total / 2.0;  // pairs
  r.scalars["contact_time_s"] = contact_time_s_;
  r.scalars["midair_overlap_max_D"] = overlap_max_;
  r.scalars["midair_overlap_mean_D"] = total > 0 ? overlap_sum_ / (total / 2.0) : 0.0;
}

}  // namespace saltation
