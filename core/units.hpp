// Physical parameters of grains and air, and the reduced units the core computes in.
//
// Inputs and outputs are physical (SI) or dimensionless (theta, tau_c, e); inside the core every
// length is in D_mean, every time in sqrt(D_mean/g) and every mass in rho_s D_mean^3, so that a
// grain of mean diameter has mass pi/6 and gravity has magnitude 1 (MODEL.md §1).
#pragma once

#include <cmath>

namespace saltation {

struct Material {
  double diameter_mean_m = 2.0e-4;   // D_mean (L2705)
  double diameter_sigma_rel = 0.15;  // standard deviation of diameters over D_mean (L2705, L2945)
  double grain_density = 2650.0;     // rho_s, kg/m^3
  double air_density = 1.174;        // rho_a, kg/m^3
  double air_viscosity = 1.8702e-5;  // mu, kg/(m s)
  double gravity = 9.81;             // g, m/s^2 (Choice, MODEL.md §1)
  double von_karman = 0.4;           // kappa
  bool buoyancy = true;              // gravity reduced by (1 - rho_a/rho_s) (Choice, MODEL.md §3)

  double density_ratio() const { return grain_density / air_density; }  // s
  double kinematic_viscosity() const { return air_viscosity / air_density; }
  // (s - 1) g D_mean, the scale that makes the Shields number (eq. 2.33).
  double shields_scale() const { return (density_ratio() - 1.0) * gravity * diameter_mean_m; }
  double shields_from_shear_velocity(double u_star) const { return u_star * u_star / shields_scale(); }
  double shear_velocity_from_shields(double theta) const { return std::sqrt(theta * shields_scale()); }
  // Magnitude of gravity on a grain in reduced units (1, or 1 - rho_a/rho_s with buoyancy).
  double reduced_gravity() const { return buoyancy ? 1.0 - air_density / grain_density : 1.0; }

  // Reduced-unit scales.
  double length_scale() const { return diameter_mean_m; }
  double time_scale() const { return std::sqrt(diameter_mean_m / gravity); }
  double velocity_scale() const { return std::sqrt(gravity * diameter_mean_m); }
  double mass_scale() const { return grain_density * diameter_mean_m * diameter_mean_m * diameter_mean_m; }
};

// Mass of a sphere of diameter d in reduced units (rho_s = 1). 2D grains are spheres moving in the
// plane (Choice, MODEL.md §1), so this is the mass in both dimensions.
inline double sphere_mass(double diameter) { return M_PI / 6.0 * diameter * diameter * diameter; }

}  // namespace saltation
