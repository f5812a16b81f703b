// The pair search (neighbour_list.hpp) finds exactly the pairs that brute force over the nearest
// periodic image finds: every pair whose surfaces are closer than the skin, each listed once.
// Exact set equality, no tolerance: the search is a filter on the same inequality.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>

#include "neighbour_list.hpp"
#include "simulation.hpp"
#include "threads.hpp"
#include "support/gas.hpp"
#include "support/pairs.hpp"
#include "support/threads.hpp"

namespace saltation {
namespace {

// Appends the grains of `gas` with their velocities, the vertical one lowered by `down`.
void add_gas(Grains& g, const Grains& gas, double down = 0.0) {
  for (std::size_t i = 0; i < gas.size(); ++i) {
    g.add(2.0 * gas.radius[i], gas.x[i], gas.y[i], gas.z[i]);
    const std::size_t k = g.size() - 1;
    g.vx[k] = gas.vx[i], g.vy[k] = gas.vy[i] - down, g.vz[k] = gas.vz[i];
  }
}

// Grains at random, overlapping freely, many of them within a diameter of the periodic edges
// (some a little outside, as between two builds, some below the wall, as a grain pressed into
// it): the places where a cell search can go wrong.
Grains crowded_near_edges(const Box& box, std::size_t n, double y_max, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  auto near_edge = [&](double period) {  // within 0.6 of 0 or of the period, either side
    const double offset = 1.2 * u(rng) - 0.6;
    return u(rng) < 0.5 ? offset : period + offset;
  };
  Grains g;
  for (std::size_t i = 0; i < n; ++i) {
    double z_score;
    do z_score = n01(rng); while (std::abs(z_score) > 3.0);
    const double d = 1.0 + 0.15 * z_score;
    const int kind = static_cast<int>(4 * u(rng));  // 0: anywhere, 1: x edge, 2: z edge, 3: both
    const double x = (kind == 1 || kind == 3) ? near_edge(box.length) : box.length * u(rng);
    const double z = box.dimension == 2 ? 0.0 : (kind >= 2) ? near_edge(box.width) : box.width * u(rng);
    const double y = -0.2 + (y_max + 0.2) * u(rng);
    g.add(d, x, y, z);
  }
  return g;
}

std::size_t pairs_across_edges(const Grains& g, const Box& box, const test::PairSet& pairs) {
  const auto by_id = g.order_by_id();
  std::size_t n = 0;
  for (auto [a, b] : pairs) {
    const std::size_t i = by_id[a], j = by_id[b];
    const bool across_x = std::abs(g.x[i] - g.x[j]) > 0.5 * box.length;
    const bool across_z = box.periodic_z() && std::abs(g.z[i] - g.z[j]) > 0.5 * box.width;
    n += across_x || across_z;
  }
  return n;
}

void expect_same_as_brute_force(const NeighbourList& list, const Grains& g, const Box& box, const std::string& what) {
  const test::Listed listed = test::listed_pairs(list, g);
  const test::PairSet expected = test::brute_force_pairs(g, box, list.skin());
  EXPECT_EQ(listed.self_pairs, 0u) << what;
  EXPECT_EQ(listed.entries, listed.pairs.size()) << what << ": some pair is listed more than once";
  EXPECT_EQ(list.pair_count(), listed.entries) << what;
  std::size_t missing = 0, extra = 0;
  for (const auto& p : expected) missing += !listed.pairs.count(p);
  for (const auto& p : listed.pairs) extra += !expected.count(p);
  EXPECT_EQ(missing, 0u) << what << ": pairs within the skin that the search did not list (of " << expected.size() << ")";
  EXPECT_EQ(extra, 0u) << what << ": listed pairs farther apart than the skin";
}

struct SearchCase {
  int dimension;
  double length, width, height_filled;
  std::size_t grains;
  double skin;
};

void PrintTo(const SearchCase& c, std::ostream* os) {
  *os << c.dimension << "D " << c.length << " x " << c.width << ", " << c.grains << " grains up to y = " << c.height_filled
      << ", skin " << c.skin;
}

class PairSearch : public ::testing::TestWithParam<SearchCase> {};

TEST_P(PairSearch, EqualsBruteForceOverPeriodicImages) {
  const SearchCase c = GetParam();
  Box box;
  box.dimension = c.dimension;
  box.length = c.length, box.width = c.width, box.height = 100.0;
  std::size_t across = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Grains g = crowded_near_edges(box, c.grains, c.height_filled, seed);
    NeighbourList list(c.skin);
    list.build(g, box);
    const std::string what = std::to_string(c.dimension) + "D seed " + std::to_string(seed);
    expect_same_as_brute_force(list, g, box, what);
    across += pairs_across_edges(g, box, test::brute_force_pairs(g, box, c.skin));
    // The grains were wrapped into the box and sorted, never lost or changed.
    ASSERT_EQ(g.size(), c.grains);
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_GE(g.x[i], 0.0);
      EXPECT_LT(g.x[i], box.length);
      if (box.periodic_z()) {
        EXPECT_GE(g.z[i], 0.0);
        EXPECT_LT(g.z[i], box.width);
      }
    }
    // Rebuilding from the stored reference positions (as after a checkpoint) lists the same pairs.
    NeighbourList again = list;
    again.rebuild_from_reference(g, box);
    EXPECT_EQ(test::listed_pairs(again, g).pairs, test::listed_pairs(list, g).pairs) << what;
  }
  // The configurations must exercise the periodic images, or the test proves little.
  EXPECT_GT(across, 20u) << "pairs across a periodic edge, over 20 configurations";
}

INSTANTIATE_TEST_SUITE_P(Configurations, PairSearch,
                         ::testing::Values(SearchCase{3, 6.0, 6.0, 6.0, 150, 0.1},    // 3 x 3 cells across: the minimum
                                           SearchCase{3, 6.0, 7.5, 4.0, 200, 0.4},    // wide skin, dense
                                           SearchCase{3, 10.0, 6.0, 30.0, 300, 0.1},  // tall and sparse
                                           SearchCase{2, 6.0, 1.3, 6.0, 60, 0.1},
                                           SearchCase{2, 20.0, 1.3, 5.0, 150, 0.3}),
                         [](const ::testing::TestParamInfo<SearchCase>& i) {
                           return "case" + std::to_string(i.index) + "_" + std::to_string(i.param.dimension) + "D";
                         });

// The kernel's tables (neighbour_list.hpp) hold the CSR list's pairs, each once, ordered by the
// work block of the first grain (threads.hpp): inner pairs have both grains in that block, outer
// pairs have the second grain elsewhere; every grain's own pairs are the ranges it names, and each
// outer pair is listed once at its second grain, by ascending index. Each part is sliced into
// groups of simd::width lanes: a lane keeps one first grain through its group, groups come
// longest first, and padding entries (a grain with itself, far along x) fill only the lanes of
// shorter runs. Exact, no tolerance: these are bookkeeping identities. 1,500 grains make six
// blocks, with many pairs across block faces and across the periodic edges.
TEST(PairSearch, KernelTablesHoldEveryPairOnceByWorkBlock) {
  Box box;
  box.dimension = 3;
  box.length = 30.0, box.width = 6.0, box.height = 100.0;
  Grains g = crowded_near_edges(box, 1500, 8.0, 5);
  NeighbourList list(0.1);
  list.build(g, box);
  const std::size_t blocks = work_blocks(g.size());
  constexpr std::size_t W = simd::width;
  ASSERT_EQ(blocks, 6u);
  ASSERT_EQ(list.block_pairs.size(), 2 * blocks + 1);
  ASSERT_EQ(list.block_pairs.back(), list.first.size());
  const auto block_of = [](std::uint32_t i) { return i / work_block; };
  test::PairSet from_tables;
  std::size_t outer = 0, padding = 0;
  std::vector<std::uint32_t> outer_at(g.size(), 0);
  for (std::size_t b = 0; b < blocks; ++b)
    for (int part = 0; part < 2; ++part) {
      std::uint32_t previous_packs = ~0u;
      for (std::size_t k = list.block_pairs[2 * b + part]; k < list.block_pairs[2 * b + part + 1];) {
        ASSERT_EQ(k % W, 0u) << "a group starts off a pack boundary";
        const std::uint32_t packs = list.group_packs[k / W];
        ASSERT_GT(packs, 0u);
        EXPECT_LE(packs, previous_packs) << "groups are not longest first";
        previous_packs = packs;
        for (std::size_t lane = 0; lane < W; ++lane) {
          bool padded = false;
          for (std::size_t p = 0; p < packs; ++p) {
            const std::size_t e = k + p * W + lane;
            const std::uint32_t i = list.first[e], j = list.second[e];
            EXPECT_EQ(i, list.first[k + lane]) << "entry " << e << " leaves its lane's grain";
            EXPECT_EQ(block_of(i), b) << "entry " << e;
            if (i == j) {
              EXPECT_EQ(list.image_x[e], simd::padding_image) << "entry " << e;
              padded = true, ++padding;
              continue;
            }
            EXPECT_FALSE(padded) << "entry " << e << ": a pair after padding in its lane";
            EXPECT_EQ(block_of(j) == b, part == 0) << "entry " << e << " (" << i << ", " << j << ")";
            from_tables.insert(test::ordered(g.id[i], g.id[j]));
            if (part == 1) ++outer, ++outer_at[j];
          }
          if (lane == 0) {
            EXPECT_FALSE(padded) << "the first lane holds the group's longest run";
          }
        }
        k += packs * W;
      }
    }
  EXPECT_EQ(list.first.size(), list.pair_count() + padding);
  EXPECT_LT(padding, list.pair_count() / 5) << "the slicing pads more than a fifth";
  EXPECT_EQ(from_tables.size(), list.pair_count()) << "some pair is in the kernel tables twice";
  EXPECT_EQ(from_tables, test::listed_pairs(list, g).pairs);
  EXPECT_GT(outer, 500u) << "too few pairs across block faces for the test to mean much";
  EXPECT_LT(outer, list.pair_count() / 2);
  ASSERT_EQ(list.incoming.size(), outer);
  for (std::size_t j = 0; j < g.size(); ++j) {
    EXPECT_EQ(list.incoming_start[j + 1] - list.incoming_start[j], outer_at[j]) << "grain " << j;
    for (std::uint32_t q = list.incoming_start[j]; q < list.incoming_start[j + 1]; ++q) {
      EXPECT_EQ(list.second[list.incoming[q]], j);
      if (q > list.incoming_start[j]) {
        EXPECT_LT(list.incoming[q - 1], list.incoming[q]);
      }
    }
  }
}

// Runs `steps` steps and counts, at each, the pairs in contact (brute force) that the list does
// not hold; adds the contacts seen to `contacts_checked`.
std::size_t unlisted_contacts(Simulation& sim, int steps, std::size_t& contacts_checked) {
  std::size_t missed = 0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const test::PairSet touching = test::brute_force_pairs(sim.grains(), sim.box(), 0.0);
    const test::PairSet listed = test::listed_pairs(sim.neighbours(), sim.grains()).pairs;
    for (const auto& p : touching) missed += !listed.count(p);
    contacts_checked += touching.size();
  }
  return missed;
}

// Between builds the list must still hold every pair in contact: it is rebuilt once a grain has
// moved skin/2, before two grains can close the skin between them. Checked at every step of a
// dense 3D gas in which every grain moves at the same speed, so that two grains approaching
// head-on close the gap between them as fast as the rebuild rule allows (a laxer rule, rebuilding
// only after a displacement of one skin, misses contacts here).
TEST(PairSearch, ListHoldsEveryContactBetweenBuilds) {
  SimulationSetup setup;
  setup.box.dimension = 3;
  setup.box.length = setup.box.width = 7.0;
  setup.box.height = 40.0;
  setup.gravity = 0.0;
  setup.contact.restitution_bed = setup.contact.restitution_midair = setup.contact.restitution_wall = 1.0;
  test::GasSpec spec;
  spec.grains = 150, spec.y_low = 17.0, spec.y_high = 23.0, spec.speed = 2.0, spec.equal_speeds = true;
  std::size_t contacts_checked = 0, missed = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    spec.seed = seed;
    Simulation sim(setup, test::random_gas(setup.box, spec));
    missed += unlisted_contacts(sim, 1000, contacts_checked);
    EXPECT_GT(sim.neighbours().builds(), 20u);
  }
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(contacts_checked, 1000u);
}

// Every pair in contact is listed at each of `steps` steps (unlisted_contacts), and more than
// `at_least` contact pair-steps were seen, or the test would not have watched the list at work.
void expect_every_contact_listed(Simulation& sim, int steps, std::size_t at_least) {
  std::size_t contacts_checked = 0;
  const std::size_t missed = unlisted_contacts(sim, steps, contacts_checked);
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(contacts_checked, at_least);
}

// A 3D box without gravity for the allowance tests, every restitution class 0.9 (lively gas).
SimulationSetup weightless_box(double length, double width, double height, double skin) {
  SimulationSetup setup;
  setup.box.dimension = 3;
  setup.box.length = length, setup.box.width = width, setup.box.height = height;
  setup.gravity = 0.0;
  setup.neighbour_skin = skin;
  setup.contact.restitution_bed = setup.contact.restitution_midair = setup.contact.restitution_wall = 0.9;
  return setup;
}

// A grain far from all others may move half its distance to the nearest before the list is
// rebuilt (its allowance, neighbour_list.hpp), not just half the skin. Checked at every step of a
// gas at rest with fast grains diving into it from 15-25 D above: every pair in contact must be
// listed, and the divers' allowances must have been larger than the classic skin/2 (or the test
// would not exercise the rule). Exact: a missed contact is a count, no tolerance.
TEST(PairSearch, LonelyGrainsMoveTheirAllowanceAndTheListStillHoldsEveryContact) {
  const SimulationSetup setup = weightless_box(8.0, 8.0, 60.0, 0.2);
  test::GasSpec spec;
  // The gas at rest, so that the divers alone set off the rebuilds.
  spec.grains = 120, spec.y_low = 1.0, spec.y_high = 6.0, spec.speed = 0.0, spec.seed = 11;
  Grains g = test::random_gas(setup.box, spec);
  const std::size_t divers = 6;
  for (std::size_t k = 0; k < divers; ++k) {
    g.add(1.0, 1.0 + 1.2 * static_cast<double>(k), 15.0 + 2.0 * static_cast<double>(k), 0.5 + 1.1 * static_cast<double>(k));
    const std::size_t i = g.size() - 1;
    g.vx[i] = 0.3, g.vy[i] = -8.0, g.vz[i] = -0.2;
  }
  Simulation sim(setup, std::move(g));
  const double classic = 0.25 * setup.neighbour_skin * setup.neighbour_skin;
  std::size_t wide = 0;  // divers (ids from 120 on) allowed more than the skin
  for (std::size_t i = 0; i < sim.grains().size(); ++i)
    wide += sim.grains().id[i] >= 120 && sim.neighbours().allowance2[i] > 4.0 * classic;
  EXPECT_EQ(wide, divers) << "the divers, 1.6 D or more from any other grain, should be allowed more than the skin";
  std::size_t contacts_checked = 0, missed = 0;
  missed += unlisted_contacts(sim, 2500, contacts_checked);
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(contacts_checked, 1000u);
  // The divers reached the gas (their centres below 8 D at the end), so their allowances shrank
  // as they came: the test saw them close in, not only fly.
  std::size_t arrived = 0;
  for (std::size_t i = 0; i < sim.grains().size(); ++i) arrived += sim.grains().id[i] >= 120 && sim.grains().y[i] < 8.0;
  EXPECT_GE(arrived, divers / 2);
}

// The same in a scene too large for the brute-force gaps (lonely grains x grains above 2e5): a
// dense gas below, a dilute one above, fast grains in both, some pairs of them listed side by
// side. The allowances then come from the cells around each grain with at most three partners
// (NeighbourList::searched_partners, searched_allowance), up to min(G_s / 2, G_o - skin/2): every pair in contact
// must still be listed at every step, and many grains must have been allowed more than skin/2.
TEST(PairSearch, AllowancesFromTheCellsStillHoldEveryContact) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  test::GasSpec dense;
  dense.grains = 500, dense.y_low = 1.0, dense.y_high = 6.0, dense.speed = 0.5, dense.seed = 3;
  Grains g = test::random_gas(setup.box, dense);
  test::GasSpec dilute;
  dilute.grains = 400, dilute.y_low = 8.0, dilute.y_high = 40.0, dilute.speed = 4.0, dilute.seed = 4;
  dilute.equal_speeds = true;  // head-on pairs close their gap as fast as the rule allows
  // Falling onto the dense gas, so that the fast grains also reach it.
  add_gas(g, test::random_gas(setup.box, dilute), 2.0);
  Simulation sim(setup, std::move(g));
  const double classic = 0.25 * setup.neighbour_skin * setup.neighbour_skin;
  std::size_t wide = 0;
  for (double a2 : sim.neighbours().allowance2) wide += a2 > 4.0 * classic;
  EXPECT_GT(wide, 200u) << "grains allowed more than the skin (of " << sim.grains().size() << ")";
  expect_every_contact_listed(sim, 600, 10000);
  // Fewer since grains in flight side by side are listed together (the next test), but many.
  EXPECT_GT(sim.neighbours().builds(), 10u);
}

// The pairs that the list must hold, by brute force at its reference positions (which may be of
// several builds, NeighbourList::settle_below): two settled grains within the settled skin, a
// settled grain and another within the settled reach, two others within the skin; the searched
// grains have at most searched_partners so listed; the list holds those pairs and those of searched
// grains within the flight reach. `flying`, if given, gets the count of pairs listed for the
// flight reach alone.
test::PairSet pairs_by_the_rule(const Simulation& sim, std::size_t* flying = nullptr) {
  const NeighbourList& list = sim.neighbours();
  Grains at_reference = sim.grains();
  at_reference.x = list.x_ref, at_reference.y = list.y_ref, at_reference.z = list.z_ref;
  const Box& box = sim.box();
  test::PairSet skin_pairs;
  const std::size_t settled = list.settled();  // the grains [0, settled) in memory order
  for (std::size_t i = 0; i < at_reference.size(); ++i)
    for (std::size_t j = i + 1; j < at_reference.size(); ++j) {
      const double skin = j < settled ? list.settled_skin() : i < settled ? list.settled_reach() : list.skin();
      if (test::separation(at_reference, box, i, j) - at_reference.radius[i] - at_reference.radius[j] < skin)
        skin_pairs.insert(test::ordered(at_reference.id[i], at_reference.id[j]));
    }
  std::map<std::uint32_t, int> count;
  for (const auto& [a, b] : skin_pairs) ++count[a], ++count[b];
  test::PairSet expected = skin_pairs;
  std::size_t reach_alone = 0;
  const Grains& g = at_reference;
  // The reach applies on the cells' path alone: grains with no partner x grains above 2e5
  // (NeighbourList::set_allowances); below it each lonely grain's gap is found by brute force.
  std::size_t lonely = 0;
  for (std::size_t i = 0; i < g.size(); ++i) lonely += !count.count(g.id[i]);
  if (static_cast<double>(lonely) * static_cast<double>(g.size()) <= 2e5) {
    if (flying) *flying = 0;
    return expected;
  }
  // A settled grain is never searched, whatever its count (three or more among the settled).
  for (std::size_t i = settled; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      if (count[g.id[i]] <= NeighbourList::searched_partners && count[g.id[j]] <= NeighbourList::searched_partners &&
          test::separation(g, box, i, j) - g.radius[i] - g.radius[j] < NeighbourList::flight_reach)
        reach_alone += expected.insert(test::ordered(g.id[i], g.id[j])).second;
  if (flying) *flying = reach_alone;
  return expected;
}

// Two grains whose gaps are both searched (at most three partners within the skin) are listed
// together when their gap is below NeighbourList::flight_reach, and then share no gap. Checked
// in a scene on the cells' path (a dense gas below, a dilute one and pairs of fast grains above, each pair
// flying together and closing its gap slowly, some across the periodic edges): the list holds
// exactly those pairs besides the skin's (brute force), and every pair in contact is listed at
// every step. The exact equality is what fails when the listing is weakened (pairs listed out to
// half the reach that the allowances skip): the list is rebuilt every ~30 steps here, before an
// unlisted pair can close a gap of 1.5 D.
TEST(PairSearch, GrainsInFlightSideBySideAreListedTogether) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  test::GasSpec dense;
  dense.grains = 500, dense.y_low = 1.0, dense.y_high = 6.0, dense.speed = 0.05, dense.seed = 7;
  Grains g = test::random_gas(setup.box, dense);
  // A dilute gas above, so that the lonely grains put the scene on the cells' path.
  test::GasSpec dilute;
  dilute.grains = 300, dilute.y_low = 8.0, dilute.y_high = 70.0, dilute.speed = 3.0, dilute.seed = 9;
  add_gas(g, test::random_gas(setup.box, dilute));
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double reach = NeighbourList::flight_reach;
  for (int k = 0; k < 60; ++k) {
    // A pair 10-60 D up, its gap between the skin and the reach, both at one fast velocity,
    // closing along their separation at 10-20 sqrt(g D), faster than the rebuilds come.
    const double x = setup.box.length * u(rng), y = 10.0 + 50.0 * u(rng), z = setup.box.width * u(rng);
    const double gap = setup.neighbour_skin + (reach - setup.neighbour_skin) * u(rng);
    const double phi = 6.283185307179586 * u(rng), c = std::cos(phi), s = std::sin(phi);
    const double d = 1.0 + gap;  // unit diameters
    const double vx = 8.0 * (u(rng) - 0.5), vy = -3.0 * u(rng), vz = 8.0 * (u(rng) - 0.5), closing = 10.0 + 10.0 * u(rng);
    g.add(1.0, x, y, z);
    g.vx[g.size() - 1] = vx + 0.5 * closing * c, g.vy[g.size() - 1] = vy, g.vz[g.size() - 1] = vz + 0.5 * closing * s;
    g.add(1.0, x + d * c, y, z + d * s);  // across an edge for some: the build wraps it
    g.vx[g.size() - 1] = vx - 0.5 * closing * c, g.vy[g.size() - 1] = vy, g.vz[g.size() - 1] = vz - 0.5 * closing * s;
  }
  Simulation sim(setup, std::move(g));
  std::size_t flying = 0;
  const test::Listed listed = test::listed_pairs(sim.neighbours(), sim.grains());
  EXPECT_EQ(listed.pairs, pairs_by_the_rule(sim, &flying));
  EXPECT_EQ(listed.entries, listed.pairs.size()) << "some pair is listed twice";
  EXPECT_GE(flying, 50u) << "pairs listed for the reach alone: too few for the test to mean much";

  expect_every_contact_listed(sim, 700, 5000);
  EXPECT_GT(sim.neighbours().builds(), 10u);
}

// Grains far in flight (more than NeighbourList::far_height above the highest classic grain)
// are allowed half their gaps to each other for their displacements less a common shift, the
// midpoint of theirs (NeighbourList::far_grains). A lattice of 35 grains 30-57 D up, 3.8 D apart
// along x (their nearest), above a dense gas at rest and below a dilute one that moves with them
// (the cells' path):
//  - moving as one at (6, 0, 2) sqrt(g D) they keep the list while they drift 3.5 D, twice half
//    their gap (the absolute rule rebuilt it at 1.9 D), and no more than their absolute allowance
//    (half the window's 9 D to the gas's searched grains);
//  - with pairs of them closing head-on at 10 sqrt(g D) besides, every pair in contact is listed
//    at every step: a rule that allowed each far grain its whole gap (not half of it) lets the
//    pairs meet unlisted, 1.9 D each from the common shift.
// Exact: counts of builds and of missed contacts, no tolerance.
Grains gas_under_far_lattice(const Box& box, double closing) {
  test::GasSpec below;
  below.grains = 500, below.y_low = 1.0, below.y_high = 6.0, below.speed = 0.0, below.seed = 21;
  Grains g = test::random_gas(box, below);
  // Lonely grains above the lattice, moving with the common shift: the cells' path.
  test::GasSpec dilute;
  dilute.grains = 300, dilute.y_low = 62.0, dilute.y_high = 110.0, dilute.speed = 0.0, dilute.seed = 22;
  const Grains above = test::random_gas(box, dilute);
  for (std::size_t i = 0; i < above.size(); ++i) {
    g.add(2.0 * above.radius[i], above.x[i], above.y[i], above.z[i]);
    g.vx[g.size() - 1] = 6.0, g.vz[g.size() - 1] = 2.0;
  }
  for (int layer = 0; layer < 7; ++layer)
    for (int column = 0; column < 5; ++column) {
      g.add(1.0, 2.4 + 4.8 * column, 30.0 + 4.5 * layer, layer % 2 ? 6.0 : 2.0);
      const std::size_t i = g.size() - 1;
      // Columns 0 and 1, 2 and 3 close on each other; column 4 goes with the common shift.
      const double towards = column == 4 ? 0.0 : column % 2 ? -0.5 * closing : 0.5 * closing;
      g.vx[i] = 6.0 + towards, g.vy[i] = 0.0, g.vz[i] = 2.0;
    }
  return g;
}

TEST(PairSearch, FarGrainsAreAllowedHalfTheirGapsAboutTheirCommonShift) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 120.0, 0.3);
  {
    Simulation sim(setup, gas_under_far_lattice(setup.box, 0.0));
    const NeighbourList& list = sim.neighbours();
    ASSERT_EQ(list.far_grains.size(), 335u) << "the lattice's and the dilute gas's grains should all be far in flight";
    const std::uint64_t builds = list.builds();
    const double drift = 3.5, speed = std::sqrt(6.0 * 6.0 + 2.0 * 2.0);
    sim.run(static_cast<std::uint64_t>(drift / speed / sim.dt()));
    EXPECT_EQ(list.builds(), builds) << "moving as one, the far grains rebuilt the list";
  }
  Simulation sim(setup, gas_under_far_lattice(setup.box, 10.0));
  std::size_t contacts_checked = 0;
  const std::size_t missed = unlisted_contacts(sim, static_cast<int>(0.5 / sim.dt()), contacts_checked);
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(contacts_checked, 28u) << "the 14 closing pairs should have met";
}

// The far grains' common shift is a function of the positions (the midpoint of their
// displacements), so their rebuilds come at the same steps on one thread and on two, and after a
// checkpoint restore: the closing pairs of the lattice above, run on 1 and 2 threads, and
// stopped and resumed from their state before the pairs meet. Exact: builds and positions equal.
TEST(PairSearch, FarGrainsRebuildTheSameOnTwoThreadsAndAfterARestore) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 120.0, 0.3);
  const Grains start = gas_under_far_lattice(setup.box, 10.0);
  const test::SplitAmongThreads split;
  const double dt = Simulation(setup, start).dt();
  // The pairs meet after 0.38 time units (3.8 D closed at 10), and part: resumed at 0.25, before
  // (a shift other than the midpoint there, 0 say, would set off a rebuild at once: the grains
  // have drifted 1.6 D, the far allowances are 1.9 D).
  const auto before = static_cast<std::uint64_t>(0.25 / dt), after = static_cast<std::uint64_t>(1.0 / dt);
  Simulation one = test::run_on_threads(1, setup, start, before + after);
  Simulation two = test::run_on_threads(2, setup, start, before + after);
  EXPECT_EQ(one.neighbours().builds(), two.neighbours().builds());
  EXPECT_EQ(one.grains().x, two.grains().x);
  EXPECT_EQ(one.grains().vz, two.grains().vz);
  omp_set_num_threads(1);
  Simulation first(setup, start);
  first.run(before);
  const Simulation::State state = first.state();
  Simulation resumed(setup, start);
  resumed.restore(state);
  const std::uint64_t builds_at_restore = first.neighbours().builds(), resumed_builds = resumed.neighbours().builds();
  resumed.run(after);
  EXPECT_GT(one.neighbours().builds(), builds_at_restore + 1) << "too few rebuilds after the restore to prove anything";
  EXPECT_EQ(one.neighbours().builds() - builds_at_restore, resumed.neighbours().builds() - resumed_builds);
  EXPECT_EQ(one.grains().x, resumed.grains().x);
  EXPECT_EQ(one.grains().vy, resumed.grains().vy);
}

// A bed on a lattice (gaps of 0.09-0.14 D, below the skin: six partners each, five at the
// floor), its top two layers jostling, and fast grains falling onto it from a dilute gas above
// (the cells' path). With h0 at the bed's top, the grains more than Simulation::settled_depth
// below it are settled (NeighbourList::settle_below), and rebuilds set off by the others keep
// them. At every step the list must equal the rule by brute force at its reference positions
// (of two builds: the settled bed's and the last one), hold every pair in contact, and
// tens of rebuilds must have kept the bed, or the test would not exercise it. Exact: counts and
// set equality, no tolerance.
Grains lattice_bed(const Box& box, int layers, double jostle, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const int nx = static_cast<int>(box.length / 1.09), nz = static_cast<int>(box.width / 1.09);
  const double ax = box.length / nx, az = box.width / nz, ay = 1.09;
  Grains g;
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < nx; ++i)
      for (int m = 0; m < nz; ++m) {
        g.add(1.0, (i + 0.5) * ax, 0.5 + k * ay, (m + 0.5) * az);
        if (k >= layers - 2) {
          const std::size_t q = g.size() - 1;
          g.vx[q] = jostle * n01(rng), g.vy[q] = jostle * n01(rng), g.vz[q] = jostle * n01(rng);
        }
      }
  return g;
}

// A lattice bed (lattice_bed) with 300 grains of a dilute gas between y_low and y_high above it,
// their vertical velocities lowered by `down`, so that they fall onto it.
Grains bed_under_falling_gas(const Box& box, int layers, std::uint64_t bed_seed, std::uint64_t gas_seed, double y_low, double y_high,
                             double down) {
  Grains g = lattice_bed(box, layers, 0.3, bed_seed);
  test::GasSpec dilute;
  dilute.grains = 300, dilute.y_low = y_low, dilute.y_high = y_high, dilute.speed = 3.0, dilute.seed = gas_seed;
  add_gas(g, test::random_gas(box, dilute), down);
  return g;
}

TEST(PairSearch, SettledBedKeptWhileItsTopMovesAndGrainsFlyAbove) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  const int layers = 6;
  Grains g = bed_under_falling_gas(setup.box, layers, 5, 6, 9.0, 30.0, 20.0);  // onto the bed, at ~20 sqrt(g D)
  const std::size_t bed = g.size() - 300;
  Simulation sim(setup, std::move(g));
  const double h0 = 0.5 + (layers - 1) * 1.09 + 0.5;
  sim.set_bed_height(h0);
  std::size_t settled_first = 0, contacts_checked = 0, missed = 0, unequal = 0, twice = 0;
  std::uint64_t builds = 0;
  for (int s = 0; s < 600; ++s) {
    sim.step();
    const NeighbourList& list = sim.neighbours();
    if (settled_first == 0) settled_first = list.settled();
    const test::Listed entries = test::listed_pairs(list, sim.grains());
    const test::PairSet& listed = entries.pairs;
    // The list and its reference positions change at builds alone: the rule checked at each.
    if (list.builds() != builds) {
      unequal += listed != pairs_by_the_rule(sim), builds = list.builds();
      twice += entries.entries != listed.size();
    }
    for (const auto& p : test::brute_force_pairs(sim.grains(), sim.box(), 0.0)) missed += !listed.count(p), ++contacts_checked;
  }
  const NeighbourList& list = sim.neighbours();
  EXPECT_EQ(unequal, 0u) << "steps at which the list was not the rule's";
  EXPECT_EQ(twice, 0u) << "builds that listed a pair twice";
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(contacts_checked, 5000u);
  // Layers 0-3 lie below h0 - 2 (their centres up to 3.77 D; h0 = 6.45 D), at the first rebuild
  // (later, impacts may have pressed more grains below it).
  EXPECT_EQ(settled_first, bed * 4 / layers) << "the bed's lowest four layers, settled";
  EXPECT_GT(list.builds(), 20u);
  // The settled grains are allowed settled_skin/2 = 0.05 D each, and the impacts push the
  // lattice's settled layers (weightless, their grains not in contact): about a third of the
  // rebuilds keep the bed here, enough to check the rule at tens of them.
  EXPECT_GT(list.builds() - list.whole_builds(), 20u) << "rebuilds that kept the settled bed, of " << list.builds();
}

// What the allowances promise, by brute force at the reference positions of a build: every
// pair not listed is at least a_i + a_j apart (their absolute displacements), or b_i + b_j for
// two far grains (their displacements less the common shift, NeighbourList::far_grains). The
// violations, and the grains allowed more than `wide` (the searched ones that exercise the rule).
struct AllowanceCheck {
  std::size_t violations = 0, pairs = 0, wide = 0;
};
AllowanceCheck check_allowances(const Simulation& sim, double wide) {
  const NeighbourList& list = sim.neighbours();
  Grains g = sim.grains();
  g.x = list.x_ref, g.y = list.y_ref, g.z = list.z_ref;
  const std::size_t n = g.size();
  std::vector<double> far_b(n, -1.0);
  for (std::size_t k = 0; k < list.far_grains.size(); ++k) far_b[list.far_grains[k]] = std::sqrt(list.far_allowance2[k]);
  std::vector<std::vector<std::uint32_t>> partners(n);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t p = list.start[i]; p < list.start[i + 1]; ++p) partners[i].push_back(list.partners[p]), partners[list.partners[p]].push_back(i);
  AllowanceCheck c;
  for (std::size_t i = 0; i < n; ++i) {
    c.wide += std::sqrt(list.allowance2[i]) > wide;
    for (std::size_t j = i + 1; j < n; ++j) {
      if (std::find(partners[i].begin(), partners[i].end(), j) != partners[i].end()) continue;
      const double gap = test::separation(g, sim.box(), i, j) - g.radius[i] - g.radius[j];
      const bool both_far = far_b[i] >= 0.0 && far_b[j] >= 0.0;
      const double room = both_far ? far_b[i] + far_b[j] : std::sqrt(list.allowance2[i]) + std::sqrt(list.allowance2[j]);
      // 1e-12 D: the rounding of an allowance made of a few gaps and halves of order 10 D.
      c.violations += room > gap + 1e-12, ++c.pairs;
    }
  }
  return c;
}

// The allowances from the cells (searched_allowance: the classic grains' gaps in SIMD lanes, a
// run of cells at once; the searched grains' gaps to each other in the window pass) must keep
// their promise at every build: a gas falling onto a dense gas (no settled bed), and fast grains
// falling onto a lattice bed whose lower layers are settled (its grains' gaps counted less their
// settled_skin/2). Exact: a count of pairs; the tolerance is the allowances' rounding.
TEST(PairSearch, AllowancesFromTheCellsKeepEveryUnlistedPairApart) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  const auto run = [&](Simulation& sim, const char* what) {
    AllowanceCheck total;
    std::uint64_t builds = 0;
    for (int s = 0; s < 600; ++s) {
      sim.step();
      if (sim.neighbours().builds() == builds) continue;
      builds = sim.neighbours().builds();
      const AllowanceCheck c = check_allowances(sim, 0.5 * setup.neighbour_skin);
      total.violations += c.violations, total.pairs += c.pairs, total.wide = std::max(total.wide, c.wide);
    }
    EXPECT_EQ(total.violations, 0u) << what << ": unlisted pairs nearer than their allowances, of " << total.pairs;
    EXPECT_GT(builds, 10u) << what;
    EXPECT_GT(total.wide, 100u) << what << ": grains allowed more than skin/2 (the searched ones)";
  };
  test::GasSpec dense;
  dense.grains = 500, dense.y_low = 1.0, dense.y_high = 6.0, dense.speed = 0.5, dense.seed = 3;
  Grains g = test::random_gas(setup.box, dense);
  test::GasSpec dilute;
  dilute.grains = 400, dilute.y_low = 8.0, dilute.y_high = 40.0, dilute.speed = 4.0, dilute.seed = 4;
  add_gas(g, test::random_gas(setup.box, dilute), 2.0);
  Simulation gas(setup, std::move(g));
  run(gas, "gas onto a dense gas");
  const int layers = 6;
  Simulation bed(setup, bed_under_falling_gas(setup.box, layers, 5, 6, 7.0, 30.0, 20.0));
  bed.set_bed_height(0.5 + (layers - 1) * 1.09 + 0.5);
  run(bed, "gas onto a settled bed");
  EXPECT_GT(bed.neighbours().settled(), 0u);
}

// The settled grains' pairs among themselves are listed within the settled skin s alone, and
// each settled grain is allowed s/2 (neighbour_list.hpp). Two settled grains of a lattice bed at
// rest, z neighbours 0.143 D apart (beyond s = 0.1: not listed together), creep towards each
// other; the list must be rebuilt, the bed chosen afresh, at the first step at which one has
// moved beyond s/2 (and not before), so that they are listed before they touch: allowed the
// scene's skin/2 = 0.15 each, they would touch unlisted. A grain flying above sets off the
// rebuilds that settle the bed and then keep it; the creep starts once the bed is settled (set
// through a state). Every pair in contact must be listed at every step, the list equal the rule
// at every build, and the two creepers must touch. Exact: counts, and the displacement at the
// whole build within one step's creep above s/2.
TEST(PairSearch, SettledGrainCreepingPastHalfTheSettledSkinIsCaught) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  const int layers = 6;
  const double h0 = 0.5 + (layers - 1) * 1.09 + 0.5;
  Grains g = lattice_bed(setup.box, layers, 0.0, 1);
  const std::size_t bed = g.size();
  g.add(1.0, 3.0, h0 + 5.0, 4.0);  // the flyer: allowed about half its 4.5 D gap to the bed
  g.vx[bed] = 50.0;  // a rebuild every ~45 steps
  // Two z neighbours in the second layer (lattice_bed: ids by layer, x, then z).
  const int nz = static_cast<int>(setup.box.width / 1.09), nx = static_cast<int>(setup.box.length / 1.09);
  const auto a = static_cast<std::uint32_t>(nx * nz + 5 * nz + 2), b = a + 1;
  Simulation sim(setup, std::move(g));
  sim.set_bed_height(h0);
  const NeighbourList& list = sim.neighbours();
  ASSERT_DOUBLE_EQ(list.settled_skin(), NeighbourList::resting_skin);
  for (int s = 0; s < 2000 && list.settled() == 0; ++s) sim.step();
  ASSERT_GT(list.settled(), 0u) << "the flyer set off no rebuild";
  const double step_creep = 0.0005;  // D a step: 100 steps to s/2, 143 to touch
  Simulation::State state = sim.state();
  {
    const auto by_id = state.grains.order_by_id();
    ASSERT_LT(by_id[a], list.settled()) << "the creepers should be settled";
    ASSERT_LT(by_id[b], list.settled());
    state.grains.vz[by_id[a]] = step_creep / sim.dt(), state.grains.vz[by_id[b]] = -step_creep / sim.dt();
  }
  sim.restore(state);
  const double start_z = state.grains.z[state.grains.order_by_id()[a]], half = 0.5 * list.settled_skin();
  std::uint64_t builds = list.builds(), whole = list.whole_builds(), kept = 0;
  std::size_t unequal = 0, missed = 0, contacts_checked = 0, touching = 0;
  bool caught = false;
  for (int s = 0; s < 300; ++s) {
    sim.step();
    const auto by_id = sim.grains().order_by_id();
    const double moved = std::abs(sim.grains().z[by_id[a]] - start_z);
    if (!caught && list.whole_builds() != whole) {
      caught = true;
      EXPECT_GT(moved, half) << "the bed chosen afresh before a settled grain had moved s/2";
      EXPECT_LE(moved, half + step_creep * (1.0 + 1e-6)) << "the bed chosen afresh a step late";
    } else if (!caught) {
      EXPECT_LE(moved, half) << "a settled grain beyond s/2 at step " << s << " with the bed kept";
      kept += list.builds() != builds;
    }
    const test::PairSet listed = test::listed_pairs(list, sim.grains()).pairs;
    if (list.builds() != builds) unequal += listed != pairs_by_the_rule(sim), builds = list.builds();
    for (const auto& p : test::brute_force_pairs(sim.grains(), sim.box(), 0.0)) {
      missed += !listed.count(p), ++contacts_checked;
      touching += p == test::ordered(a, b);
    }
  }
  EXPECT_TRUE(caught) << "the settled bed was never chosen afresh";
  EXPECT_GT(kept, 0u) << "no rebuild kept the settled bed while the creepers crept";
  EXPECT_EQ(unequal, 0u) << "builds at which the list was not the rule's";
  EXPECT_EQ(missed, 0u) << "pair-steps in contact but not listed, of " << contacts_checked;
  EXPECT_GT(touching, 0u) << "the creepers never touched: the test proves nothing";
}

// A checkpoint of a state whose settled bed is of an earlier build than the other grains'
// reference positions comes back with the same list and tables, and the resumed run with the
// same bits as the one that went on (the list is the same function of the reference positions
// and the settled count). Exact equality.
TEST(PairSearch, SettledBedComesBackTheSameFromACheckpoint) {
  const SimulationSetup setup = weightless_box(24.0, 8.0, 80.0, 0.3);
  Grains g = bed_under_falling_gas(setup.box, 6, 7, 8, 10.0, 40.0, 3.0);
  const Grains start = g;
  Simulation sim(setup, std::move(g));
  sim.set_bed_height(6.45);
  // Until a rebuild that kept the settled bed.
  std::uint64_t whole = 0;
  for (int s = 0; s < 400 && !(sim.neighbours().settled() > 0 && sim.neighbours().builds() > whole + 2); ++s) {
    sim.step();
    whole = sim.neighbours().whole_builds();
  }
  ASSERT_GT(sim.neighbours().settled(), 0u);
  ASSERT_GT(sim.neighbours().builds(), sim.neighbours().whole_builds()) << "no rebuild kept the settled bed";
  const Simulation::State state = sim.state();
  Simulation resumed(setup, start);
  resumed.set_bed_height(6.45);
  resumed.restore(state);
  const NeighbourList &a = sim.neighbours(), &b = resumed.neighbours();
  EXPECT_EQ(a.settled(), b.settled());
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.partners, b.partners);
  EXPECT_EQ(a.allowance2, b.allowance2);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_EQ(a.image_x, b.image_x);
  EXPECT_EQ(a.image_z, b.image_z);
  EXPECT_EQ(a.incoming, b.incoming);
  const std::uint64_t builds_a = a.builds(), builds_b = b.builds();
  for (int s = 0; s < 300; ++s) sim.step(), resumed.step();
  EXPECT_GT(a.builds() - builds_a, 5u) << "too few rebuilds after the restore to prove anything";
  EXPECT_EQ(a.builds() - builds_a, b.builds() - builds_b);
  EXPECT_EQ(sim.grains().x, resumed.grains().x);
  EXPECT_EQ(sim.grains().y, resumed.grains().y);
  EXPECT_EQ(sim.grains().vz, resumed.grains().vz);
}

// The cell search needs at least three cells across each periodic direction (with fewer, a
// neighbour cell would be visited twice); a shorter box is refused with a message naming the key.
TEST(PairSearch, RefusesABoxShorterThanThreeCells) {
  Box box;
  box.dimension = 3;
  box.length = 3.0, box.width = 6.0, box.height = 10.0;
  Grains g;
  g.add(1.0, 1.0, 1.0, 1.0);
  NeighbourList list(0.1);
  try {
    list.build(g, box);
    FAIL() << "a 3 D long box was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("length_D"), std::string::npos) << e.what();
  }
  box.length = 6.0, box.width = 3.0;
  try {
    list.build(g, box);
    FAIL() << "a 3 D wide box was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width_D"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace saltation
