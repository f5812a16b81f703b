#include "wind_profile.hpp"

#include <stdexcept>
#include <string>

namespace saltation {

WindProfile::WindProfile(double height, double shear_velocity, double kappa, double roughness,
                         double stress_scale, bool log_interpolation)
    : u_star_(shear_velocity),
      kappa_(kappa),
      y0_(roughness),
      inv_y0_(1.0 / roughness),
      inv_stress_(1.0 / (stress_scale * shear_velocity * shear_velocity)),
      log_interpolation_(log_interpolation) {
  const auto nodes = static_cast<std::size_t>(std::ceil(height)) + 1;
  last_cell_ = nodes - 2;
  u_.assign(nodes, 0.0), tau_.assign(nodes, 0.0), ell_.assign(nodes, 0.0);
  drag_.assign(nodes - 1, 0.0);
  base_x_.assign(nodes - 1, 0.0), base_u_.assign(nodes - 1, 0.0), slope_.assign(nodes - 1, 0.0);
  set_log_law(0.0);
}

double WindProfile::log_law(double y, double h0) const {
  return y > h0 ? node_value(std::log((y - h0 + y0_) * inv_y0_), 0.0) : 0.0;
}

void WindProfile::set_log_law(double h0) {
  h0_ = h0;
  update_ell();
  for (std::size_t j = 0; j < u_.size(); ++j) u_[j] = static_cast<double>(j) > h0_ ? node_value(ell_[j], 0.0) : 0.0;
  std::fill(tau_.begin(), tau_.end(), 0.0);
  build_cells();
}

void WindProfile::clear_drag() {
  std::fill(drag_.begin(), drag_.begin() + static_cast<std::ptrdiff_t>(top_) + 1, 0.0);
  top_ = 0;
}

void WindProfile::update_ell() {
  if (h0_ == ell_h0_) return;
  for (std::size_t j = 0; j < ell_.size(); ++j) {
    const double y = static_cast<double>(j);
    ell_[j] = y > h0_ ? std::log((y - h0_ + y0_) * inv_y0_) : 0.0;
  }
  ell_h0_ = h0_;
}

double WindProfile::relax(double h0, double area, double keep) {
  h0_ = h0;
  if (u_star_ == 0.0) return 0.0;  // still air: the profile is zero and stays so
  update_ell();
  // tau_g at the nodes: the drag of the cells at and above each node, per bed area (eq. 2.34).
  const std::size_t n = u_.size();
  const double inv_area = 1.0 / area;
  double above = 0.0;
  for (std::size_t j = n; j-- > 0;) {
    if (j < n - 1) above += drag_[j] * inv_area;
    tau_[j] = above;
  }
  // Integrate du/dy = u_tau / (kappa (y - h0 + y0)) upward from u(h0) = 0 as log law minus deficit.
  const auto j0 = std::min(static_cast<std::size_t>(std::max(h0_, 0.0)), n - 1);  // node at or below h0
  double change = 0.0;
  for (std::size_t j = 0; j <= j0; ++j) change = std::max(change, std::abs(u_[j])), u_[j] = 0.0;
  if (j0 + 1 < n) {
    const double tau_h0 = tau_[j0 + 1] + drag_[j0] * inv_area * (static_cast<double>(j0 + 1) - h0_);
    double shear_below = local_shear(tau_h0), ell_below = 0.0, deficit = 0.0;
    for (std::size_t j = j0 + 1; j < n; ++j) {
      const double shear = local_shear(tau_[j]);
      deficit += (u_star_ - 0.5 * (shear_below + shear)) * (ell_[j] - ell_below);
      const double target = node_value(ell_[j], deficit);
      change = std::max(change, std::abs(target - u_[j]));
      u_[j] = target + keep * (u_[j] - target);  // eq. 2.35, n sweeps at once
      shear_below = shear, ell_below = ell_[j];
    }
  }
  build_cells();
  return change;
}

void WindProfile::raise_bed(double h) {
  if (!(h > h0_)) return;
  h0_ = h;
  update_ell();
  for (std::size_t j = 0; j < u_.size() && static_cast<double>(j) <= h0_; ++j) u_[j] = 0.0;
  build_cells();
}

void WindProfile::build_cells() {
  const std::size_t cells = drag_.size();
  for (std::size_t k = 0; k < cells; ++k) {
    const double y_low = static_cast<double>(k), y_high = y_low + 1.0;
    if (y_high <= h0_) {  // inside the bed: no wind
      base_x_[k] = base_u_[k] = slope_[k] = 0.0;
      continue;
    }
    // From the lower node, or from (h0, 0) in the cell that holds the bed surface.
    const bool surface = y_low <= h0_;
    const double x_low = log_interpolation_ ? (surface ? 0.0 : ell_[k]) : (surface ? h0_ : y_low);
    const double x_high = log_interpolation_ ? ell_[k + 1] : y_high;
    const double u_low = surface ? 0.0 : u_[k];
    base_x_[k] = x_low;
    base_u_[k] = u_low;
    const double rise = u_[k + 1] - u_low;
    if (!log_interpolation_ && !surface) slope_[k] = rise;  // a full cell is 1 D wide
    else slope_[k] = x_high > x_low ? rise / (x_high - x_low) : 0.0;
  }
}

std::vector<double> WindProfile::state() const {
  std::vector<double> s;
  s.reserve(state_size(u_.size()));
  s.push_back(h0_);
  s.insert(s.end(), u_.begin(), u_.end());
  s.insert(s.end(), tau_.begin(), tau_.end());
  return s;
}

void WindProfile::restore(const std::vector<double>& s, std::size_t& offset) {
  const std::size_t n = u_.size();
  if (s.size() < offset + state_size(n))
    throw std::invalid_argument("wind profile state holds " + std::to_string(s.size() - offset) +
                                " values, a profile of " + std::to_string(n) + " nodes needs " +
                                std::to_string(state_size(n)));
  h0_ = s[offset++];
  std::copy_n(s.begin() + static_cast<std::ptrdiff_t>(offset), n, u_.begin()), offset += n;
  std::copy_n(s.begin() + static_cast<std::ptrdiff_t>(offset), n, tau_.begin()), offset += n;
  update_ell();
  build_cells();
}

}  // namespace saltation
