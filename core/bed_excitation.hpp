// Ways of setting a bed into motion that are not wind: the thesis' trigger and perturbation.
//
// Trigger (L2717, L2960): "at t = 0, some particles are dropped from randomly chosen heights and
// when they reach the ground they collide with particles at rest inside the bed and thereby
// trigger saltation". Choice: the `count` highest grains of the bed are lifted to heights drawn
// uniformly in [h0 + low, h0 + high] (D_mean) above the bed, at rest; the number of grains is unchanged.
//
// Perturbation (L2262-2266): "once every second, each surface grain is lifted by D_mean with
// probability c". Choice for "surface grain": a grain at rest on the bed, i.e. with its centre in
// [h0 - D_mean, h0 + D_mean] and a speed below 0.5 sqrt(g D_mean) (a grain in flight is not on the
// surface). It is moved up by D_mean with its velocity unchanged: it then falls back onto the bed,
// which is what "lifted" does to a resting grain.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <vector>

#include "grains.hpp"
#include "random.hpp"

namespace saltation {

struct Trigger {
  std::size_t count = 5;
  double low_D = 5.0, high_D = 20.0;  // drop heights above h0
};

inline void drop_trigger_grains(Grains& g, double bed_height, const Trigger& t, Random& random) {
  std::vector<std::size_t> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  // Highest first; ties broken by id so that the choice does not depend on the memory order.
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return g.y[a] != g.y[b] ? g.y[a] > g.y[b] : g.id[a] < g.id[b];
  });
  for (std::size_t k = 0; k < std::min(t.count, g.size()); ++k) {
    const std::size_t i = order[k];
    g.y[i] = bed_height + random.uniform(t.low_D, t.high_D);
    g.vx[i] = g.vy[i] = g.vz[i] = 0.0;
  }
}

struct Perturbation {
  double probability = 0.2;  // c (L2264)
  double interval_s = 1.0;   // once every second
};

// Lifts each surface grain by D_mean with probability c; returns how many were lifted. Grains
// are visited in id order so that the random draws do not depend on the memory order.
inline std::size_t perturb_surface(Grains& g, double bed_height, double probability, Random& random) {
  std::size_t lifted = 0;
  for (std::uint32_t i : g.order_by_id()) {
    const double speed2 = g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
    const bool on_surface = std::abs(g.y[i] - bed_height) <= 1.0 && speed2 < 0.25;
    if (on_surface && random.uniform() < probability) g.y[i] += 1.0, ++lifted;
  }
  return lifted;
}

}  // namespace saltation
