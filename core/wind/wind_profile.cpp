#include "wind_profile.hpp"

#include "../exact_conversions.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace saltation {

WindProfile::WindProfile(double height, double shear_velocity, double kappa, double roughness,
                         double stress_scale, bool log_interpolation, double spacing)
    : u_star_(shear_velocity),
      kappa_(kappa),
      y0_(roughness),
      inv_y0_(1.0 / roughness),
      inv_stress_(1.0 / (stress_scale * shear_velocity * shear_velocity)),
      stress_scale_(stress_scale),
      dy_(spacing),
      inv_dy_(1.0 / spacing),
      log_interpolation_(log_interpolation) {
  const auto nodes = static_cast<std::size_t>(std::ceil(height / spacing)) + 1;
  last_cell_ = static_cast<std::int32_t>(nodes) - 2;
  u_.assign(nodes, 0.0), tau_.assign(nodes, 0.0), ell_.assign(nodes, 0.0);
  shear_.assign(nodes, 0.0), slope_of_deficit_.assign(nodes, 0.0), deficit_.assign(nodes, 0.0);
  drag_.assign(nodes - 1, 0.0);
  base_x_.assign(nodes - 1, 0.0), slope_.assign(nodes - 1, 0.0);
  set_log_law(0.0);
}

void WindProfile::set_shear_velocity(double shear_velocity) {
  u_star_ = shear_velocity;
  inv_stress_ = 1.0 / (stress_scale_ * shear_velocity * shear_velocity);
}

double WindProfile::log_law(double y, double h0) const {
  return y > h0 ? node_value(std::log((y - h0 + y0_) * inv_y0_), 0.0) : 0.0;
}

void WindProfile::set_log_law(double h0) {
  h0_ = h0;
  update_ell();
  for (std::size_t j = 0; j < u_.size(); ++j) u_[j] = node_height(j) > h0_ ? node_value(ell_[j], 0.0) : 0.0;
  std::fill(tau_.begin(), tau_.end(), 0.0);
  build_cells();
}

void WindProfile::update_ell() {
  if (h0_ == ell_h0_) return;
  for (std::size_t j = 0; j < ell_.size(); ++j) {
    const double y = node_height(j);
    ell_[j] = y > h0_ ? std::log((y - h0_ + y0_) * inv_y0_) : 0.0;
  }
  ell_h0_ = h0_;
}

double WindProfile::relax(double h0, double area, double keep, bool track_change) {
  return track_change ? relax_tracked<true>(h0, area, keep) : relax_tracked<false>(h0, area, keep);
}

template <bool track_change>
double WindProfile::relax_tracked(double h0, double area, double keep) {
  h0_ = h0;
  if (u_star_ == 0.0) return 0.0;  // still air: the profile is zero and stays so
  update_ell();
  // tau_g at the nodes: the drag of the cells at and above each node, per bed area (eq. 2.34).
  // Above the highest cell holding drag (top_) it is zero: only the nodes that held stress at the
  // last update are cleared there, so that the empty height of a tall domain costs nothing.
  const std::size_t n = u_.size();
  const double inv_area = 1.0 / area;
  const std::size_t stressed = std::min(top_, n - 2);  // nodes above it carry no stress
  std::fill(tau_.begin() + static_cast<std::ptrdiff_t>(stressed) + 1,
            tau_.begin() + static_cast<std::ptrdiff_t>(std::max(stressed, stressed_top_)) + 1, 0.0);
  double above = 0.0;
  for (std::size_t j = stressed + 1; j-- > 0;) {
    above += drag_[j] * inv_area;
    tau_[j] = above;
  }
  stressed_top_ = stressed;
  // Integrate du/dy = u_tau / (kappa (y - h0 + y0)) upward from u(h0) = 0 as log law minus deficit.
  // The node at or below h0. (For h0 on a node, h0 / Dy may round to just below it: that node,
  // whose l is 0, is then the end of a cell of no width, and its target is 0.)
  const auto j0 = std::min(static_cast<std::size_t>(std::max(h0_, 0.0) * inv_dy_), n - 1);
  double change = 0.0;
  for (std::size_t j = 0; j <= j0; ++j) change = std::max(change, std::abs(u_[j])), u_[j] = 0.0;
  if (j0 + 1 >= n) {
    build_cells();
    return change;
  }
  // Up to the first node whose cell below carries no stress, the deficit is a running sum; from
  // there on u_tau = u* exactly, the deficit stays what it is, and the nodes are independent.
  // The stressed nodes in passes: their u_tau and increments, independent, in SIMD lanes; the
  // running sum, the one chain; the new u. The same operations as one node after the other.
  const std::size_t free_from = std::max(j0 + 1, std::min(stressed + 2, n));
  // (The cell's part above h0 as a fraction of the cell, inside the product, so that the
  // compiler fuses the same multiply-add as on a grid of unit spacing.)
  const double tau_h0 = tau_[j0 + 1] + drag_[j0] * inv_area * ((node_height(j0 + 1) - h0_) * inv_dy_);
  double *shear = shear_.data(), *slope = slope_of_deficit_.data(), *deficit = deficit_.data();
  const double *tau = tau_.data(), *ell_of = ell_.data();
  shear[j0] = local_shear(tau_h0);
#pragma omp simd
  for (std::size_t j = j0 + 1; j < free_from; ++j) shear[j] = local_shear(tau[j]);
#pragma omp simd
  for (std::size_t j = j0 + 1; j < free_from; ++j) slope[j] = u_star_ - 0.5 * (shear[j - 1] + shear[j]);
  // The running sum, deficit_j = deficit_{j-1} + slope_j (l_j - l_{j-1}) with one rounding (the
  // fused multiply-add the compiler made of the one-node loop); l counts from 0 at h0.
  double running = 0.0;
  for (std::size_t j = j0 + 1; j < free_from; ++j)
    running = std::fma(slope[j], ell_of[j] - (j == j0 + 1 ? 0.0 : ell_of[j - 1]), running), deficit[j] = running;
  {
    double* u = u_.data();
#pragma omp simd reduction(max : change)
    for (std::size_t j = j0 + 1; j < free_from; ++j) {
      const double target = node_value(ell_of[j], deficit[j]);
      if constexpr (track_change) change = std::max(change, std::abs(target - u[j]));
      u[j] = target + keep * (u[j] - target);  // eq. 2.35, n sweeps at once
    }
  }
  const double deficit_above = running;
  double* u = u_.data();
  const double* ell = ell_.data();
#pragma omp simd reduction(max : change)
  for (std::size_t j = free_from; j < n; ++j) {
    const double target = node_value(ell[j], deficit_above);
    if constexpr (track_change) change = std::max(change, std::abs(target - u[j]));
    u[j] = target + keep * (u[j] - target);
  }
  build_cells();
  return change;
}

void WindProfile::raise_bed(double h) {
  if (!(h > h0_)) return;
  h0_ = h;
  update_ell();
  for (std::size_t j = 0; j < u_.size() && node_height(j) <= h0_; ++j) u_[j] = 0.0;
  build_cells();
}

void WindProfile::build_cells() {
  const std::size_t cells = drag_.size();
  // A cell's wind starts from u at its lower node, which is 0 in the bed and in the cell holding
  // its surface (relax and raise_bed zero the nodes at or below h0), so `at` reads u itself;
  // a cell needs its slope, and with log interpolation its lower abscissa (cell_base).
  // In the bed and in the cell holding its surface, case by case; above, each cell runs from
  // its lower node to its upper one, in one vectorised pass.
  std::size_t k = 0;
  for (; k < cells && node_height(k) <= h0_; ++k) {
    const double y_high = node_height(k + 1);
    if (y_high <= h0_) {  // inside the bed: no wind
      base_x_[k] = slope_[k] = 0.0;
      continue;
    }
    // The cell that holds the bed surface runs from (h0, 0).
    const double x_low = log_interpolation_ ? 0.0 : h0_;
    const double x_high = log_interpolation_ ? ell_[k + 1] : y_high;
    base_x_[k] = x_low;
    slope_[k] = x_high > x_low ? u_[k + 1] / (x_high - x_low) : 0.0;
  }
  const double *u = u_.data(), *ell = ell_.data();
  double *base_x = base_x_.data(), *slope = slope_.data();
  if (log_interpolation_) {
#pragma omp simd
    for (std::size_t c = k; c < cells; ++c) {
      base_x[c] = ell[c];
      // Selected in bits (exact_conversions.hpp): the division under a ternary was a branch, and
      // the loop stayed scalar with AVX2.
      slope[c] = select_bits(ell[c + 1] > ell[c], (u[c + 1] - u[c]) / (ell[c + 1] - ell[c]), 0.0);
    }
  } else {
    const double inv_dy = inv_dy_;  // a full cell is Dy wide
#pragma omp simd
    for (std::size_t c = k; c < cells; ++c) slope[c] = (u[c + 1] - u[c]) * inv_dy;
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
  stressed_top_ = n - 1;
  update_ell();
  build_cells();
}

}  // namespace saltation
