// The pair kernel's tables (contact/pair_forces.hpp): the pair list's pairs laid out by work block
// and sliced by SIMD lane, as sparse-matrix codes slice a matrix (SELL-C-sigma, C = simd::width,
// sigma = the block), rebuilt with the list and constant between builds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "box.hpp"

namespace saltation {

struct PairTables {
  // The pairs as tables for the pair-force kernel, entry k = (first[k], second[k]), with the
  // periodic image, constant between builds: dx = x_i - x_j + image_x[k] L_x, the same for z.
  // They are ordered by work block (threads.hpp) of the first grain: work block b holds its inner
  // pairs, both grains in the block, as entries [block_pairs[2b], block_pairs[2b + 1]), then its
  // outer pairs, the second grain in another block, up to block_pairs[2b + 2].
  // Each part is sliced into groups of simd::width grains, one per SIMD lane, the grains sorted
  // by their number of pairs in the part, most first: a group of P packs is P x width entries,
  // pack p holding each lane grain's p-th pair (entry base + p width + lane), in CSR order. A
  // lane whose grain has fewer pairs, or a lane past the last grain, is padded with the grain
  // paired with itself (first = second), simd::padding_image lengths away along x: out of
  // contact, so its force is exactly zero. group_packs[base / width] = P. Every pack's first
  // grains are then fixed for a whole group, and the kernel sums their forces in registers,
  // with no test for the end of a run: a branch whose pattern no predictor learns on a large bed
  // (bench/JOURNAL.md).
  std::vector<std::uint32_t> first, second;
  std::vector<std::int8_t> image_x, image_z;
  std::vector<std::uint32_t> block_pairs, group_packs;
  // The outer pairs in which grain i is the second grain, as pair indices in ascending order:
  // incoming[incoming_start[i] .. incoming_start[i + 1]).
  std::vector<std::uint32_t> incoming_start, incoming;
  // Work block b shares pairs with blocks block_partner_low[b] .. block_partner_high[b] at most
  // (itself included). Once those blocks' pairs are computed, b's pair forces are complete and
  // no other pair reads its grains this step, so the kernel may close b at once, while it is
  // still in cache (contact/pair_forces.hpp). The blocks that block c completes, those with
  // block_partner_high = c, in ascending order: completed_by[completed_by_start[c] .. [c + 1]).
  std::vector<std::uint32_t> block_partner_low, block_partner_high;
  std::vector<std::uint32_t> completed_by_start, completed_by;

  // The tables of n grains whose pairs are listed in CSR form, grain i's partners
  // partner[start[i] .. start[i + 1]), at reference positions x, z (for the periodic images).
  // The first `kept_blocks` work blocks keep the entries of the last tabulation: a block's entries
  // depend on its own grains' pairs alone, and the caller vouches that those have not changed
  // (the settled bed's, NeighbourList). The incoming pairs and the block partners are all made
  // afresh.
  void tabulate(std::size_t n, const std::uint32_t* start, const std::uint32_t* partner, const double* x, const double* z,
                const Box& box, std::size_t kept_blocks = 0);

 private:
  void tabulate_block_partners();  // from block_pairs and second
};

}  // namespace saltation
