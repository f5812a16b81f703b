// The bottom wall (a grain collides with its own mirror image, thesis §2.1.4, L1723-1737) and the
// reflective lid.
#pragma once

#include <algorithm>
#include <cstddef>

#include "contact/spring_dashpot.hpp"
#include "exact_conversions.hpp"
#include "grains.hpp"

namespace saltation {

// A grain at height y < R overlaps its mirror image at -y by xi = 2 (R - y); the pair's reduced
// mass is m/2 and its normal relative velocity 2 v_y, so the spring-dashpot force on the grain is
//     F_y = (m/2) [k 2 (R - y) - g 2 v_y] = m [k (R - y) - g v_y],
// the same oscillator as a grain-grain contact: duration t_c, restitution e_w. The law is called
// with the factors of two taken out (m, R - y, v_y): the same number as with them, since scaling
// by two is exact in binary arithmetic, for two multiplications fewer per grain.
// Returns the vertical wall force on one grain (zero above the wall); `depth` = R - y.
// The force is computed for every grain and kept by a select in bits, here and below: as a
// ternary, its products stood under the condition, a branch, and the grain pass that calls these
// ran grain by grain with AVX2 (exact_conversions.hpp, select_bits; AVX-512 predicates them).
inline double bottom_wall_force(const SpringDashpot& wall, double mass, double depth, double vy) {
  return select_bits(depth > 0.0, wall.force(mass, depth, vy), 0.0);
}

// The mirror image moves with the grain along the wall, so it cannot hold a bed back: a bed of
// frictionless grains slides on it as a whole under the grains' impacts (cases/jump_metastability_2d
// README, "bed creep"). The thesis also describes the wall as returning a grain "with velocity
// -e_w v" (L1714-1716), the whole velocity. Read as a wall at rest whose dashpot acts on the full
// velocity (eq. 2.17), a touching grain also feels F_t = -m g v_t along the wall, with the same
// damping rate g as the normal force: its tangential velocity decays by e_w^2 over one contact
// time. Returns that factor -m g for a grain touching the wall (zero above it); the caller
// multiplies by v_x and v_z. Optional (ContactClasses::wall_tangential_damping).
inline double bottom_wall_drag(const SpringDashpot& wall, double mass, double depth) {
  return select_bits(depth > 0.0, -mass * wall.damping, 0.0);
}

// The lid at y = height reflects a grain elastically. It is meant to be out of reach: the count of
// reflections is reported so a run can tell when it was not.
// Returns true (and mirrors the grain back below the lid) when it has crossed it. Written with
// selects, not branches, so that the drift loop that calls it stays vectorised (in bits: the
// mirror's arithmetic under a ternary was a branch with AVX2).
inline bool reflect_at_lid(double& y, double& vy, double radius, double height) {
  const double top = height - radius;
  const bool crossed = y > top;
  y = select_bits(crossed, 2.0 * top - y, y);
  vy = select_bits(crossed & (vy > 0.0), -vy, vy);  // & (not &&, a branch)
  return crossed;
}

}  // namespace saltation
