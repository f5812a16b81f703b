// What a grain weighs (MODEL.md §1). In 3D a grain is a sphere. In 2D the thesis' "disks" (L1602,
// L2703) have no stated mass; Choice (revised): a disk of thickness D_mean,
//     m_i = rho_s (pi D_i^2 / 4) D_mean,
// as a 2D code in units of D_mean weighs a disk by its area. The drag and projected area stay a
// sphere's (eq. 2.36). With sphere masses the 2D `paper` run put the jump at theta_c ~ 0.033 and
// t0 at 0.34 s; weighed as disks it gave theta_c ~ 0.0475, A ~ 1.50 and t0 ~ 0.53 s, the thesis'
// 0.048, 1.52 and 0.524 s (cases/jump_metastability_2d/README.md). The sphere stays an option.
//
// The contact law uses the pair's reduced mass (spring_dashpot.hpp), so a bed at rest is nearly
// the same under either rule; a moving grain of the same speed carries m_disk / m_sphere
// = 1.5 D_mean / D_i times the momentum, and the drag accelerates it that much less.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "grains.hpp"
#include "units.hpp"

namespace saltation {

enum class GrainMass { sphere, disk };

inline const char* name(GrainMass m) { return m == GrainMass::disk ? "disk" : "sphere"; }
inline GrainMass grain_mass_named(const std::string& s) {
  if (s == "sphere") return GrainMass::sphere;
  if (s == "disk") return GrainMass::disk;
  throw std::invalid_argument("grain_mass = \"" + s + "\" is not one of \"sphere\", \"disk\"");
}

// The mass of a grain of diameter d (reduced units: rho_s = 1, D_mean = 1).
inline double grain_mass(GrainMass rule, double diameter) {
  return rule == GrainMass::disk ? M_PI / 4.0 * diameter * diameter : sphere_mass(diameter);
}

// Sets every grain's mass and 1/m from its radius by the rule.
inline void weigh(Grains& g, GrainMass rule) {
  for (std::size_t i = 0; i < g.size(); ++i) {
    g.mass[i] = grain_mass(rule, 2.0 * g.radius[i]);
    g.inv_mass[i] = 1.0 / g.mass[i];
  }
}

}  // namespace saltation
