// Ch. 7's observers (core/run/granular_profiles.hpp, hops.hpp, midair_collisions.hpp): each
// measures what its equation or its rule says on states whose answer is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "run/granular_profiles.hpp"
#include "run/hops.hpp"
#include "run/midair_collisions.hpp"
#include "simulation.hpp"
#include "support/collisions.hpp"

namespace saltation {
namespace {

// Grains of mean diameter (mass pi/6 in reduced units) at height y with the given velocities.
Grains grains_at(double y, const std::vector<std::array<double, 3>>& v) {
  Grains g;
  for (std::size_t i = 0; i < v.size(); ++i) g.add(1.0, double(i), y, 0.0, v[i][0], v[i][1], v[i][2]);
  return g;
}

// Exact sums: four grains whose statistics follow by hand. Tolerance: rounding of a few sums of
// order one, 1e-12.
TEST(GranularProfiles, EquationsOnFourGrains) {
  const double m = M_PI / 6.0;
  // v = (2, 1, 0), (2, -1, 0), (4, 1, 0), (4, -1, 0): v_m = (3, 0, 0); |v - v_m|^2 = 2 each.
  const Grains g = grains_at(5.2, {{{2, 1, 0}}, {{2, -1, 0}}, {{4, 1, 0}}, {{4, -1, 0}}});
  SliceVelocityMoments s(2.5, 20.0);
  s.add(g);
  const std::size_t k = 2;  // [5, 7.5)
  EXPECT_EQ(s.grains(k), 4.0);
  EXPECT_EQ(s.grains(0), 0.0);
  EXPECT_NEAR(s.temperature(k), m * 2.0 / 3.0, 1e-12);  // eq. 7.1: sum m |v - v_m|^2 / (3 N)
  EXPECT_NEAR(s.temperature_x(k), 1.0, 1e-12);          // <(v_x - 3)^2> = 1
  EXPECT_NEAR(s.temperature_y(k), 1.0, 1e-12);          // <v_y^2> = 1
  EXPECT_NEAR(s.anisotropy(k), 1.0, 1e-12);
  // alpha = +-atan(1/2), +-atan(1/4): mean 0, variance the mean square
  const double a2 = 0.5 * (std::pow(std::atan(0.5), 2) + std::pow(std::atan(0.25), 2));
  EXPECT_NEAR(s.alignment(k), a2, 1e-12);
  // E = <m v_y v^2>: (+5 - 5 + 17 - 17) m / 4 = 0; tilt one grain to see the sign
  EXPECT_NEAR(s.energy_flux(k), 0.0, 1e-12);
  SliceVelocityMoments down(2.5, 20.0);
  down.add(grains_at(5.2, {{{0, -2, 0}}}));
  EXPECT_NEAR(down.energy_flux(k), m * -2.0 * 4.0, 1e-12);  // a falling grain carries energy down: E < 0
  EXPECT_TRUE(std::isnan(down.temperature(k)));             // one grain: no spread
}

// Pooling: two samples of two grains each give what one sample of all four gives (the time
// average is over all grain samples). The same sums in another order: 1e-12.
TEST(GranularProfiles, SamplesArePooled) {
  SliceVelocityMoments two(2.5, 20.0), one(2.5, 20.0);
  two.add(grains_at(5.2, {{{2, 1, 0}}, {{2, -1, 0}}}));
  two.add(grains_at(5.2, {{{4, 1, 0}}, {{4, -1, 0}}}));
  one.add(grains_at(5.2, {{{2, 1, 0}}, {{2, -1, 0}}, {{4, 1, 0}}, {{4, -1, 0}}}));
  EXPECT_NEAR(two.temperature(2), one.temperature(2), 1e-12);
  EXPECT_NEAR(two.alignment(2), one.alignment(2), 1e-12);
  SliceVelocityMoments back(2.5, 20.0);
  back.restore(two.state());
  EXPECT_EQ(back.temperature(2), two.temperature(2));
}

// A Maxwellian of variance s^2 per component around a drift (3, 0.5, 0): T = m s^2 and
// T_x = s^2, T_y = s^2 + 0.25 (not centred). 20000 grains: the sample variance has relative
// standard error sqrt(2/N) = 1% per component, 0.6% for T (three components); tolerance 5 sigma.
TEST(GranularProfiles, MaxwellianTemperature) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 0.8);
  std::vector<std::array<double, 3>> v(20000);
  for (auto& u : v) u = {3.0 + n(rng), 0.5 + n(rng), n(rng)};
  Grains g;
  for (const auto& u : v) g.add(1.0, 0.0, 1.0, 0.0, u[0], u[1], u[2]);
  SliceVelocityMoments s(2.5, 20.0);
  s.add(g);
  const double m = M_PI / 6.0, s2 = 0.64;
  EXPECT_NEAR(s.temperature(0), m * s2, 5 * 0.006 * m * s2);
  EXPECT_NEAR(s.temperature_x(0), s2, 5 * 0.01 * s2);
  EXPECT_NEAR(s.temperature_y(0), s2 + 0.25, 5 * 0.01 * (s2 + 0.25));
}

// A ballistic hop (g = 1 in reduced units): launched at y0 = 10 with v_y = 4 above h0 = 9.5 and
// the reference h0 + 1: max height y0 + v^2/2 = 18 (8.5 above h0); the crossings of y = 10.5 at
// v t - t^2/2 = 0.5, t = 4 -+ sqrt(15): flight 2 sqrt(15). Checked every dt = 1e-3: the apex is
// missed by at most dt^2/8 in height and each crossing by dt in time. A grain already up at the
// first check (mid-hop from before) is not counted.
TEST(Hops, BallisticHopHeightAndFlightTime) {
  HopTracker hops;
  const double y0 = 10.0, v = 4.0, h0 = 9.5, dt = 1e-3;
  Grains g;
  g.add(1.0, 0.0, y0, 0.0);
  g.add(1.0, 5.0, 30.0, 0.0);  // up at the first check, falls at 2 D per time unit below the reference later
  for (int k = 0; k <= 9000; ++k) {
    const double t = k * dt;
    g.y[0] = std::max(y0 - 0.5, y0 + v * t - 0.5 * t * t);  // lands at rest below the reference
    g.y[1] = std::max(5.0, 30.0 - 2.0 * t);
    hops.check(g, t, h0);
  }
  RunRecord r;
  hops.record(r);
  ASSERT_EQ(r.scalar("hops_counted"), 1.0);
  const Table& t = r.table("hops");
  std::size_t bin = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["hops"][k] > 0) bin = k;
  EXPECT_NEAR(t["max_height_D"][bin], 8.5, HopTracker::bin_D / 2 + dt * dt / 8);
  EXPECT_NEAR(t["flight_time_sum_s"][bin], 2.0 * std::sqrt(15.0), 2 * dt);
}

// Launches: grain 0 at rest (y = 5.5), struck obliquely from below-behind by grain 1 (y = 5.2;
// both in free space); then, looked at by the hop check only, grain 0 rises above the reference
// h0 + 1 and lands. h0 = 4: both centres above h0 and grain 1 above the reference, a mid-air blow
// from a grain in flight; h0 = 4.5: a mid-air pair, grain 1 below the reference (a grain of the
// bed's top); h0 = 5.35: grain 1 at or below h0, the same blow a bed contact. Counts of one event: exact.
TEST(HopLaunches, AHopIsToldByItsGrainsLastContact) {
  for (double h0 : {4.0, 4.5, 5.35}) {
    SimulationSetup setup = test::free_space(0.05, 0.7, 50.0);
    Grains g;
    g.add(1.0, 6.0, 5.5, 6.0);
    g.add(1.0, 4.0, 5.2, 6.0, 1.0, 0.0, 0.0);
    Simulation sim(setup, std::move(g));
    HopTracker hops;
    Grains at(sim.grains());
    const auto look = [&](double y0, double t) {
      for (std::size_t i = 0; i < at.size(); ++i) at.y[i] = at.id[i] == 0 ? y0 : 1.0;
      hops.check(at, t, h0);
    };
    look(h0 + 0.5, 0.0);  // below the reference h0 + 1
    for (int k = 0; k < 4000; ++k) sim.step(), hops.see_contacts(sim, h0);
    look(h0 + 3.0, 1.0), look(h0 + 0.5, 2.0);
    RunRecord r;
    hops.record(r);
    ASSERT_EQ(r.scalar("hops_counted"), 1.0) << "h0 = " << h0;
    EXPECT_EQ(r.scalar("hops_launched_midair"), h0 < 5.2 ? 1.0 : 0.0) << "h0 = " << h0;
    EXPECT_EQ(r.scalar("hops_launched_from_flight"), h0 + 1.0 < 5.2 ? 1.0 : 0.0) << "h0 = " << h0;
    // The same state through a checkpoint: restored, it records the same.
    HopTracker back;
    back.restore(hops.state());
    RunRecord again;
    back.record(again);
    EXPECT_EQ(again.scalar("hops_launched_midair"), r.scalar("hops_launched_midair"));
    EXPECT_EQ(again.scalar("hops_launched_from_flight"), r.scalar("hops_launched_from_flight"));
  }
}

// Looking every floor(t_c / 2 dt) steps sees every contact at least once: a pair in mid-air at
// approach speeds 0.2 to 20 (reduced units) and impact parameters 0 to 0.8 of R_i + R_j, the look
// at every phase of the interval. The linear law's contact lasts t_c at any speed (MODEL.md §2);
// an oblique one's overlap is that of its normal part. (Grazing passes, b -> R_i + R_j at high
// speed, can be shorter, and they move their grains little; not claimed.)
TEST(HopLaunches, ALookEveryHalfContactTimeSeesEveryContact) {
  const double t_c = 0.05, n_c = 50.0;
  const auto interval = std::uint64_t(std::floor(n_c / 2.0));
  for (double speed : {0.2, 2.0, 20.0})
    for (double b : {0.0, 0.4, 0.8})
      for (std::uint64_t phase = 0; phase < interval; ++phase) {
        SimulationSetup setup = test::free_space(t_c, 0.7, n_c);
        Grains g;
        g.add(1.0, 6.0, 6.0, 6.0);
        g.add(1.0, 6.0 - 1.02, 6.0 - b, 6.0, speed, 0.0, 0.0);
        Simulation sim(setup, std::move(g));
        HopTracker hops;
        Grains at(sim.grains());
        hops.check(at, 0.0, 0.0);  // both above the reference (1 D above h0 = 0): mid-hop, not counted
        for (std::uint64_t k = 1; k <= std::uint64_t(3.0 / speed / sim.dt()) + 200; ++k) {
          sim.step();
          if ((k + phase) % interval == 0) hops.see_contacts(sim, 0.0);
        }
        // Grain 0 now looked at below the reference, then above: its hop's launch is its last contact.
        for (std::size_t i = 0; i < at.size(); ++i) at.y[i] = 0.5;
        hops.check(at, 1.0, 0.0);
        for (std::size_t i = 0; i < at.size(); ++i) at.y[i] = 5.0;
        hops.check(at, 2.0, 0.0);
        for (std::size_t i = 0; i < at.size(); ++i) at.y[i] = 0.5;
        hops.check(at, 3.0, 0.0);
        RunRecord r;
        hops.record(r);
        ASSERT_EQ(r.scalar("hops_counted"), 2.0);
        EXPECT_EQ(r.scalar("hops_launched_midair"), 2.0) << "speed " << speed << ", b " << b << ", phase " << phase;
      }
}

// Two grains collide head-on above h0: sampled at every step over a window W around the
// collision, contacts / grains / t_c gives one collision per grain in W (rate x W = 1), to
// the step's share of the contact, 1/n_c (the count of steps in contact is t_c/dt +- 1).
// With h0 above both centres the same pair is a bed pair: no mid-air contact.
TEST(MidairCollisions, OneCollisionPerGrainInTheWindow) {
  for (double h0 : {0.0, 8.0}) {
    SimulationSetup setup = test::free_space(0.05, 0.7, 50.0);
    Grains g;
    g.add(1.0, 4.0, 6.0, 6.0, 1.0, 0.0, 0.0);
    g.add(1.0, 6.0, 6.0, 6.0, -1.0, 0.0, 0.0);
    Simulation sim(setup, std::move(g));
    sim.set_bed_height(h0);
    MidairCollisionCount count;
    const int steps = 2000;  // 2000 dt = 2 t_c: the grains meet after ~0.5 time units = 500 dt... within
    for (int k = 0; k < 2 * steps; ++k) {
      sim.step();
      count.sample(sim, h0);
    }
    RunRecord r;
    count.record(r);
    const double contacts = r.scalar("midair_contacts_counted");
    if (h0 > 7.0) {
      EXPECT_EQ(contacts, 0.0) << "both centres below h0";
      continue;
    }
    const double window = 2 * steps * sim.dt(), t_c = 0.05;
    // pairs x 2 grains / (2 grains x samples) / t_c x window = steps in contact x dt / t_c
    EXPECT_NEAR(2.0 * contacts / (2.0 * 2 * steps) / t_c * window, 1.0, 1.0 / 50.0 + 1e-9);
  }
}

}  // namespace
}  // namespace saltation
