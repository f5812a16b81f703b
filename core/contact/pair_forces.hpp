// The one pair loop: every listed pair in contact gets the normal force of its restitution class.
//
// The loop is written once and instantiated per class rule (restitution_classes.hpp), so the
// inner loop carries no switch. Forces are accumulated with Newton's third law: each pair is
// evaluated once and its force added to both grains.
#pragma once

#include <algorithm>
#include <cmath>

#include "../box.hpp"
#include "../grains.hpp"
#include "../neighbour_list.hpp"

namespace saltation {

struct ContactTally {
  double max_overlap = 0.0;  // largest xi seen, in D_mean
  std::size_t contacts = 0;  // pairs in contact this step
};

template <class ClassRule>
ContactTally add_pair_forces(Grains& g, const NeighbourList& list, const Box& box, const ClassRule& rule) {
  const double Lx = box.length, inv_Lx = box.inv_length();
  const double Lz = box.width_periodic(), inv_Lz = box.inv_width_periodic();
  const double* x = g.x.data(); const double* y = g.y.data(); const double* z = g.z.data();
  const double* vx = g.vx.data(); const double* vy = g.vy.data(); const double* vz = g.vz.data();
  const double* radius = g.radius.data(); const double* mass = g.mass.data();
  double* fx = g.fx.data(); double* fy = g.fy.data(); double* fz = g.fz.data();
  ContactTally tally;
  const std::size_t n = g.size();
  for (std::size_t i = 0; i < n; ++i) {
    double fxi = 0.0, fyi = 0.0, fzi = 0.0;
    for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k) {
      const std::uint32_t j = list.partners[k];
      const double dx = minimum_image(x[i] - x[j], Lx, inv_Lx);
      const double dy = y[i] - y[j];
      const double dz = minimum_image(z[i] - z[j], Lz, inv_Lz);
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double touch = radius[i] + radius[j];
      if (r2 >= touch * touch) continue;
      const double r = std::sqrt(r2);
      const double overlap = touch - r;
      const double inv_r = 1.0 / r;
      const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
      const double vn = (vx[i] - vx[j]) * nx + (vy[i] - vy[j]) * ny + (vz[i] - vz[j]) * nz;
      const double m_ij = mass[i] * mass[j] / (mass[i] + mass[j]);
      const double f = rule(y[i], y[j]).force(m_ij, overlap, vn);
      fxi += f * nx, fyi += f * ny, fzi += f * nz;
      fx[j] -= f * nx, fy[j] -= f * ny, fz[j] -= f * nz;
      tally.max_overlap = std::max(tally.max_overlap, overlap);
      ++tally.contacts;
    }
    fx[i] += fxi, fy[i] += fyi, fz[i] += fzi;
  }
  return tally;
}

}  // namespace saltation
