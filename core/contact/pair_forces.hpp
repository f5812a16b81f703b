// The pair-force kernel: the one place where the contact law meets the pair list.
//
// Two passes, so that the result is the same for any number of threads:
//  1. every listed pair k gets the force vector of its restitution class, F_k (on its first grain;
//     its second grain feels -F_k), stored per pair. Pairs are independent, so this pass runs in
//     parallel and in SIMD lanes, with no branch: pairs out of contact get a zero force.
//  2. every grain sums the forces of its pairs in a fixed order (its own pairs, then the pairs in
//     which it is the second grain, both by ascending pair index), so its total force does not
//     depend on how the pairs were shared among threads.
// Newton's third law holds exactly: the same F_k is added to one grain and subtracted from the other.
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

// The kernel's working memory: the force on the first grain of each pair, by pair index (fx fy fz 0),
// and a copy of the grains packed one grain per 64-byte record (x y z R vx vy vz 1/m), so that the
// SIMD loop loads a pair's two records with two aligned loads instead of gathers, which are slow
// on current x86 cores, and finds the pair's constants R_i + R_j and m_ij there too.
struct PairForces {
  std::vector<simd::Slot> slots;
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

// Pairs [begin, end) of the list: SIMD packs of simd::width pairs, then the rest one by one.
template <bool tangential, class ClassRule>
ContactTally compute_pair_force_range(const Grains& g, const NeighbourList& list, const Box& box,
                                      const ClassRule& rule, PairForces& out, std::size_t begin, std::size_t end) {
  const double Lx = box.length, Lz = box.width_periodic();
  const double *x = g.x.data(), *y = g.y.data(), *z = g.z.data();
  const double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  const std::uint32_t *first = list.first.data(), *second = list.partners.data();
  const std::int8_t *image_x = list.image_x.data(), *image_z = list.image_z.data();
  const double *radius = g.radius.data(), *inv_mass = g.inv_mass.data();
  simd::Slot* slots = out.slots.data();
  ContactTally tally;
  std::size_t k = begin;
#if defined(__AVX512F__)
  using simd::Pack, simd::widen;
  constexpr std::size_t W = simd::width;
  const simd::Record* records = out.records.data();
  Pack max_overlap{};
  for (; k + W <= end; k += W) {
    const std::uint32_t *i = first + k, *j = second + k;
    Pack dx, dy, dz, dvx, dvy, dvz, touch, inverse_mass_sum;  // r_i - r_j, v_i - v_j, R_i + R_j, 1/m_i + 1/m_j
    simd::record_differences(records, i, j, dx, dy, dz, dvx, dvy, dvz, touch, inverse_mass_sum);
    dx += Lx * widen(image_x + k), dz += Lz * widen(image_z + k);
    Pack y_i{}, y_j{};
    if constexpr (ClassRule::needs_heights) y_i = simd::gather(y, i), y_j = simd::gather(y, j);
    Pack f_x, f_y, f_z, overlap;
    pair_force<tangential>(rule, dx, dy, dz, dvx, dvy, dvz, y_i, y_j, touch, 1.0 / inverse_mass_sum, f_x, f_y, f_z,
                           overlap);
    simd::store_slots(slots + k, f_x, f_y, f_z);
    max_overlap = simd::max(max_overlap, overlap);
    tally.contacts += simd::count(overlap > 0.0);
  }
  tally.max_overlap = simd::max_lane(max_overlap);
#endif
  for (; k < end; ++k) {
    const std::uint32_t i = first[k], j = second[k];
    double overlap, f_x, f_y, f_z;
    pair_force<tangential>(rule, x[i] - x[j] + Lx * image_x[k], y[i] - y[j], z[i] - z[j] + Lz * image_z[k],
                           vx[i] - vx[j], vy[i] - vy[j], vz[i] - vz[j], y[i], y[j], radius[i] + radius[j],
                           1.0 / (inv_mass[i] + inv_mass[j]), f_x, f_y, f_z, overlap);
    slots[k] = {{f_x, f_y, f_z, 0.0}};
    tally.max_overlap = std::max(tally.max_overlap, overlap);
    tally.contacts += overlap > 0.0;
  }
  return tally;
}

// Every listed pair, the pairs shared among the threads in contiguous blocks.
template <bool tangential, class ClassRule>
ContactTally compute_pair_forces(const Grains& g, const NeighbourList& list, const Box& box, const ClassRule& rule,
                                 PairForces& out) {
  const std::size_t pairs = list.pair_count();
  out.slots.resize(pairs);
  return for_blocks(
      pairs, simd::width,
      [&](std::size_t begin, std::size_t end) {
        return compute_pair_force_range<tangential>(g, list, box, rule, out, begin, end);
      },
      ContactTally::combine);
}

// Adds grain i's pair forces to (fx, fy, fz): + its own pairs, - the pairs it is second in.
inline void gather_pair_force(const NeighbourList& list, const PairForces& f, std::size_t i, double& fx, double& fy,
                              double& fz) {
  simd::add_slots(f.slots.data(), list.start[i], list.start[i + 1], list.incoming.data() + list.incoming_start[i],
                  list.incoming.data() + list.incoming_start[i + 1], fx, fy, fz);
}

}  // namespace saltation
