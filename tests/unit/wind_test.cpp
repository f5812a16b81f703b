// The wind (core/wind/): Cheng's drag against its asymptotes and against the SI formula, the
// terminal velocity of a falling grain, the Ungar-Haff feedback (the log law to round-off when no
// grain takes stress, a slower wind near the bed and the slope u*/kappa above the grains when
// some do, the relaxation's lag), the bed height of a settled bed, bit-identical checkpoints and
// the errors a bad wind setup gives.
#include <gtest/gtest.h>

#include "support/same_grains.hpp"
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "bed.hpp"
#include "threads.hpp"
#include "simulation.hpp"
#include "support/temp_dir.hpp"
#include "support/tolerances.hpp"
#include "support/wind_beds.hpp"
#include "units.hpp"
#include "wind/bed_height.hpp"
#include "wind/drag.hpp"
#include "wind/slice_sums.hpp"
#include "wind/wind_field.hpp"
#include "wind/wind_profile.hpp"
#include "turbulence/turbulence_field.hpp"

namespace saltation {
namespace {

using test::box_2d;
using test::lattice_bed;
using test::small_bed_2d;
using test::wind_with_shields;
using test::tolerance::eps;

using test::num;

// SI drag coefficient, written out from eq. 2.37 independently of core/wind/drag.hpp.
double cheng_si(double reynolds) { return std::pow(std::pow(32.0 / reynolds, 2.0 / 3.0) + 1.0, 1.5); }

// --- Drag -------------------------------------------------------------------------------------

// Stokes limit: C_d Re / 32 = (1 + y)^{3/2} with y = (Re/32)^{2/3} -> 1. The binomial series
// 1 + (3/2) y + (3/8) y^2 - (1/16) y^3 + ... alternates with shrinking terms after the second for
// y < 1, so 0 <= C_d Re/32 - (1 + 1.5 y) <= 0.375 y^2: an exact bound, checked with 8 eps of
// round-off (pow twice, a product and a quotient) on top.
TEST(WindDrag, ChengStokesLimit) {
  for (double re : {1e-8, 1e-6, 1e-4, 1e-2, 1e-1}) {
    const double y = std::pow(re / 32.0, 2.0 / 3.0);
    const double r = cheng_drag_coefficient(re) * re / 32.0 - (1.0 + 1.5 * y);
    EXPECT_GE(r, -8 * eps) << "Re = " << re;
    EXPECT_LE(r, 0.375 * y * y + 8 * eps) << "Re = " << re;
  }
  EXPECT_NEAR(cheng_drag_coefficient(1e-8) * 1e-8 / 32.0, 1.0, 1e-5);  // C_d -> 32/Re
}

// Newton limit: C_d = (1 + x)^{3/2} with x = (32/Re)^{2/3} -> 0, the same series and bound.
TEST(WindDrag, ChengHighReynoldsLimit) {
  for (double re : {1e3, 1e4, 1e6, 1e8, 1e10}) {
    const double x = std::pow(32.0 / re, 2.0 / 3.0);
    const double r = cheng_drag_coefficient(re) - (1.0 + 1.5 * x);
    EXPECT_GE(r, -8 * eps) << "Re = " << re;
    EXPECT_LE(r, 0.375 * x * x + 8 * eps) << "Re = " << re;
  }
  EXPECT_NEAR(cheng_drag_coefficient(1e10), 1.0, 1e-5);  // C_d -> 1
}

// The kernel's cube root (Newton steps, drag.hpp) against std::cbrt over 60 decades: 4 eps is
// the last Newton step's rounding (a few multiplications, each 0.5 eps, amplified by the step's
// factor (4 - q y^3)/3 ~ 1) plus the final q y^2.
TEST(WindDrag, CubeRootToRoundOff) {
  EXPECT_EQ(cube_root(0.0), 0.0);
  double worst = 0.0;
  for (double q = 1e-30; q < 1e30; q *= 1.0123) worst = std::max(worst, std::abs(cube_root(q) / std::cbrt(q) - 1.0));
  EXPECT_LE(worst, 4 * eps);
  RecordProperty("worst_relative_error", num(worst));
}

// The kernel's factored form k d^2 (A + w^{2/3})^{3/2} equals k d^2 C_d(Re) w with C_d from
// eq. 2.37 over Re from 1e-6 to 1e5: both forms are a handful of roundings of the same exact
// number (pow is within 1 ulp, the cube root within 4 eps), so 32 eps covers them.
TEST(WindDrag, KernelEqualsTheFormula) {
  const DragLaw law = DragLaw::from(Material{});
  for (double w = 1e-6; w < 2e5; w *= 1.37) {
    const double d = 1.3;
    const double direct = law.prefactor * d * d * cheng_drag_coefficient(law.reynolds_per_speed * w) * w;
    EXPECT_NEAR(law.factor(d, w * w) / direct, 1.0, 32 * eps) << "w = " << w;
  }
}

// A grain at rest in a uniform wind U = 5 m/s: F = +(pi D^2/8) rho_a C_d U^2 along the wind
// (v_r = -U x^, so F = -(...) |v_r| v_r points downwind), computed in SI from eqs. 2.36-2.38
// and compared with the reduced kernel times the force unit rho_s D^3 g. The two differ only by
// the unit conversions' and pow's roundings: 64 eps.
TEST(WindDrag, GrainAtRestInAUniformWind) {
  const Material m;
  const DragLaw law = DragLaw::from(m);
  const double u = 5.0, diameter = 1.2 * m.diameter_mean_m;
  const double re = m.air_density * u * m.diameter_mean_m / m.air_viscosity;  // D_mean in Re
  const double expected = M_PI * diameter * diameter / 8.0 * m.air_density * cheng_si(re) * u * u;
  const double w = u / m.velocity_scale();  // reduced relative speed; v_r,x = -w
  const double reduced = -law.factor(1.2, w * w) * (-w);
  const double newton = reduced * m.mass_scale() * m.gravity;
  EXPECT_GT(newton, 0.0) << "the drag must push a resting grain downwind";
  EXPECT_NEAR(newton / expected, 1.0, 64 * eps) << "got " << newton << " N, expected " << expected << " N";
}

// A grain falling in still air reaches the speed at which drag balances its buoyant weight,
//     m g (1 - rho_a/rho_s) = (pi D^2/8) rho_a C_d(Re) v_t^2,
// solved here by bisection in SI. The simulated grain starts at rest; near v_t the speed relaxes
// at the rate (dlnF/dlnv) g'/v_t ~ 1.4 g'/v_t, so after 25 v_t/g' the transient is e^-35 ~ 1e-15
// of v_t. Velocity Verlet's fixed point is exactly F(v) = m g' (the forces are steady there), so
// what remains is the kernel's round-off (~1e-15 in F, 1e-15 in v): 1e-10 has a wide margin yet
// catches any error of the drag law, the reduced units or the buoyancy (4.4e-4).
TEST(WindDrag, TerminalVelocityInStillAir) {
  const Material m;
  const double d = m.diameter_mean_m, g = m.gravity * (1.0 - m.air_density / m.grain_density);
  const double weight = m.grain_density * M_PI / 6.0 * d * d * d * g;
  auto excess = [&](double v) {
    const double re = m.air_density * v * d / m.air_viscosity;
    return weight - M_PI * d * d / 8.0 * m.air_density * cheng_si(re) * v * v;
  };
  double lo = 0.0, hi = 100.0;  // m/s; excess(lo) > 0 > excess(hi)
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) (excess(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
  const double v_terminal = 0.5 * (lo + hi) / m.velocity_scale();  // reduced

  const double t_end = 25.0 * v_terminal / m.reduced_gravity();
  SimulationSetup s;
  s.box = box_2d(4.0, v_terminal * t_end + 100.0);
  s.contact.contact_time = 1.0;  // no contact ever happens: a long step
  s.gravity = m.reduced_gravity();
  Grains grain;
  grain.add(1.0, 2.0, s.box.height - 10.0, 0.0);
  Simulation sim(s, std::move(grain));
  sim.add_field(std::make_unique<WindField>(wind_with_shields(0.0), m, s.box));
  sim.run(static_cast<std::uint64_t>(std::ceil(t_end / sim.dt())));
  ASSERT_GT(sim.grains().y[0], 1.0) << "the grain reached the floor: the box is too short for the test";
  EXPECT_NEAR(-sim.grains().vy[0] / v_terminal, 1.0, 1e-10)
      << "v_t = " << v_terminal * m.velocity_scale() << " m/s expected, got "
      << -sim.grains().vy[0] * m.velocity_scale() << " m/s";
  RecordProperty("terminal_velocity_m_s", num(v_terminal * m.velocity_scale()));
}

// The field applies the kernel with the wind at the grain: at a node, with the feedback off, the
// wind is the log law, and a resting grain there feels F_x = k d^2 C_d u^2 > 0 (4 eps: the
// expected value takes the same kernel, the log law two roundings apart). A rising grain feels a
// downward drag unless the drag is x-only, which drops it exactly. The lift (eq. 2.39) on a
// resting grain half-way between two nodes, where the linear profile's du/dy is the nodes'
// difference, is (pi D^3/8) rho_a 0.425 C_d 2 u du/dy upward: from the SI formula with du/dy
// taken from the same two node values, 64 eps (pow against the kernel, <= 32 eps as above, the
// mid-point value and the unit conversions, a few eps each).
TEST(WindDrag, FieldAppliesDragAndLiftAtTheGrain) {
  const Material m;
  const Box box = box_2d(20.0, 60.0);
  for (int variant = 0; variant < 3; ++variant) {  // full drag, x-only drag, full drag + lift
    WindSetup w = wind_with_shields(0.1);
    w.feedback = false;
    w.drag_x_only = variant == 1;
    w.lift = variant == 2;
    w.log_interpolation = false;  // the lift's reference below takes u and du/dy linear between nodes
    WindField wind(w, m, box);
    Grains g = lattice_bed(box.length, 4);
    const std::size_t resting = g.size();
    g.add(1.0, 3.0, 10.0, 0.0);                  // at rest at the node y = 10
    g.add(1.0, 7.0, 10.0, 0.0, 0.0, 2.0, 0.0);   // rising
    g.add(1.0, 11.0, 10.5, 0.0);                 // at rest between nodes 10 and 11
    wind.add_forces(g, box, 0.0);
    ASSERT_EQ(wind.bed_height(), 4.0);
    const double u = wind.profile().log_law(10.0, 4.0);
    const double fx = wind.drag_law().factor(1.0, u * u) * u;
    EXPECT_GT(g.fx[resting], 0.0);
    EXPECT_NEAR(g.fx[resting] / fx, 1.0, 4 * eps) << "variant " << variant;
    if (variant == 1) {
      EXPECT_EQ(g.fy[resting + 1], 0.0) << "x-only drag has no vertical part";
    } else {
      EXPECT_LT(g.fy[resting + 1], 0.0) << "drag must brake a rising grain";
    }
    if (variant != 2) {
      EXPECT_EQ(g.fy[resting + 2], 0.0) << "no lift without lift";
    } else {
      const double u10 = wind.profile().velocity()[10], u11 = wind.profile().velocity()[11];
      const double u_mid = 0.5 * (u10 + u11), shear = u11 - u10;  // reduced
      const double v = m.velocity_scale(), D = m.diameter_mean_m;
      const double re = m.air_density * u_mid * v * D / m.air_viscosity;
      const double lift_si = M_PI * D * D * D / 8.0 * m.air_density * 0.425 * cheng_si(re) * 2.0 * (u_mid * v) *
                             (shear * v / D);
      const double lift = g.fy[resting + 2] * m.mass_scale() * m.gravity;
      EXPECT_GT(lift, 0.0);
      EXPECT_NEAR(lift / lift_si, 1.0, 64 * eps);
    }
  }
}

// In 3D the drag acts on the whole relative velocity, spanwise too: F = -k(|v_r|) v_r with
// |v_r|^2 = (v_x - u)^2 + v_y^2 + v_z^2. (In 2D v_z = 0, and the kernel leaves those terms out; a
// 3D scene given the 2D kernel would show f_z = 0 and a k without v_z^2.) The kernel and the
// formula are the same expressions, so they agree to a few ulps.
TEST(WindDrag, SpanwiseMotionIsDraggedIn3D) {
  const Material m;
  Box box = box_2d(20.0, 60.0);
  box.dimension = 3, box.width = 6.0;
  WindSetup w = wind_with_shields(0.1);
  w.feedback = false;
  WindField wind(w, m, box);
  Grains g = lattice_bed(box.length, 4);
  const std::size_t flyer = g.size();
  g.add(1.0, 3.0, 10.0, 2.0, 0.0, 0.0, 3.0);  // at the node y = 10, moving spanwise at 3 sqrt(g D)
  wind.add_forces(g, box, 0.0);
  ASSERT_EQ(wind.bed_height(), 4.0);
  const double u = wind.profile().log_law(10.0, 4.0);
  const double k = wind.drag_law().factor(1.0, u * u + 9.0);
  EXPECT_NEAR(g.fx[flyer] / (k * u), 1.0, 4 * eps);
  EXPECT_NEAR(g.fz[flyer] / (-k * 3.0), 1.0, 4 * eps);
}

// The drag, the binning and the profile do not depend on the number of threads (threads.hpp):
// the same grains on 1 and 2 threads give the same forces and the same profile, to the bit.
// The test lowers parallel_threshold() to 0 so that 2 threads do split the work; 2333 grains, odd,
// so that the threads' blocks and the SIMD remainder both have odd sizes. On the thesis' grid
// and on a grid of D/4, whose bed spans more slices than the binning's SIMD windows.
TEST(WindDrag, ResultsDoNotDependOnTheThreadCount) {
  const Material m;
  const Box box = box_2d(30.0, 60.0);
  WindSetup w = wind_with_shields(0.1);
  w.lift = true;
  w.initial_sweeps = 20;  // a short start: the test is about the arithmetic, not the fixed point
  auto run = [&](int threads, double grid) {
    omp_set_num_threads(threads);
    w.grid_D = grid;
    Grains g;
    for (int i = 0; i < 2333; ++i)
      g.add(0.8 + 0.0001 * i, 0.0129 * i, 0.5 + 0.03 * (i % 333), 0.0, 0.01 * (i % 17), 0.02 * (i % 5));
    WindField wind(w, m, box);
    for (int k = 0; k < 20; ++k) wind.add_forces(g, box, 0.0);
    return std::pair{g.fx, wind.state()};
  };
  const std::size_t threshold_before = parallel_threshold();
  parallel_threshold() = 0;
  for (const double grid : {1.0, 0.25}) {
    const auto one = run(1, grid), two = run(2, grid);
    EXPECT_EQ(one.first, two.first) << "grid_D = " << grid;
    EXPECT_EQ(one.second, two.second) << "grid_D = " << grid;
  }
  parallel_threshold() = threshold_before;
  omp_set_num_threads(1);
}

// --- The feedback ----------------------------------------------------------------------------

// With no grain stress the solver is the law of the wall to round-off: (i) the profile alone, at
// an h0 between nodes, after many updates; (ii) the field over a resting lattice (h0 = 4, every
// centre below it), whose initial profile needs one sweep and which stays bit for bit the same
// step after step. 4 eps: the test's (u*/kappa) ln(...) and the solver's (u* l)/kappa are the
// same numbers rounded in a different order (one log, two products or quotients).
TEST(WindFeedback, LogLawExactWithoutGrainStress) {
  const Material m;
  const double u_star = m.shear_velocity_from_shields(0.1) / m.velocity_scale(), y0 = 1.0 / 30.0;
  auto log_law = [&](double y, double h0) { return y > h0 ? u_star / 0.4 * std::log((y - h0 + y0) / y0) : 0.0; };
  auto worst_error = [&](const std::vector<double>& u, double h0) {
    double worst = 0.0;
    for (std::size_t j = 0; j < u.size(); ++j) {
      const double exact = log_law(static_cast<double>(j), h0);
      worst = std::max(worst, exact == 0.0 ? std::abs(u[j]) : std::abs(u[j] / exact - 1.0));
    }
    return worst;
  };
  WindProfile p(80.0, u_star, 0.4, y0, 1.0 / m.density_ratio());
  p.relax(3.37, 26.0, 0.0);  // the target itself, integrated from the new h0
  for (int k = 0; k < 100; ++k) p.relax(3.37, 26.0, std::pow(0.99, 4));
  EXPECT_LE(worst_error(p.velocity(), 3.37), 4 * eps) << "the profile alone, h0 = 3.37";

  const Box box = box_2d(20.0, 80.0);
  WindField wind(wind_with_shields(0.1), m, box);
  Grains g = lattice_bed(box.length, 4);
  EXPECT_EQ(wind.initialise(g), 1u) << "with no grain stress the log law is already stationary";
  ASSERT_EQ(wind.bed_height(), 4.0);
  EXPECT_LE(worst_error(wind.profile().velocity(), 4.0), 4 * eps) << "initial profile over a resting lattice";
  const std::vector<double> initial = wind.profile().velocity();
  for (int step = 0; step < 200; ++step) wind.add_forces(g, box, 0.0);
  EXPECT_EQ(wind.profile().velocity(), initial) << "200 steps without grain stress changed the profile";
}

// Grains in the wind take momentum from it: 6 grains from 1 to 11 D above the bed, moving
// downwind at 70% of the log-law wind at their height, so that they take a part of the stress
// (grains at rest in mid-air take all of it, and the sweeps then oscillate instead of converging:
// u_tau = u* sqrt(1 - tau_g/tau_b) is infinitely steep at tau_g = tau_b).
// The initial profile (drag and profile iterated together) is slower than the log law through
// the layer, while above the highest grain, where tau_g = 0, its slope in ln(y - h0 + y0) is
// u*/kappa again (Fig. 2.13a). The iteration stops once a sweep changes u by < 1e-12 u*, i.e.
// (sweep weight 0.01) once u is within ~1e-10 u* of its target; the target's slope above the
// grains is exact, so 1e-9 u* bounds the slope error over any two nodes. The grain stress at h0
// equals the grains' drag (by the current profile) over A to the same 1e-9 (relative).
TEST(WindFeedback, GrainsSlowTheWindBelowAndKeepTheSlopeAbove) {
  const Material m;
  const Box box = box_2d(20.0, 80.0);
  WindField wind(wind_with_shields(0.1), m, box);
  Grains g = lattice_bed(box.length, 4);
  for (int i = 0; i < 6; ++i) {
    const double y = 5.0 + 2.0 * i;  // 5 to 15
    g.add(1.0, 3.0 * i + 1.0, y, 0.0, 0.7 * wind.profile().log_law(y, 4.0));
  }
  const std::size_t sweeps = wind.initialise(g);
  EXPECT_LT(sweeps, 100000u) << "the initial iteration did not converge";
  const WindProfile& p = wind.profile();
  const double h0 = p.bed_height(), u_star = p.shear_velocity();
  ASSERT_EQ(h0, 4.0);
  for (int j = 6; j <= 15; ++j)
    EXPECT_LT(p.velocity()[j], 0.95 * p.log_law(j, h0)) << "node " << j << ": the grains should slow the wind";
  const double l16 = std::log((16.0 - h0 + 1.0 / 30) * 30.0);
  for (int j = 17; j < 80; ++j) {
    const double lj = std::log((j - h0 + 1.0 / 30) * 30.0);
    EXPECT_NEAR(p.velocity()[j] - p.velocity()[16], u_star / 0.4 * (lj - l16), 1e-9 * u_star) << "node " << j;
  }
  double drag = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) drag += wind.drag_x(g, i);
  EXPECT_NEAR(p.grain_stress()[5] / (drag / box.bed_area()), 1.0, 1e-9);
  const double tau_b = u_star * u_star / m.density_ratio();
  RecordProperty("initial_sweeps", num(sweeps));
  RecordProperty("initial_residual", num(wind.initial_residual()));
  RecordProperty("grain_stress_over_total", num(p.grain_stress()[5] / tau_b));
  RecordProperty("u_over_log_law_at_6D", num(p.velocity()[6] / p.log_law(6, h0)));
}

// The relaxation's lag (eq. 2.35): with the grain stress held fixed, after k steps of 4 sweeps
// the profile has moved by 1 - 0.99^(4k) of the way to its target, at every node (63% after 25
// steps), and one update equals four explicit sweeps u <- 0.99 u + 0.01 U. Each update rounds
// every node once or twice (eps |u|), so after k updates the error is below 4 k eps max|u|.
TEST(WindFeedback, RelaxationLagsByTheStatedFactor) {
  const double u_star = 10.0, area = 26.0, h0 = 2.5, keep = std::pow(0.99, 4);
  WindProfile relaxed(40.0, u_star, 0.4, 1.0 / 30.0, 1.0 / 2257.0), target = relaxed;
  for (WindProfile* p : {&relaxed, &target}) {
    p->set_log_law(h0);
    for (int k = 3; k < 9; ++k) p->add_drag(static_cast<std::size_t>(k), 0.2);  // grains pulled downwind
  }
  target.relax(h0, area, 0.0);  // keep = 0: the target itself
  const std::vector<double> u0 = relaxed.velocity(), U = target.velocity();
  std::vector<double> explicit_sweeps = u0;
  double scale = 0.0, full = 0.0;
  for (std::size_t j = 0; j < U.size(); ++j) scale = std::max(scale, std::abs(u0[j])), full = std::max(full, std::abs(U[j] - u0[j]));
  ASSERT_GT(full, 0.1 * u_star) << "the fixed stress should move the profile noticeably";
  for (int step = 1; step <= 100; ++step) {
    relaxed.relax(h0, area, keep);
    for (int sweep = 0; sweep < 4; ++sweep)
      for (std::size_t j = 0; j < U.size(); ++j) explicit_sweeps[j] = 0.99 * explicit_sweeps[j] + 0.01 * U[j];
    if (step != 1 && step != 10 && step != 25 && step != 100) continue;
    const double moved = 1.0 - std::pow(0.99, 4 * step), tolerance = 4 * step * eps * scale;
    for (std::size_t j = 0; j < U.size(); ++j) {
      EXPECT_NEAR(relaxed.velocity()[j] - u0[j], moved * (U[j] - u0[j]), tolerance) << "step " << step << " node " << j;
      EXPECT_NEAR(relaxed.velocity()[j], explicit_sweeps[j], tolerance) << "step " << step << " node " << j;
    }
  }
  EXPECT_NEAR(1.0 - std::pow(0.99, 100), 0.634, 0.001);  // the stated 63% after 25 steps
}

// --- The bed height --------------------------------------------------------------------------

// The bed surface: the mean, over columns 1.5 D wide, of the highest grain top in the column.
double surface_height(const Grains& g, const Box& box) {
  const int columns = static_cast<int>(box.length / 1.5);
  std::vector<double> top(columns, 0.0);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const int c = std::min(columns - 1, static_cast<int>(g.x[i] / box.length * columns));
    top[c] = std::max(top[c], g.y[i] + g.radius[i]);
  }
  double sum = 0.0;
  for (double t : top) sum += t;
  return sum / columns;
}

// On a settled 2D bed (180 grains, 30 D long) the packing rule must find the surface: within
// 1 D of "the highest grain tops minus half a diameter" (MODEL.md's expectation). Tolerance 1 D:
// the top layer is one diameter thick and rough, and the slices are 1 D thick; a rule a layer
// off fails. Measured over six seeds (2D, and 3D on 8 x 8 D): h0 lies 0.02-0.13 D below the
// surface in 2D and 0.3-0.4 D in 3D, i.e. at the level of the highest centres: counted by
// centres, a slice stays near the bulk value up to them. So a bed at rest has (nearly) no centre
// above h0 and takes (nearly) no wind.
// The thesis' wind-threshold rule puts h0 on the node below the grains that absorb the wind's
// stress: by its definition the first node above h0 exceeds 0.1 u* and every node at or below
// is 0; it lies in the top 2.5 D of the bed (measured 1.9-2.0 D below the surface in 2D and
// 1.4-1.7 D in 3D over six seeds: the top two layers take the stress; nodes are 1 D apart).
// The grain stress and the volumes per slice are sums in the order slice_sums.hpp fixes: lane
// i mod 8 in index order below dense_slices, one sum in index order above, the lanes combined as a
// pairwise tree. Whatever the number of SIMD windows the binning uses (0: one by one), every sum
// equals that order written out plainly, to the last bit: the windows are a way of computing the
// same sums, not other sums. Grains crowd the bed's slices (as in a run), some fly up to slice
// 90, and 1,003 grains leave a partial pack of eight. With a window that missed a grain, added one
// twice or took a lane out of order the sums would differ (additions of these values do not
// commute to the bit).
TEST(WindSlices, EveryWayOfBinningGivesTheSameSumsToTheLastBit) {
  const std::size_t n = 1003, slices = 100;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::uint32_t> slice(n);
  std::vector<double> drag(n), radius(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double y = unit(rng) < 0.9 ? 12.0 * unit(rng) : 12.0 + 78.0 * unit(rng);
    slice[i] = static_cast<std::uint32_t>(y);
    drag[i] = (unit(rng) - 0.3) * std::pow(10.0, 4.0 * unit(rng) - 2.0);
    radius[i] = 0.4 + 0.2 * unit(rng);
  }
  for (const double a : {1.0, 0.0}) {  // spheres, disks
    const double b = 1.0 - a;
    // The order written out: per slice, per lane, in index order from +0.0.
    std::vector<double> drag_lane(slices * 8, 0.0), volume_lane(slices * 8, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t lane = slice[i] < dense_slices ? i % 8 : 0;
      drag_lane[8 * slice[i] + lane] += drag[i];
      double& volume = volume_lane[8 * slice[i] + lane];
      volume = std::fma(radius[i] * radius[i], std::fma(a, radius[i], b), volume);  // one rounding, as documented
    }
    const auto tree = [](const double* l) { return ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7])); };
    for (std::size_t windows = 0; windows <= dense_slices / slice_lanes; ++windows) {
      std::vector<double> partial(slice_slots(slices), 0.0);
      add_to_slices<true>(slice.data(), drag.data(), radius.data(), a, b, n, slices, windows, partial.data());
      for (std::size_t k = 0; k < slices; ++k) {
        const double drag_sum = k < dense_slices ? tree(&drag_lane[8 * k]) : drag_lane[8 * k];
        const double volume_sum = k < dense_slices ? tree(&volume_lane[8 * k]) : volume_lane[8 * k];
        ASSERT_EQ(slice_total(partial.data(), k, 0), drag_sum) << "drag, slice " << k << ", windows " << windows;
        ASSERT_EQ(slice_total(partial.data(), k, 1), volume_sum) << "volume, slice " << k << ", windows " << windows;
      }
    }
  }
}

TEST(WindBedHeight, NearTheSurfaceOfASettledBed) {
  test::TempDir store("wind-bed");
  SettleReport report;
  const BedRecipe recipe = small_bed_2d();
  const Grains g = settled_bed(recipe, {store.path()}, report);
  const Box& box = recipe.setup.box;
  const double surface = surface_height(g, box);
  const Material m;
  WindField packing(wind_with_shields(0.05), m, box);
  packing.initialise(g);
  EXPECT_NEAR(packing.bed_height(), surface - 0.5, 1.0) << "surface at " << surface;

  WindSetup thesis = wind_with_shields(0.05);
  thesis.bed_height_rule = BedHeightRule::wind_threshold;
  WindField threshold(thesis, m, box);
  threshold.initialise(g);
  const double h0 = threshold.bed_height(), u_star = threshold.shear_velocity();
  EXPECT_EQ(h0, std::floor(h0)) << "the thesis rule puts h0 on a node";
  EXPECT_GT(h0, surface - 2.5) << "surface at " << surface;
  EXPECT_LT(h0, surface) << "surface at " << surface;
  const auto node = static_cast<std::size_t>(h0);
  EXPECT_GT(threshold.profile().velocity()[node + 1], 0.1 * u_star);
  for (std::size_t j = 0; j <= node; ++j) EXPECT_EQ(threshold.profile().velocity()[j], 0.0) << "node " << j;
  RecordProperty("surface_D", num(surface));
  RecordProperty("h0_packing_D", num(packing.bed_height()));
  RecordProperty("h0_wind_threshold_D", num(threshold.bed_height()));
  RecordProperty("initial_sweeps_packing", num(packing.initial_sweeps_taken()));
  RecordProperty("initial_sweeps_threshold", num(threshold.initial_sweeps_taken()));
  RecordProperty("initial_residual_threshold", num(threshold.initial_residual()));
}

// The packing rule on hand-made slices: bulk = median of slices 1-3 (an odd slice does not move
// it), the highest crossing of half of it (a loose slice inside the bed does not stop it),
// interpolated between slice centres; no bed gives h0 = 0. The thesis rule takes the highest
// node of the run of sub-threshold nodes right above h0, and keeps h0 if there is none.
TEST(WindBedHeight, PackingRuleOnKnownSlices) {
  EXPECT_EQ(bed_height_from_packing({1.2, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0}, 0.5), 5.0);
  EXPECT_EQ(bed_height_from_packing({1.2, 1.0, 0.1, 1.0, 1.0, 0.25, 0.0}, 0.5), 4.5 + 0.5 / 0.75);
  EXPECT_EQ(bed_height_from_packing({0.0, 0.0, 0.0, 0.0, 0.0}, 0.5), 0.0);
  EXPECT_EQ(bed_height_from_wind({0, 0, 0.05, 0.08, 0.5, 1.0}, 1.0, 0.1), 3.0);
  EXPECT_EQ(bed_height_from_wind({0, 0, 0.5, 0.08, 0.5, 1.0}, 1.0, 0.1), 1.0);
}

// --- Checkpoints ---------------------------------------------------------------------------

// A run resumed from a state taken mid-way continues bit for bit: a settled bed, a few grains
// kicked into the wind at theta = 0.1 (so the feedback, h0 and the restitution classes all move),
// 10 steps, the state, 590 more; a second simulation restored from that state must end with the
// same grains and the same wind state, to the bit. For both bed-height rules, with lift, on the
// thesis' grid and on one of 0.3 D (whose node heights j 0.3 do not divide back to j exactly).
// A small 2D bed whose top grains are kicked into the wind at theta = 0.1 (a third of those above
// 4.5 D: a splash, so that the feedback, h0 and the restitution classes all move), with lift, the
// mid-air class's restitution apart from the bed's so that h0 matters to the contacts.
struct WindySplash {
  Grains bed;
  WindSetup wind;
  SimulationSetup setup;
};
WindySplash windy_splash(const std::string& store_name) {
  test::TempDir store(store_name);
  SettleReport report;
  const BedRecipe recipe = small_bed_2d();
  WindySplash s{settled_bed(recipe, {store.path()}, report), wind_with_shields(0.1), recipe.setup};
  for (std::size_t i = 0; i < s.bed.size(); ++i)
    if (s.bed.y[i] > 4.5 && i % 3 == 0) s.bed.vx[i] = 20.0, s.bed.vy[i] = 15.0;
  s.wind.lift = true;
  s.setup.contact.restitution_midair = 0.5;
  return s;
}

class WindCheckpoint : public ::testing::TestWithParam<std::tuple<BedHeightRule, double>> {};
std::string rule_name(BedHeightRule r) { return r == BedHeightRule::packing ? "packing" : "wind_threshold"; }

TEST_P(WindCheckpoint, RestoredRunIsBitIdentical) {
  WindySplash splash = windy_splash("wind-checkpoint");
  const Grains& bed = splash.bed;
  WindSetup& w = splash.wind;
  w.bed_height_rule = std::get<0>(GetParam());
  w.grid_D = std::get<1>(GetParam());
  const SimulationSetup& setup = splash.setup;
  const Material m;
  auto make = [&](Grains g) {
    auto sim = std::make_unique<Simulation>(setup, std::move(g));
    sim->add_field(std::make_unique<WindField>(w, m, setup.box));
    return sim;
  };
  auto wind_of = [](const Simulation& s) { return static_cast<const WindField*>(s.fields()[0].get()); };
  int h0_moves = 0;  // steps of the resumed stretch at which h0 changed
  auto run = [&](Simulation& s, int steps) {
    for (int k = 0; k < steps; ++k) {
      s.step();
      h0_moves += wind_of(s)->bed_height() != s.bed_height();
      s.set_bed_height(wind_of(s)->bed_height());  // the hook the scene runner provides
    }
  };
  // The state is taken early, while the splash still lifts h0 under the threshold rule (whose
  // h0 sits on the profile's nodes and moves a few times in the whole run).
  auto first = make(bed);
  run(*first, 10);
  const Simulation::State mid = first->state();
  h0_moves = 0;
  run(*first, 590);
  const int h0_moves_first = h0_moves;

  auto second = make(mid.grains);
  second->restore(mid);
  run(*second, 590);
  const Grains &a = first->grains(), &b = second->grains();
  test::expect_same_grains(a, b, "restored wind run", /*with_forces=*/true);
  EXPECT_EQ(first->fields()[0]->state(), second->fields()[0]->state());
  EXPECT_EQ(wind_of(*first)->bed_height(), wind_of(*second)->bed_height());
  EXPECT_NE(mid.field_states[0], first->fields()[0]->state()) << "the wind should have changed, or the test proves nothing";
  // Compared at every step, not only between the two ends: h0 can move and come back.
  EXPECT_GT(h0_moves_first, 0) << "h0 should have moved in the resumed stretch, or the test proves little";
}

INSTANTIATE_TEST_SUITE_P(BothRulesTwoGrids, WindCheckpoint,
                         ::testing::Combine(::testing::Values(BedHeightRule::packing, BedHeightRule::wind_threshold),
                                            ::testing::Values(1.0, 0.3)),
                         [](const ::testing::TestParamInfo<std::tuple<BedHeightRule, double>>& p) {
                           return rule_name(std::get<0>(p.param)) + (std::get<1>(p.param) == 1.0 ? "" : "_grid_0_3");
                         });

// --- A close fused with the next drift (Simulation::step(true)) ----------------------------

// The wind, which reads no force, is computed before the contacts and added by the close, which
// then also does the next step's half kick and drift (Simulation::step). The splash of the
// checkpoint test, 600 steps with the scene runner's hook, three ways: step() throughout; every
// step but each seventh and the last fused with the next drift, on 1 and 2 threads: the same
// grains, forces, wind and rebuilds to the bit (the same operations on the same numbers). While a
// drift is pending, the grains and the state are refused. The wind behind a wrapper that reads
// the forces (ForceField's default) keeps the field after the close and never fuses.
class ReadsTheForces : public ForceField {
 public:
  explicit ReadsTheForces(std::unique_ptr<WindField> wind) : wind_(std::move(wind)) {}
  std::string name() const override { return wind_->name(); }
  void add_forces(Grains& g, const Box& box, double time) override { wind_->add_forces(g, box, time); }
  const WindField& wind() const { return *wind_; }

 private:
  std::unique_ptr<WindField> wind_;
};

TEST(WindFusedSteps, FusedWithTheNextDriftIsBitForBitTheStepByStepRun) {
  const WindySplash splash = windy_splash("wind-fused");
  const Grains& bed = splash.bed;
  const WindSetup& w = splash.wind;
  const SimulationSetup& setup = splash.setup;
  const Material m;
  const int steps = 600;
  auto run = [&](bool fused, bool after_close) {
    auto sim = std::make_unique<Simulation>(setup, bed);
    auto wind = std::make_unique<WindField>(w, m, setup.box);
    const WindField* field = wind.get();
    if (after_close) sim->add_field(std::make_unique<ReadsTheForces>(std::move(wind)));
    else sim->add_field(std::move(wind));
    for (int k = 0; k < steps; ++k) {
      const bool drift_next = fused && k % 7 != 6 && k + 1 < steps;
      sim->step(drift_next);
      EXPECT_EQ(sim->drift_pending(), drift_next && !after_close) << "step " << k;
      if (k == 100 && sim->drift_pending()) {
        EXPECT_THROW(sim->grains(), std::logic_error);
        EXPECT_THROW(sim->state(), std::logic_error);
      }
      sim->set_bed_height(field->bed_height());  // the hook the scene runner provides
    }
    return std::make_pair(std::move(sim), field);
  };
  const std::size_t threshold_before = parallel_threshold();
  parallel_threshold() = 0;  // the small bed on two threads too
  omp_set_num_threads(1);
  const auto [by_steps, by_steps_wind] = run(false, false);
  EXPECT_GT(by_steps->neighbours().builds(), 5u) << "no rebuilds: the test would prove little";
  for (int threads = 1; threads <= 2; ++threads) {
    omp_set_num_threads(threads);
    const auto [fused, fused_wind] = run(true, false);
    const std::string what = "fused, " + std::to_string(threads) + " thread(s)";
    test::expect_same_grains(by_steps->grains(), fused->grains(), what, /*with_forces=*/true);
    EXPECT_EQ(by_steps_wind->state(), fused_wind->state()) << what;
    EXPECT_EQ(by_steps->neighbours().builds(), fused->neighbours().builds()) << what;
    EXPECT_EQ(by_steps->time(), fused->time()) << what;
    EXPECT_EQ(by_steps->lid_hits(), fused->lid_hits()) << what;
    EXPECT_EQ(by_steps->max_overlap_seen(), fused->max_overlap_seen()) << what;
  }
  omp_set_num_threads(1);
  run(true, true);  // never pending (checked in the loop)
  parallel_threshold() = threshold_before;
}

// The wind with a turbulence tracer before it, in the scene's order (run/scene_steps.cpp): neither
// reads the forces, so both come before the contacts, into cleared forces, and the steps fuse.
// The splash above, 600 steps, for both couplings (F = m a_t; u_t in the wind's drag), the tracer
// stepped every DEM step (update_t_eta = 0) and every few (the default's rule at a large <eps>):
//  - fused (every seventh step and the last not) on 1 and 2 threads against step() throughout:
//    the same grains, forces, tracer columns, wind and tracer states to the bit;
//  - the tracer columns, by grain id, against a tracer stepped on its own 600 times from the same
//    grains, and against the run with the wind after the close (a wrapper that reads the forces):
//    a tracer's numbers are Philox's of (step, id) and its (chi, u, a) depend on nothing else, so
//    a tracer that advanced twice, or not at all, in any step differs from both, whatever the
//    trajectories' round-off (the run after the close rounds the force sums otherwise).
std::vector<double> tracer_columns_by_id(const Grains& g, const TurbulenceField& t) {
  std::vector<std::size_t> columns{t.chi_column()};
  for (std::size_t c : t.velocity_columns()) columns.push_back(c);
  for (std::size_t c : t.acceleration_columns()) columns.push_back(c);
  std::vector<double> out;
  const std::vector<std::uint32_t> by_id = g.order_by_id();
  for (std::size_t c : columns)
    for (std::uint32_t i : by_id) out.push_back(g.column(c)[i]);
  return out;
}
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST(WindFusedSteps, WithTheTracerFusedIsBitForBitTheStepByStepRun) {
  const WindySplash splash = windy_splash("wind-tracer-fused");
  const Grains& bed = splash.bed;
  const WindSetup& w = splash.wind;
  const SimulationSetup& setup = splash.setup;
  const Material m;
  const int steps = 600;
  const std::uint64_t seed = 5;
  const std::size_t threshold_before = parallel_threshold();
  parallel_threshold() = 0;  // the small bed on two threads too
  for (const TurbulenceCoupling coupling : {TurbulenceCoupling::force, TurbulenceCoupling::drag}) {
    for (const double update_t_eta : {0.0, 0.01}) {
      TurbulenceSetup t;
      t.dissipation = 5.0;  // m^2/s^3: t_eta ~ 1.5 ms, a tracer step of the default every few DEM steps
      t.coupling = coupling;
      t.update_t_eta = update_t_eta;
      const TracerParameters p = TracerParameters::from(t, m, w.shear_velocity(m));
      const std::string what = std::string(coupling == TurbulenceCoupling::force ? "force" : "drag") +
                               (update_t_eta == 0.0 ? ", every step" : ", update_t_eta 0.01");
      struct Run {
        std::unique_ptr<Simulation> sim;
        const TurbulenceField* tracer;
        const WindField* wind;
      };
      auto run = [&](bool fused, bool after_close) {
        Run r{std::make_unique<Simulation>(setup, bed), nullptr, nullptr};
        auto tracer = std::make_unique<TurbulenceField>(t, p, r.sim->dt(), setup.box.dimension, seed);
        auto wind = std::make_unique<WindField>(w, m, setup.box);
        r.tracer = tracer.get(), r.wind = wind.get();
        r.sim->add_field(std::move(tracer));
        if (coupling == TurbulenceCoupling::drag) wind->add_fluctuation(r.tracer->velocity_columns());
        if (after_close) r.sim->add_field(std::make_unique<ReadsTheForces>(std::move(wind)));
        else r.sim->add_field(std::move(wind));
        for (int k = 0; k < steps; ++k) {
          const bool drift_next = fused && k % 7 != 6 && k + 1 < steps;
          r.sim->step(drift_next);
          EXPECT_EQ(r.sim->drift_pending(), drift_next && !after_close) << what << ", step " << k;
          r.sim->set_bed_height(r.wind->bed_height());  // the hook the scene runner provides
        }
        return r;
      };
      omp_set_num_threads(1);
      const Run by_steps = run(false, false);
      const std::uint64_t per_update = by_steps.tracer->steps_per_update();
      RecordProperty("steps_per_update_" + std::string(coupling == TurbulenceCoupling::force ? "force" : "drag") +
                         (update_t_eta == 0.0 ? "_every" : "_default"),
                     std::to_string(per_update));
      if (update_t_eta == 0.0) EXPECT_EQ(per_update, 1u) << what;
      else EXPECT_GT(per_update, 1u) << what << ": the tracer should hold its state between updates";
      EXPECT_LT(per_update, 60u) << what << ": too few tracer steps for the test to prove much";
      EXPECT_EQ(by_steps.tracer->steps(), static_cast<std::uint64_t>(steps)) << what;
      EXPECT_EQ(by_steps.tracer->updates(), steps / per_update) << what;
      EXPECT_GT(by_steps.sim->neighbours().builds(), 5u) << what << ": no rebuilds: the test would prove little";
      const std::vector<double> columns = tracer_columns_by_id(by_steps.sim->grains(), *by_steps.tracer);
      for (int threads = 1; threads <= 2; ++threads) {
        omp_set_num_threads(threads);
        const Run fused = run(true, false);
        const std::string how = what + ", fused, " + std::to_string(threads) + " thread(s)";
        test::expect_same_grains(by_steps.sim->grains(), fused.sim->grains(), how, /*with_forces=*/true);
        const Grains &a = by_steps.sim->grains(), &b = fused.sim->grains();
        for (std::size_t c = 0; c < a.columns().size(); ++c)
          EXPECT_TRUE(same_bits(a.column(c), b.column(c))) << how << ", column " << a.columns()[c].name;
        EXPECT_EQ(by_steps.tracer->state(), fused.tracer->state()) << how;
        EXPECT_EQ(by_steps.wind->state(), fused.wind->state()) << how;
        EXPECT_EQ(by_steps.sim->neighbours().builds(), fused.sim->neighbours().builds()) << how;
        EXPECT_EQ(by_steps.sim->time(), fused.sim->time()) << how;
      }
      omp_set_num_threads(1);
      // The tracer on its own, from the same grains: the start's draw, then one call a step.
      Grains alone = bed;
      TurbulenceField reference(t, p, by_steps.sim->dt(), setup.box.dimension, seed);
      reference.add_columns(alone);
      for (int k = 0; k <= steps; ++k) reference.add_forces(alone, setup.box, k * by_steps.sim->dt());
      EXPECT_TRUE(same_bits(columns, tracer_columns_by_id(alone, reference))) << what << ": the tracer on its own";
      EXPECT_EQ(by_steps.tracer->state(), reference.state()) << what;
      const Run after_close = run(true, true);  // never pending (checked in the loop)
      EXPECT_TRUE(same_bits(columns, tracer_columns_by_id(after_close.sim->grains(), *after_close.tracer)))
          << what << ": the fields after the close";
      // ... whose grains moved otherwise by round-off only, but moved: the check above is not of
      // a run that never left its start.
      EXPECT_NE(bed.state_checksum(), by_steps.sim->grains().state_checksum()) << what;
    }
  }
  parallel_threshold() = threshold_before;
}

// --- Setup errors --------------------------------------------------------------------------

// Every bad value is refused with a message naming its key (and, for ranges, the value and the
// valid range); the field refuses it at construction.
TEST(WindSetupErrors, NameTheKey) {
  struct Case {
    std::function<void(WindSetup&)> change;
    std::string key, value;
  };
  const std::vector<Case> cases = {
      {[](WindSetup& w) { w.shields = -0.1; }, "shields", "-0.1"},
      {[](WindSetup& w) { w.shields = NAN; w.shear_velocity_m_s = -1; }, "shear_velocity_m_s", "-1"},
      {[](WindSetup& w) { w.shear_velocity_m_s = 0.4; }, "shear_velocity_m_s", "both"},
      {[](WindSetup& w) { w.shields = NAN; }, "shields", "neither"},
      {[](WindSetup& w) { w.sweeps_per_step = 0; }, "sweeps_per_step", "0"},
      {[](WindSetup& w) { w.relaxation = 0.0; }, "relaxation", "0"},
      {[](WindSetup& w) { w.relaxation = 1.5; }, "relaxation", "1.5"},
      {[](WindSetup& w) { w.initial_sweeps = -1; }, "initial_sweeps", "-1"},
      {[](WindSetup& w) { w.bed_packing_ratio = 1.0; }, "bed_packing_ratio", "1"},
      {[](WindSetup& w) { w.wind_threshold = 0.0; }, "wind_threshold", "0"},
      {[](WindSetup& w) { w.lift_ratio = -0.4; }, "lift_ratio", "-0.4"},
      {[](WindSetup& w) { w.roughness_D = 0.0; }, "roughness_D", "0"},
      {[](WindSetup& w) { w.grid_D = 0.01; }, "grid_D", "0.01"},
      {[](WindSetup& w) { w.grid_D = 6.0; }, "grid_D", "6"},
      {[](WindSetup& w) { w.bed_height_rule = BedHeightRule::wind_threshold, w.feedback = false; }, "bed_height_rule",
       "wind_threshold"},
  };
  const Material m;
  const Box box = box_2d(20.0, 40.0);
  for (const Case& c : cases) {
    WindSetup w = wind_with_shields(0.05);
    c.change(w);
    try {
      WindField field(w, m, box);
      ADD_FAILURE() << c.key << ": no error";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(c.key), std::string::npos) << msg;
      EXPECT_NE(msg.find(c.value), std::string::npos) << msg;
    }
  }
  EXPECT_NO_THROW(wind_with_shields(0.05).validate());
}

}  // namespace
}  // namespace saltation
