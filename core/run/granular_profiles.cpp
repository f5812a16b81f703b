#include "granular_profiles.hpp"

#include <cmath>
#include <stdexcept>

namespace saltation {

SliceVelocityMoments::SliceVelocityMoments(double slice_D, double height_D)
    : slice_D_(slice_D), s_(static_cast<std::size_t>(std::ceil(height_D / slice_D)), Sums{}) {
  if (!(slice_D > 0.0)) throw std::invalid_argument("SliceVelocityMoments: slice_D must be > 0");
}

void SliceVelocityMoments::add(const Grains& g) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (!(g.y[i] >= 0.0)) continue;
    const auto k = static_cast<std::size_t>(g.y[i] / slice_D_);
    if (k >= s_.size()) continue;
    const double mass = g.mass[i], ux = g.vx[i], uy = g.vy[i], uz = g.vz[i], v2 = ux * ux + uy * uy + uz * uz;
    // alpha = arctan(v_y / v_x) as eq. 7.3 writes it: a grain moving against the wind has the same
    // alpha as one with the wind along the mirrored path; v_x = 0 gives +-pi/2.
    const double a = std::atan(uy / ux);
    Sums& t = s_[k];
    t[n] += 1.0, t[m] += mass, t[vx] += ux, t[vy] += uy, t[vz] += uz;
    t[mvx] += mass * ux, t[mvy] += mass * uy, t[mvz] += mass * uz, t[mv2] += mass * v2;
    t[vx2] += ux * ux, t[vy2] += uy * uy;
    if (std::isfinite(a)) t[alpha] += a, t[alpha2] += a * a;  // 0/0 (a grain at rest): no angle
    t[energy] += mass * uy * v2;
  }
}

double SliceVelocityMoments::temperature(std::size_t k) const {
  const Sums& t = s_[k];
  if (t[n] < 2.0) return NAN;
  const double mx = t[vx] / t[n], my = t[vy] / t[n], mz = t[vz] / t[n];
  const double centred = t[mv2] - 2.0 * (mx * t[mvx] + my * t[mvy] + mz * t[mvz]) + (mx * mx + my * my + mz * mz) * t[m];
  return centred / (3.0 * t[n]);
}

double SliceVelocityMoments::alignment(std::size_t k) const {
  const Sums& t = s_[k];
  if (t[n] < 2.0) return NAN;
  const double mean = t[alpha] / t[n];
  return t[alpha2] / t[n] - mean * mean;
}

double SliceVelocityMoments::temperature_x(std::size_t k) const {
  const Sums& t = s_[k];
  if (t[n] < 2.0) return NAN;
  const double mean = t[vx] / t[n];
  return t[vx2] / t[n] - mean * mean;
}

double SliceVelocityMoments::temperature_y(std::size_t k) const {
  const Sums& t = s_[k];
  return t[n] < 2.0 ? NAN : t[vy2] / t[n];
}

double SliceVelocityMoments::anisotropy(std::size_t k) const { return temperature_y(k) / temperature_x(k); }

double SliceVelocityMoments::energy_flux(std::size_t k) const {
  const Sums& t = s_[k];
  return t[n] < 1.0 ? NAN : t[energy] / t[n];
}

std::vector<double> SliceVelocityMoments::state() const {
  std::vector<double> out = {slice_D_, double(s_.size())};
  for (const Sums& t : s_) out.insert(out.end(), t.begin(), t.end());
  return out;
}

void SliceVelocityMoments::restore(const std::vector<double>& st) {
  if (st.size() < 2 || st[0] != slice_D_ || st.size() != 2 + std::size_t(st[1]) * Sum::count || std::size_t(st[1]) != s_.size())
    throw std::runtime_error("SliceVelocityMoments::restore: a state of another shape");
  for (std::size_t k = 0; k < s_.size(); ++k)
    for (std::size_t j = 0; j < Sum::count; ++j) s_[k][j] = st[2 + k * Sum::count + j];
}

void GranularProfileMean::start(const SceneSteps& s) {
  const MeasureSetup& m = s.scene().measure;
  every_ = s.steps_in(m.profiles_interval_s);
  from_ = m.profiles_from_s >= 0 ? s.steps_in(m.profiles_from_s) : UINT64_MAX;
  if (!sums_) {
    sums_.emplace(m.slice_D, s.sim().box().height);
    if (!restored_.empty()) sums_->restore(restored_), restored_.clear();
  }
}

void GranularProfileMean::after_step(const SceneSteps& s) {
  const std::uint64_t step = s.sim().steps();
  if (step < from_ || step % every_ != 0) return;
  sums_->add(s.sim().grains());
  ++samples_;
}

// {samples, then the moments' state}
std::vector<double> GranularProfileMean::state() const {
  std::vector<double> out = {double(samples_)};
  if (sums_) {
    const std::vector<double> m = sums_->state();
    out.insert(out.end(), m.begin(), m.end());
  }
  return out;
}

void GranularProfileMean::restore(const std::vector<double>& s) {
  samples_ = static_cast<std::uint64_t>(s.at(0));
  restored_.assign(s.begin() + 1, s.end());
  if (sums_ && !restored_.empty()) sums_->restore(restored_), restored_.clear();
}

void GranularProfileMean::record(RunRecord& r) const {
  Table& t = r.tables["granular_profiles"];
  t = Table{};
  r.scalars["granular_profile_samples"] = double(samples_);
  if (!sums_ || samples_ == 0) return;
  std::vector<double> grains(sums_->slices());
  for (std::size_t k = 0; k < grains.size(); ++k) grains[k] = sums_->grains(k);
  const std::size_t top = filled_bins(grains);
  t.add("y_D") = bin_centres(top, sums_->slice_D());
  const auto column = [&](const std::string& name, auto of) {
    std::vector<double>& c = t.add(name);
    for (std::size_t k = 0; k < top; ++k) c.push_back(of(k));
  };
  column("grains_per_sample", [&](std::size_t k) { return sums_->grains(k) / double(samples_); });
  column("temperature", [&](std::size_t k) { return sums_->temperature(k); });
  column("temperature_x", [&](std::size_t k) { return sums_->temperature_x(k); });
  column("temperature_y", [&](std::size_t k) { return sums_->temperature_y(k); });
  column("alignment_rad2", [&](std::size_t k) { return sums_->alignment(k); });
  column("anisotropy", [&](std::size_t k) { return sums_->anisotropy(k); });
  column("energy_flux", [&](std::size_t k) { return sums_->energy_flux(k); });
}

}  // namespace saltation
