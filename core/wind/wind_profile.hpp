// The mean wind u(y) over the bed, with the grains' feedback (Ungar & Haff; thesis §2.2.2-2.2.3,
// eqs. 2.21-2.35, L1750-2291; PRL 107 eq. 1; MODEL.md §3).
//
// ## Physics
// Without grains the wind is the law of the wall over the bed height h0 (PRL 107 eq. 1):
//     u(y) = (u*/kappa) ln((y - h0 + y0)/y0)  for y > h0,   u = 0 below.
// The grains above a height y take the grain stress tau_g(y) = sum_{i: y_i > y} F^x_i / A (eq. 2.34,
// F^x the wind's drag x-force on grain i, A the bed area) out of the total stress rho_a u*^2,
// leaving the air the shear velocity (eq. 2.32)
//     u_tau(y) = u* sqrt(max(0, 1 - tau_g(y) / (rho_a u*^2))),
// with which the mixing-length closure (eqs. 2.25-2.31) gives
//     du/dy = u_tau(y) / (kappa (y - h0 + y0)),   u(h0) = 0.
// The drag depends on u and u on the drag, so the profile is relaxed towards the solution,
// u <- (1 - w) u + w U, w = 0.01 (eq. 2.35).
//
// ## Discretisation
// Nodes y_j = j Dy from the wall to the lid; the thesis' spacing is Dy = D_mean (L2082-2094),
// `spacing` sets another ([wind] grid_D). tau_g at node j sums the drag binned in the cells
// [y_k, y_k+1), k >= j, so it is exact at the nodes (the grains above y_j are those of the cells
// at and above j); in the cell holding h0 it is interpolated linearly. Across each cell the
// integral of dy / (y - h0 + y0) is exact (a difference of logarithms) and u_tau is the mean of
// its two end values (trapezoid). The integration runs in l = ln((y - h0 + y0)/y0), which has no
// length scale: Dy enters only through the nodes' heights j Dy and the linear interpolation's
// slopes per D_mean, so at Dy = 1 every product by Dy is exact and the arithmetic is that of the
// grid of unit spacing. Where u_tau varies smoothly the trapezoid is second order in Dy; across a
// grain's own height tau_g jumps (a grain is a step of stress), and a cell holding one is first
// order (half the jump of u_tau times the cell's width in l, at most). Written as the log law
// minus a deficit,
//     U_j = (u* l_j - delta_j) / kappa,   l_j = ln((y_j - h0 + y0)/y0),
//     delta_j = sum over cells below j of (u* - mean u_tau) (l_{k+1} - l_k),
// the deficit is exactly zero where tau_g = 0 (u_tau = u* exactly), so with no grain stress the
// solver returns the log law to the last bit, whatever the number of sweeps.
//
// ## Choices
// - tau_g counts every grain above y, moving or at rest (eq. 2.34 as written): a resting grain
//   whose centre stands above h0 takes drag and so stress. With the packing rule for h0
//   (bed_height.hpp) a settled bed has (nearly) no centre above h0 and leaves the log law as it
//   is; under the thesis' wind-threshold rule its top layers take the whole stress. Near
//   tau_g = rho_a u*^2 the square root of eq. 2.32 is infinitely steep and the relaxed iteration
//   can oscillate instead of converging (grains at rest in mid-air that take all the stress do
//   this): WindField reports the initial iteration's residual.
// - Sweeps share one target: within a time step the drag is evaluated once and the n sweeps of
//   eq. 2.35 relax towards the same U, i.e. u <- U + (1 - w)^n (u - U), one pass over the grid.
//   The thesis recomputes the drag between sweeps; the two differ at second order in w (the
//   target moves by O(w) per sweep), while the grains' drag, the costly part, is computed once.
//   The lag is part of the model and tied to the step: a change of the grain stress reaches
//   1 - (1 - w)^(n k) of its full effect on the wind after k steps (63% after 25 steps at n = 4).
// - The profile itself is relaxed, on a fixed grid, as the thesis writes: when h0 moves, the
//   old and new log laws mix for ~25 steps. Nodes at and below h0 are set to zero (L2133-2140).
// - Between nodes u is linear in y, the first cell running from (h0, 0) to the first node above.
//   Within about a cell of h0 this underestimates the log law, by an amount that depends on
//   where h0 falls between nodes (at Dy = D_mean by 38% half-way across a full first cell, 17%
//   half-way across the second when h0 lies 0.1 D below a node); `log_interpolation` makes u linear in l(y)
//   instead, exact for the log law, at the cost of one logarithm per grain (core/simd_log.hpp,
//   within 1 ulp of std::log and in SIMD lanes, which std::log does not allow).
//
// ## Units
// Reduced: heights in D_mean, speeds in sqrt(g D_mean), stresses in rho_s g D_mean.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "../simd_log.hpp"

namespace saltation {

class WindProfile {
 public:
  WindProfile() = default;
  // A column [0, height] of nodes y_j = j spacing (heights in D_mean, as everywhere in this class);
  // u* in sqrt(g D_mean), y0 in D_mean; `stress_scale` is rho_a/rho_s, so that rho_a u*^2 in
  // reduced units is stress_scale u*^2.
  WindProfile(double height, double shear_velocity, double kappa, double roughness, double stress_scale,
              bool log_interpolation = false, double spacing = 1.0);

  std::size_t nodes() const { return u_.size(); }
  double spacing() const { return dy_; }  // Dy, D_mean
  // y_j = j Dy: the one expression of a node's height, so that a height taken from a node (the
  // thesis rule's h0, bed_height.hpp) compares equal with it.
  double node_height(std::size_t j) const { return static_cast<double>(j) * dy_; }
  double bed_height() const { return h0_; }
  double shear_velocity() const { return u_star_; }
  // A new u* (the wind lowered or raised mid-run); the profile itself relaxes to it (eq. 2.35).
  void set_shear_velocity(double shear_velocity);
  double kappa() const { return kappa_; }
  double roughness() const { return y0_; }
  const std::vector<double>& velocity() const { return u_; }       // u at the nodes
  const std::vector<double>& grain_stress() const { return tau_; } // tau_g at the nodes (last update)
  const std::vector<double>& drag_per_cell() const { return drag_; }  // binned F^x, cells [y_k, y_k+1)

  // The law of the wall over h0 with no grain stress, evaluated as the solver evaluates it.
  double log_law(double y, double h0) const;
  // Sets the profile to the law of the wall over h0 (no grain stress).
  void set_log_law(double h0);

  // Grain stress input: the wind's drag x-force on each grain, binned by the cell of its centre.
  std::size_t cell(double y) const {
    // Through a 32-bit signed integer: one conversion instruction in SIMD lanes with AVX2 too (to
    // unsigned, x86 needs a branch; from 64-bit, AVX2 has none and the drag pass stayed scalar).
    // y >= 0 here and below the lid, so the value always fits. Ternaries on values, not std::min
    // and std::max, whose references to a member GCC 12 cannot select in SIMD lanes: with them
    // the drag pass did not vectorise.
    const double in_cells = y * inv_dy_;
    const std::int32_t floor_y = static_cast<std::int32_t>(in_cells > 0.0 ? in_cells : 0.0), last = last_cell_;
    return static_cast<std::size_t>(floor_y < last ? floor_y : last);
  }
  void add_drag(std::size_t cell_index, double fx) {
    drag_[cell_index] += fx;
    top_ = std::max(top_, cell_index);
  }
  // The whole step's drag at once: cells [0, top] for the caller to write (every one of them),
  // the cells above top cleared. WindField's binning fills the profile this way; add_drag adds
  // to one cell of a profile built by hand (tests).
  double* drag_to_fill(std::size_t top) {
    top = std::min(top, drag_.size() - 1);
    if (top_ > top) std::fill(drag_.begin() + static_cast<std::ptrdiff_t>(top) + 1, drag_.begin() + static_cast<std::ptrdiff_t>(top_) + 1, 0.0);
    top_ = top;
    return drag_.data();
  }

  // One time step's update over bed height h0 with bed area `area`: the target U from the binned
  // drag, then u <- U + keep (u - U) with keep = (1 - w)^sweeps (0: u = U). Returns max |U - u|
  // before the update (how far from stationary the profile was), or 0 without `track_change`
  // (a time step's caller does not use it, and its maximum over every node of a tall domain
  // was a third of the free air's cost).
  double relax(double h0, double area, double keep, bool track_change = true);
  // Moves the bed up to h >= h0 without a new target (the thesis rule): u = 0 at and below h.
  void raise_bed(double h);

  // The wind at height y, and its slope du/dy per D_mean (for the lift). The per-grain loops call the
  // templated forms, compiled once per interpolation so that the linear one has no logarithm.
  template <bool Log>
  double at(double y) const { return at<Log>(y, cell(y)); }
  template <bool Log>
  double at(double y, std::size_t k) const {  // k = cell(y)
    const double above = abscissa<Log>(y) - cell_base<Log>(k);
    return u_[k] + slope_[k] * (above > 0.0 ? above : 0.0);
  }
  template <bool Log>
  double shear_at(double y) const {
    const std::size_t k = cell(y);
    const double s = abscissa<Log>(y) > cell_base<Log>(k) ? slope_[k] : 0.0;
    if constexpr (Log) return s / (std::max(y - h0_, 0.0) + y0_);
    return s;
  }
  double at(double y) const { return log_interpolation_ ? at<true>(y) : at<false>(y); }
  double shear_at(double y) const { return log_interpolation_ ? shear_at<true>(y) : shear_at<false>(y); }
  bool log_interpolation() const { return log_interpolation_; }

  // Checkpoint: h0, the node velocities and the last grain stress (everything else is derived;
  // the spacing is the scene's, which a resumed run must have unchanged, and a state of another
  // node count is refused).
  std::vector<double> state() const;
  void restore(const std::vector<double>& s, std::size_t& offset);
  static constexpr std::size_t state_size(std::size_t nodes) { return 1 + 2 * nodes; }

 private:
  // u at a node from l_j and the accumulated deficit (the one expression both paths use).
  double node_value(double ell, double deficit) const { return (u_star_ * ell - deficit) / kappa_; }
  // u_tau at a grain stress tau, for u* > 0 (relax returns before it in still air); tau = 0 gives
  // u* exactly. No branch, so that the stressed nodes take it in SIMD lanes.
  double local_shear(double tau) const { return u_star_ * std::sqrt(std::max(0.0, 1.0 - tau * inv_stress_)); }
  // y, or l(y) with log interpolation: per grain in the drag pass, so by simd_log, which
  // vectorises (std::log does not), within 1 ulp of std::log; the nodes' l_j (update_ell) stay
  // std::log's. Its argument is >= 1 (to a rounding) and finite, inside simd_log's domain.
  template <bool Log>
  double abscissa(double y) const {
    if constexpr (Log) return simd_log((std::max(y - h0_, 0.0) + y0_) * inv_y0_);
    return y;
  }
  // Where the interpolation starts in cell k, base_x_[k]. Linear in y, that is the cell's floor
  // y_k, or h0 in the cell holding the bed surface, and in the cells below it (slope 0) any value
  // does: max(y_k, h0) in all of them, computed rather than gathered (one gather of three fewer a
  // grain in the drag pass, which the gathers dominate: bench/JOURNAL.md).
  template <bool Log>
  double cell_base(std::size_t k) const {
    if constexpr (Log) return base_x_[k];
    const double floor_k = static_cast<double>(static_cast<std::int32_t>(k)) * dy_, h0 = h0_;  // k < 2^31 (cell)
    return floor_k > h0 ? floor_k : h0;
  }
  void update_ell();  // l_j for the current h0 (only when h0 changed)
  void build_cells();

  double u_star_ = 0.0, kappa_ = 0.4, y0_ = 1.0 / 30.0, inv_y0_ = 30.0, inv_stress_ = 0.0, stress_scale_ = 0.0;
  double dy_ = 1.0, inv_dy_ = 1.0;  // the node spacing Dy and 1/Dy, D_mean
  template <bool track_change>
  double relax_tracked(double h0, double area, double keep);
  bool log_interpolation_ = false;
  double h0_ = 0.0, ell_h0_ = NAN;
  std::size_t top_ = 0;
  std::int32_t last_cell_ = 0;
  std::size_t stressed_top_ = 0;  // highest node whose tau_ may be non-zero
  std::vector<double> u_, tau_, ell_;        // per node
  std::vector<double> shear_, slope_of_deficit_, deficit_;  // per node, relax's scratch
  std::vector<double> drag_;                 // per cell
  // per cell: u = u_k + slope max(0, x - base_x) (base_x: log only), x = l(y) or y in D_mean
  std::vector<double> base_x_, slope_;
};

}  // namespace saltation
