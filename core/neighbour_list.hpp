// Pair search: linked cells, grains sorted by cell, and a Verlet list with a skin (MODEL.md §2).
//
// Every pair whose surfaces are closer than `skin` is listed once (Newton-3 halving): grain i's
// partners are partners[start[i] .. start[i+1]). The list stays valid while every grain i has
// moved less than its allowance a_i since the build, a_i = G_i / 2 with G_i (>= skin) the surface
// gap to the nearest grain not listed with it: an unlisted pair (i, j) then cannot have closed,
// since a_i + a_j <= max(G_i, G_j) <= its gap at the build. For a grain with listed partners G_i
// is taken as the skin (the classic skin/2 rule); a grain with none (one in flight, far from the
// others) gets its true G_i, found by brute force. In a saltating bed those grains, tens of
// diameters up at tens of sqrt(g D), had set off 97% of the rebuilds (bench/JOURNAL.md).
// In a scene too large for brute force the gaps come from the cells (set_allowances), and two
// grains whose gaps are both searched are listed together out to `flight_reach`, so that grains
// in flight side by side do not share a small gap between them. A listed pair keeps its periodic
// image until the next build, so a grain with partners is allowed at most half the room to the
// pair's next image.
// `needs_rebuild` tracks the rule with one pass over the displacements.
//
// The search is exact: it finds the same pairs as brute force over all periodic images
// (tests/unit/neighbour_list_test.cpp). Cells span only the height the grains occupy, so a tall
// empty domain costs nothing.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "box.hpp"
#include "grains.hpp"
#include "pair_tables.hpp"

namespace saltation {

// The list's pairs also come as the pair kernel's tables (PairTables, pair_tables.hpp), which the
// kernel reads through the list: list.first, list.second, ...
class NeighbourList : public PairTables {
 public:
  explicit NeighbourList(double skin = 0.1) : skin_(skin) {}

  // Sorts the grains by cell (permuting every per-grain array) and lists the pairs. The order
  // depends only on the positions, so rebuilding from the same state gives the same list.
  void build(Grains& grains, const Box& box);
  // Lists pairs from the reference positions stored at the last build, without reordering:
  // used after a checkpoint restore, so that the resumed run sees exactly the same list.
  void rebuild_from_reference(const Grains& grains, const Box& box);

  // build() in phases, for a team of threads (Simulation::grain_steps): on one thread
  // sort_grains, index_cells and prepare_parts(threads); search_pairs by every thread on its
  // share of the grains, into its own part; finish_pairs on one thread, which joins the parts
  // in order. The search, three quarters of a build, is then shared, and the list is the same
  // whatever the split: each grain's partners are found in the same order.
  void sort_grains(Grains& grains, const Box& box);
  void index_cells(const Grains& grains, const Box& box);
  void prepare_parts(std::size_t parts) { found_.resize(parts), found_count_.assign(parts, 0); }
  void search_pairs(const Grains& grains, const Box& box, std::size_t begin, std::size_t end, std::size_t part);
  void finish_pairs(const Grains& grains, const Box& box, std::size_t parts);

  // True once a grain has moved farther than its allowance since the build, from the largest
  // d_i^2 - a_i^2 (the caller's drift pass computes it with `allowance2`; periodic wrap is applied
  // only at builds, so plain differences are displacements).
  static bool needs_rebuild(double largest_excess2) { return largest_excess2 > 0.0; }

  double skin() const { return skin_; }
  std::size_t pair_count() const { return partners.size(); }
  std::uint64_t builds() const { return builds_; }

  std::vector<std::uint32_t> start;     // size N + 1
  std::vector<std::uint32_t> partners;  // size = pairs

  // Positions at the last build: the reference for the displacement check (and checkpoints).
  std::vector<double> x_ref, y_ref, z_ref;
  // Each grain's allowance squared, a_i^2 (see above), in memory order.
  std::vector<double> allowance2;

 private:
  void list_pairs(const Grains& grains, const Box& box);  // from x_ref, y_ref, z_ref, on one thread
  void set_allowances(const Grains& grains, const Box& box);
  double searched_allowance(const Grains& grains, const Box& box, std::uint32_t i, const std::uint32_t* slot,
                            const std::uint32_t* listed, std::size_t listed_count, double r_max) const;
  void add_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>& extra);
  // The farthest a grain's gap is searched for among the cells (searched_allowance), D_mean,
  // and the most partners a grain may have for its gap to be searched (set_allowances).
  static constexpr double gap_reach = 8.0;
 public:
  // Two grains whose gaps are both searched are listed together when their gap is below this,
  // D_mean (searched_allowance): grains in flight side by side, a splash's ejecta, mostly
  // keep their gap, and sharing it had rebuilt the list every 3.4 steps (bench/JOURNAL.md).
  static constexpr double flight_reach = 3.0;
   private:
  static constexpr std::uint8_t few_partners = 2;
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
    // cache to the other's, at ~230 ns a cache line on this project's VM (bench/JOURNAL.md).
    int index(int ix, int iy, int iz) const { return (ix * ny + iy) * nz + iz; }
    int index(const Cell& c) const { return index(c.ix, c.iy, c.iz); }
  };
  Grid make_grid(const std::vector<double>& y, const std::vector<double>& radius, const Box& box) const;

  double skin_;
  std::uint64_t builds_ = 0;
  std::vector<std::uint32_t> cell_start_, order_;
  std::vector<int> cell_of_grain_;
  std::vector<Grid::Cell> cells_;  // each grain's cell at the last listing
  Grid grid_;                      // the cells of the last listing
  std::vector<std::vector<std::uint32_t>> found_;  // search_pairs' partners, one part per thread,
  std::vector<std::size_t> found_count_;           // in the first found_count_[part] entries
};

}  // namespace saltation
