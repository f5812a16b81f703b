// Pair search: linked cells, grains sorted by cell, and a Verlet list with a skin (MODEL.md §2).
//
// Every pair whose surfaces are closer than `skin` is listed once (Newton-3 halving): grain i's
// partners are partners[start[i] .. start[i+1]). The list stays valid until some grain has moved
// by more than skin/2 since the build, because then two grains can have closed the skin between
// them; `needs_rebuild` tracks that with one pass over the displacements.
//
// The search is exact: it finds the same pairs as brute force over all periodic images
// (tests/unit/neighbour_list_test.cpp). Cells span only the height the grains occupy, so a tall
// empty domain costs nothing.
#pragma once

#include <cstdint>
#include <vector>

#include "box.hpp"
#include "grains.hpp"

namespace saltation {

class NeighbourList {
 public:
  explicit NeighbourList(double skin = 0.1) : skin_(skin) {}

  // Sorts the grains by cell (permuting every per-grain array) and lists the pairs. The order
  // depends only on the positions, so rebuilding from the same state gives the same list.
  void build(Grains& grains, const Box& box);
  // Lists pairs from the reference positions stored at the last build, without reordering:
  // used after a checkpoint restore, so that the resumed run sees exactly the same list.
  void rebuild_from_reference(const Grains& grains, const Box& box);

  // True once a grain has moved more than skin/2 since the build, from the largest squared
  // displacement since then (the caller's drift pass computes it; periodic wrap is applied only
  // at builds, so plain differences are displacements).
  bool needs_rebuild(double max_displacement2) const { return max_displacement2 > 0.25 * skin_ * skin_; }

  double skin() const { return skin_; }
  std::size_t pair_count() const { return partners.size(); }
  std::uint64_t builds() const { return builds_; }

  std::vector<std::uint32_t> start;     // size N + 1
  std::vector<std::uint32_t> partners;  // size = pairs

  // The same pairs as flat arrays for the pair-force kernel, pair k = (first[k], second[k]), with
  // the periodic image, constant between builds: dx = x_i - x_j + image_x[k] L_x, the same for z.
  // They are ordered by work block (threads.hpp) of the first grain: work block b holds its inner
  // pairs, both grains in the block, as [block_pairs[2b], block_pairs[2b + 1]), then its outer
  // pairs, the second grain in another block, up to block_pairs[2b + 2]; in each part the pairs
  // keep the order of the CSR list above.
  std::vector<std::uint32_t> first, second;
  std::vector<std::int8_t> image_x, image_z;
  std::vector<std::uint32_t> block_pairs;
  // The outer pairs in which grain i is the second grain, as pair indices in ascending order:
  // incoming[incoming_start[i] .. incoming_start[i + 1]).
  std::vector<std::uint32_t> incoming_start, incoming;
  // Positions at the last build: the reference for the displacement check (and checkpoints).
  std::vector<double> x_ref, y_ref, z_ref;

 private:
  void list_pairs(const Grains& grains, const Box& box);  // from x_ref, y_ref, z_ref
  void tabulate_pairs(const Grains& grains, const Box& box);
  struct Grid {
    int nx = 1, ny = 1, nz = 1;
    double cell_x = 1, cell_y = 1, cell_z = 1, y_low = 0;
    struct Cell {
      int ix, iy, iz;
    };
    Cell cell_of(double x, double y, double z) const;
    // Cells in memory with x slowest: a grain's partners lie within two x-columns of cells
    // however long the bed, and the threads' blocks of grains (contiguous in memory) are slabs
    // across x, whose faces (the bed's height times its width) are the smallest cut through a
    // long bed. Across a face every step's positions and pair forces pass from one core's
    // cache to the other's, at ~230 ns a cache line on this project's VM (bench/README.md).
    int index(int ix, int iy, int iz) const { return (ix * ny + iy) * nz + iz; }
    int index(const Cell& c) const { return index(c.ix, c.iy, c.iz); }
  };
  Grid make_grid(const std::vector<double>& y, const std::vector<double>& radius, const Box& box) const;

  double skin_;
  std::uint64_t builds_ = 0;
  std::vector<std::uint32_t> cell_start_, order_;
  std::vector<int> cell_of_grain_;
  std::vector<Grid::Cell> cells_;  // each grain's cell at the last listing
};

}  // namespace saltation
