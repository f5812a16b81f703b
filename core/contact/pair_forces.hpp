// The pair-force kernel: the one place where the contact law meets the pair list.
//
// Each pair's force F_k (of its restitution class, on its first grain; its second grain feels
// -F_k) is computed once per step, in SIMD lanes and with no branch: pairs out of contact get a
// zero force. The grains are summed block by block (work blocks, threads.hpp), so that the result
// is the same for any number of threads:
//  1. a pair inside a block subtracts F_k from its second grain's running sum; a pair reaching
//     out of the block stores F_k (slot k); either adds F_k to its first grain's sum in a SIMD
//     lane, which joins that grain's running sum at the end of its group of packs. The block's
//     pairs go in a fixed order (pair_tables.hpp), inner then outer;
//  2. once every pair it is in is done, every grain subtracts the stored forces of the outer pairs
//     it is second in, by ascending pair index (subtract_incoming_pair_forces), block by block,
//     as soon as a block is complete (pair_forces_of_blocks).
// A block's grains are all one thread's, so step 1 writes only the thread's own sums, and only the
// outer pairs' forces pass between threads. Newton's third law holds exactly: the same F_k is
// added to one grain and subtracted from the other.
//
// The class rule (restitution_classes.hpp) is a template parameter, so the inner loop is compiled
// once per rule and never tests a switch.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../box.hpp"
#include "../grains.hpp"
#include "../neighbour_list.hpp"
#include "../simd.hpp"
#include "../threads.hpp"

namespace saltation {

struct ContactTally {
  double max_overlap = 0.0;  // largest xi seen, in D_mean
  std::size_t contacts = 0;  // pairs in contact this step

  static ContactTally combine(const ContactTally& a, const ContactTally& b) {
    return {std::max(a.max_overlap, b.max_overlap), a.contacts + b.contacts};
  }
};

// The kernel's working memory: each grain's running sum of its pair forces (fx fy fz 0); the force
// on the first grain of each outer pair, by pair index; and a copy of the grains packed one grain
// per 64-byte record (x y z R vx vy vz 1/m), so that the SIMD loop loads a pair's two records with
// two aligned loads instead of gathers, which are slow on current x86 cores, and finds the pair's
// constants R_i + R_j and m_ij there too.
struct PairForces {
  std::vector<simd::Slot> sums, slots;
  std::vector<simd::Record> records;
};

// Packs the records of grains [begin, end).
inline void pack_records(const Grains& g, std::vector<simd::Record>& records, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i)
    records[i] = simd::make_record(g.x[i], g.y[i], g.z[i], g.radius[i], g.vx[i], g.vy[i], g.vz[i], g.inv_mass[i]);
}

// The force on the first grain of one pair (or of a pack of pairs, T = simd::Pack), from the
// separation d = r_i - r_j, the relative velocity, the heights, R_i + R_j and the reduced mass
// m_ij = 1 / (1/m_i + 1/m_j).
// Pairs out of contact get zero force and zero overlap.
// With `tangential`, the dashpot also acts on the sliding velocity v_t = v_ij - v_n n (eq. 2.17
// literally; spring_dashpot.hpp): F_i += -m_ij c v_t, c the class's damping rate.
template <bool tangential, class T, class ClassRule>
inline void pair_force(const ClassRule& rule, T dx, T dy, T dz, T dvx, T dvy, T dvz, T y_i, T y_j, T touch,
                       T reduced_mass, T& fx, T& fy, T& fz, T& overlap_in_contact) {
  const T r2 = dx * dx + dy * dy + dz * dz;
  const auto in_contact = r2 < touch * touch;
  const T r = simd::sqrt(r2);
  const T inv_r = 1.0 / r;
  const T overlap = touch - r;
  const T vn = (dvx * dx + dvy * dy + dvz * dz) * inv_r;  // v_n = (v_i - v_j) . n, n = d / r
  const T f_over_r = simd::select(in_contact, rule.force(y_i, y_j, reduced_mass, overlap, vn) * inv_r, T{});
  fx = f_over_r * dx, fy = f_over_r * dy, fz = f_over_r * dz;
  if constexpr (tangential) {
    const T drag = simd::select(in_contact, reduced_mass * rule.damping(y_i, y_j), T{});
    const T vn_over_r = vn * inv_r;  // v_n n = (v_n / r) d
    fx -= drag * (dvx - vn_over_r * dx), fy -= drag * (dvy - vn_over_r * dy), fz -= drag * (dvz - vn_over_r * dz);
  }
  overlap_in_contact = simd::select(in_contact, overlap, T{});
}

// Entries [begin, end) of the tables, all inner (`inner`) or all outer pairs of one block, group
// by group (pair_tables.hpp): a group's first grains are the same in each of its packs, so
// their forces are summed in registers, lane by lane, and added to their sums once at the end.
// The second grains' sums take each pair as it comes (inner pairs) or its slot does (outer).
template <bool tangential, bool inner, class ClassRule>
ContactTally pair_force_run(const NeighbourList& list, const Box& box, const ClassRule& rule,
                            PairForces& out, std::size_t begin, std::size_t end) {
  const double Lx = box.length, Lz = box.width_periodic();
  const std::uint32_t *first = list.first.data(), *second = list.second.data(), *group_packs = list.group_packs.data();
  const std::int8_t *image_x = list.image_x.data(), *image_z = list.image_z.data();
  simd::Slot *sums = out.sums.data(), *slots = out.slots.data();
  const simd::Record* records = out.records.data();
  constexpr std::size_t W = simd::width;
  ContactTally tally;
#if defined(__AVX512F__) || defined(__AVX2__)
  using simd::Pack, simd::widen;
  Pack max_overlap{};
  for (std::size_t k = begin; k < end;) {
    const std::uint32_t* i = first + k;  // the group's first grains, one per lane
    Pack a[8], b[8];                      // their records and the second grains', as columns
    simd::record_columns(records, i, a);
    Pack sum_x{}, sum_y{}, sum_z{};
    // Each pack's forces reach its second grains' sums (or its slots) one pack late, after the
    // next pack's arithmetic: by then they are computed, and the writes do not wait in the core
    // for the long chain of the square root and the division (-7% on the kernel alone,
    // bench/JOURNAL.md). Nothing in the arithmetic reads the sums, so the order of the writes,
    // and every bit, is the same.
    Pack late_x{}, late_y{}, late_z{};
    std::size_t late_k = 0;
    bool late = false;
    const auto write_late_pack = [&] {
      if (!late) return;
      simd::PackForces forces;
      simd::pair_forces_by_pair(late_x, late_y, late_z, forces);
      if constexpr (inner)
        simd::subtract_pair_forces(sums, second + late_k, forces);
      else
        simd::store_slots(slots + late_k, forces);
    };
    for (const std::size_t group_end = k + W * group_packs[k / W]; k < group_end; k += W) {
      simd::record_columns(records, second + k, b);
      // r_i - r_j, v_i - v_j, R_i + R_j, 1/m_i + 1/m_j
      Pack dx = a[0] - b[0] + Lx * widen(image_x + k), dy = a[1] - b[1], dz = a[2] - b[2] + Lz * widen(image_z + k);
      const Pack dvx = a[4] - b[4], dvy = a[5] - b[5], dvz = a[6] - b[6], touch = a[3] + b[3], inverse_mass_sum = a[7] + b[7];
      Pack y_i{}, y_j{};
      if constexpr (ClassRule::needs_heights) y_i = a[1], y_j = b[1];
      Pack f_x, f_y, f_z, overlap;
      pair_force<tangential>(rule, dx, dy, dz, dvx, dvy, dvz, y_i, y_j, touch, 1.0 / inverse_mass_sum, f_x, f_y, f_z,
                             overlap);
      sum_x += f_x, sum_y += f_y, sum_z += f_z;
      write_late_pack();
      late_x = f_x, late_y = f_y, late_z = f_z, late_k = k, late = true;
      max_overlap = simd::max(max_overlap, overlap);
      tally.contacts += simd::count(overlap > 0.0);
    }
    write_late_pack();
    simd::PackForces group_sums;
    simd::pair_forces_by_pair(sum_x, sum_y, sum_z, group_sums);
    simd::add_lane_sums(sums, i, group_sums);
  }
  tally.max_overlap = simd::max_lane(max_overlap);
#else
  static_assert(W == 1, "a SIMD width without a kernel for it");
  for (std::size_t k = begin; k < end;) {
    const std::uint32_t i = first[k];  // the group's one first grain
    const double* a = records[i].v;    // x y z R vx vy vz 1/m
    double sum_x = 0.0, sum_y = 0.0, sum_z = 0.0;
    for (const std::size_t group_end = k + group_packs[k]; k < group_end; ++k) {
      const std::uint32_t j = second[k];
      const double* b = records[j].v;
      double overlap, f_x, f_y, f_z;
      pair_force<tangential>(rule, a[0] - b[0] + Lx * image_x[k], a[1] - b[1], a[2] - b[2] + Lz * image_z[k],
                             a[4] - b[4], a[5] - b[5], a[6] - b[6], a[1], b[1], a[3] + b[3], 1.0 / (a[7] + b[7]),
                             f_x, f_y, f_z, overlap);
      sum_x += f_x, sum_y += f_y, sum_z += f_z;
      if constexpr (inner)
        sums[j].v[0] -= f_x, sums[j].v[1] -= f_y, sums[j].v[2] -= f_z;
      else
        slots[k] = {{f_x, f_y, f_z, 0.0}};
      tally.max_overlap = std::max(tally.max_overlap, overlap);
      tally.contacts += overlap > 0.0;
    }
    sums[i].v[0] += sum_x, sums[i].v[1] += sum_y, sums[i].v[2] += sum_z;
  }
#endif
  return tally;
}

// Sizes the kernel's working memory to the grains and the list, before any thread computes.
inline void prepare_pair_forces(const Grains& g, const NeighbourList& list, PairForces& out) {
  out.sums.resize(g.size());
  out.slots.resize(list.first.size());
}

// The pairs of the work blocks of grains [grain_begin, grain_end), a thread's share (for_grains),
// block by block, each block's running sums started from zero. A block whose partner blocks
// (pair_tables.hpp) all lie in the share is closed, close_block(b), as soon as the last of
// them has had its pairs: its sums are complete (its grains subtract their incoming forces in
// close_block), no pair still to come reads its grains, and its grains are still in this core's
// cache. Closed in a later sweep, every grain's state, pair sum and incoming forces were read a
// second time each step (4% of the step on 18,000 grains, bench/JOURNAL.md). The other blocks
// wait for every thread's pairs (close_remaining_blocks).
template <bool tangential, class ClassRule, class CloseBlock>
ContactTally pair_forces_of_blocks(const NeighbourList& list, const Box& box, const ClassRule& rule,
                                   PairForces& out, std::size_t grain_begin, std::size_t grain_end,
                                   CloseBlock close_block) {
  const std::size_t first_block = grain_begin / work_block, end_block = work_blocks(grain_end);
  ContactTally tally;
  for (std::size_t b = first_block; b < end_block; ++b) {
    std::fill(out.sums.begin() + static_cast<std::ptrdiff_t>(b * work_block),
              out.sums.begin() + static_cast<std::ptrdiff_t>(std::min(grain_end, (b + 1) * work_block)), simd::Slot{});
    const std::uint32_t* edge = list.block_pairs.data() + 2 * b;
    tally = ContactTally::combine(tally, pair_force_run<tangential, true>(list, box, rule, out, edge[0], edge[1]));
    tally = ContactTally::combine(tally, pair_force_run<tangential, false>(list, box, rule, out, edge[1], edge[2]));
    for (std::uint32_t q = list.completed_by_start[b]; q < list.completed_by_start[b + 1]; ++q)
      if (const std::uint32_t done = list.completed_by[q]; list.block_partner_low[done] >= first_block) close_block(done);
  }
  return tally;
}

// The blocks of a thread's share that pair_forces_of_blocks left open, those with a partner block
// in another thread's share: called once every thread's pairs are done.
template <class CloseBlock>
void close_remaining_blocks(const NeighbourList& list, std::size_t grain_begin, std::size_t grain_end,
                            CloseBlock close_block) {
  const std::size_t first_block = grain_begin / work_block, end_block = work_blocks(grain_end);
  for (std::size_t b = first_block; b < end_block; ++b)
    if (list.block_partner_low[b] < first_block || list.block_partner_high[b] >= end_block) close_block(b);
}

// Completes the pair-force sums of grains [begin, end): each subtracts the slots of the outer
// pairs it is second in, by ascending pair index. Called once every pair they are in is done.
// One loop over the grains' incoming pairs, not a loop per grain: whether a grain has any, and
// how many, follows no pattern that a branch predictor can learn on a bed of more than a few
// thousand grains; per grain, this loop cost 5x more on 18,000 grains than on 4,500 (rdtsc
// around it, 2026-12-15). The order of each grain's terms is the same.
inline void subtract_incoming_pair_forces(const NeighbourList& list, PairForces& f, std::size_t begin, std::size_t end) {
  const std::uint32_t *incoming = list.incoming.data(), *second = list.second.data();
  simd::Slot* sums = f.sums.data();
  const simd::Slot* slots = f.slots.data();
  for (std::uint32_t q = list.incoming_start[begin]; q < list.incoming_start[end]; ++q) {
    const std::uint32_t k = incoming[q];
    simd::subtract_slot(sums[second[k]], slots[k]);
  }
}

}  // namespace saltation
