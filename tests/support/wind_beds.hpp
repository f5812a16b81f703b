// The boxes and beds the wind's tests stand on (wind_test.cpp, wind_grid_test.cpp).
#pragma once

#include <iomanip>
#include <sstream>
#include <string>

#include "bed.hpp"
#include "box.hpp"
#include "grains.hpp"
#include "units.hpp"
#include "wind/wind_field.hpp"

namespace saltation::test {

inline Box box_2d(double length, double height) {
  Box b;
  b.dimension = 2;
  b.length = length, b.height = height, b.width = 1.3;
  return b;
}

// A number for a test's trace or recorded property, to `digits` significant digits.
inline std::string num(double v, int digits = 6) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}
inline std::string num(std::size_t v) { return std::to_string(v); }

inline WindSetup wind_with_shields(double theta) {
  WindSetup w;
  w.shields = theta;
  return w;
}

// A square lattice of unit grains at rest, `layers` deep: every slice [k, k+1), k < layers, holds
// the same grains, so the packing rule puts h0 exactly at y = layers (half-way between the full
// slice centred at layers - 1/2 and the empty one above), above every centre: no grain feels wind.
inline Grains lattice_bed(double length, int layers) {
  Grains g;
  for (int j = 0; j < layers; ++j)
    for (int i = 0; i < static_cast<int>(length); ++i) g.add(1.0, i + 0.5, j + 0.5, 0.0);
  return g;
}

// 180 grains poured on a 2D floor 30 D long and settled: six layers, e = 0.7, e_w = 0.2.
inline BedRecipe small_bed_2d(std::uint64_t seed = 3) {
  BedRecipe r;
  r.setup.box = box_2d(30.0, 60.0);
  r.setup.contact.contact_time = 0.05;
  r.setup.contact.restitution_bed = r.setup.contact.restitution_midair = 0.7;
  r.setup.contact.restitution_wall = 0.2;
  r.setup.gravity = Material{}.reduced_gravity();
  r.grains = BedRecipe::grains_for_layers(r.setup.box, 6.0);
  r.seed = seed;
  return r;
}

}  // namespace saltation::test
