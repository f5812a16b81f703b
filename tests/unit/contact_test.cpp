// The spring-dashpot contact as the integrator delivers it (contact/spring_dashpot.hpp): the
// restitution e = -v_n(after) / v_n(before) and the contact time t_c actually obtained, for two
// grains of equal and of unequal size colliding head-on and for a grain hitting the bottom wall,
// without gravity. The force is not clipped, so for the continuous system both are exact; the
// tolerances are the time step's (support/tolerances.hpp, derived there from the modified
// equation of velocity Verlet). Clipping the attractive pull at the end of a contact would raise e
// to 0.214, 0.397, 0.550, 0.718 for e = 0.05, 0.3, 0.5, 0.7, far outside these tolerances.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "contact/discrete_restitution.hpp"
#include "contact/spring_dashpot.hpp"
#include "contact/time_step.hpp"
#include "support/collisions.hpp"
#include "support/tolerances.hpp"

namespace saltation {
namespace {

using test::Collision;

constexpr double tau_c = 0.05;
constexpr double approach_speed = 2.0;  // the law is linear: e and t_c do not depend on it
constexpr int phases = 16;              // where within a step the contact begins: k / 16

struct Config {
  std::string name;
  std::function<Collision(const SimulationSetup&, double phase)> collide;
};

const std::vector<Config>& configs() {
  static const std::vector<Config> c = {
      {"equal pair d = 1 + 1", [](const SimulationSetup& s, double p) { return test::head_on(s, 1.0, 1.0, approach_speed, p); }},
      {"unequal pair d = 0.8 + 1.3",
       [](const SimulationSetup& s, double p) { return test::head_on(s, 0.8, 1.3, approach_speed, p); }},
      {"grain d = 1 on the wall", [](const SimulationSetup& s, double p) { return test::onto_wall(s, 1.0, 0.5 * approach_speed, p); }},
  };
  return c;
}

class ContactLaw : public ::testing::TestWithParam<double> {};

// |e_measured - e| <= tolerance::restitution(e, n_c) at every phase, for n_c = 50 (the default)
// and n_c = 100; the bound halves with n_c, so passing both also checks the first order.
TEST_P(ContactLaw, RestitutionIsTheTargetToTheTimeStepsAccuracy) {
  const double e = GetParam();
  for (double n_c : {50.0, 100.0}) {
    const SimulationSetup setup = test::free_space(tau_c, e, n_c);
    const double tol = test::tolerance::restitution(e, n_c);
    for (const Config& config : configs()) {
      double worst = 0.0;
      for (int k = 0; k < phases; ++k) {
        const Collision c = config.collide(setup, k / double(phases));
        ASSERT_TRUE(c.finite) << config.name;
        worst = std::max(worst, std::abs(c.restitution - e));
        EXPECT_NEAR(c.restitution, e, tol) << "restitution, " << config.name << ", n_c = " << n_c << ", contact starting "
                                           << k << "/" << phases << " into a step";
      }
      RecordProperty("worst_restitution_error_" + std::to_string(int(n_c)), std::to_string(worst));
    }
  }
}

// The error is the time step's, not the model's: halving dt halves the error. The error jumps
// with the phase (whether the contact spans one step more or less), so the statistic is its mean
// over 64 evenly spaced phases: first order gives a ratio 1/2, accepted up to 0.6 for the phase
// structure; e = 1 is third order (1/8). A model error (a clipped dashpot, a wrong eta) would not
// shrink at all.
TEST_P(ContactLaw, RestitutionErrorShrinksWithTheTimeStep) {
  const double e = GetParam();
  constexpr int fine_phases = 64;
  for (const Config& config : configs()) {
    double mean[2] = {0.0, 0.0};
    for (int r = 0; r < 2; ++r) {
      const SimulationSetup setup = test::free_space(tau_c, e, r == 0 ? 50.0 : 100.0);
      for (int k = 0; k < fine_phases; ++k)
        mean[r] += std::abs(config.collide(setup, k / double(fine_phases)).restitution - e) / fine_phases;
    }
    EXPECT_LE(mean[1], 0.6 * mean[0]) << config.name << ": mean |e - " << e << "| over the phases is " << mean[0]
                                      << " at n_c = 50 and " << mean[1] << " at n_c = 100";
  }
}

// The contact lasts t_c = pi / omega whatever the masses: the reduced mass in the law makes the
// oscillator of the overlap the same for every pair (a law with m_i in place of m_ij would make
// the unequal pair last sqrt(m_i / m_ij) = 1.2 or 2.3 times as long) and for the wall's mirror pair.
TEST_P(ContactLaw, ContactTimeIsTauC) {
  const double e = GetParam();
  for (double n_c : {50.0, 100.0}) {
    const SimulationSetup setup = test::free_space(tau_c, e, n_c);
    const double dt = setup.time_step();
    // The modified equation's shift of t_c is that of the law's own damping: calibrated to the
    // step (discrete_restitution.hpp), eta is below -omega ln(e)/pi by O(1/n_c), so the bound
    // takes the e that the law's eta stands for in continuous time.
    const double e_of_law = std::exp(-0.5 * setup.bed_law().damping * tau_c);
    const double tol = test::tolerance::contact_time_in_steps(e_of_law) * dt;
    for (const Config& config : configs())
      for (int k = 0; k < phases; ++k) {
        const Collision c = config.collide(setup, k / double(phases));
        EXPECT_NEAR(c.contact_time, tau_c, tol) << "contact time, " << config.name << ", n_c = " << n_c << ", phase " << k << "/"
                                                << phases << " (tolerance " << tol / dt << " dt)";
        // The number of steps that end in contact is t_c / dt within one step either way.
        EXPECT_NEAR(c.steps_in_contact, n_c, 1.0 + tol / dt) << config.name;
      }
  }
}

// The deepest overlap is the analytic peak of xi(t) = (v0/omega) e^{-eta t} sin(omega t)
// (peak_overlap), sampled at step ends: within the modified equation's first-order shift of eta
// and omega (each at most eta dt = |ln e| / n_c), VV's amplitude error on the spring (its
// modified energy makes the amplitude larger by (omega dt)^2 / 8) and the sampling of the peak at
// step ends (smaller by at most 1 - cos(omega dt / 2) = (omega dt)^2 / 8), omega dt = pi / n_c.
TEST_P(ContactLaw, PeakOverlapIsTheAnalyticPeak) {
  const double e = GetParam();
  const double n_c = 50.0;
  const SimulationSetup setup = test::free_space(tau_c, e, n_c);
  const SpringDashpot law = SpringDashpot::from_contact_time(tau_c, e);
  const double tol = 2.0 * (-std::log(e)) / n_c + M_PI * M_PI / (4.0 * n_c * n_c);
  for (const Config& config : configs())
    for (int k = 0; k < phases; ++k) {
      const Collision c = config.collide(setup, k / double(phases));
      EXPECT_NEAR(c.max_overlap / peak_overlap(law, c.approach_speed), 1.0, tol) << config.name << ", phase " << k;
    }
}

INSTANTIATE_TEST_SUITE_P(Restitutions, ContactLaw, ::testing::Values(0.05, 0.3, 0.5, 0.7, 0.9, 1.0),
                         [](const ::testing::TestParamInfo<double>& param) {
                           char name[16];
                           std::snprintf(name, sizeof name, "e%g", param.param);  // e0.05 -> e0_05
                           std::string s = name;
                           std::replace(s.begin(), s.end(), '.', '_');
                           return s;
                         });

// The coefficients themselves: e = exp(-pi eta / omega) and t_c = pi / omega, recovered from the
// stiffness and damping the law stores (round-off: a handful of operations on O(1) numbers).
TEST(SpringDashpot, CoefficientsEncodeContactTimeAndRestitution) {
  for (double t_c : {0.005, 0.05, 0.5})
    for (double e : {0.01, 0.3, 0.7, 1.0}) {
      const SpringDashpot law = SpringDashpot::from_contact_time(t_c, e);
      const double eta = 0.5 * law.damping, omega = std::sqrt(law.stiffness - eta * eta);
      EXPECT_NEAR(M_PI / omega, t_c, 1e-12 * t_c);
      EXPECT_NEAR(std::exp(-M_PI * eta / omega), e, 1e-12);
    }
  const SpringDashpot off = SpringDashpot::pass_through();
  EXPECT_EQ(off.force(1.0, 0.1, -1.0), 0.0);
}

// The calibrated law (discrete_restitution.hpp; MODEL.md §2): averaged over where in a step the
// contact begins, the integrated contact leaves with the configured e at any n_c, from the
// smallest the stability bound accepts to 200, for e from 0.01 to 0.95, grain pairs of equal and
// unequal size and the wall. The calibration solves the scalar map of the overlap; the grains
// in 3D do the same arithmetic up to the rounding of their geometry (the distance's square root,
// the projection on n: ~1e-15 a step over <= 10^3 steps) plus the bisection's 1e-12 in eta: 1e-8.
// The mean over the phases is not continuous in eta: when a phase's contact gains a step, its
// restitution jumps by up to 2 e eta dt = 2 e |ln e| / n_c (tolerances.hpp), 1/64 of that in the
// mean, and the bisection may end on such a jump, on either side of e: that share is added.
// The continuous law misses by O(1/n_c) (0.0041 for e = 0.01 at n_c = 50), far outside.
TEST(CalibratedRestitution, MeanOverPhasesIsTheTargetAtAnyTimeStep) {
  for (double e : {0.01, 0.05, 0.2, 0.7, 0.95}) {
    const double smallest = min_steps_per_contact(e);
    for (double n_c : {std::ceil(smallest), 20.0, 50.0, 200.0}) {
      if (n_c < smallest) continue;
      const SimulationSetup setup = test::free_space(tau_c, e, n_c);
      for (const Config& config : configs()) {
        double mean = 0.0;
        for (int k = 0; k < restitution_phases; ++k)
          mean += config.collide(setup, (k + 0.5) / restitution_phases).restitution / restitution_phases;
        const double jump = 2.0 * e * -std::log(e) / n_c / restitution_phases;
        EXPECT_NEAR(mean, e, 1e-8 + jump) << config.name << ", n_c = " << n_c;
      }
    }
  }
  SimulationSetup continuous = test::free_space(tau_c, 0.01, 50.0);
  continuous.contact.calibrated_restitution = false;
  double mean = 0.0;
  for (int k = 0; k < restitution_phases; ++k)
    mean += test::head_on(continuous, 1.0, 1.0, approach_speed, (k + 0.5) / restitution_phases).restitution / restitution_phases;
  EXPECT_GT(std::abs(mean - 0.01), 1e-3) << "the continuous law should miss e = 0.01 at n_c = 50 by O(1/n_c)";
}

// The calibration refuses a step on which no damping gives e (near the integrator's stability
// limit the discrete contact gains energy as the damping grows), naming the parameter.
TEST(CalibratedRestitution, TooCoarseAStepIsAClearError) {
  try {
    calibrated_eta(tau_c, 0.01, 8.0);
    FAIL() << "n_c = 8 cannot give e = 0.01";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("steps_per_contact = 8"), std::string::npos) << error.what();
  }
}

// The tangential dashpot (ContactClasses::tangential_dashpot, eq. 2.17 literally): a pair that
// slides while in contact feels -m_ij c v_t, so its sliding velocity v_t decays as exp(-c t) and
// leaves the contact at e^2 of its value (c = 2 eta, t_c = pi/omega: exp(-2 eta t_c) = e^2),
// while the normal restitution stays e. Off, a frictionless contact keeps v_t.
// Tolerances: the force acts on the step grid, so the damping is resolved to about one step at
// each end of the contact: 1 - exp(-c dt) of e^2 (1.4% at e = 0.7, n_c = 50). The contact normal
// also turns while the grains slide past each other, which mixes the normal impulse, (1 + e)
// v_n, into the tangent by about half the turn, (v_t t_c)/(R_i + R_j): relative to v_t that is
// (1 + e) v_n t_c / (2 (R_i + R_j)), 0.09% at the slow approach used here.
TEST(TangentialDashpot, SlidingVelocityLeavesAtESquaredAndNormalRestitutionStaysE) {
  constexpr double v_n = 0.02, v_t = 0.005, d = 1.0;
  for (double e : {0.3, 0.7, 0.95})
    for (bool tangential : {false, true}) {
      SimulationSetup setup = test::free_space(tau_c, e, 50.0);
      setup.contact.tangential_dashpot = tangential;
      const SpringDashpot law = setup.bed_law();
      // Equal grains approach along x with relative velocity (-v_n, v_t, 0), 3.5 steps apart.
      const double gap = v_n * setup.time_step() * 3.5, c = 6.0;
      Grains g;
      g.add(d, c + 0.5 * (d + gap), c, c, -0.5 * v_n, 0.5 * v_t, 0.0);
      g.add(d, c - 0.5 * (d + gap), c, c, 0.5 * v_n, -0.5 * v_t, 0.0);
      Simulation sim(setup, std::move(g));
      const auto xi = [&](const Simulation& s) {
        const Grains& gr = s.grains();
        const double dx = gr.x[0] - gr.x[1], dy = gr.y[0] - gr.y[1], dz = gr.z[0] - gr.z[1];
        return d - std::sqrt(dx * dx + dy * dy + dz * dz);
      };
      const Collision col = test::detail::follow_contact(sim, xi, 1000);
      const Grains& gr = sim.grains();
      const double dx = gr.x[0] - gr.x[1], dy = gr.y[0] - gr.y[1], r = std::hypot(dx, dy);
      const double dvx = gr.vx[0] - gr.vx[1], dvy = gr.vy[0] - gr.vy[1];
      const double normal = (dvx * dx + dvy * dy) / r, sliding = (dvy * dx - dvx * dy) / r;
      const double expected = tangential ? e * e : 1.0;
      const double turn = (1.0 + e) * v_n * col.contact_time / (2.0 * d);
      const double step = tangential ? e * e * (1.0 - std::exp(-law.damping * setup.time_step())) : 0.0;
      EXPECT_NEAR(sliding / v_t, expected, step + turn) << "e = " << e << ", tangential dashpot " << tangential;
      EXPECT_NEAR(normal / v_n, e, test::tolerance::restitution(e, 50.0) + turn) << "e = " << e;
      EXPECT_EQ(gr.vz[0] - gr.vz[1], 0.0);
    }
}

}  // namespace
}  // namespace saltation
