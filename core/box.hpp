// The simulation box: periodic in x (and z in 3D), a mirror wall at y = 0, a reflective lid.
//
// 2D and 3D are one code: in 2D every grain has z = 0 and the box has no periodic z; `width` is
// then the thickness of the slab used to turn forces into stresses (W = 1.3 D_mean, L2103-2107).
#pragma once

#include <cmath>

namespace saltation {

struct Box {
  int dimension = 3;     // 2 or 3
  double length = 50.0;  // L_x, in D_mean, periodic
  double height = 100.0; // L_y, in D_mean: bottom wall at 0, reflective lid at `height`
  double width = 7.5;    // L_z, in D_mean: periodic in 3D, slab thickness in 2D

  bool periodic_z() const { return dimension == 3; }
  // Bed area A that turns a sum of forces or momenta into a stress or a flux (MODEL.md §5):
  // L_x L_z in 3D, L_x W in 2D.
  double bed_area() const { return length * width; }

  // Minimum-image separation along x and z. The factor is 0 for a non-periodic z, so that one
  // branch-free expression serves 2D and 3D.
  double inv_length() const { return 1.0 / length; }
  double inv_width_periodic() const { return periodic_z() ? 1.0 / width : 0.0; }
  double width_periodic() const { return periodic_z() ? width : 0.0; }
};

inline double minimum_image(double d, double period, double inv_period) {
  return d - period * std::nearbyint(d * inv_period);
}

// A periodic coordinate brought into [0, period): the pair list wraps positions with it at its
// builds, and the outputs with it when they write them.
inline double wrap_into_period(double v, double period) { return v - period * std::floor(v / period); }

}  // namespace saltation
