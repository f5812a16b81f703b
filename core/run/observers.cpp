#include "observers.hpp"

#include <cmath>
#include <stdexcept>

namespace saltation {

void FluxSeries::start(const SceneSteps& s) {
  const Scene& scene = s.scene();
  every_ = s.steps_in(scene.measure.flux_interval_s);
  area_ = scene.measure.flux_area_D2 > 0 ? scene.measure.flux_area_D2 : scene.setup.box.bed_area();
  stop_when_settled_ = scene.measure.stop_when_settled;
  airborne_ = !std::isnan(scene.measure.flux_above_bed_D), above_D_ = scene.measure.flux_above_bed_D;
  if (airborne_ != (q_above_.size() == t_s_.size()) && !t_s_.empty())
    throw std::runtime_error("FluxSeries::start: a resumed series without its q_above, or with one the scene does not ask for");
  if (t_s_.empty()) sample(s);  // the sample at t = 0 (a resumed series has it)
}

// {stop test (3), samples n, t_s (n), q (n)[, q_above (n)]}
std::vector<double> FluxSeries::state() const {
  std::vector<double> s = stop_.state();
  s.push_back(double(t_s_.size()));
  s.insert(s.end(), t_s_.begin(), t_s_.end());
  s.insert(s.end(), q_.begin(), q_.end());
  if (airborne_) s.insert(s.end(), q_above_.begin(), q_above_.end());
  return s;
}

void FluxSeries::restore(const std::vector<double>& s) {
  stop_.restore(s);
  const auto n = static_cast<std::ptrdiff_t>(s.at(3));
  // restore comes before start: the shape says whether the series had q_above (start checks it
  // against the scene)
  const auto columns = n > 0 ? (s.size() - 4) / static_cast<std::size_t>(n) : 2;
  if ((columns != 2 && columns != 3) || s.size() != 4 + columns * static_cast<std::size_t>(n))
    throw std::runtime_error("FluxSeries::restore: a state of another shape");
  t_s_.assign(s.begin() + 4, s.begin() + 4 + n), q_.assign(s.begin() + 4 + n, s.begin() + 4 + 2 * n);
  q_above_.assign(s.begin() + 4 + 2 * n, s.end());
  airborne_ = columns == 3 && n > 0;  // until start reads the scene: state() gives back what it was given
}

void FluxSeries::after_step(const SceneSteps& s) {
  if (s.sim().steps() % every_ == 0) sample(s);
}

void FluxSeries::sample(const SceneSteps& s) {
  const Material& m = s.scene().material;
  const double t = s.time_s(), q = dimensionless_flux(flux(s.sim().grains(), area_, m), m);
  const double above = s.scene().measure.stop_above_bed_D;
  t_s_.push_back(t), q_.push_back(q);
  if (airborne_) q_above_.push_back(dimensionless_flux(flux_above(s.sim().grains(), s.bed_height() + above_D_, area_, m), m));
  stop_.feed(t, above < 0 ? q : dimensionless_flux(flux_above(s.sim().grains(), s.bed_height() + above, area_, m), m));
}

void FluxSeries::record(RunRecord& r) const {
  Table& t = r.tables["flux"];
  t = Table{};
  t.add("t_s") = t_s_;
  t.add("q") = q_;
  if (airborne_) t.add("q_above") = q_above_;
  r.scalars["stopped"] = stop_.stopped();
  r.scalars["stopped_since_s"] = stop_.stopped_since();
}

namespace {
void accumulate(SliceProfiles& sum, const SliceProfiles& p) {
  if (sum.y_D.empty()) {
    sum = p;
    return;
  }
  const std::size_t n = std::min(sum.y_D.size(), p.y_D.size());
  for (std::size_t k = 0; k < n; ++k) {
    sum.packing_fraction[k] += p.packing_fraction[k], sum.concentration[k] += p.concentration[k];
    sum.flux[k] += p.flux[k], sum.momentum_transfer[k] += p.momentum_transfer[k], sum.wind[k] += p.wind[k];
  }
}
}  // namespace

void ProfileMean::start(const SceneSteps& s) {
  const MeasureSetup& m = s.scene().measure;
  every_ = s.steps_in(m.profiles_interval_s);
  from_ = m.profiles_from_s >= 0 ? s.steps_in(m.profiles_from_s) : UINT64_MAX;
  last_bed_height_ = s.bed_height();
}

void ProfileMean::after_step(const SceneSteps& s) {
  last_bed_height_ = s.bed_height();
  const std::uint64_t step = s.sim().steps();
  if (step < from_ || step % every_ != 0) return;
  const Scene& scene = s.scene();
  accumulate(sum_, slice_profiles(s.sim().grains(), scene.setup.box, scene.material, scene.measure.slice_D, s.wind()));
  bed_height_sum_ += s.bed_height();
  ++samples_;
}

// {samples, sum of h0, last h0, slice_D, slices n, then y_D and the six sums (n each)}
std::vector<double> ProfileMean::state() const {
  std::vector<double> s = {double(samples_), bed_height_sum_, last_bed_height_, sum_.slice_D, double(sum_.y_D.size())};
  for (const auto* v : {&sum_.y_D, &sum_.packing_fraction, &sum_.concentration, &sum_.mean_vx, &sum_.flux,
                        &sum_.momentum_transfer, &sum_.wind})
    s.insert(s.end(), v->begin(), v->end());
  return s;
}

void ProfileMean::restore(const std::vector<double>& s) {
  const auto n = static_cast<std::size_t>(s.at(4));
  if (s.size() != 5 + 7 * n) throw std::runtime_error("ProfileMean::restore: a state of another shape");
  samples_ = static_cast<std::size_t>(s[0]), bed_height_sum_ = s[1], last_bed_height_ = s[2];
  sum_ = SliceProfiles{};
  sum_.slice_D = s[3];
  auto at = s.begin() + 5;
  for (auto* v : {&sum_.y_D, &sum_.packing_fraction, &sum_.concentration, &sum_.mean_vx, &sum_.flux,
                  &sum_.momentum_transfer, &sum_.wind})
    v->assign(at, at + static_cast<std::ptrdiff_t>(n)), at += static_cast<std::ptrdiff_t>(n);
}

void ProfileMean::record(RunRecord& r) const {
  Table& t = r.tables["profiles"];
  t = Table{};
  const double f = samples_ ? 1.0 / static_cast<double>(samples_) : 0.0;
  auto mean = [&](const std::vector<double>& v) {
    std::vector<double> out(v);
    for (double& x : out) x *= f;
    return out;
  };
  if (samples_) {
    t.add("y_D") = sum_.y_D;
    t.add("packing_fraction") = mean(sum_.packing_fraction);
    t.add("concentration_kg_m3") = mean(sum_.concentration);
    // The time-averaged flux over the time-averaged concentration: the mean v_x of the mass that
    // passed through the slice, so that flux = c <v_x> holds for the averages too (a mean of the
    // samples' means would count a sample with an empty slice as v_x = 0).
    std::vector<double> vx(sum_.flux.size(), 0.0);
    for (std::size_t k = 0; k < vx.size(); ++k)
      if (sum_.concentration[k] > 0.0) vx[k] = sum_.flux[k] / sum_.concentration[k];  // kg/(m^2 s) / (kg/m^3)
    t.add("mean_vx_m_s") = vx;
    t.add("flux_kg_m2_s") = mean(sum_.flux);
    t.add("momentum_transfer_N_m3") = mean(sum_.momentum_transfer);
    t.add("wind_m_s") = mean(sum_.wind);
  }
  r.scalars["bed_height_D"] = samples_ ? bed_height_sum_ / static_cast<double>(samples_) : last_bed_height_;
}

void record_tallies(const Simulation& sim, RunRecord& r) {
  r.scalars["max_overlap_D"] = sim.max_overlap_seen();
  r.scalars["lid_hits"] = static_cast<double>(sim.lid_hits());
  r.scalars["particle_steps"] = static_cast<double>(sim.steps() * sim.grains().size());
}

}  // namespace saltation
