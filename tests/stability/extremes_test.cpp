// The extremes the core must survive or refuse (MODEL.md §2): contact stiffness across two
// decades, restitution from 0.01 to 1, a grain hitting a bed at 50 m/s, the smallest time step the
// core accepts on a dense lattice, and a time step too coarse to be accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "bed.hpp"
#include "contact/spring_dashpot.hpp"
#include "contact/time_step.hpp"
#include "support/collisions.hpp"
#include "support/gas.hpp"
#include "support/tolerances.hpp"
#include "units.hpp"

namespace saltation {
namespace {

bool all_finite(const Grains& g) {
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!std::isfinite(g.x[i] + g.y[i] + g.z[i] + g.vx[i] + g.vy[i] + g.vz[i])) return false;
  return true;
}

// Isolated contacts at tau_c = 0.005, 0.05, 0.5 and e = 0.01, 0.7, 1: the dimensionless dynamics
// of one contact does not depend on tau_c, so restitution and peak overlap meet the same
// time-step tolerances as in contact_test.cpp at every stiffness (at tau_c = 0.5 the overlap,
// 0.16 D, is larger than the neighbour skin: the pair must stay listed).
TEST(Stiffness, IsolatedContactsAcrossTwoDecadesOfTauC) {
  for (double tau_c : {0.005, 0.05, 0.5})
    for (double e : {0.01, 0.7, 1.0}) {
      const SimulationSetup setup = test::free_space(tau_c, e);
      const SpringDashpot law = SpringDashpot::from_contact_time(tau_c, e);
      const double n_c = setup.steps_per_contact;
      const double peak_tol = 2.0 * (-std::log(e)) / n_c + M_PI * M_PI / (4.0 * n_c * n_c);
      for (double phase : {0.0, 0.37, 0.81}) {
        for (const test::Collision& c : {test::head_on(setup, 1.0, 1.0, 1.0, phase), test::head_on(setup, 0.8, 1.3, 1.0, phase),
                                         test::onto_wall(setup, 1.0, 1.0, phase)}) {
          ASSERT_TRUE(c.finite) << "tau_c = " << tau_c << ", e = " << e;
          EXPECT_NEAR(c.restitution, e, test::tolerance::restitution(e, n_c)) << "tau_c = " << tau_c << ", e = " << e;
          EXPECT_NEAR(c.max_overlap / peak_overlap(law, c.approach_speed), 1.0, peak_tol) << "tau_c = " << tau_c << ", e = " << e;
        }
      }
    }
}

// A pile of equal grains poured in 2D and left to settle for 5 time units, at each stiffness:
// nothing blows up and the deepest overlap stays below what the impacts and the weight allow.
// Impacts: a grain moves at most as fast as free fall from the pour height H plus its pour speed
// (< 0.5, five standard deviations), v_max = sqrt(2 g H) + 0.5, so two grains meet at most at
// 2 v_max and a grain meets the wall's mirror image at most at 2 v_max. One contact at approach
// speed u overlaps at most peak_overlap(u) (free pair; the wall's mirror pair is one) times
// sqrt(2) (the grain it hits held fixed: for equal masses the spring then acts on the impactor
// with half its pair stiffness). Weight: a bottom contact carries at most the n_layers grains
// above it, xi <= 2 n_layers g / k. Bound: sqrt(2) peak_overlap(2 v_max) + 2 n_layers g / k.
TEST(Stiffness, SettlingPileStaysBoundedAcrossTwoDecadesOfTauC) {
  for (double tau_c : {0.005, 0.05, 0.5}) {
    BedRecipe r;
    r.setup.box.dimension = 2;
    r.setup.box.length = 20.0, r.setup.box.width = 1.3, r.setup.box.height = 30.0;
    r.setup.contact.contact_time = tau_c;
    r.grains = BedRecipe::grains_for_layers(r.setup.box, 3.0);
    r.diameter_sigma_rel = 0.0;
    Simulation sim(r.setup, pour_bed(r));
    const double top = *std::max_element(sim.grains().y.begin(), sim.grains().y.end());
    const double v_max = std::sqrt(2.0 * r.setup.gravity * top) + 0.5;
    const SpringDashpot law = r.setup.bed_law();
    const double layers = static_cast<double>(r.grains) / r.setup.box.length;
    const double bound = std::sqrt(2.0) * peak_overlap(law, 2.0 * v_max) + 2.0 * layers * r.setup.gravity / law.stiffness;
    sim.run(static_cast<std::uint64_t>(5.0 / sim.dt()));
    ASSERT_TRUE(all_finite(sim.grains())) << "tau_c = " << tau_c;
    EXPECT_LE(sim.max_overlap_seen(), bound) << "tau_c = " << tau_c << ": deepest overlap, D_mean";
    EXPECT_EQ(sim.lid_hits(), 0u);
    // It has settled some: the pile is at most as tall as it was poured.
    EXPECT_LT(*std::max_element(sim.grains().y.begin(), sim.grains().y.end()), top);
  }
}

// An FCC lattice of equal grains, compressed so that all 12 neighbours overlap (by 0.03 D),
// vibrating, run at exactly the smallest n_c the core accepts (min_steps_per_contact). The
// fastest lattice mode (longitudinal, at the zone boundary) has omega = 2 omega_pair and a
// dashpot rate 4 times the pair's; the stability margin of 4 (time_step.hpp) must cover that. A
// stable run's energy stays within VV's modified-energy error, (omega_max dt)^2 / 4 = (2 pi /
// n_c)^2 / 4 <= 25% (n_c >= 2 pi), of the start: the bound 1.3 E0. An unstable one grows
// exponentially and passes it within a few hundred steps.
// The tangential dashpot (eq. 2.17 literally) adds the same damping rate to the shear modes,
// which carry no spring: a pure damping mode is stable for c dt < 2, looser than the normal
// modes' bound, so the same n_c must hold with it on.
TEST(Restitution, DenseLatticeIsStableAtTheSmallestAcceptedTimeStep) {
  for (bool tangential : {false, true})
  for (double e : {0.01, 0.7, 1.0}) {
    const double a = std::sqrt(2.0) * (1.0 - 0.03);  // cubic cell of nearest-neighbour distance 0.97
    const int n = 4, layers = 4;
    SimulationSetup s;
    s.box.dimension = 3;
    s.box.length = s.box.width = n * a;
    s.box.height = 40.0;
    s.gravity = 0.0;
    s.contact.restitution_bed = s.contact.restitution_midair = s.contact.restitution_wall = e;
    s.contact.tangential_dashpot = tangential;
    s.steps_per_contact = min_steps_per_contact(e, tangential);
    std::mt19937_64 rng(5);
    std::normal_distribution<double> jiggle(0.0, 0.05);
    Grains g;
    const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < layers; ++j)
        for (int k = 0; k < n; ++k)
          for (const auto& b : basis)
            g.add(1.0, (i + b[0]) * a, 15.0 + (j + b[1]) * a, (k + b[2]) * a, jiggle(rng), jiggle(rng), jiggle(rng));
    Simulation sim(s, std::move(g));
    const double e0 = test::mechanical_energy(sim.grains(), s);
    double highest = e0;
    for (int step = 1; step <= 4000; ++step) {
      sim.step();
      if (step % 20 == 0) highest = std::max(highest, test::mechanical_energy(sim.grains(), s));
    }
    ASSERT_TRUE(all_finite(sim.grains())) << "e = " << e << ", tangential dashpot " << tangential;
    EXPECT_LE(highest, 1.3 * e0) << "e = " << e << " at n_c = " << s.steps_per_contact << ", tangential dashpot " << tangential;
    if (e < 1.0) {
      EXPECT_LT(test::mechanical_energy(sim.grains(), s), e0) << "e = " << e << ": no dissipation";
    }
  }
}

// single_contact_stability_limit, checked against an independent iteration of velocity Verlet
// (half kick, drift, force with the half-step velocity, half kick) on one contact that never
// opens: at 3% above the limit the amplitude stays bounded, at 3% below it grows. A stable run's
// energy norm sqrt(k x^2 + v^2) can exceed its start near the boundary (VV's modified energy,
// by 1 / sqrt(1 - (omega dt)^2 / 4) ~ 4 at 3% from the undamped limit): bounded means < 100.
// An unstable one grows exponentially, by more than 1e6 over 3000 steps.
TEST(TimeStep, SingleContactLimitIsTheStabilityBoundary) {
  for (double e : {0.01, 0.1, 0.5, 0.9, 1.0}) {
    const double limit = single_contact_stability_limit(e);
    auto growth = [&](double n_c) {
      const SpringDashpot law = SpringDashpot::from_contact_time(1.0, e);
      const double h = 1.0 / n_c;
      double x = 0.0, v = 1.0, a = 0.0, biggest = 0.0;
      for (int s = 0; s < 3000; ++s) {
        v += 0.5 * h * a;
        x += h * v;
        a = -(law.stiffness * x + law.damping * v);
        v += 0.5 * h * a;
        biggest = std::max(biggest, std::hypot(x * std::sqrt(law.stiffness), v));
      }
      return biggest;
    };
    EXPECT_LT(growth(1.03 * limit), 100.0) << "e = " << e << ": unstable above the limit " << limit;
    EXPECT_GT(growth(0.97 * limit), 1e6) << "e = " << e << ": still stable below the limit " << limit;
  }
}

// A grain hitting a bed at 50 m/s (v = 50 / sqrt(g D_mean) = 1129 in reduced units) with a contact
// stiff enough for it: tau_c = 2e-4, so that the free pair's peak overlap is 0.06 D. The bed is an
// FCC stack of equal grains (6 layers, gaps of 1e-3 D), the impactor falls straight onto a top
// grain. Nothing may blow up; the deepest overlap is at least the free pair's peak (the target is
// backed by the bed, so it yields less than a free grain; 10% below for the time step, as in
// contact_test.cpp) and at most twice it (the target held fixed: sqrt(2); the wall's mirror
// pair: 2); the bed dissipates (e = 0.7), so the total energy can only fall.
TEST(Impact, GrainAt50MetresPerSecondOnABed) {
  const double v = 50.0 / Material{}.velocity_scale();
  ASSERT_NEAR(v, 1129.0, 1.0);
  SimulationSetup s;
  s.box.dimension = 3;
  const double a = std::sqrt(2.0) * 1.001;
  const int n = 4, cells_high = 3;
  s.box.length = s.box.width = n * a;
  s.box.height = 40.0;
  s.contact.contact_time = 2e-4;
  s.contact.restitution_bed = s.contact.restitution_midair = 0.7;
  s.contact.restitution_wall = 0.5;
  Grains g;
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  double top = 0.0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < cells_high; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) {
          const double y = 0.501 + (j + b[1]) * a;
          g.add(1.0, (i + b[0] + 0.25) * a, y, (k + b[2] + 0.25) * a);
          top = std::max(top, y);
        }
  // Above the top grain at ((1 + 0.5 + 0.25) a, top, (1 + 0 + 0.25) a): a top-layer site.
  const double xi = (1.75) * a, zi = 1.25 * a;
  g.add(1.0, xi, top + 1.0 + 0.01, zi, 0.0, -v, 0.0);
  const std::uint32_t impactor = static_cast<std::uint32_t>(g.size() - 1);
  Simulation sim(s, std::move(g));
  const double e0 = test::mechanical_energy(sim.grains(), s);
  const SpringDashpot law = s.bed_law();
  const double free_peak = peak_overlap(law, v);
  ASSERT_LT(free_peak, 0.07);
  sim.run(2500);  // 50 t_c = 0.01 time units: the impactor would fly 11 D in that time
  ASSERT_TRUE(all_finite(sim.grains()));
  EXPECT_GE(sim.max_overlap_seen(), 0.9 * free_peak);
  EXPECT_LE(sim.max_overlap_seen(), 2.0 * free_peak) << "free-pair peak overlap " << free_peak;
  EXPECT_LT(test::mechanical_energy(sim.grains(), s), e0);
  const auto by_id = sim.grains().order_by_id();
  const std::size_t i = by_id[impactor];
  EXPECT_GT(sim.grains().y[i], 0.5) << "the impactor went through the bed";
  EXPECT_GT(sim.grains().vy[i], -0.8 * v) << "the impactor was not slowed down";
  RecordProperty("max_overlap_over_free_peak", std::to_string(sim.max_overlap_seen() / free_peak));
}

// Too coarse a time step is refused before anything runs, with a message naming the parameter:
// n_c = 3 at e = 0.01 is far below the bound min_steps_per_contact(0.01) = 4 x 5.9. The bound
// itself is the edge: just below refused, at it accepted.
TEST(TimeStep, TooCoarseIsRefused) {
  SimulationSetup s = test::free_space(0.05, 0.01, 3.0);
  try {
    s.validate();
    FAIL() << "steps_per_contact = 3 with e = 0.01 was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("steps_per_contact"), std::string::npos) << what;
    EXPECT_NE(what.find("= 3 "), std::string::npos) << what;
  }
  Grains g;
  g.add(1.0, 6.0, 6.0, 6.0);
  EXPECT_THROW(Simulation(s, g), std::invalid_argument);
  const double n_min = min_steps_per_contact(0.01);
  s.steps_per_contact = n_min * (1.0 - 1e-9);
  EXPECT_THROW(s.validate(), std::invalid_argument);
  s.steps_per_contact = n_min;
  EXPECT_NO_THROW(s.validate());
  // The wall's restitution counts as well: the stiffest dashpot sets the bound.
  s = test::free_space(0.05, 0.7, 10.0);
  EXPECT_NO_THROW(s.validate());
  s.contact.restitution_wall = 0.01;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace saltation
