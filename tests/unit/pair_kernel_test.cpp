// The pair-force kernel (contact/pair_forces.hpp) with its bookkeeping — cells, the Verlet list,
// work blocks, inner and outer pairs, SIMD packs and their scalar remainders, the per-grain sums —
// gives every grain the force that a plain loop over all pairs of grains and their nearest
// periodic image gives with the same contact law. Any pair lost, counted twice or given the wrong
// image or sign would show as an error of the size of one contact force (here at least 1e-3 of the
// largest); the two sums differ only in the order of their ~12 terms, so by a few ulps of the
// largest force: the tolerance of 1e-12 of it sits far between the two.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "contact/pair_forces.hpp"
#include "contact/restitution_classes.hpp"
#include "force_field.hpp"
#include "simulation.hpp"
#include "threads.hpp"
#include "support/threads.hpp"

namespace saltation {
namespace {

// The largest |v - v_plain| and |x - x_plain| over the grains and components (the same memory
// order: the list was not rebuilt).
std::pair<double, double> largest_differences(const Grains& g, const Grains& plain) {
  double worst_v = 0.0, worst_x = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    worst_v = std::max({worst_v, std::abs(g.vx[i] - plain.vx[i]), std::abs(g.vy[i] - plain.vy[i]),
                        std::abs(g.vz[i] - plain.vz[i])});
    worst_x = std::max({worst_x, std::abs(g.x[i] - plain.x[i]), std::abs(g.y[i] - plain.y[i]),
                        std::abs(g.z[i] - plain.z[i])});
  }
  return {worst_v, worst_x};
}

// Plain velocity Verlet of `plain` for `steps` steps with the forces that `forces(first)` leaves
// in fx, fy, fz (first: the forces of the start, before any step). Returns the largest velocity
// change of a half kick, the scale of the comparison's tolerance.
template <class Forces>
double plain_verlet(Grains& plain, double dt, int steps, const std::vector<double>& fx, const std::vector<double>& fy,
                    const std::vector<double>& fz, Forces forces) {
  forces(true);
  double largest_kick = 0.0;
  for (int s = 0; s < steps; ++s) {
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const double k = 0.5 * dt * plain.inv_mass[i];
      plain.vx[i] += k * fx[i], plain.vy[i] += k * fy[i], plain.vz[i] += k * fz[i];
      plain.x[i] += dt * plain.vx[i], plain.y[i] += dt * plain.vy[i], plain.z[i] += dt * plain.vz[i];
    }
    forces(false);
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const double k = 0.5 * dt * plain.inv_mass[i];
      largest_kick = std::max({largest_kick, std::abs(k * fx[i]), std::abs(k * fy[i]), std::abs(k * fz[i])});
      plain.vx[i] += k * fx[i], plain.vy[i] += k * fy[i], plain.vz[i] += k * fz[i];
    }
  }
  return largest_kick;
}

// `steps` fused steps of the core (run(), no fields) from `start` with bed height h0, on one and
// two threads, against the plain integration: the two differ only in the order of each force's
// ~12 terms, a few ulps of the largest force per step, so 1e-12 of the largest velocity change
// bounds v; positions add dt times that and a rounding of x itself, a few ulps of the box.
void expect_core_equals_plain(const SimulationSetup& setup, const Grains& start, double h0, int steps,
                              const Grains& plain, double largest_kick) {
  const test::SplitAmongThreads split;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim(setup, start);
    sim.set_bed_height(h0);
    ASSERT_EQ(sim.neighbours().builds(), 1u);
    sim.run(static_cast<std::uint64_t>(steps));
    ASSERT_EQ(sim.neighbours().builds(), 1u) << "the list was rebuilt, and the grains reordered";
    const auto [worst_v, worst_x] = largest_differences(sim.grains(), plain);
    EXPECT_LT(worst_v, 1e-12 * largest_kick) << threads << " thread(s)";
    EXPECT_LT(worst_x, 1e-12 * setup.box.length) << threads << " thread(s)";
  }
}

// A jittered lattice with spacing a little under a diameter, so that most neighbours touch,
// across the periodic edges too, with random velocities so that the dashpots matter.
Grains pressed_lattice(const Box& box, int layers, double spacing, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03), speed(-1.0, 1.0);
  const int nx = static_cast<int>(std::lround(box.length / spacing));
  const int nz = box.dimension == 3 ? static_cast<int>(std::lround(box.width / spacing)) : 1;
  Grains g;
  for (int layer = 0; layer < layers; ++layer)
    for (int ix = 0; ix < nx; ++ix)
      for (int iz = 0; iz < nz; ++iz) {
        const double z = box.dimension == 3 ? (iz + 0.5) * box.width / nz + jitter(rng) : 0.0;
        g.add(1.0 + jitter(rng), (ix + 0.5) * box.length / nx + jitter(rng), 1.0 + layer * spacing + jitter(rng), z);
        const std::size_t i = g.size() - 1;
        g.vx[i] = speed(rng), g.vy[i] = speed(rng), g.vz[i] = box.dimension == 3 ? speed(rng) : 0.0;
      }
  return g;
}

// Every grain's pair force by brute force over all pairs (i < j), nearest image in x and z.
template <bool tangential, class Rule>
void brute_force(const Grains& g, const Box& box, const Rule& rule, std::vector<double>& fx, std::vector<double>& fy,
                 std::vector<double>& fz, std::size_t& contacts) {
  const std::size_t n = g.size();
  fx.assign(n, 0.0), fy.assign(n, 0.0), fz.assign(n, 0.0);
  contacts = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length());
      const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
      double f_x, f_y, f_z, overlap;
      pair_force<tangential>(rule, dx, g.y[i] - g.y[j], dz, g.vx[i] - g.vx[j], g.vy[i] - g.vy[j], g.vz[i] - g.vz[j],
                             g.y[i], g.y[j], g.radius[i] + g.radius[j], 1.0 / (g.inv_mass[i] + g.inv_mass[j]), f_x, f_y,
                             f_z, overlap);
      contacts += overlap > 0.0;
      fx[i] += f_x, fy[i] += f_y, fz[i] += f_z;
      fx[j] -= f_x, fy[j] -= f_y, fz[j] -= f_z;
    }
}

struct KernelCase {
  int dimension;
  bool tangential, two_classes;
};

class PairKernel : public ::testing::TestWithParam<KernelCase> {};

TEST_P(PairKernel, EqualsBruteForceOverAllPairs) {
  const KernelCase c = GetParam();
  SimulationSetup setup;
  setup.box.dimension = c.dimension;
  setup.box.length = 30.0, setup.box.width = 6.0, setup.box.height = 40.0;
  setup.gravity = 0.0;  // the grains' total force is then their pair force (all are above the wall)
  setup.contact.restitution_bed = 0.7;
  setup.contact.restitution_midair = c.two_classes ? 0.4 : 0.7;
  setup.contact.tangential_dashpot = c.tangential;
  const Grains start = pressed_lattice(setup.box, c.dimension == 3 ? 8 : 12, 0.97, 3);
  // Six work blocks in 3D (1,488 grains), two in 2D (372): outer pairs, and a short last block.
  ASSERT_EQ(work_blocks(start.size()), c.dimension == 3 ? 6u : 2u);
  const Simulation sim(setup, start);  // computes the forces of the initial state
  const Grains& g = sim.grains();      // sorted by cell: compare in that order
  for (std::size_t i = 0; i < g.size(); ++i) ASSERT_GT(g.y[i], g.radius[i]) << "a grain touches the wall";

  std::vector<double> fx, fy, fz;
  std::size_t contacts = 0;
  const auto run = [&](const auto& rule) {
    if (c.tangential) brute_force<true>(g, setup.box, rule, fx, fy, fz, contacts);
    else brute_force<false>(g, setup.box, rule, fx, fy, fz, contacts);
  };
  // h0 = 0 (the simulation's before a wind sets it): with two classes every pair is mid-air.
  if (setup.contact.uniform()) run(UniformContact{setup.bed_law()});
  else run(BedOrMidairContact{setup.bed_law(), setup.midair_law(), sim.bed_height()});

  EXPECT_EQ(sim.last_step().contacts, contacts);
  // A square (2D) or cubic (3D) lattice has 2 or 3 neighbours per grain; most of them touch.
  EXPECT_GT(static_cast<double>(contacts), (c.dimension == 3 ? 2.0 : 1.4) * static_cast<double>(g.size()))
      << "too few contacts to mean much";
  double largest = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) largest = std::max({largest, std::abs(fx[i]), std::abs(fy[i]), std::abs(fz[i])});
  for (std::size_t i = 0; i < g.size(); ++i)
    worst = std::max({worst, std::abs(g.fx[i] - fx[i]), std::abs(g.fy[i] - fy[i]), std::abs(g.fz[i] - fz[i])});
  EXPECT_LT(worst, 1e-12 * largest) << "largest force " << largest;
}

// The kernel closes a work block (completes its sums, kicks and drifts its grains) as soon as
// every block it shares a pair with has had its pairs, before the pairs of later blocks are
// computed. Closed one block too early, a pair reaching into it would see its grains already
// drifted, by dt v ~ 1e-3 D, and its force would be off by ~1e-3 of a contact force. Here three
// fused steps of the kernel, on one thread and on two, against plain velocity Verlet with the
// brute-force forces: the two differ only in the order of each force's ~12 terms, a few ulps of
// the largest force per step, so 1e-12 of the largest velocity change bounds the difference
// (an early close showed as 7e-2 in v and 2e-4 in x).
TEST_P(PairKernel, StepsEqualPlainVelocityVerletWithBruteForceForces) {
  const KernelCase c = GetParam();
  SimulationSetup setup;
  setup.box.dimension = c.dimension;
  setup.box.length = 30.0, setup.box.width = 6.0, setup.box.height = 40.0;
  setup.gravity = 0.0;  // no wall contact and no gravity: the pair forces alone
  setup.contact.restitution_bed = 0.7;
  setup.contact.restitution_midair = c.two_classes ? 0.4 : 0.7;
  setup.contact.tangential_dashpot = c.tangential;
  const Grains start = Simulation(setup, pressed_lattice(setup.box, c.dimension == 3 ? 8 : 12, 0.97, 5)).grains();
  constexpr int steps = 3;

  // Plain velocity Verlet in the same (sorted) order; the kernel's list does not change in three
  // steps (the grains move ~3e-3 D, far below skin/2).
  Grains plain = start;
  std::vector<double> fx, fy, fz;
  std::size_t contacts = 0;
  const SpringDashpot bed = setup.bed_law(), midair = setup.midair_law();
  const auto forces = [&] {
    if (c.tangential) {
      if (setup.contact.uniform()) brute_force<true>(plain, setup.box, UniformContact{bed}, fx, fy, fz, contacts);
      else brute_force<true>(plain, setup.box, BedOrMidairContact{bed, midair, 0.0}, fx, fy, fz, contacts);
    } else {
      if (setup.contact.uniform()) brute_force<false>(plain, setup.box, UniformContact{bed}, fx, fy, fz, contacts);
      else brute_force<false>(plain, setup.box, BedOrMidairContact{bed, midair, 0.0}, fx, fy, fz, contacts);
    }
  };
  const double largest_kick = plain_verlet(plain, setup.time_step(), steps, fx, fy, fz, [&](bool) { forces(); });
  ASSERT_GT(largest_kick, 1e-3) << "the forces must change the velocities for the test to mean anything";
  expect_core_equals_plain(setup, start, 0.0, steps, plain, largest_kick);
}

INSTANTIATE_TEST_SUITE_P(Kernels, PairKernel,
                         ::testing::Values(KernelCase{3, false, false}, KernelCase{3, true, false},
                                           KernelCase{3, true, true}, KernelCase{2, false, true},
                                           KernelCase{2, true, false}),
                         [](const ::testing::TestParamInfo<KernelCase>& i) {
                           return std::to_string(i.param.dimension) + "D" + (i.param.tangential ? "_dashpot" : "") +
                                  (i.param.two_classes ? "_two_classes" : "");
                         });

// --- The bed class ---------------------------------------------------------------------------
// With the bed height h0 in the middle of the lattice, the kernel meets all three kinds of pair:
// both centres at or below h0 (bed, e_bed), one on each side (bed, e_bed) and both above it
// (mid-air, e). h0 is set to the height of one grain, so that the rule's "at or below" is met
// with equality too. The tolerances are those of the tests above.

// A force field that adds nothing: adding it makes the simulation compute the forces of its
// state again (Simulation::add_field), now with the bed height set.
struct NoForce : ForceField {
  std::string name() const override { return "none"; }
  void add_forces(Grains&, const Box&, double) override {}
};

struct ClassCounts {
  std::size_t bed = 0, mixed = 0, midair = 0, at_h0 = 0;  // pairs in contact
};
ClassCounts contacts_by_class(const Grains& g, const Box& box, double h0) {
  ClassCounts n;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length()), dy = g.y[i] - g.y[j];
      const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
      const double touch = g.radius[i] + g.radius[j];
      if (dx * dx + dy * dy + dz * dz >= touch * touch) continue;
      const int below = (g.y[i] <= h0) + (g.y[j] <= h0);
      (below == 2 ? n.bed : below == 1 ? n.mixed : n.midair) += 1;
      n.at_h0 += std::min(g.y[i], g.y[j]) == h0;
    }
  return n;
}

// The grain whose height is nearest the middle of the lattice: h0 is its y, exactly.
double middle_height(const Grains& g) {
  double lo = g.y[0], hi = g.y[0];
  for (double y : g.y) lo = std::min(lo, y), hi = std::max(hi, y);
  double best = g.y[0];
  for (double y : g.y)
    if (std::abs(y - 0.5 * (lo + hi)) < std::abs(best - 0.5 * (lo + hi))) best = y;
  return best;
}

class PairKernelWithBed : public ::testing::TestWithParam<KernelCase> {};

SimulationSetup bed_setup(const KernelCase& c) {
  SimulationSetup setup;
  setup.box.dimension = c.dimension;
  setup.box.length = 30.0, setup.box.width = 6.0, setup.box.height = 40.0;
  setup.gravity = 0.0;
  setup.contact.restitution_bed = 0.9;
  setup.contact.restitution_midair = 0.4;
  setup.contact.tangential_dashpot = c.tangential;
  return setup;
}

template <class Rule>
double worst_difference(const Grains& g, const Box& box, const Rule& rule, bool tangential, const std::vector<double>& fx,
                        const std::vector<double>& fy, const std::vector<double>& fz) {
  std::vector<double> gx, gy, gz;
  std::size_t contacts = 0;
  if (tangential) brute_force<true>(g, box, rule, gx, gy, gz, contacts);
  else brute_force<false>(g, box, rule, gx, gy, gz, contacts);
  double worst = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    worst = std::max({worst, std::abs(gx[i] - fx[i]), std::abs(gy[i] - fy[i]), std::abs(gz[i] - fz[i])});
  return worst;
}

TEST_P(PairKernelWithBed, EqualsBruteForceWithBedMixedAndMidairPairs) {
  const KernelCase c = GetParam();
  const SimulationSetup setup = bed_setup(c);
  Simulation sim(setup, pressed_lattice(setup.box, c.dimension == 3 ? 8 : 12, 0.97, 7));
  const double h0 = middle_height(sim.grains());
  sim.set_bed_height(h0);
  sim.add_field(std::make_unique<NoForce>());
  const Grains& g = sim.grains();
  for (std::size_t i = 0; i < g.size(); ++i) ASSERT_GT(g.y[i], g.radius[i]) << "a grain touches the wall";

  const ClassCounts n = contacts_by_class(g, setup.box, h0);
  EXPECT_GT(n.bed, g.size() / 4) << "bed pairs";
  EXPECT_GT(n.midair, g.size() / 4) << "mid-air pairs";
  EXPECT_GT(n.mixed, 10u) << "pairs with one centre on each side of h0";
  EXPECT_GE(n.at_h0, 1u) << "no pair in contact has its lower centre exactly at h0";
  EXPECT_EQ(sim.last_step().contacts, n.bed + n.mixed + n.midair);

  std::vector<double> fx, fy, fz;
  std::size_t contacts = 0;
  const BedOrMidairContact rule{setup.bed_law(), setup.midair_law(), h0};
  if (c.tangential) brute_force<true>(g, setup.box, rule, fx, fy, fz, contacts);
  else brute_force<false>(g, setup.box, rule, fx, fy, fz, contacts);
  double largest = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) largest = std::max({largest, std::abs(fx[i]), std::abs(fy[i]), std::abs(fz[i])});
  for (std::size_t i = 0; i < g.size(); ++i)
    worst = std::max({worst, std::abs(g.fx[i] - fx[i]), std::abs(g.fy[i] - fy[i]), std::abs(g.fz[i] - fz[i])});
  EXPECT_LT(worst, 1e-12 * largest) << "largest force " << largest;

  // The comparison tells the classes apart: the kernel's forces are far from those of every pair
  // mid-air (h0 = 0) and from those of a rule with "below" in place of "at or below" (h0 just
  // under the grain at h0).
  EXPECT_GT(worst_difference(g, setup.box, BedOrMidairContact{rule.bed, rule.midair, 0.0}, c.tangential, g.fx, g.fy, g.fz),
            1e-3 * largest);
  const double just_below = std::nextafter(h0, -INFINITY);
  EXPECT_GT(worst_difference(g, setup.box, BedOrMidairContact{rule.bed, rule.midair, just_below}, c.tangential, g.fx, g.fy,
                             g.fz),
            1e-6 * largest);
}

// Three fused steps (run(), no fields) with h0 mid-bed against plain velocity Verlet with the
// brute-force forces of the same rule, on one and two threads, as
// StepsEqualPlainVelocityVerletWithBruteForceForces above. The simulation computed its first
// forces at construction, before h0 was set (at its default 0, every pair mid-air): the plain
// integration starts from those, and uses h0 from then on.
TEST_P(PairKernelWithBed, StepsEqualPlainVelocityVerletWithBruteForceForces) {
  const KernelCase c = GetParam();
  const SimulationSetup setup = bed_setup(c);
  const Grains start = Simulation(setup, pressed_lattice(setup.box, c.dimension == 3 ? 8 : 12, 0.97, 9)).grains();
  const double h0 = middle_height(start);
  const ClassCounts n = contacts_by_class(start, setup.box, h0);
  ASSERT_GT(n.bed, 0u);
  ASSERT_GT(n.mixed, 0u);
  ASSERT_GT(n.midair, 0u);
  constexpr int steps = 3;

  Grains plain = start;
  std::vector<double> fx, fy, fz;
  std::size_t contacts = 0;
  const SpringDashpot bed = setup.bed_law(), midair = setup.midair_law();
  const auto forces = [&](double height) {
    const BedOrMidairContact rule{bed, midair, height};
    if (c.tangential) brute_force<true>(plain, setup.box, rule, fx, fy, fz, contacts);
    else brute_force<false>(plain, setup.box, rule, fx, fy, fz, contacts);
  };
  const double largest_kick =
      plain_verlet(plain, setup.time_step(), steps, fx, fy, fz, [&](bool first) { forces(first ? 0.0 : h0); });
  ASSERT_GT(largest_kick, 1e-3);
  expect_core_equals_plain(setup, start, h0, steps, plain, largest_kick);
}

INSTANTIATE_TEST_SUITE_P(Kernels, PairKernelWithBed,
                         ::testing::Values(KernelCase{3, false, true}, KernelCase{3, true, true},
                                           KernelCase{2, false, true}, KernelCase{2, true, true}),
                         [](const ::testing::TestParamInfo<KernelCase>& i) {
                           return std::to_string(i.param.dimension) + "D" + (i.param.tangential ? "_dashpot" : "");
                         });

}  // namespace
}  // namespace saltation
