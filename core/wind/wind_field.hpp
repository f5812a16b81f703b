// The wind as a force field: each step it drags every grain (drag.hpp), finds the bed height
// (bed_height.hpp) and relaxes the wind profile with the grains' feedback (wind_profile.hpp).
//
// Order within a step (thesis L2184-2209): the drag is computed with the profile of the previous
// step; its x-forces give the grain stress; h0 is recomputed; the profile is relaxed towards the
// solution for that stress. The forces of step n thus see the wind of step n-1, as in the thesis.
//
// Cost per grain-step: one pass computing the drag (vectorised, split among threads), one serial
// pass binning drag and volume by height (serial so that sums never depend on the thread count),
// and O(grid) for the profile, with one logarithm per node only when h0 has moved.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../force_field.hpp"
#include "../units.hpp"
#include "bed_height.hpp"
#include "drag.hpp"
#include "wind_profile.hpp"

namespace saltation {

enum class BedHeightRule {
  packing,         // where the packing fraction falls below half its bulk value (default)
  wind_threshold,  // where the computed wind first exceeds 0.1 u* (the thesis, L2133-2140)
};

struct WindSetup {
  // The wind strength: set exactly one (the other stays NaN).
  double shields = NAN;             // theta = u*^2 / ((s - 1) g D_mean)  (eq. 2.33)
  double shear_velocity_m_s = NAN;  // u*, m/s
  bool feedback = true;             // the grains' drag slows the wind (Ungar & Haff, eqs. 2.21-2.35)
  int sweeps_per_step = 4;          // relaxation sweeps per time step (L2208)
  double relaxation = 0.01;         // weight of the new profile per sweep (eq. 2.35)
  int initial_sweeps = 100000;      // cap on the sweeps of the initial profile (L2207)
  BedHeightRule bed_height_rule = BedHeightRule::packing;
  double bed_packing_ratio = 0.5;   // packing rule: fraction of the bulk packing that marks h0
  double wind_threshold = 0.1;      // thesis rule: u / u* that marks h0
  bool lift = false;                // shear lift (eq. 2.39)
  double lift_ratio = 0.425;        // C_l / C_d (L2866)
  bool drag_x_only = false;         // drop the vertical and spanwise drag (drag.hpp)
  // u between nodes linear in ln(y - h0 + y0) (MODEL.md §3 Choice, revised: exact for the log law)
  // instead of linear in y (60% below the law 0.25 D above h0, 9-13% over a resting bed).
  bool log_interpolation = true;
  double roughness_D = 1.0 / 30.0;  // y0 / D_mean (L4501)
  // The spacing Dy of the profile's nodes / D_mean: the thesis' slices are one diameter thick
  // (L2082-2094); halving it shows what the answer owes to the grid (MODEL.md §3). The drag, the
  // grain volumes and the packing rule's slices are binned on it (wind_profile.hpp, bed_height.hpp).
  double grid_D = 1.0;
  // A layer started by a stronger wind: theta = start_shields until t = start_s, then `shields`.
  // Whether saltation lives at a theta is then asked of a layer already in flight (the wind that
  // keeps it, an impact threshold) rather than of a bed at rest hit by a few trigger grains (the
  // wind that starts it). NaN: the wind is `shields` throughout.
  double start_shields = NAN;
  double start_s = NAN;
  // From start_s on, theta is lowered linearly in time to `shields` over this long (0: at once).
  // A sudden drop leaves the near-bed air without shear while the layer of the stronger wind
  // still carries the stress (bench/JOURNAL.md); a ramp tells that apart from the weaker wind
  // itself failing to keep the layer.
  double start_ramp_s = 0.0;

  // Throws std::invalid_argument naming the key, its value and the valid range.
  void validate() const;
  double shear_velocity(const Material& m) const;  // u* in m/s from whichever was set
  bool starts_stronger() const { return !std::isnan(start_shields); }
};

class WindField : public ForceField {
 public:
  WindField(const WindSetup& setup, const Material& material, const Box& box);

  std::string name() const override { return "wind"; }
  void add_forces(Grains& g, const Box& box, double time) override;
  // The drag and lift of each grain's x and v in the profile: no force read.
  bool reads_forces() const override { return false; }
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;

  // The initial profile for these grains (the thesis' 100000 sweeps, L2204-2209): drag and
  // profile are iterated together, each sweep recomputing the drag, until a sweep changes the
  // profile by less than 1e-12 u* or `initial_sweeps` is reached. With no grain stress the log
  // law is already the answer: one sweep. The first add_forces calls it if nobody did.
  std::size_t initialise(const Grains& g);
  bool initialised() const { return initialised_; }
  std::size_t initial_sweeps_taken() const { return initial_sweeps_taken_; }
  // The last initial sweep's largest change of u over u* (how stationary the initial profile is;
  // it stays above 1e-12 only when the sweeps ran out).
  double initial_residual() const { return initial_residual_; }

  const WindSetup& setup() const { return setup_; }
  const Material& material() const { return material_; }
  const DragLaw& drag_law() const { return drag_; }
  const WindProfile& profile() const { return profile_; }
  double bed_height() const { return profile_.bed_height(); }  // h0, D_mean
  double bed_area() const { return area_; }                     // A, D_mean^2
  double wind_at(double y) const { return profile_.at(y); }     // u(y), sqrt(g D_mean)
  double shear_velocity() const { return profile_.shear_velocity(); }  // u*, sqrt(g D_mean)
  double shear_velocity_m_s() const { return shear_velocity() * material_.velocity_scale(); }
  double shields() const { return material_.shields_from_shear_velocity(shear_velocity_m_s()); }
  // The wind of `shields` after a stronger start (WindSetup::start_shields): from the next
  // add_forces on, the profile relaxes under the new u* (eq. 2.35) from where it stands.
  void end_start();
  // During the lowering (WindSetup::start_ramp_s): the wind of Shields number `theta` from the
  // next add_forces on.
  void set_shields(double theta);
  // From now on the drag sees the air's velocity u(y) x + u_t, u_t from these grain columns (x,
  // y, z: a turbulence tracer's velocity, turbulence/turbulence_field.hpp; eq. 2.40). Off (the
  // default) the drag pass is the one without it: the choice is made once per step.
  void add_fluctuation(const std::array<std::size_t, 3>& columns) { fluctuation_ = columns, fluctuating_ = true; }
  bool fluctuating() const { return fluctuating_; }
  // The drag x-force on grain i from the current profile (rho_s D_mean^3 g), without any
  // fluctuation.
  double drag_x(const Grains& g, std::size_t i) const;

 private:
  // The drag pass, its stages (drag_stages.hpp) as template parameters.
  template <bool Spanwise, class Flow, class Drag, class Lift, class Sink>
  void drag_block(const Grains& g, Flow flow, Drag law, Lift lift, Sink sink, std::size_t begin, std::size_t end) const;
  template <bool Spanwise, class Flow, class Drag, class Lift, class Sink>
  void for_each_drag(const Grains& g, Flow flow, Drag law, Lift lift, Sink sink) const;
  template <class Sink>
  void dispatch_drag(const Grains& g, Sink sink) const;
  // cells_known: the drag pass has left each grain's profile cell in cell_ (one conversion of y
  // a grain, in SIMD lanes, instead of a second one in this serial loop).
  void bin(const Grains& g, bool cells_known = false);
  double current_bed_height() const;
  double update_profile(double h0, double keep, bool track_change = true);  // returns the largest change of u (0 without track_change)

  WindSetup setup_;
  Material material_;
  DragLaw drag_;
  WindProfile profile_;
  double area_, height_;
  double keep_per_step_;  // (1 - w)^sweeps_per_step
  bool initialised_ = false;
  std::size_t initial_sweeps_taken_ = 0;
  double initial_residual_ = 0.0;
  std::vector<double> drag_x_;  // per grain, this step (scratch)
  std::vector<std::uint32_t> cell_;  // per grain, its profile cell this step (scratch)
  std::vector<double> filled_;  // grain volume per slice [y_k, y_k+1) of the profile's cells (scratch)
  std::vector<double> partials_;  // lane sums of drag and volume per slice (slice_sums.hpp; scratch)
  std::size_t filled_top_ = 0;  // highest slice holding a grain at the last binning
  PackingSlabs slabs_;          // how the packing rule reads filled_
  std::array<std::size_t, 3> fluctuation_{};  // grain columns of u_t (add_fluctuation)
  bool fluctuating_ = false;
  int dimension_;
};

}  // namespace saltation
