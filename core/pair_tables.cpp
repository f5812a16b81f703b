#include "pair_tables.hpp"

#include <algorithm>
#include <cmath>

#include "simd.hpp"
#include "threads.hpp"

namespace saltation {

namespace {

// The grains [begin, end) that have pairs, by length[i] descending and by index among equals,
// to `sorted`; returns how many. A bucket sort, one length at a time, sixteen grains per
// compare: a counting sort's counters form a chain through memory whenever neighbouring grains
// have the same length, as they mostly do, and cost more than the rest of the tabulation.
std::uint32_t sort_by_length(const std::uint32_t* length, std::uint32_t begin, std::uint32_t end, std::uint32_t* sorted) {
  const std::uint32_t longest = *std::max_element(length + begin, length + end);
  std::uint32_t* out = sorted;
  for (std::uint32_t c = longest; c > 0; --c) {
    std::uint32_t i = begin;
#if defined(__AVX512F__)
    const __m512i wanted = _mm512_set1_epi32(static_cast<int>(c)), step = _mm512_set1_epi32(16);
    __m512i index = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(begin)),
                                     _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    for (; i + 16 <= end; i += 16, index = _mm512_add_epi32(index, step)) {
      const __mmask16 hit = _mm512_cmpeq_epi32_mask(_mm512_loadu_si512(length + i), wanted);
      _mm512_storeu_si512(out, _mm512_maskz_compress_epi32(hit, index));
      out += __builtin_popcount(hit);
    }
#endif
    for (; i < end; ++i)
      if (length[i] == c) *out++ = i;
  }
  return static_cast<std::uint32_t>(out - sorted);
}

}  // namespace

void PairTables::tabulate(std::size_t n, const std::uint32_t* start_of, const std::uint32_t* partner, const double* x,
                          const double* z, const Box& box, std::size_t kept_blocks) {
  const std::size_t blocks = work_blocks(n);
  if (block_pairs.size() != 2 * blocks + 1) kept_blocks = 0;
  kept_blocks = std::min(kept_blocks, blocks);
  const std::uint32_t first_grain = static_cast<std::uint32_t>(std::min(n, kept_blocks * work_block));
  constexpr std::uint32_t lanes = simd::width;
  const double inv_Lx = box.inv_length(), inv_Lz = box.inv_width_periodic();
  const auto inner = [](std::uint32_t i, std::uint32_t j) { return i / work_block == j / work_block; };

  // Each grain's pairs in the two parts of its block: inner, then outer.
  std::vector<std::uint32_t> run_length[2] = {std::vector<std::uint32_t>(n), std::vector<std::uint32_t>(n)};
  for (std::uint32_t i = first_grain; i < n; ++i) {
    std::uint32_t c = 0;
    for (std::uint32_t p = start_of[i], p_end = start_of[i + 1]; p < p_end; ++p) c += inner(i, partner[p]);
    run_length[0][i] = c, run_length[1][i] = start_of[i + 1] - start_of[i] - c;
  }

  // The layout: per block and part, the grains with pairs sorted by their number, most first
  // (sort_by_length), `lanes` to a group; entry_of[part][i], grain i's first entry.
  std::vector<std::uint32_t> entry_of[2] = {std::vector<std::uint32_t>(n), std::vector<std::uint32_t>(n)};
  std::vector<std::uint32_t> by_length(work_block + 16), lane_grains, packs_of_group;  // 16: room for a SIMD store
  lane_grains.reserve(n + 2 * blocks * lanes), packs_of_group.reserve(n / lanes + 2 * blocks);
  block_pairs.resize(2 * blocks + 1);
  std::fill(block_pairs.begin() + static_cast<std::ptrdiff_t>(2 * kept_blocks) + 1, block_pairs.end(), 0u);
  const std::uint32_t kept_entries = block_pairs[2 * kept_blocks];
  std::uint32_t entries = kept_entries;
  for (std::size_t b = kept_blocks; b < blocks; ++b) {
    const std::uint32_t begin = static_cast<std::uint32_t>(b * work_block);
    const std::uint32_t end = static_cast<std::uint32_t>(std::min(n, (b + 1) * work_block));
    for (int part = 0; part < 2; ++part) {
      const std::uint32_t* length = run_length[part].data();
      const std::uint32_t with_pairs = sort_by_length(length, begin, end, by_length.data());
      for (std::uint32_t q = 0; q < with_pairs; q += lanes) {
        const std::uint32_t grains_in_group = std::min(lanes, with_pairs - q), packs = length[by_length[q]];
        packs_of_group.push_back(packs);
        for (std::uint32_t lane = 0; lane < lanes; ++lane) {
          // A lane past the group's grains repeats the first lane's grain, all padding.
          const std::uint32_t i = by_length[q + (lane < grains_in_group ? lane : 0)];
          if (lane < grains_in_group) entry_of[part][i] = entries + lane;
          lane_grains.push_back(i);
        }
        entries += lanes * packs;
      }
      block_pairs[2 * b + 1 + part] = entries;
    }
  }

  // Padding first, a pack at a time: every entry of a group's lane is its grain paired with
  // itself, far along x (simd::padding_image), out of contact, so that its force is zero and it
  // counts no contact; then each grain's pairs overwrite the first entries of its lane.
  first.resize(entries), second.resize(entries), image_x.resize(entries), image_z.resize(entries);
  group_packs.resize(entries / lanes);
  for (std::uint32_t g = 0, e = kept_entries; g < packs_of_group.size(); ++g) {
    group_packs[e / lanes] = packs_of_group[g];
    for (std::uint32_t p = 0; p < packs_of_group[g]; ++p, e += lanes) {
      std::copy_n(lane_grains.data() + g * lanes, lanes, first.data() + e);
      std::copy_n(lane_grains.data() + g * lanes, lanes, second.data() + e);
      std::fill_n(image_x.data() + e, lanes, simd::padding_image);
      std::fill_n(image_z.data() + e, lanes, std::int8_t{0});
    }
  }
  // Each grain's pairs to the first entries of its lanes (the padding holds its index already).
  std::uint32_t* second_of = second.data();
  std::int8_t *image_x_of = image_x.data(), *image_z_of = image_z.data();
  for (std::uint32_t i = first_grain; i < n; ++i) {
    std::uint32_t inner_at = entry_of[0][i], outer_at = entry_of[1][i];  // in registers: no chain through memory
    for (std::uint32_t p = start_of[i], p_end = start_of[i + 1]; p < p_end; ++p) {
      const std::uint32_t j = partner[p];
      const bool is_outer = !inner(i, j);
      const std::uint32_t k = is_outer ? outer_at : inner_at;
      inner_at += is_outer ? 0 : lanes, outer_at += is_outer ? lanes : 0;
      second_of[k] = j;
      // Grains are wrapped into the box at builds only, so the image that is nearest now stays
      // the nearest until the next build, or the pair cannot touch through another: the
      // allowances of a pair's grains leave it half the room to its next image each
      // (NeighbourList::set_allowances).
      image_x_of[k] = static_cast<std::int8_t>(-std::nearbyint((x[i] - x[j]) * inv_Lx));
      image_z_of[k] = static_cast<std::int8_t>(-std::nearbyint((z[i] - z[j]) * inv_Lz));
    }
  }
  // The outer pairs at their second grains, by ascending entry.
  incoming_start.assign(n + 1, 0);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::uint32_t k = block_pairs[2 * b + 1]; k < block_pairs[2 * b + 2]; ++k) incoming_start[second[k] + 1] += first[k] != second[k];
  for (std::size_t i = 0; i < n; ++i) incoming_start[i + 1] += incoming_start[i];
  incoming.resize(incoming_start[n]);
  std::vector<std::uint32_t> fill(incoming_start.begin(), incoming_start.end() - 1);
  for (std::size_t b = 0; b < blocks; ++b)
    for (std::uint32_t k = block_pairs[2 * b + 1]; k < block_pairs[2 * b + 2]; ++k)
      if (first[k] != second[k]) incoming[fill[second[k]]++] = k;
  tabulate_block_partners();
}

void PairTables::tabulate_block_partners() {
  const std::size_t blocks = block_pairs.size() / 2;
  block_partner_low.resize(blocks), block_partner_high.resize(blocks);
  for (std::uint32_t b = 0; b < blocks; ++b) block_partner_low[b] = block_partner_high[b] = b;
  for (std::uint32_t b = 0; b < blocks; ++b)
    for (std::uint32_t p = block_pairs[2 * b + 1]; p < block_pairs[2 * b + 2]; ++p) {
      const std::uint32_t c = static_cast<std::uint32_t>(second[p] / work_block);  // padding: c = b
      block_partner_low[b] = std::min(block_partner_low[b], c), block_partner_high[b] = std::max(block_partner_high[b], c);
      block_partner_low[c] = std::min(block_partner_low[c], b), block_partner_high[c] = std::max(block_partner_high[c], b);
    }
  completed_by_start.assign(blocks + 1, 0);
  for (std::uint32_t b = 0; b < blocks; ++b) ++completed_by_start[block_partner_high[b] + 1];
  for (std::size_t c = 0; c < blocks; ++c) completed_by_start[c + 1] += completed_by_start[c];
  completed_by.resize(blocks);
  std::vector<std::uint32_t> fill(completed_by_start.begin(), completed_by_start.end() - 1);
  for (std::uint32_t b = 0; b < blocks; ++b) completed_by[fill[block_partner_high[b]]++] = b;
}


}  // namespace saltation
