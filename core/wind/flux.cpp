#include "flux.hpp"

#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wind_field.hpp"

namespace saltation {

double flux(const Grains& g, double area_D2, const Material& m) {
  double p = 0.0;  // sum m v_x in rho_s D^3 sqrt(g D)
  for (std::size_t i = 0; i < g.size(); ++i) p += g.mass[i] * g.vx[i];
  // kg/(m s) = (rho_s D^3)(sqrt(g D)) / D^2
  return p / area_D2 * m.grain_density * m.diameter_mean_m * m.velocity_scale();
}

double flux_above(const Grains& g, double height, double area_D2, const Material& m) {
  double p = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) p += g.y[i] > height ? g.mass[i] * g.vx[i] : 0.0;
  return p / area_D2 * m.grain_density * m.diameter_mean_m * m.velocity_scale();
}

double dimensionless_flux(double q, const Material& m) {
  const double d = m.diameter_mean_m;
  return q / (m.grain_density * std::sqrt(m.shields_scale() * d * d));
}

SaturatedFlux saturated_flux(const std::vector<double>& t, const std::vector<double>& q, double t_transient,
                             std::size_t blocks) {
  if (t.size() != q.size())
    throw std::invalid_argument("saturated_flux: " + std::to_string(t.size()) + " times but " +
                                std::to_string(q.size()) + " flux values");
  if (blocks < 10) throw std::invalid_argument("saturated_flux: blocks = " + std::to_string(blocks) + ", need >= 10");
  const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t_transient) - t.begin());
  const std::size_t kept = t.size() - first, per_block = kept / blocks;
  if (per_block < 2)
    throw std::invalid_argument("saturated_flux: " + std::to_string(kept) + " samples after t_transient = " +
                                std::to_string(t_transient) + " are too few for " + std::to_string(blocks) +
                                " blocks of at least 2");
  SaturatedFlux r;
  r.blocks = blocks, r.samples = per_block * blocks;
  const std::size_t start = t.size() - r.samples;  // the oldest remainder is dropped
  const double dt = (t.back() - t[start]) / static_cast<double>(r.samples - 1);
  r.block_duration = dt * static_cast<double>(per_block);

  std::vector<double> means(blocks);
  for (std::size_t b = 0; b < blocks; ++b) means[b] = gsl_stats_mean(q.data() + start + b * per_block, 1, per_block);
  r.mean = gsl_stats_mean(means.data(), 1, blocks);
  r.error = gsl_stats_sd_m(means.data(), 1, blocks, r.mean) / std::sqrt(static_cast<double>(blocks));

  // Integrated autocorrelation time, summed while the autocorrelation stays positive.
  const double* x = q.data() + start;
  const std::size_t n = r.samples;
  const double variance = gsl_stats_variance_m(x, 1, n, r.mean);
  double sum = 0.5;
  if (variance > 0.0) {
    for (std::size_t k = 1; k < n / 2; ++k) {
      double c = 0.0;
      for (std::size_t i = 0; i + k < n; ++i) c += (x[i] - r.mean) * (x[i + k] - r.mean);
      const double rho = c / (static_cast<double>(n - k) * variance);
      if (!(rho > 0.0)) break;
      sum += rho;
    }
  }
  r.correlation_time = dt * sum;
  r.reliable = r.block_duration >= 5.0 * r.correlation_time;
  return r;
}

SliceProfiles slice_profiles(const Grains& g, const Box& box, const Material& m, double slice_D,
                             const WindField* wind) {
  if (!(slice_D > 0.0)) throw std::invalid_argument("slice_profiles: slice_D = " + std::to_string(slice_D) + ", need > 0");
  const auto slices = static_cast<std::size_t>(std::ceil(box.height / slice_D));
  SliceProfiles p;
  p.slice_D = slice_D;
  p.y_D.resize(slices);
  p.packing_fraction.assign(slices, 0.0), p.concentration.assign(slices, 0.0), p.mean_vx.assign(slices, 0.0), p.flux.assign(slices, 0.0);
  p.momentum_transfer.assign(slices, 0.0), p.wind.assign(slices, 0.0);
  std::vector<double> mass(slices, 0.0);
  const bool spheres = box.dimension == 3;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto k = std::min(static_cast<std::size_t>(std::max(g.y[i], 0.0) / slice_D), slices - 1);
    const double r = g.radius[i];
    p.packing_fraction[k] += spheres ? 4.0 / 3.0 * M_PI * r * r * r : M_PI * r * r;
    mass[k] += g.mass[i];
    p.flux[k] += g.mass[i] * g.vx[i];
    if (wind) p.momentum_transfer[k] += wind->drag_x(g, i);
  }
  // SI: mass rho_s D^3, velocity sqrt(g D), force rho_s D^3 g.
  const double v = m.velocity_scale();
  const double per_volume = 1.0 / (box.bed_area() * slice_D);  // 1 / (A slice), D^-3
  const double slab = box.length * slice_D * (spheres ? box.width : 1.0);
  for (std::size_t k = 0; k < slices; ++k) {
    p.y_D[k] = (static_cast<double>(k) + 0.5) * slice_D;
    p.packing_fraction[k] /= slab;
    p.concentration[k] = mass[k] * per_volume * m.grain_density;  // kg/m^3
    p.mean_vx[k] = mass[k] > 0.0 ? p.flux[k] / mass[k] * v : 0.0;
    p.flux[k] *= per_volume * m.grain_density * v;                        // kg/(m^2 s)
    p.momentum_transfer[k] *= per_volume * m.grain_density * m.gravity;  // N/m^3
    p.wind[k] = wind ? wind->wind_at(p.y_D[k]) * v : 0.0;
  }
  return p;
}

bool SaltationStop::feed(double t, double q) {
  if (q < floor_) {
    if (!below_) below_ = true, since_ = t;
    stopped_ = t - since_ >= hold_;
  } else {
    below_ = stopped_ = false;
  }
  return stopped_;
}

}  // namespace saltation
