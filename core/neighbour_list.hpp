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
// Grains far in flight (far_grains: searched, more than far_height above the highest classic
// grain at the build) are allowed their gaps to each other about a common shift c: a far grain k
// keeps an allowance a_k for its displacement d_k (its gaps to every other grain, as above) and
// gets b_k = G_f,k / 2 for d_k - c, G_f,k its gap to the nearest far grain not listed with it
// (or half the room to the next image of a pair of two far grains). Two far grains unlisted then
// cannot have closed: |d_i - d_j| = |(d_i - c) - (d_j - c)| <= b_i + b_j <= G_f, whatever c, as
// long as both are measured against the same c at the same moment; against every other grain
// the absolute displacements count, as before. The caller takes c at each drift as the midpoint
// of the far grains' displacements at the drift before (a function of the positions alone, and
// of minima and maxima: the same on any number of threads and after a checkpoint restore).
// Far up the wind carries them all along x: at theta = 0.44 they had set off 44% of the rebuilds
// with their G_f / 2 (bench/JOURNAL.md).
//
// The settled bed (settle_below): at a build, the grains below a height given by the caller
// (h0 less a depth, Simulation), each with at least three partners among themselves, become
// grains [0, settled()) in their own cells, and the others follow in theirs. While no settled
// grain has moved beyond its allowance, a rebuild re-sorts, re-searches and re-tabulates the
// others alone: the settled grains keep their reference positions, their pairs among themselves
// and their kernel tables. The rule above holds as it is, since every reference position may be
// of another build: the list is at every moment the one a build from the reference positions
// gives. A grain's pairs with the settled bed are listed at it, not at the settled grain, so that
// the settled grains' lists do not change. The bed below h0 had been rebuilt with the grains in
// flight every ~8.5 steps at theta = 0.44, half of the step (bench/JOURNAL.md).
// The settled grains hardly move, and their pairs among themselves are listed within a smaller
// skin s (settled_skin: a resting bed's, or a quarter of the scene's), each allowed s/2; a pair
// of a settled grain with another within (skin + s)/2 (settled_reach). The rule still holds
// pair by pair: two settled grains unlisted are s apart, a settled and a classic one
// (skin + s)/2 = s/2 + skin/2, and a searched grain counts its gap G to a settled one as G - s/2
// (searched_allowance). A settled grain that moves s/2 sets off a rebuild, which chooses the bed
// afresh. At theta = 0.44 the pairs in the bed's 0.4 D skin had made the pair kernel half of the
// step, on 1.4 times the resting bed's pairs (bench/JOURNAL.md).
//
// The search is exact: it finds the same pairs as brute force over all periodic images
// (tests/unit/neighbour_list_test.cpp). Cells span only the height the grains occupy, so a tall
// empty domain costs nothing.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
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
  explicit NeighbourList(double skin = 0.1) : skin_(skin), settled_skin_(std::min(skin, std::max(resting_skin, 0.25 * skin))) {}

  // Sorts the grains by cell (permuting every per-grain array) and lists the pairs. The order
  // depends only on the positions, so rebuilding from the same state gives the same list.
  void build(Grains& grains, const Box& box);
  // Lists pairs from the reference positions stored at the last build, without reordering:
  // used after a checkpoint restore, so that the resumed run sees exactly the same list.
  // `settled`: the settled grains' count at that build (settled()).
  void rebuild_from_reference(const Grains& grains, const Box& box, std::size_t settled = 0);

  // At the next build that chooses the settled bed (one at which a settled grain has moved beyond
  // its allowance, or none is settled), the grains below `height` with three partners or more
  // among themselves are settled; -infinity (the default) settles none, and every build is whole.
  void settle_below(double height) { settle_below_ = height; }
  std::size_t settled() const { return settled_; }
  // The builds that chose the settled bed afresh (every build while none is settled).
  std::uint64_t whole_builds() const { return whole_builds_; }

  // build() in phases, for a team of threads (Simulation::grain_steps): on one thread
  // sort_grains (which keeps the settled bed or chooses it), index_cells and prepare_parts(threads);
  // search_pairs by every thread on its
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

  // The grains far in flight (see the header's note on them), in memory order, each with its
  // allowance b_k^2 against the others of them, for their displacements less a common shift c:
  // the list also needs a rebuild once |d_k - c|^2 > b_k^2 for one of them, c any vector the same
  // for all of them at that moment (the caller's drift pass takes the midpoint of their
  // displacements at the step before, relative_centre: a function of the positions alone).
  std::vector<std::uint32_t> far_grains;
  std::vector<double> far_allowance2;
  // The midpoint of the far grains' displacements d = (x, y, z) - reference, component by
  // component, over the box [low, high] of them; 0 without far grains.
  struct Shift {
    double low[3] = {inf, inf, inf}, high[3] = {-inf, -inf, -inf};
    void add(double dx, double dy, double dz) {
      low[0] = std::min(low[0], dx), low[1] = std::min(low[1], dy), low[2] = std::min(low[2], dz);
      high[0] = std::max(high[0], dx), high[1] = std::max(high[1], dy), high[2] = std::max(high[2], dz);
    }
    static Shift combine(const Shift& a, const Shift& b) {
      Shift s;
      for (int c = 0; c < 3; ++c) s.low[c] = std::min(a.low[c], b.low[c]), s.high[c] = std::max(a.high[c], b.high[c]);
      return s;
    }
    std::array<double, 3> centre() const {
      if (!(low[0] <= high[0])) return {0.0, 0.0, 0.0};  // no far grains
      return {0.5 * (low[0] + high[0]), 0.5 * (low[1] + high[1]), 0.5 * (low[2] + high[2])};
    }
    static constexpr double inf = std::numeric_limits<double>::infinity();
  };
  // The far grains' displacements at positions x, y, z (every grain's arrays).
  Shift far_shift(const double* x, const double* y, const double* z) const;
  // max_k |d_k - centre|^2 - b_k^2 over the far grains at positions x, y, z (-infinity without).
  double largest_far_excess2(const double* x, const double* y, const double* z, const std::array<double, 3>& centre) const;

  double skin() const { return skin_; }
  // The settled grains' pairs among themselves are listed within this smaller skin, and each
  // settled grain is allowed half of it; a grain's pairs with the settled bed within the mean of
  // the two skins (see the header's note on the settled bed).
  double settled_skin() const { return settled_skin_; }
  double settled_reach() const { return 0.5 * (skin_ + settled_skin_); }
  // The settled bed's skin: a resting bed's (the scenes' default, SimulationSetup::neighbour_skin),
  // or a quarter of the scene's when that is more, or the scene's when that is less. A wide skin
  // is a scene's of fast grains, whose impacts move the settled grains more: with the 2D scene's
  // 0.6 D, 0.1 D had chosen the bed afresh at a sixth of the builds and cost 3%, 0.15 D none
  // (bench/JOURNAL.md).
  static constexpr double resting_skin = 0.1;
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
                            const std::uint32_t* listed, std::size_t listed_count, double r_max,
                            double gap_searched, double classic_top) const;
  bool settled_grain_moved(const Grains& grains) const;
  void choose_settled_bed(Grains& grains, const Box& box);
  void sort_by_cells(Grains& grains, const Box& box, const std::vector<std::uint8_t>& settling);
  void sort_active_grains(Grains& grains, const Box& box);
  void list_settled_pairs(const Grains& grains, const Box& box);
  void add_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>& extra);
  // The farthest a grain's gap is searched for among the cells (searched_allowance), D_mean.
  static constexpr double gap_reach = 8.0;
  // A searched grain is far in flight when it is this much above the highest classic grain at
  // the build, D_mean (set_allowances).
  static constexpr double far_height = gap_reach;
 public:
  // Two grains whose gaps are both searched are listed together when their gap is below this,
  // D_mean (searched_allowance): grains in flight side by side, a splash's ejecta, mostly
  // keep their gap, and sharing it had rebuilt the list every 3.4 steps (bench/JOURNAL.md).
  static constexpr double flight_reach = 3.0;
  // The most partners a grain may have for its gap to be searched (set_allowances). With two,
  // grains at the bed's surface at 10-35 sqrt(g D) with three partners or more, allowed skin/2,
  // set off half the rebuilds at theta = 0.44; with three, a build came every 11.5 steps instead
  // of 10.3 (with four or six, their pairs listed together for flight_reach and the wider
  // window cost more than the builds saved: bench/JOURNAL.md).
  static constexpr std::uint8_t searched_partners = 3;

 private:
  // A settled grain has more partners among the settled than this (choose_settled_bed).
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
  // The cells of grains y[from, to) (the height they occupy), each at least one reach wide.
  Grid make_grid(const double* y, std::size_t from, std::size_t to, const std::vector<double>& radius,
                 const Box& box) const;
  // Grains [first, end), sorted by the cells of `grid`: cell c holds grains [cell_start[c],
  // cell_start[c + 1]) (indices into the whole arrays).
  struct CellRange {
    Grid grid;
    std::uint32_t first = 0, end = 0;
    std::vector<std::uint32_t> cell_start;
  };
  struct Search;  // the cell search (neighbour_list.cpp)

  double skin_, settled_skin_;
  std::uint64_t builds_ = 0, whole_builds_ = 0;
  double settle_below_ = -std::numeric_limits<double>::infinity();
  std::size_t settled_ = 0;
  std::size_t tables_kept_ = 0;  // the work blocks whose kernel tables this build keeps
  std::vector<std::uint32_t> order_;
  std::vector<int> cell_of_grain_;
  std::vector<Grid::Cell> cells_;  // each grain's cell, in its range's grid, at the last listing
  CellRange settled_cells_, active_cells_;
  // The settled grains' pairs among themselves, in CSR form (kept while the bed is), and the
  // height of the highest settled grain.
  std::vector<std::uint32_t> settled_start_, settled_partners_;
  double settled_top_ = 0.0;
  std::vector<std::vector<std::uint32_t>> found_;  // search_pairs' partners, one part per thread,
  std::vector<std::size_t> found_count_;           // in the first found_count_[part] entries
};

}  // namespace saltation
