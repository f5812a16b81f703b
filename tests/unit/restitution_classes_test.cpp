// The restitution classes (contact/restitution_classes.hpp; thesis ch. 7, MODEL.md §2): a pair
// with at least one centre at or below the bed height h0 leaves with e_bed, a pair with both
// centres above it with the mid-air e, and with mid-air collisions off a mid-air pair passes
// through while a pair touching the bed still collides. Isolated contacts without gravity
// (support/collisions.hpp), the classes' restitutions far apart (0.9 and 0.5), so that a pair
// given the other class's law misses by 0.4.
//
// Tolerance: each class's damping is calibrated to the time step (discrete_restitution.hpp), so
// that the mean of the outgoing restitution over `restitution_phases` evenly spaced contact
// phases is the class's e, to the calibration's 1e-8 plus the share of a restitution jump the
// bisection may end on, 2 e |ln e| / n_c / restitution_phases (the CalibratedRestitution test of
// contact_test.cpp derives both). Each phase alone is within tolerance::restitution(e, n_c).
#include <gtest/gtest.h>

#include <cmath>

#include "contact/discrete_restitution.hpp"
#include "simulation.hpp"
#include "support/collisions.hpp"
#include "support/tolerances.hpp"

namespace saltation {
namespace {

constexpr double tau_c = 0.05, n_c = 50.0, speed = 2.0;
constexpr double e_bed = 0.9, e_midair = 0.5;

SimulationSetup two_classes(bool midair_collisions = true) {
  SimulationSetup s = test::free_space(tau_c, e_bed, n_c);
  s.contact.restitution_midair = e_midair;
  s.contact.midair_collisions = midair_collisions;
  return s;
}

double phase_tolerance(double e) { return 1e-8 + 2.0 * e * -std::log(e) / n_c / restitution_phases; }

// The mean restitution of equal grains colliding head-on in the middle of the 12 D box, over
// the contact phases, with the bed height at h0; every phase's restitution also checked.
double mean_restitution(const SimulationSetup& setup, double h0, double e_expected, const char* what) {
  double mean = 0.0;
  for (int k = 0; k < restitution_phases; ++k) {
    const test::Collision c = test::head_on(setup, 1.0, 1.0, speed, (k + 0.5) / restitution_phases, 3, h0);
    EXPECT_TRUE(c.finite) << what;
    EXPECT_NEAR(c.restitution, e_expected, test::tolerance::restitution(e_expected, n_c)) << what << ", phase " << k;
    mean += c.restitution / restitution_phases;
  }
  return mean;
}

// The head-on pair's centres sit at y = 6 +- 0.64 (0.5 + gap) = 6 +- 0.33 and move by less than
// the peak overlap (0.02 D) along y during the contact: h0 = 0 and 5 leave both above, 6 puts
// the upper one above and the lower one below, 7 both below.
TEST(RestitutionClasses, MidairPairLeavesWithEAndBedPairWithEBed) {
  const SimulationSetup setup = two_classes();
  ASSERT_FALSE(setup.contact.uniform());
  for (double h0 : {0.0, 5.0})
    EXPECT_NEAR(mean_restitution(setup, h0, e_midair, "both centres above h0"), e_midair, phase_tolerance(e_midair))
        << "h0 = " << h0;
  EXPECT_NEAR(mean_restitution(setup, 6.0, e_bed, "one centre below h0"), e_bed, phase_tolerance(e_bed));
  EXPECT_NEAR(mean_restitution(setup, 7.0, e_bed, "both centres below h0"), e_bed, phase_tolerance(e_bed));
}

// Two equal grains pass each other along x, 0.4 D apart in y, at relative speed 2: they overlap
// for ~900 steps, down to 0.6 D apart, and leave as they came.
struct Pass {
  Grains start, end;
  double deepest = 0.0;  // the largest overlap seen, D
};
Pass grazing_pass(const SimulationSetup& setup, double h0) {
  const double dy = 0.4, touch_dx = std::sqrt(1.0 - dy * dy), c = 6.0;
  const double x0 = touch_dx + 3.5 * speed * setup.time_step();  // touching 3.5 steps after the start
  Pass p;
  p.start.add(1.0, c - 0.5 * x0, c + 0.5 * dy, c, 0.5 * speed, 0.0, 0.0);
  p.start.add(1.0, c + 0.5 * x0, c - 0.5 * dy, c, -0.5 * speed, 0.0, 0.0);
  Simulation sim(setup, p.start);
  sim.set_bed_height(h0);
  const auto xi = [](const Simulation& s) {
    const Grains& g = s.grains();
    const double dx = g.x[0] - g.x[1], ddy = g.y[0] - g.y[1], dz = g.z[0] - g.z[1];
    return 1.0 - std::sqrt(dx * dx + ddy * ddy + dz * dz);
  };
  const test::Collision col = test::detail::follow_contact(sim, xi, 3000);
  p.deepest = col.max_overlap;
  p.end = sim.grains();
  return p;
}

// Mid-air collisions off: a pair with both centres above h0 meets no force at all, so the
// velocities after the pass are the velocities before, exactly (each half kick adds 0 * F / m
// with F = 0). The same pass with the lower centre below h0 is a bed pair: it collides.
TEST(RestitutionClasses, MidairCollisionsOffPassThroughWhileBedPairsStillCollide) {
  const SimulationSetup setup = two_classes(false);
  const Pass above = grazing_pass(setup, 0.0);
  EXPECT_GT(above.deepest, 0.3) << "the grains must overlap deeply for the test to mean anything";
  for (std::size_t i = 0; i < 2; ++i) {
    const std::size_t k = test::detail::index_of(above.end, above.start.id[i]);
    EXPECT_EQ(above.end.vx[k], above.start.vx[i]) << "grain " << i;
    EXPECT_EQ(above.end.vy[k], above.start.vy[i]) << "grain " << i;
    EXPECT_EQ(above.end.vz[k], above.start.vz[i]) << "grain " << i;
  }
  // The lower centre (y = 5.8) below h0 = 6: they collide and turn away from each other, the
  // upper grain upwards, long before they could overlap by 0.3 D.
  const Pass touching_bed = grazing_pass(setup, 6.0);
  EXPECT_LT(touching_bed.deepest, 0.1);
  const std::size_t upper = test::detail::index_of(touching_bed.end, 0);
  EXPECT_GT(touching_bed.end.vy[upper], 0.1 * speed) << "the bed pair did not collide";

  // Head-on, with the lower centre below h0: a bed pair, leaving with e_bed.
  EXPECT_NEAR(mean_restitution(setup, 6.0, e_bed, "mid-air off, one centre below h0"), e_bed, phase_tolerance(e_bed));
}

}  // namespace
}  // namespace saltation
