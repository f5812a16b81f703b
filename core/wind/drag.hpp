// The wind's drag on one grain (thesis §2.2.3, eqs. 2.36-2.38; PRL 107 eqs. 2-3; MODEL.md §3),
// and the optional shear lift (eq. 2.39).
//
// ## Physics
// A grain of diameter D_i moving at v through air that moves at u(y) x^ feels
//
//     F_d = -(pi D_i^2 / 8) rho_a C_d |v_r| v_r,      v_r = v - u(y_i) x^           (eq. 2.36)
//     C_d = ((32/Re)^{2/3} + 1)^{3/2},                Re  = rho_a |v_r| D_mean / mu  (2.37, 2.38)
//
// Cheng's coefficient for natural grains: C_d -> 32/Re in the Stokes limit (so F -> 4 pi mu D v,
// a third above the Stokes sphere's 3 pi mu D v, as Cheng fits irregular grains) and C_d -> 1 at
// high Re. Every grain uses D_mean in Re (eq. 2.38 says so), its own D_i in the prefactor.
//
// The shear lift (eq. 2.39) pushes a grain towards the faster air above it:
//     F_l = (pi D_i^3 / 8) rho_a C_l d(v_r^2)/dy  y^,   d(v_r^2)/dy = 2 (u - v_x) du/dy,
// with C_l = lift_ratio C_d (0.425 in fig. 4.6, L2866): upward for a grain slower than the wind.
//
// ## Choices
// - The full vector v_r (MODEL.md §3): drag also damps vertical and spanwise motion. The x-only
//   form (the text's "along the x-direction", L2144) is the x component of the same force, with
//   the same |v_r| in C_d and in the magnitude: it only drops the vertical and spanwise damping,
//   so comparing the two isolates that one effect.
// - In reduced units (units.hpp: D_mean, sqrt(D_mean/g), rho_s D_mean^3) with w = |v_r| and
//   d = D_i / D_mean, C_d |v_r| = ((32/(R w))^{2/3} + 1)^{3/2} w = (A + w^{2/3})^{3/2}, where R is Re
//   per unit reduced speed and A = (32/R)^{2/3}. So
//         F_d = -k d^2 (A + w^{2/3})^{3/2} v_r,     k = (pi/8) rho_a/rho_s,
//   which is finite at w = 0 (the Stokes limit, k d^2 A^{3/2} v_r) and needs w^{2/3} = (w^2)^{1/3}
//   but no |v_r| itself: one cube root and one square root per grain. The cube root is four
//   Newton steps on a bit-pattern guess, plain IEEE arithmetic that vectorises (std::cbrt does
//   not, and costs 20 ns); it agrees with std::cbrt to 1e-15 (tested).
//
// ## Units
// Reduced: speeds in sqrt(g D_mean), forces in rho_s D_mean^3 g.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "../exact_conversions.hpp"
#include "../units.hpp"

namespace saltation {

// Cheng's drag coefficient as written (eq. 2.37), for checks and outputs; the per-grain kernel
// below uses the factored form.
inline double cheng_drag_coefficient(double reynolds) {
  return std::pow(std::pow(32.0 / reynolds, 2.0 / 3.0) + 1.0, 1.5);
}

// q^{1/3} for q >= 0 (0 gives 0): Newton steps on y = q^{-1/3}, y <- y (4 - q y^3) / 3, from a
// guess made by dividing the exponent bits by three (relative error < 4%, then 1e-3, 1e-6,
// 1e-12, round-off after the fourth step).
inline double cube_root(double q) {
  // The bits' integer over three, through a double (to_double and to_word are the casts, written
  // so that the drag pass vectorises on AVX2 too: exact_conversions.hpp).
  const std::uint64_t bits = to_word(to_double(std::bit_cast<std::uint64_t>(q)) * (1.0 / 3.0));
  double y = std::bit_cast<double>(0x553ef0ff289dd796ull - bits);
  // Each step as a shallow tree, (q y)(y y) and y/3 side by side: three roundings deep instead
  // of five, and the drag pass waits on this chain (bench/JOURNAL.md).
  for (int k = 0; k < 4; ++k) y = (y * (1.0 / 3.0)) * std::fma(-(q * y), y * y, 4.0);
  return q * y * y;
}

// The drag law's constants in reduced units, computed once from the material.
struct DragLaw {
  double prefactor = 0.0;           // k = (pi/8) rho_a / rho_s
  double stokes = 0.0;              // A = (32 / R)^{2/3}
  double reynolds_per_speed = 0.0;  // R = rho_a sqrt(g D_mean) D_mean / mu: Re of a reduced speed of 1

  static DragLaw from(const Material& m) {
    DragLaw d;
    d.prefactor = M_PI / 8.0 / m.density_ratio();
    d.reynolds_per_speed = m.velocity_scale() * m.diameter_mean_m / m.kinematic_viscosity();
    d.stokes = std::pow(32.0 / d.reynolds_per_speed, 2.0 / 3.0);
    return d;
  }

  // k d^2 C_d |v_r| for a grain of reduced diameter d and squared relative speed w2: the drag
  // force is minus this times v_r.
  double factor(double diameter, double speed2) const {
    const double b = stokes + cube_root(speed2);
    return prefactor * diameter * diameter * b * std::sqrt(b);
  }

  // The vertical shear lift (eq. 2.39) on a grain whose drag factor is `drag_factor`: with
  // C_l = ratio C_d and C_d = factor / (k d^2 |v_r|),
  //     F_l = k d^3 C_l 2 (u - v_x) du/dy = 2 ratio d factor (u - v_x) / |v_r| du/dy.
  // (u - v_x) / |v_r| lies in [-1, 1]; it is taken as 0 at |v_r| = 0, where u - v_x = 0 too.
  static double lift(double ratio, double diameter, double drag_factor, double slip_x, double speed2,
                     double shear) {
    // The division made whatever speed2 (by 1 at speed2 = 0), its result then selected: under the
    // condition, as a ternary, it was a branch, and the drag pass with the lift stayed scalar on
    // AVX2 (exact_conversions.hpp, select_bits).
    const bool moving = speed2 > 0.0;
    const double cos_slip = select_bits(moving, -slip_x / select_bits(moving, std::sqrt(speed2), 1.0), 0.0);  // slip_x = v_x - u
    return 2.0 * ratio * diameter * drag_factor * cos_slip * shear;
  }
};

}  // namespace saltation
