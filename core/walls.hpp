// The bottom wall (a grain collides with its own mirror image, thesis §2.1.4, L1723-1737) and the
// reflective lid.
#pragma once

#include <algorithm>
#include <cstddef>

#include "contact/spring_dashpot.hpp"
#include "grains.hpp"

namespace saltation {

// A grain at height y < R overlaps its mirror image at -y by xi = 2 (R - y); the pair's reduced
// mass is m/2 and its normal relative velocity 2 v_y, so the spring-dashpot force on the grain is
//     F_y = (m/2) [k 2 (R - y) - g 2 v_y] = m [k (R - y) - g v_y],
// the same oscillator as a grain-grain contact: duration t_c, restitution e_w.
inline double add_bottom_wall_forces(Grains& g, const SpringDashpot& wall) {
  double max_overlap = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double depth = g.radius[i] - g.y[i];
    if (depth <= 0.0) continue;
    g.fy[i] += g.mass[i] * (wall.stiffness * depth - wall.damping * g.vy[i]);
    max_overlap = std::max(max_overlap, 2.0 * depth);
  }
  return max_overlap;
}

// The lid at y = height reflects a grain elastically. It is meant to be out of reach: the count of
// reflections is reported so a run can tell when it was not.
inline std::size_t reflect_at_lid(Grains& g, double height) {
  std::size_t hits = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double top = height - g.radius[i];
    if (g.y[i] > top) {
      g.y[i] = 2.0 * top - g.y[i];
      if (g.vy[i] > 0.0) g.vy[i] = -g.vy[i];
      ++hits;
    }
  }
  return hits;
}

}  // namespace saltation
