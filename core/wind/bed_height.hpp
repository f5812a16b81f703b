// Where the bed ends and the wind begins: the bed height h0, recomputed every step (L2129;
// MODEL.md §3). Two rules.
//
// - Packing (the default, a Choice of MODEL.md §3): h0 is the height at which the horizontally
//   averaged packing fraction, in slabs one D_mean thick counted by grain centres, falls below
//   `ratio` (1/2) of the bed's bulk value. The bulk value is the median of the three slabs from
//   1, 2 and 3 D up, above the wall's [0, 1) (whose flat wall orders the grains into a denser
//   first layer): a median ignores one odd slab, and three fit in the thinnest bed of the thesis
//   (500 grains on 75 D, ~6.5 D). The crossing is the highest one (so a loose slab inside the
//   bed cannot stop the search; no saltation cloud reaches half the bulk packing), interpolated
//   linearly between slab centres, so h0 moves continuously as grains leave or join the
//   surface. For a settled bed it lies near the centres of the top layer, about half a diameter
//   below the highest grain tops.
//   The grains come binned in the wind's slices [j Dy, (j+1) Dy) (wind_profile.hpp). With
//   Dy = D_mean a slab is a slice. A slice thinner than a grain does not measure a packing
//   fraction when it counts centres: it sees the layering of the centres (the slices of a
//   lattice alternate full and empty at Dy = D/2, and three in four are empty at D/4), and in a
//   saltation cloud it holds a few grains. So a slab is round(D/Dy) slices, one D_mean, and the
//   slabs start at every slice: the packing is measured as on the unit grid, its crossing
//   sampled Dy apart. Slices thicker than a grain are slabs of one slice; h0 is then resolved
//   only to a slice. All slices are equally thick, so their volume cancels from the ratio.
// - Wind threshold (the thesis, L2133-2140): h0 is where the computed wind first exceeds
//   `threshold` (0.1) u*: the nodes above the current h0 where the relaxed profile is still
//   below it are taken as bed. Read literally this rule only ever raises h0 (the profile is zero
//   below h0 by construction, and the text gives no way down); it starts from h0 = 0 and the
//   initial profile's sweeps lift it to the top of the layer that absorbs the wind's stress.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace saltation {

// The slabs the packing rule reads off slices Dy = `spacing` thick (D_mean): `slices` slices each,
// one D_mean (one slice at Dy >= D_mean), the bulk's starting at the slices that hold 1, 2 and
// 3 D. Made once per grid, so that a step's rule does only the step's work.
struct PackingSlabs {
  explicit PackingSlabs(double spacing = 1.0);
  double spacing;
  std::size_t slices;
  std::array<std::size_t, 3> bulk;
};

// `filled[k]`: grain volume (or, in 2D, great-circle area) with centres in slice
// [k Dy, (k+1) Dy), in any unit common to all slices; the slices above `top` are empty (the
// search starts there). Returns h0 in D_mean, 0 when there is no bed (the bulk slabs are empty).
double bed_height_from_packing(const std::vector<double>& filled, double ratio, std::size_t top = SIZE_MAX,
                               const PackingSlabs& slabs = PackingSlabs());

// The highest node j >= h0 such that every node in (h0, j] has u below `threshold`; h0 itself when
// the first node above it already exceeds the threshold. `u` holds node values at y_j = j Dy,
// Dy = `spacing` (WindProfile::node_height); heights in D_mean.
double bed_height_from_wind(const std::vector<double>& u, double h0, double threshold, double spacing = 1.0);

}  // namespace saltation
