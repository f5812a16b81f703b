// The saltation measurements (core/wind/flux.hpp): the flux and its dimensionless form in SI on
// configurations whose answer is known, the saturated-flux estimator on a synthetic series with
// known mean and correlation, the slice profiles' integrals, and the "saltation stopped" rule.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "run/observers.hpp"
#include "support/tolerances.hpp"
#include "units.hpp"
#include "wind/flux.hpp"
#include "wind/wind_field.hpp"

namespace saltation {
namespace {

using test::tolerance::eps;

Box box_2d(double length, double height) {
  Box b;
  b.dimension = 2;
  b.length = length, b.height = height, b.width = 1.3;
  return b;
}

// One grain of diameter D_mean at 1 m/s in a 2D box 75 D long: q = m v / (L W D^2) with the
// sphere mass rho_s pi D^3 / 6, and q~ = q / (rho_s sqrt((s-1) g D^3)), which in reduced units is
// sum m v / A / sqrt(s - 1). A handful of roundings on each side: 16 eps.
TEST(WindFlux, OneGrainInSI) {
  const Material m;
  const Box box = box_2d(75.0, 100.0);
  Grains g;
  g.add(1.0, 10.0, 20.0, 0.0, 1.0 / m.velocity_scale());
  const double D = m.diameter_mean_m;
  const double expected = m.grain_density * M_PI / 6.0 * D * D * D * 1.0 / (75.0 * 1.3 * D * D);
  const double q = flux(g, box, m);
  EXPECT_NEAR(q / expected, 1.0, 16 * eps);
  const double q_reduced = g.mass[0] * g.vx[0] / box.bed_area();
  EXPECT_NEAR(dimensionless_flux(q, m) / (q_reduced / std::sqrt(m.density_ratio() - 1.0)), 1.0, 16 * eps);
  // MODEL.md §5: one grain at 1 m/s is q~ ~ 2.5e-3 in this box (the stop floor's reference).
  EXPECT_NEAR(dimensionless_flux(q, m), 2.5e-3, 0.1e-3);
}

// An AR(1) series x_n = mu + rho (x_{n-1} - mu) + sigma e_n (rho = 0.9, 200 000 samples after a
// transient that starts 20 sigma_x off): its mean is mu, the standard error of a mean of n samples
// is sigma_x sqrt((1 + rho)/((1 - rho) n)) and tau_int = dt (1 + rho) / (2 (1 - rho)) = 9.5 dt.
// With 10 blocks the block standard deviation is itself uncertain by 1/sqrt(2 * 9) = 24%, so the
// error estimate must lie within a factor [0.4, 1.6] of the true one (2.5 of its own sigmas);
// the mean must lie within 4 estimated errors of mu (a 4-sigma event fails 1 run in 16 000 — the
// seed is fixed, so the test is deterministic). tau_int, summed over the positive part of the
// autocorrelation of 200 000 samples, is good to ~5%: +-15% accepted.
TEST(WindFlux, SaturatedFluxOfACorrelatedSeries) {
  const double mu = 0.02, rho = 0.9, sigma = 1e-3, dt = 0.01;
  const double sigma_x = sigma / std::sqrt(1.0 - rho * rho);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> t, q;
  double x = mu + 20.0 * sigma_x;
  for (int n = 0; n < 202000; ++n) {
    t.push_back(n * dt), q.push_back(x);
    x = mu + rho * (x - mu) + noise(rng);
  }
  const SaturatedFlux s = saturated_flux(t, q, 20.0);  // the transient decays as 0.9^n: gone after 2000
  const double true_error = sigma_x * std::sqrt((1.0 + rho) / ((1.0 - rho) * static_cast<double>(s.samples)));
  EXPECT_EQ(s.blocks, 10u);
  EXPECT_NEAR(s.mean, mu, 4.0 * s.error);
  EXPECT_GT(s.error, 0.4 * true_error);
  EXPECT_LT(s.error, 1.6 * true_error);
  EXPECT_NEAR(s.correlation_time / (9.5 * dt), 1.0, 0.15);
  EXPECT_TRUE(s.reliable);
  // A series whose blocks are shorter than 5 tau_int is flagged.
  const std::vector<double> short_t(t.begin(), t.begin() + 2200), short_q(q.begin(), q.begin() + 2200);
  EXPECT_FALSE(saturated_flux(short_t, short_q, 20.0).reliable);
  EXPECT_THROW(saturated_flux(t, q, 20.0, 5), std::invalid_argument);
}

// Slice profiles: a lattice of unit grains fills pi/4 of each 2D slice (great circles over the
// slab area), exactly up to the sums' round-off; grains moving at v in one slice give mean_vx = v
// there, and flux = concentration x mean_vx in each slice; the flux profile integrates to q and the momentum transfer to the total drag over A
// (the sums of a few hundred terms in another order: 1e-13).
TEST(WindFlux, SliceProfilesIntegrateToTheTotals) {
  const Material m;
  const Box box = box_2d(20.0, 40.0);
  Grains g;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 20; ++i) g.add(1.0, i + 0.5, j + 0.5, 0.0);
  for (int i = 0; i < 10; ++i) g.add(1.0, 2.0 * i + 0.5, 10.2, 0.0, 5.0);
  for (int i = 0; i < 5; ++i) g.add(1.1, 4.0 * i + 0.5, 14.7, 0.0, 9.0, 1.0);
  WindSetup w;
  w.shields = 0.1;
  WindField wind(w, m, box);
  wind.initialise(g);
  const SliceProfiles p = slice_profiles(g, box, m, 1.0, &wind);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(p.packing_fraction[k], M_PI / 4.0, 1e-13) << "slice " << k;
  EXPECT_NEAR(p.mean_vx[10] / (5.0 * m.velocity_scale()), 1.0, 1e-13);
  // The concentration is the slice's grain mass over A x slice, and flux = c <v_x> in every slice.
  double mass_10 = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) mass_10 += g.y[i] >= 10.0 && g.y[i] < 11.0 ? g.mass[i] : 0.0;
  const double slice_m3 = box.bed_area() * m.diameter_mean_m * m.diameter_mean_m * m.diameter_mean_m;
  EXPECT_NEAR(p.concentration[10] / (mass_10 * m.mass_scale() / slice_m3), 1.0, 1e-13);
  for (std::size_t k = 0; k < p.y_D.size(); ++k) EXPECT_NEAR(p.flux[k], p.concentration[k] * p.mean_vx[k], 1e-12 * std::abs(p.flux[k]));
  double q = 0.0, transfer = 0.0, drag = 0.0;
  for (std::size_t k = 0; k < p.y_D.size(); ++k)
    q += p.flux[k] * p.slice_D * m.diameter_mean_m, transfer += p.momentum_transfer[k] * p.slice_D * m.diameter_mean_m;
  for (std::size_t i = 0; i < g.size(); ++i) drag += wind.drag_x(g, i);
  const double drag_si = drag * m.mass_scale() * m.gravity / (box.bed_area() * m.diameter_mean_m * m.diameter_mean_m);
  EXPECT_NEAR(q / flux(g, box, m), 1.0, 1e-13);
  EXPECT_NEAR(transfer / drag_si, 1.0, 1e-13);
  EXPECT_GT(transfer, 0.0) << "grains slower than the wind take momentum from it";
  EXPECT_NEAR(p.wind[20] / (wind.wind_at(20.5) * m.velocity_scale()), 1.0, 1e-15);
}

// The stop test's airborne flux: only grains whose centre is above the height count, so that a
// creeping bed (every surface grain at 0.01 sqrt(gD)) carries q but no airborne flux.
TEST(WindFlux, FluxAboveAHeightCountsOnlyTheGrainsAboveIt) {
  const Material m;
  const Box box = box_2d(20.0, 40.0);
  Grains g;
  for (int i = 0; i < 20; ++i) g.add(1.0, i + 0.5, 3.5, 0.0, 0.01);
  EXPECT_GT(flux(g, box, m), 0.0);
  EXPECT_EQ(flux_above(g, 4.0, box.bed_area(), m), 0.0);
  g.add(1.0, 3.0, 12.0, 0.0, 5.0);
  const double one = g.mass.back() * 5.0 / box.bed_area() * m.grain_density * m.diameter_mean_m * m.velocity_scale();
  EXPECT_NEAR(flux_above(g, 4.0, box.bed_area(), m) / one, 1.0, 1e-15);
  EXPECT_NEAR(flux_above(g, -1.0, box.bed_area(), m) / flux(g, box, m), 1.0, 1e-14) << "below every grain: q itself";
}

// Saltation has stopped once q~ has stayed below the floor for the hold time; a burst above the
// floor restarts the clock, and the reported time is the start of the quiet interval.
TEST(WindFlux, SaltationStopNeedsAQuietInterval) {
  SaltationStop stop(1e-4, 0.5);
  auto t = [](int n) { return 0.01 * n; };  // samples every 0.01 s
  int n = 0;
  for (; n < 300; ++n) EXPECT_FALSE(stop.feed(t(n), 0.01));
  for (; n < 330; ++n) EXPECT_FALSE(stop.feed(t(n), 0.0));  // quiet for 0.3 s only
  EXPECT_FALSE(stop.feed(t(n++), 2e-4));                     // a last grain in flight
  const int quiet_from = n;
  for (; n < quiet_from + 49; ++n) EXPECT_FALSE(stop.feed(t(n), 5e-5)) << "n = " << n;
  for (n = quiet_from + 51; n < quiet_from + 100; ++n) EXPECT_TRUE(stop.feed(t(n), 0.0)) << "n = " << n;
  EXPECT_EQ(stop.stopped_since(), t(quiet_from));
}

}  // namespace
}  // namespace saltation

namespace saltation {
namespace {

// The flux series' checkpoint state with and without the airborne column ([measure]
// flux_above_bed_D): what is restored is given back whole, a state of another shape is refused.
TEST(WindFlux, FluxSeriesStateKeepsTheAirborneColumn) {
  const std::vector<double> stop = {0.0, 0.0, -1.0};  // SaltationStop: below, stopped, since
  std::vector<double> plain = stop, airborne = stop;
  plain.insert(plain.end(), {2.0, 0.0, 0.01, 1e-3, 2e-3});
  airborne.insert(airborne.end(), {2.0, 0.0, 0.01, 1e-3, 2e-3, 0.0, 5e-4});
  for (const auto& s : {plain, airborne}) {
    FluxSeries f;
    f.restore(s);
    EXPECT_EQ(f.state(), s);
  }
  std::vector<double> odd = airborne;
  odd.push_back(1.0);
  FluxSeries f;
  EXPECT_THROW(f.restore(odd), std::runtime_error);
}

}  // namespace
}  // namespace saltation
