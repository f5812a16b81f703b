// Gravity, the bottom wall and the lid (walls.hpp): free flight is the parabola, a grain at rest
// on the wall sits at the static overlap its weight implies, and the lid reflects elastically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "simulation.hpp"
#include "support/tolerances.hpp"
#include "units.hpp"

namespace saltation {
namespace {

SimulationSetup tall_box(double gravity) {
  SimulationSetup s;
  s.box.dimension = 3;
  s.box.length = 10.0, s.box.width = 10.0, s.box.height = 100.0;
  s.gravity = gravity;
  return s;
}

// Under a constant force velocity Verlet is exact: x_{n+1} = x_n + v_n dt + a dt^2 / 2 is the
// parabola sampled at the steps. What is left is round-off: a few roundings per step, each at
// most eps times the size of the number (|y| <= 55 here, |v| t <= 4), accumulating at worst
// linearly over n steps: tolerance 4 n eps (|y| + |v| t).
TEST(Gravity, FreeFallIsTheParabola) {
  for (double g : {1.0, Material{}.reduced_gravity()}) {
    const SimulationSetup setup = tall_box(g);
    Grains grains;
    // Different sizes, so different masses: the fall does not depend on the mass.
    const double d[3] = {0.7, 1.0, 1.4}, vx0 = 0.3, vy0 = 2.0, vz0 = -0.2, y0 = 50.0;
    for (int k = 0; k < 3; ++k) grains.add(d[k], 2.0 + 3.0 * k, y0, 5.0, vx0, vy0, vz0);
    Simulation sim(setup, std::move(grains));
    const int n = 4000;  // t = 4: up 2 D, then down 6 D past the start
    double worst_y = 0, worst_v = 0;
    for (int s = 1; s <= n; ++s) {
      sim.step();
      const double t = sim.time();
      ASSERT_EQ(t, s * sim.dt());
      const Grains& out = sim.grains();
      for (std::size_t i = 0; i < out.size(); ++i) {
        const double x0 = 2.0 + 3.0 * out.id[i];
        const double y_exact = y0 + vy0 * t - 0.5 * g * t * t, v_exact = vy0 - g * t;
        const double tol = 4.0 * s * test::tolerance::eps * (std::abs(out.y[i]) + (std::abs(vy0) + g * t) * t + 1.0);
        ASSERT_NEAR(out.y[i], y_exact, tol) << "grain d = " << 2 * out.radius[i] << ", step " << s;
        ASSERT_NEAR(out.vy[i], v_exact, tol) << "grain d = " << 2 * out.radius[i] << ", step " << s;
        ASSERT_NEAR(out.x[i], x0 + vx0 * t, tol);
        ASSERT_NEAR(out.z[i], 5.0 + vz0 * t, tol);
        ASSERT_EQ(out.vx[i], vx0);  // no force along x or z: not even round-off
        ASSERT_EQ(out.vz[i], vz0);
        worst_y = std::max(worst_y, std::abs(out.y[i] - y_exact)), worst_v = std::max(worst_v, std::abs(out.vy[i] - v_exact));
      }
    }
    RecordProperty("worst_y_error", std::to_string(worst_y));
  }
}

// The wall pushes with F = m [k_w (R - y) - g_w v_y] (walls.hpp: the mirror-image pair with
// reduced mass m/2), so a grain at rest sits at R - y = gravity / k_w, whatever its mass. The
// discrete map of VV has the same fixed point (zero force, zero velocity), so after the
// transient has decayed (amplitude ~ (g/k) e^{-eta t}, with eta t >= 60 |ln e_w| > 70 here) only
// round-off is left: the overlap is a difference of O(1) numbers, eps / (g/k) ~ 1e-12 relative;
// tolerance 1e-9 relative.
TEST(Wall, GrainAtRestSitsAtItsStaticOverlap) {
  struct Case { double tau_c, e_w; };
  for (const Case c : {Case{0.05, 0.3}, Case{0.5, 0.5}, Case{0.005, 0.2}}) {
    SimulationSetup setup = tall_box(1.0);
    setup.contact.contact_time = c.tau_c;
    setup.contact.restitution_wall = c.e_w;
    const double k_w = setup.wall_law().stiffness;
    const double expected = setup.gravity / k_w;
    Grains grains;
    for (int k = 0; k < 3; ++k) {
      const double d = 0.7 + 0.35 * k;
      grains.add(d, 2.0 + 3.0 * k, 0.5 * d, 5.0);  // touching the wall, at rest
    }
    Simulation sim(setup, std::move(grains));
    sim.run(static_cast<std::uint64_t>(60 * setup.steps_per_contact));
    const Grains& out = sim.grains();
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_NEAR((out.radius[i] - out.y[i]) / expected, 1.0, 1e-9)
          << "tau_c = " << c.tau_c << ", e_w = " << c.e_w << ", d = " << 2 * out.radius[i] << ": overlap "
          << out.radius[i] - out.y[i] << ", expected gravity / k_w = " << expected;
      EXPECT_LT(std::abs(out.vy[i]), 1e-9 * std::sqrt(expected)) << "still moving";
    }
    // The reported overlap is the mirror pair's, 2 (R - y).
    EXPECT_NEAR(sim.last_step().max_overlap / (2.0 * expected), 1.0, 1e-9);
  }
}

// With wall_tangential_damping, a grain resting on the wall and sliding along it feels
// F_t = -m g_w v_t (walls.hpp), so its tangential velocity decays as exp(-g_w t): by e_w^2 over
// one contact time. Velocity Verlet applies the damping with the velocity of the half step, a
// per-step factor 1 - g dt + O((g dt)^2) instead of exp(-g dt): after n steps |ln(v/v0) + g t|
// is about n (g dt)^2 / 2; the tolerance is twice that, g t * g dt. Off, nothing acts along the
// wall: the velocity stays exactly v0. A grain above the wall never feels it.
TEST(Wall, TangentialDampingBrakesSlidingGrainsOnly) {
  for (const double e_w : {0.2, 0.5, 0.9}) {
    for (const bool damped : {true, false}) {
      SimulationSetup setup = tall_box(1.0);
      setup.contact.restitution_wall = e_w;
      setup.contact.wall_tangential_damping = damped;
      const double g_w = setup.wall_law().damping, static_depth = setup.gravity / setup.wall_law().stiffness;
      Grains grains;
      grains.add(1.0, 2.0, 0.5 - static_depth, 5.0, 0.1, 0.0, -0.05);  // resting on the wall, sliding
      grains.add(1.0, 6.0, 30.0, 5.0, 0.1, 0.0, -0.05);                // in flight: never touches it here
      Simulation sim(setup, std::move(grains));
      const auto n = static_cast<std::uint64_t>(setup.steps_per_contact);  // one contact time
      sim.run(n);
      const Grains& out = sim.grains();
      const std::size_t resting = out.id[0] == 0 ? 0 : 1, flying = 1 - resting;
      const double t = sim.time();
      if (damped) {
        const double tol = g_w * t * g_w * sim.dt();
        EXPECT_NEAR(std::log(out.vx[resting] / 0.1), -g_w * t, tol) << "e_w = " << e_w;
        EXPECT_NEAR(std::log(out.vz[resting] / -0.05), -g_w * t, tol) << "e_w = " << e_w;
        // The continuous law's rate brakes by e_w^2 over one contact time exactly; the scenes' law is
        // calibrated to the step (discrete_restitution.hpp) and within a few percent of it.
        const double continuous = SpringDashpot::from_contact_time(setup.contact.contact_time, e_w).damping;
        EXPECT_NEAR(std::exp(-continuous * setup.contact.contact_time), e_w * e_w, 1e-12);
      } else {
        EXPECT_EQ(out.vx[resting], 0.1);
        EXPECT_EQ(out.vz[resting], -0.05);
      }
      EXPECT_EQ(out.vx[flying], 0.1);
      EXPECT_EQ(out.vz[flying], -0.05);
    }
  }
}

// The lid reflects a grain elastically: the speed is unchanged (a sign flip, no rounding), the
// grain stays below the lid, and each reflection is counted.
TEST(Lid, ReflectsElasticallyAndCounts) {
  SimulationSetup setup = tall_box(0.0);
  setup.box.height = 20.0;
  Grains grains;
  grains.add(1.0, 5.0, 18.0, 5.0, 0.1, 3.0, 0.0);
  Simulation sim(setup, std::move(grains));
  sim.run(1000);  // reaches the lid (at y = 19.5 for its centre) after ~0.5 time units = 500 steps
  EXPECT_EQ(sim.lid_hits(), 1u);
  EXPECT_EQ(sim.grains().vy[0], -3.0);
  EXPECT_EQ(sim.grains().vx[0], 0.1);
  EXPECT_LT(sim.grains().y[0], 19.5);
}

}  // namespace
}  // namespace saltation
