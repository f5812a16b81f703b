#include "wind_field.hpp"

#include "../require.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "../optional_physics.hpp"
#include "../threads.hpp"
#include "bed_height.hpp"
#include "drag_stages.hpp"
#include "slice_sums.hpp"

namespace saltation {

namespace {
// Wind keys are named with their section.
void require_wind(bool ok, const std::string& key, double value, const std::string& range) {
  require(ok, "[wind] " + key, value, range);
}

constexpr double state_tag = 20260101.0;  // marks a wind state; bump when the layout changes
}  // namespace

void WindSetup::validate() const {
  const bool has_theta = !std::isnan(shields), has_u = !std::isnan(shear_velocity_m_s);
  if (has_theta == has_u)
    throw std::invalid_argument(std::string("[wind] set exactly one of shields and shear_velocity_m_s (") +
                                (has_theta ? "both are set" : "neither is set") + ")");
  if (has_theta) require_wind(shields >= 0 && std::isfinite(shields), "shields", shields, ">= 0 (0: still air)");
  if (has_u)
    require_wind(shear_velocity_m_s >= 0 && std::isfinite(shear_velocity_m_s), "shear_velocity_m_s",
            shear_velocity_m_s, ">= 0 m/s (0: still air)");
  require_wind(sweeps_per_step >= 1, "sweeps_per_step", sweeps_per_step, ">= 1 (the thesis uses 4)");
  require_wind(relaxation > 0 && relaxation <= 1, "relaxation", relaxation, "0 < w <= 1 (the thesis uses 0.01)");
  require_wind(initial_sweeps >= 0, "initial_sweeps", initial_sweeps, ">= 0 (the thesis uses 100000)");
  require_wind(bed_packing_ratio > 0 && bed_packing_ratio < 1, "bed_packing_ratio", bed_packing_ratio, "0 < ratio < 1");
  require_wind(wind_threshold > 0 && wind_threshold < 1, "wind_threshold", wind_threshold, "0 < threshold < 1 (u / u*)");
  if (bed_height_rule == BedHeightRule::wind_threshold && !feedback)
    throw std::invalid_argument(
        "[wind] bed_height_rule = wind_threshold needs feedback = true: without grain stress the wind "
        "exceeds the threshold right above h0, so the rule cannot find the bed");
  if (lift && !optional_physics_built)
    throw std::invalid_argument("[wind] lift = true, but this build has no optional physics (SALTATION_OPTIONAL_PHYSICS=0)");
  require_wind(lift_ratio >= 0 && std::isfinite(lift_ratio), "lift_ratio", lift_ratio, ">= 0 (C_l / C_d; 0.425 in L2866)");
  require_wind(roughness_D > 0 && roughness_D < 1, "roughness_D", roughness_D, "0 < y0 < 1 D_mean (1/30 in L4501)");
  require_wind(grid_D >= 0.05 && grid_D <= 5.0, "grid_D", grid_D, "0.05 to 5 D_mean (1 in L2082)");
  if (starts_stronger()) {
    if (!has_theta) throw std::invalid_argument("[wind] start_shields needs shields (the wind after the start), not shear_velocity_m_s");
    require_wind(start_shields > 0 && std::isfinite(start_shields), "start_shields", start_shields, "> 0");
    require_wind(start_s > 0 && std::isfinite(start_s), "start_s", start_s, "> 0 s (how long the stronger wind blows)");
    require_wind(start_ramp_s >= 0 && std::isfinite(start_ramp_s), "start_ramp_s", start_ramp_s,
                 ">= 0 s (how long the lowering to shields takes; 0: at once)");
  } else if (!std::isnan(start_s)) {
    throw std::invalid_argument("[wind] start_s is set but start_shields is not (the stronger wind of the start)");
  } else if (start_ramp_s != 0.0) {
    throw std::invalid_argument("[wind] start_ramp_s is set but start_shields is not (the stronger wind the ramp lowers)");
  }
}

double WindSetup::shear_velocity(const Material& m) const {
  return std::isnan(shields) ? shear_velocity_m_s : m.shear_velocity_from_shields(shields);
}

void WindField::end_start() { profile_.set_shear_velocity(setup_.shear_velocity(material_) / material_.velocity_scale()); }

void WindField::set_shields(double theta) {
  profile_.set_shear_velocity(material_.shear_velocity_from_shields(theta) / material_.velocity_scale());
}

WindField::WindField(const WindSetup& setup, const Material& material, const Box& box)
    : setup_(setup), material_(material), drag_(DragLaw::from(material)), area_(box.bed_area()),
      height_(box.height), dimension_(box.dimension) {
  setup_.validate();
  const double u_star = (setup_.starts_stronger() ? material.shear_velocity_from_shields(setup_.start_shields)
                                                  : setup_.shear_velocity(material)) /
                        material.velocity_scale();
  profile_ = WindProfile(box.height, u_star, material.von_karman, setup_.roughness_D,
                         1.0 / material.density_ratio(), setup_.log_interpolation, setup_.grid_D);
  keep_per_step_ = std::pow(1.0 - setup_.relaxation, setup_.sweeps_per_step);
  filled_.assign(profile_.nodes() - 1, 0.0);
  slabs_ = PackingSlabs(setup_.grid_D);
  partials_.assign(slice_slots(filled_.size()), 0.0);
}

// Drag (and lift) on grains [begin, end), stage by stage (drag_stages.hpp): the air's velocity at
// the grain (`flow`, today the mean wind of the current profile), the drag law on the grain's slip
// through it (`law`), the lift (`lift`). sink(i, k, fx, fy, fz) receives the force, with k the
// profile cell of the grain's centre (the binning takes it from there). The arrays are this
// function's locals, so that the loop vectorises with plain loads (simulation.cpp says why), and
// the profile's lookups avoid std::min/max on members (wind_profile.hpp says why).
template <bool Spanwise, class Flow, class Drag, class Lift, class Sink>
void WindField::drag_block(const Grains& g, const Flow flow, const Drag law, const Lift lift, Sink sink,
                           std::size_t begin, std::size_t end) const {
  const double transverse = setup_.drag_x_only ? 0.0 : 1.0;
  const double *y = g.y.data(), *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data(), *radius = g.radius.data();
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    const std::size_t cell = flow.cell(y[i]);
    const Slip v_r = flow.slip(i, y[i], cell, vx[i], vy[i], vz[i]);
    // In 2D v_z is 0: the spanwise terms add exact zeros, and are left out (sink gets no f_z).
    const double speed2 = Spanwise ? v_r.x * v_r.x + v_r.y * v_r.y + v_r.z * v_r.z : v_r.x * v_r.x + v_r.y * v_r.y;
    const double diameter = 2.0 * radius[i];
    const double k = law.factor(diameter, speed2);  // F_d = -k v_r (eq. 2.36)
    const double fy = lift.vertical(-transverse * k * v_r.y, flow, y[i], diameter, k, v_r.x, speed2);
    if constexpr (Spanwise) sink(i, cell, -k * v_r.x, fy, -transverse * k * v_r.z);
    else sink(i, cell, -k * v_r.x, fy);
  }
}

// Every grain, each thread taking a block aligned to the SIMD width, so that a grain's force is
// computed the same way whatever the thread count (threads.hpp; small scenes stay on one thread).
template <bool Spanwise, class Flow, class Drag, class Lift, class Sink>
void WindField::for_each_drag(const Grains& g, const Flow flow, const Drag law, const Lift lift, Sink sink) const {
  for_grains(g.size(), [&](std::size_t begin, std::size_t end) { drag_block<Spanwise>(g, flow, law, lift, sink, begin, end); });
}

// The stages of this step's drag pass, chosen once: the air at the grain (the mean wind,
// interpolated in ln y or in y, with or without a tracer's fluctuation), Cheng's drag law, the
// lift or none; and the dimension.
template <class Sink>
void WindField::dispatch_drag(const Grains& g, Sink sink) const {
  const auto with = [&](auto flow, auto lift) {
    if (dimension_ == 3) for_each_drag<true>(g, flow, drag_, lift, sink);
    else for_each_drag<false>(g, flow, drag_, lift, sink);
  };
  const auto with_flow = [&](auto flow) {
    if constexpr (optional_physics_built) {
      if (setup_.lift) return with(flow, ShearLift{setup_.lift_ratio});
    }
    with(flow, NoLift{});
  };
  if constexpr (optional_physics_built) {
    if (fluctuating_) {
      const double *ux = g.column(fluctuation_[0]).data(), *uy = g.column(fluctuation_[1]).data(),
                   *uz = g.column(fluctuation_[2]).data();
      if (setup_.log_interpolation) with_flow(FluctuatingWind<MeanWind<true>>{{profile_}, ux, uy, uz});
      else with_flow(FluctuatingWind<MeanWind<false>>{{profile_}, ux, uy, uz});
      return;
    }
  }
  if (setup_.log_interpolation) with_flow(MeanWind<true>{profile_});
  else with_flow(MeanWind<false>{profile_});
}

// Bins this step's drag x-forces (the grain stress, eq. 2.34) and, for the packing rule, the grain
// volumes by the profile's cell [y_k, y_k+1) of their centres (slice_sums.hpp), in an order fixed
// by the grains' order whatever the thread count.
void WindField::bin(const Grains& g, bool cells_known) {
  const std::size_t n = g.size();
  std::fill(partials_.begin(), partials_.begin() + static_cast<std::ptrdiff_t>(slice_slots(filled_top_ + 1)), 0.0);
  // Volume weight r^3 (3D spheres) or r^2 (2D great circles): r^2 (a r + b).
  const double a = dimension_ == 3 ? 1.0 : 0.0, b = 1.0 - a;
  const double *y = g.y.data(), *radius = g.radius.data(), *drag_x = drag_x_.data();
  cell_.resize(n);
  std::uint32_t* cell = cell_.data();
  if (!cells_known) {
#pragma omp simd
    for (std::size_t i = 0; i < n; ++i) cell[i] = static_cast<std::uint32_t>(profile_.cell(y[i]));
  }
  // The highest cell in SIMD lanes, apart: in the binning loop it was a chain of comparisons
  // from one grain to the next.
  std::uint32_t highest = 0;
#pragma omp simd reduction(max : highest)
  for (std::size_t i = 0; i < n; ++i) highest = cell[i] > highest ? cell[i] : highest;
  const std::size_t top = highest;
  // Windows of eight slices up to a slice above the bed surface (the last step's h0), at most
  // four: the grains above them are few and go one by one.
  const std::size_t surface = profile_.cell(profile_.bed_height()) + 1;
  const std::size_t windows = std::min({dense_slices / slice_lanes, top / slice_lanes + 1, surface / slice_lanes + 1});
  // A slot's drag and volume side by side, in one cache line. In two arrays, the one-by-one loop
  // ran 1.3x slower in one build than in the other (perf: the stores stalled), which made "off
  // costs nothing" read +3%; a store to one array and a load from the other at a distance that
  // the core's store-to-load check confuses (4 KiB) is the likely cause.
  double* partial = partials_.data();
  // The volumes only for the packing rule: the loop is compiled with and without them.
  if (setup_.bed_height_rule == BedHeightRule::packing)
    add_to_slices<true>(cell, drag_x, radius, a, b, n, filled_.size(), windows, partial);
  else
    add_to_slices<false>(cell, drag_x, radius, a, b, n, filled_.size(), windows, partial);
  // The totals of slices [0, top]: the dense ones from their lanes, the others copied out of
  // their one slot each (a loop that vectorises; slice by slice through add_drag this was 8% of
  // the wind). Without feedback the profile never takes drag. With no grains, top = 0 and slice
  // 0's sums are zero.
  if (filled_top_ > top)
    std::fill(filled_.begin() + static_cast<std::ptrdiff_t>(top) + 1, filled_.begin() + static_cast<std::ptrdiff_t>(filled_top_) + 1, 0.0);
  double* drag = setup_.feedback ? profile_.drag_to_fill(top) : nullptr;
  double* filled = filled_.data();
  const std::size_t dense_end = std::min(top + 1, dense_slices);
  for (std::size_t k = 0; k < dense_end; ++k) {
    if (drag) drag[k] = slice_total(partial, k, 0);
    filled[k] = slice_total(partial, k, 1);
  }
  if (top >= dense_slices) {  // (a column shorter than the dense slices has no sparse ones)
    const double* sparse = sparse_slots(partial);
    if (drag) {
#pragma omp simd
      for (std::size_t k = dense_end; k <= top; ++k) drag[k] = sparse[2 * k];
    }
#pragma omp simd
    for (std::size_t k = dense_end; k <= top; ++k) filled[k] = sparse[2 * k + 1];
  }
  filled_top_ = top;
}

double WindField::current_bed_height() const {
  if (setup_.bed_height_rule == BedHeightRule::wind_threshold) return profile_.bed_height();
  return bed_height_from_packing(filled_, setup_.bed_packing_ratio, filled_top_, slabs_);
}

double WindField::update_profile(double h0, double keep, bool track_change) {
  const double change = profile_.relax(h0, area_, setup_.feedback ? keep : 0.0, track_change);
  if (setup_.bed_height_rule == BedHeightRule::wind_threshold)
    profile_.raise_bed(bed_height_from_wind(profile_.velocity(), profile_.bed_height(),
                                            setup_.wind_threshold * profile_.shear_velocity(), profile_.spacing()));
  return change;
}

std::size_t WindField::initialise(const Grains& g) {
  const bool packing = setup_.bed_height_rule == BedHeightRule::packing;
  drag_x_.assign(g.size(), 0.0);
  bin(g);  // the volumes, for the packing rule
  profile_.set_log_law(packing ? current_bed_height() : 0.0);
  initial_sweeps_taken_ = 0, initial_residual_ = 0.0;
  if (setup_.feedback && profile_.shear_velocity() > 0.0) {
    double* drag_x = drag_x_.data();
    const double tolerance = 1e-12 * profile_.shear_velocity();
    const double keep = 1.0 - setup_.relaxation;  // one sweep of eq. 2.35
    while (initial_sweeps_taken_ < static_cast<std::size_t>(setup_.initial_sweeps)) {
      dispatch_drag(g, [=](std::size_t i, std::size_t, double fx, double, auto...) { drag_x[i] = fx; });
      bin(g);
      const double h_before = profile_.bed_height();
      const double change = update_profile(h_before, keep);
      ++initial_sweeps_taken_;
      initial_residual_ = change / profile_.shear_velocity();
      if (change <= tolerance && profile_.bed_height() == h_before) break;
    }
  }
  initialised_ = true;
  return initial_sweeps_taken_;
}

void WindField::add_forces(Grains& g, const Box& box, double /*time*/) {
  if (box.height != height_ || box.bed_area() != area_)
    throw std::logic_error("WindField: the box differs from the one the wind was built for");
  if (!initialised_) initialise(g);
  drag_x_.resize(g.size());  // allocates only when the grain count grows
  cell_.resize(g.size());
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *drag_x = drag_x_.data();
  std::uint32_t* cell = cell_.data();
  dispatch_drag(g, [=](std::size_t i, std::size_t k, double ax, double ay, auto... az) {
    fx[i] += ax, fy[i] += ay;
    ((fz[i] += az), ...);  // in 3D only
    drag_x[i] = ax, cell[i] = static_cast<std::uint32_t>(k);
  });
  bin(g, true);
  update_profile(current_bed_height(), keep_per_step_, false);
}

double WindField::drag_x(const Grains& g, std::size_t i) const {
  const double sx = g.vx[i] - profile_.at(g.y[i]);
  const double speed2 = sx * sx + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
  return -drag_.factor(2.0 * g.radius[i], speed2) * sx;
}

std::vector<double> WindField::state() const {
  std::vector<double> s{state_tag, initialised_ ? 1.0 : 0.0, static_cast<double>(initial_sweeps_taken_),
                        initial_residual_};
  const std::vector<double> p = profile_.state();
  s.insert(s.end(), p.begin(), p.end());
  return s;
}

void WindField::restore(const std::vector<double>& s) {
  const std::size_t expected = 4 + WindProfile::state_size(profile_.nodes());
  if (s.size() != expected || s[0] != state_tag)
    throw std::invalid_argument("wind state does not match this wind field: " + std::to_string(s.size()) +
                                " values, expected " + std::to_string(expected) +
                                " (a box of another height, another grid_D, or another field's state)");
  initialised_ = s[1] != 0.0;
  initial_sweeps_taken_ = static_cast<std::size_t>(s[2]);
  initial_residual_ = s[3];
  std::size_t offset = 4;
  profile_.restore(s, offset);
}

}  // namespace saltation
