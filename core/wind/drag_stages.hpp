// The stages of the wind's drag pass (WindField::drag_block): for each grain, the air's velocity
// at the grain, as the grain's slip through it (v_r = v - u); the drag law on that slip
// (drag.hpp, Cheng's); and the lift, if any. Each stage is a small value type that the pass takes
// as a template parameter, chosen once per step (WindField::dispatch_drag): the loop is compiled
// once per combination and never tests a switch, and a stage that is off is a type that does
// nothing (NoLift), not a zero added (x + 0 turns -0 into +0 and costs an add).
//
// A new stage is one new type in the place of its kind, not one more flag of the loop: the
// turbulent fluctuation of the air at each grain (read from the grain's columns,
// Grains::add_column) is a flow that wraps MeanWind and takes the grain's fluctuation off its
// slip, slip.x -= u'_x[i] and so on (FluctuatingWind).
#pragma once

#include <cstddef>

#include "drag.hpp"
#include "wind_profile.hpp"

namespace saltation {

// A grain's velocity relative to the air, v_r = v - u (eq. 2.36).
struct Slip {
  double x, y, z;
};

// The air's velocity at a grain: the mean wind, the law-of-the-wall profile with the grains'
// feedback (wind_profile.hpp), along x, at the grain's centre, interpolated between nodes
// linearly in ln(y - h0 + y0) (Log, exact for the log law) or in y.
template <bool Log>
struct MeanWind {
  const WindProfile& profile;
  // The profile cell [k, k+1) of height y (the binning takes it from the drag pass).
  std::size_t cell(double y) const { return profile.cell(y); }
  // Grain `grain` at height y, in profile cell `cell`, moving at (vx, vy, vz).
  Slip slip(std::size_t /*grain*/, double y, std::size_t cell, double vx, double vy, double vz) const {
    return {vx - profile.at<Log>(y, cell), vy, vz};
  }
  // du/dy at height y (the shear lift's).
  double shear(double y) const { return profile.shear_at<Log>(y); }
};

// The air's velocity at a grain with the turbulent fluctuation of its tracer added, u = u(y) x +
// u_t (eq. 2.40; turbulence/tracer.hpp, coupling = "drag"): u_t read from the tracer's grain
// columns. The lift still sees the mean shear (eq. 2.39 is written for the mean profile).
template <class Mean>
struct FluctuatingWind {
  Mean mean;
  const double *ux, *uy, *uz;  // u_t per grain, memory order (uz: zeros in 2D)
  std::size_t cell(double y) const { return mean.cell(y); }
  Slip slip(std::size_t grain, double y, std::size_t cell, double vx, double vy, double vz) const {
    const Slip s = mean.slip(grain, y, cell, vx, vy, vz);
    return {s.x - ux[grain], s.y - uy[grain], s.z - uz[grain]};
  }
  double shear(double y) const { return mean.shear(y); }
};

// The lift stage takes the vertical drag fy and returns the vertical force. Its arguments are
// numbers, not the slip: a struct passed by reference inside the SIMD loop is kept in memory,
// and the loop was then not vectorised.

// No lift: the vertical force is the drag's alone.
struct NoLift {
  template <class Flow>
  double vertical(double fy, const Flow& /*flow*/, double /*y*/, double /*diameter*/, double /*drag_factor*/,
                  double /*slip_x*/, double /*speed2*/) const {
    return fy;
  }
};

// The shear lift (eq. 2.39, drag.hpp) in the flow's mean shear at the grain, C_l = ratio C_d.
struct ShearLift {
  double ratio;
  template <class Flow>
  double vertical(double fy, const Flow& flow, double y, double diameter, double drag_factor, double slip_x,
                  double speed2) const {
    return fy + DragLaw::lift(ratio, diameter, drag_factor, slip_x, speed2, flow.shear(y));
  }
};

}  // namespace saltation
