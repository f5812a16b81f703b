// Conservation laws of the contact dynamics, without gravity and away from the walls: total
// momentum to round-off (Newton's third law holds by construction, spring_dashpot.hpp), and for
// e = 1 energy to the integrator's second order.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "support/collisions.hpp"
#include "support/gas.hpp"
#include "support/tolerances.hpp"
#include "units.hpp"

namespace saltation {
namespace {

std::array<double, 3> momentum(const Grains& g) {
  std::array<double, 3> p{0, 0, 0};
  for (std::size_t i = 0; i < g.size(); ++i) p[0] += g.mass[i] * g.vx[i], p[1] += g.mass[i] * g.vy[i], p[2] += g.mass[i] * g.vz[i];
  return p;
}
double sum_abs_momentum(const Grains& g) {
  double s = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    s += g.mass[i] * std::sqrt(g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
  return s;
}
double lowest_clearance(const Grains& g) {  // min over grains of y - R: > 0 means no wall contact
  double c = INFINITY;
  for (std::size_t i = 0; i < g.size(); ++i) c = std::min(c, g.y[i] - g.radius[i]);
  return c;
}

SimulationSetup gas_box(int dimension, double restitution, double steps_per_contact = 50.0) {
  SimulationSetup s;
  s.box.dimension = dimension;
  s.box.length = dimension == 3 ? 10.0 : 30.0;
  s.box.width = dimension == 3 ? 10.0 : 1.3;
  s.box.height = 60.0;
  s.contact.contact_time = 0.05;
  s.contact.restitution_bed = s.contact.restitution_midair = s.contact.restitution_wall = restitution;
  s.steps_per_contact = steps_per_contact;
  s.gravity = 0.0;
  return s;
}

class Momentum : public ::testing::TestWithParam<int> {};

// A dense, dissipative (e = 0.7), polydisperse gas in the middle of a tall box, drifting along
// the periodic directions so that grains cross the periodic boundaries: total momentum must stay
// what it was to round-off (tolerance::momentum_relative of sum |p|) for 5000 steps, as long as no
// grain touches the wall or the lid (checked, or the test would prove nothing).
TEST_P(Momentum, ConservedToRoundOffInAPeriodicBox) {
  const int dim = GetParam();
  const SimulationSetup setup = gas_box(dim, 0.7);
  test::GasSpec spec;
  spec.grains = dim == 3 ? 300 : 150;
  spec.y_low = 25.0, spec.y_high = 35.0;
  spec.seed = 7;
  Grains g = test::random_gas(setup.box, spec);
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] += 0.5, g.vz[i] += dim == 3 ? 0.3 : 0.0;
  Simulation sim(setup, std::move(g));
  const auto p0 = momentum(sim.grains());
  const double scale = sum_abs_momentum(sim.grains());
  const double ke0 = sim.grains().kinetic_energy();
  std::uint64_t contact_steps = 0;
  double worst = 0.0;
  for (int s = 0; s < 5000; ++s) {
    sim.step();
    contact_steps += sim.last_step().contacts;
    ASSERT_GT(lowest_clearance(sim.grains()), 0.0) << "a grain reached the wall at step " << s << ": not an isolated system";
    if (s % 100 == 99) {
      const auto p = momentum(sim.grains());
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(p[c] - p0[c]) / scale);
    }
  }
  ASSERT_EQ(sim.lid_hits(), 0u);
  // Enough collisions for the check to mean something: contact-steps / n_c counts collisions (a
  // head-on one lasts n_c steps, a grazing one less), at least one per grain.
  ASSERT_GT(static_cast<double>(contact_steps) / setup.steps_per_contact, static_cast<double>(sim.grains().size()));
  EXPECT_LT(sim.grains().kinetic_energy(), 0.9 * ke0) << "the dashpot should have dissipated energy";
  EXPECT_LE(worst, test::tolerance::momentum_relative) << "worst |P(t) - P(0)| / sum |p| over 5000 steps";
}

INSTANTIATE_TEST_SUITE_P(Dimensions, Momentum, ::testing::Values(2, 3),
                         [](const ::testing::TestParamInfo<int>& i) { return std::to_string(i.param) + "D"; });

// 1000 elastic binary collisions at once, each pair far from the others, with random direction,
// impact parameter (b^2 uniform: every part of the cross-section equally likely), sizes (reduced
// masses) and phase of the contact start within a step. For each pair the relative energy change
// once it has separated:
//  - never more than tolerance::elastic_collision_energy(n_c) (VV's modified energy);
//  - its mean over the pairs falls as dt^2: the ratio n_c = 50 to n_c = 100 is 4 for a second-order
//    method. One collision's error is erratic in dt (the force has a kink where the contact starts
//    and ends, and the phase of the kink within a step matters), with random sign and a spread
//    about 1.4 times its mean, so the mean over 1000 pairs has a standard error of ~5% and the
//    ratio of two such means ~7%: 3 to 5 is more than three standard errors either side of 4,
//    and excludes first order (2) and third order (8).
// (Why not the total energy of a gas: its error is the sum of these random-sign errors over
// collisions whose phases differ between the two time steps, so its ratio is a ratio of two random
// walks, anywhere between 0.1 and 50; the mean of |error| per collision is the quantity that
// converges. The gas is checked for its bound below.)
TEST(Energy, ElasticCollisionErrorIsSecondOrderInTheTimeStep) {
  constexpr int per_side = 10;
  constexpr double spacing = 4.0, speed = 1.0;
  double mean_error[2] = {0, 0};
  for (int r = 0; r < 2; ++r) {
    const double n_c = r == 0 ? 50.0 : 100.0;
    SimulationSetup setup = test::free_space(0.05, 1.0, n_c);
    setup.box.length = setup.box.width = per_side * spacing;
    setup.box.height = per_side * spacing + 10.0;
    const double h = setup.time_step();
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Grains g;
    std::vector<double> e_before;
    for (int a = 0; a < per_side; ++a)
      for (int b = 0; b < per_side; ++b)
        for (int c = 0; c < per_side; ++c) {
          // Random unit vector n (direction of approach) and a unit vector w normal to it.
          const double cz = 2.0 * u(rng) - 1.0, phi = 2.0 * M_PI * u(rng), sz = std::sqrt(1.0 - cz * cz);
          const double n[3] = {sz * std::cos(phi), sz * std::sin(phi), cz};
          double w[3] = {-n[1], n[0], 0.0};
          const double wn = std::hypot(w[0], w[1]);
          if (wn < 1e-6) w[0] = 1.0, w[1] = 0.0; else w[0] /= wn, w[1] /= wn;
          const double d1 = 0.8 + 0.4 * u(rng), d2 = 0.8 + 0.4 * u(rng), touch = 0.5 * (d1 + d2);
          const double impact = touch * std::sqrt(u(rng)) * 0.999;  // grazing at most 0.999 touch
          const double along = std::sqrt(touch * touch - impact * impact) + speed * h * (3.0 + u(rng));
          const double m1 = sphere_mass(d1), m2 = sphere_mass(d2), M = m1 + m2;
          const double p[3] = {(a + 0.5) * spacing, (b + 0.5) * spacing + 5.0, (c + 0.5) * spacing};
          double x1[3], x2[3];
          for (int k = 0; k < 3; ++k) {
            x1[k] = p[k] + 0.5 * along * n[k] + 0.5 * impact * w[k];
            x2[k] = p[k] - 0.5 * along * n[k] - 0.5 * impact * w[k];
          }
          const double u1 = speed * m2 / M, u2 = speed * m1 / M;
          g.add(d1, x1[0], x1[1], x1[2], -u1 * n[0], -u1 * n[1], -u1 * n[2]);
          g.add(d2, x2[0], x2[1], x2[2], u2 * n[0], u2 * n[1], u2 * n[2]);
          e_before.push_back(0.5 * m1 * m2 / M * speed * speed);
        }
    Simulation sim(setup, std::move(g));
    sim.run(static_cast<std::uint64_t>(3 + 3 * n_c));
    const Grains& out = sim.grains();
    const auto by_id = out.order_by_id();
    const double bound = test::tolerance::elastic_collision_energy(n_c);
    double sum = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < e_before.size(); ++k) {
      const std::size_t i = by_id[2 * k], j = by_id[2 * k + 1];
      const double dx = out.x[i] - out.x[j], dy = out.y[i] - out.y[j], dz = out.z[i] - out.z[j];
      const double dvx = out.vx[i] - out.vx[j], dvy = out.vy[i] - out.vy[j], dvz = out.vz[i] - out.vz[j];
      // The pair has separated and is moving apart: its energy is final.
      ASSERT_GT(std::sqrt(dx * dx + dy * dy + dz * dz), out.radius[i] + out.radius[j]) << "pair " << k;
      ASSERT_GT(dx * dvx + dy * dvy + dz * dvz, 0.0) << "pair " << k;
      const double e_after = 0.5 * (out.mass[i] * (out.vx[i] * out.vx[i] + out.vy[i] * out.vy[i] + out.vz[i] * out.vz[i]) +
                                    out.mass[j] * (out.vx[j] * out.vx[j] + out.vy[j] * out.vy[j] + out.vz[j] * out.vz[j]));
      const double err = std::abs(e_after - e_before[k]) / e_before[k];
      EXPECT_LE(err, bound) << "pair " << k << " at n_c = " << n_c;
      sum += err, worst = std::max(worst, err);
    }
    mean_error[r] = sum / static_cast<double>(e_before.size());
    RecordProperty("mean_error_nc" + std::to_string(int(n_c)), std::to_string(mean_error[r]));
    RecordProperty("worst_error_nc" + std::to_string(int(n_c)), std::to_string(worst));
  }
  const double ratio = mean_error[0] / mean_error[1];
  EXPECT_GE(ratio, 3.0) << "mean relative energy error per collision: " << mean_error[0] << " (n_c = 50), " << mean_error[1]
                        << " (n_c = 100)";
  EXPECT_LE(ratio, 5.0) << "mean relative energy error per collision: " << mean_error[0] << " (n_c = 50), " << mean_error[1]
                        << " (n_c = 100)";
}

// An elastic (e = 1) gas with many collisions, 3D periodic, no gravity: the total mechanical
// energy (kinetic + elastic, support/gas.hpp) stays within tolerance::elastic_collision_energy of
// its initial value at all times. Each collision's error is below that fraction of the collision's
// own energy (test above), the errors have random signs, and a collision carries a small part of
// the total, so their sum stays far below it; a pair missing from the neighbour list or a force
// without its reaction would break the bound by orders of magnitude.
TEST(Energy, ConservedInAnElasticGas) {
  const SimulationSetup setup = gas_box(3, 1.0);
  test::GasSpec spec;
  spec.grains = 200;
  spec.y_low = 27.0, spec.y_high = 33.0;
  spec.seed = 3;
  Simulation sim(setup, test::random_gas(setup.box, spec));
  const double e0 = test::mechanical_energy(sim.grains(), setup);
  const double bound = test::tolerance::elastic_collision_energy(setup.steps_per_contact);
  std::uint64_t contact_steps = 0;
  double worst = 0.0;
  for (int s = 0; s < 2000; ++s) {
    sim.step();
    contact_steps += sim.last_step().contacts;
    if (s % 10 == 9) worst = std::max(worst, std::abs(test::mechanical_energy(sim.grains(), setup) - e0) / e0);
  }
  ASSERT_GT(lowest_clearance(sim.grains()), 0.0);
  // At least one collision per grain (contact-steps / n_c counts collisions).
  ASSERT_GT(static_cast<double>(contact_steps) / setup.steps_per_contact, static_cast<double>(spec.grains))
      << "too few collisions to test anything";
  EXPECT_LE(worst, bound) << "worst relative energy error over 2000 steps";
  RecordProperty("worst_relative_energy_error", std::to_string(worst));
}

}  // namespace
}  // namespace saltation
