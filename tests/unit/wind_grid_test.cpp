// The wind's vertical grid ([wind] grid_D, the node spacing Dy; MODEL.md §3 asks that the
// default's answer not move when Dy is halved). On grids of D/2 and D/4 as on the thesis' D: with
// no grain stress the solver is the law of the wall to round-off, at the nodes and between them,
// and so is its shear (the lift's); the packing rule finds the surface of a resting bed that it
// finds on the unit grid; the thesis rule puts h0 on a node of any grid; the profile under a
// fixed grain stress converges at the order its discretisation has, first where a grain's
// height splits a cell, second where the stress is smooth; the feedback of fixed grains agrees
// between grids within the integration's own error bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include "bed.hpp"
#include "support/temp_dir.hpp"
#include "support/tolerances.hpp"
#include "support/wind_beds.hpp"
#include "units.hpp"
#include "wind/bed_height.hpp"
#include "wind/wind_field.hpp"
#include "wind/wind_profile.hpp"

namespace saltation {
namespace {

using test::box_2d;
using test::lattice_bed;
using test::wind_with_shields;
using test::tolerance::eps;

std::string num(double v) { return test::num(v, 4); }

WindSetup on_grid(double grid_D, WindSetup w = wind_with_shields(0.1)) {
  w.grid_D = grid_D;
  return w;
}

const Material material;
const double u_star = material.shear_velocity_from_shields(0.1) / material.velocity_scale(), y0 = 1.0 / 30.0;
const double stress_scale = 1.0 / material.density_ratio(), tau_b = stress_scale * u_star * u_star;

// --- No grain stress -------------------------------------------------------------------------

// The law of the wall, written out.
double law(double y, double h0) { return y > h0 ? u_star / 0.4 * std::log((y - h0 + y0) / y0) : 0.0; }

// The worst relative error against the law: at the nodes, and between them on a sweep 0.0137 D
// apart, where u must be 0 exactly at and below h0.
double worst_at_nodes(const WindProfile& p) {
  double worst = 0.0;
  for (std::size_t j = 0; j < p.nodes(); ++j) {
    const double exact = law(p.node_height(j), p.bed_height()), u = p.velocity()[j];
    worst = std::max(worst, exact == 0.0 ? std::abs(u) : std::abs(u / exact - 1.0));
  }
  return worst;
}
template <class Wind>
double worst_between(const Wind& wind_at, double h0, double top) {
  double worst = 0.0;
  for (double y = 0.0; y < top; y += 0.0137) {
    const double exact = law(y, h0), u = wind_at(y);
    worst = std::max(worst, exact == 0.0 ? std::abs(u) : std::abs(u / exact - 1.0));
  }
  return worst;
}

// (i) The profile alone over h0 = 3.37 (between the nodes of every grid), after many updates;
// (ii) the field over a resting lattice, whose centres all lie below the h0 the packing rule
// finds: one initial sweep, and 200 steps that leave the profile as it was, bit for bit.
// At the nodes 4 eps, as on the unit grid (wind_test.cpp: the same numbers rounded in another
// order). Between them, with the log interpolation, u = u_k + slope (l(y) - l_k): u_k within
// 4 eps of u; slope (l(y) - l_k) is at most the nodes' difference, each node 4 eps off: 8 eps;
// l(y) within 1 ulp (simd_log) and its argument's two roundings: 3 eps of l, and so of u; the
// product and the sum, one rounding each: 17 eps (measured: 2).
// The shear (the lift's du/dy) is slope / (y - h0 + y0), the slope (u_k+1 - u_k) / (l_k+1 - l_k)
// of two nodes u_j = u* l_j / kappa, each within 2 eps of its own l_j (the nodes' l cancel): a
// difference quotient, within 2 eps (l_k + l_k+1) / (l_k+1 - l_k) + 1 eps of u*/kappa (the
// cancellation grows as the cells shrink: ~1000 eps high up at D/4), and 7 eps more for the
// division and the test's own law. Linear in y it is the nodes' difference over Dy (a power of 2
// here: 1/Dy is exact), off by the nodes' 4 eps each and the subtraction's rounding: 12 eps of
// the largest u, over Dy. (The sweeps start off the nodes: at a node itself the shear is the
// cell's below it, or 0 at the lowest, a one-sided choice of no weight.)
TEST(WindGrid, LogLawExactAtAndBetweenNodes) {
  const Box box = box_2d(20.0, 80.0);
  for (const double dy : {1.0, 0.5, 0.25}) {
    SCOPED_TRACE("grid_D = " + num(dy));
    WindProfile p(box.height, u_star, 0.4, y0, stress_scale, true, dy);
    p.relax(3.37, 26.0, 0.0);
    for (int k = 0; k < 100; ++k) p.relax(3.37, 26.0, std::pow(0.99, 4));
    EXPECT_EQ(p.nodes(), static_cast<std::size_t>(80.0 / dy) + 1);
    const double at_nodes = worst_at_nodes(p), between = worst_between([&](double y) { return p.at(y); }, 3.37, box.height);
    EXPECT_LE(at_nodes, 4 * eps) << "the profile alone, at the nodes";
    EXPECT_LE(between, 17 * eps) << "between the nodes";
    RecordProperty("worst_between_nodes_eps_grid_" + num(dy), num(between / eps));
    double worst_shear = 0.0, worst_linear_shear = 0.0;  // over their bounds
    WindProfile linear(box.height, u_star, 0.4, y0, stress_scale, false, dy);
    linear.relax(3.37, 26.0, 0.0);
    for (double y = 3.5071; y < box.height - dy; y += 0.0137) {
      const std::size_t k = p.cell(y);
      const double u_low = law(p.node_height(k), 3.37), u_high = law(p.node_height(k + 1), 3.37);  // ratios as l's
      const double bound = eps * (2.0 * (u_low + u_high) / (u_high - u_low) + 8.0);
      worst_shear = std::max(worst_shear, std::abs(p.shear_at(y) * 0.4 * (y - 3.37 + y0) / u_star - 1.0) / bound);
      const double difference = (u_high - u_low) / dy, linear_bound = 12 * eps * law(box.height, 3.37) / dy;
      if (linear.node_height(k) > 3.37)  // the cells above the one holding h0
        worst_linear_shear = std::max(worst_linear_shear, std::abs(linear.shear_at(y) - difference) / linear_bound);
    }
    EXPECT_LE(worst_shear, 1.0) << "du/dy with the log interpolation, over its bound";
    EXPECT_LE(worst_linear_shear, 1.0) << "du/dy, linear in y, over its bound";
    RecordProperty("shear_error_over_bound_grid_" + num(dy), num(worst_shear));

    WindField wind(on_grid(dy), material, box);
    Grains g = lattice_bed(box.length, 4);
    EXPECT_EQ(wind.initialise(g), 1u) << "with no grain stress the log law is already stationary";
    const double h0 = wind.bed_height();
    EXPECT_GT(h0, 3.5) << "a centre stands above h0";
    EXPECT_LE(worst_at_nodes(wind.profile()), 4 * eps) << "initial profile over a resting lattice";
    EXPECT_LE(worst_between([&](double y) { return wind.wind_at(y); }, h0, box.height), 17 * eps);
    const std::vector<double> initial = wind.profile().velocity();
    for (int step = 0; step < 200; ++step) wind.add_forces(g, box, 0.0);
    EXPECT_EQ(wind.profile().velocity(), initial) << "200 steps without grain stress changed the profile";
    RecordProperty("h0_lattice_grid_" + num(dy), num(h0));
  }
}

// --- The bed height --------------------------------------------------------------------------

// Counted by centres, a slice thinner than a grain sees the layering of the centres: a lattice's
// slices alternate full and empty at Dy = D/2, three in four are empty at D/4, and the median of
// such slices would put the bulk at 0 (bed_height.hpp). The rule's slabs of one D_mean see a full
// bed. h0 lies half-way between the centre of the highest full slab and that of the next, one
// slice up: on the unit grid the top layer's centre and the empty slice's, 4 for four layers; on
// finer grids the highest full slab is centred on the lattice's top, so h0 = 4 + Dy/2. Exact:
// slab sums of ones and zeros.
TEST(WindGrid, PackingRuleReadsSlabsOneDiameterThick) {
  for (const double dy : {1.0, 0.5, 0.25, 0.125}) {
    std::vector<double> filled(static_cast<std::size_t>(10.0 / dy), 0.0);
    for (int layer = 0; layer < 4; ++layer) filled[static_cast<std::size_t>((layer + 0.5) / dy)] = 1.0;
    EXPECT_EQ(bed_height_from_packing(filled, 0.5, SIZE_MAX, PackingSlabs(dy)), dy < 1 ? 4.0 + dy / 2 : 4.0) << "grid_D = " << dy;
  }
}

Grains settled(const BedRecipe& recipe, const test::TempDir& store) {
  SettleReport report;
  return settled_bed(recipe, {store.path()}, report);
}

BedRecipe small_bed_3d(std::uint64_t seed) {
  BedRecipe r = test::small_bed_2d(seed);
  r.setup.box.dimension = 3, r.setup.box.length = 8.0, r.setup.box.width = 8.0, r.setup.box.height = 40.0;
  r.setup.contact.restitution_wall = 0.5;
  r.grains = BedRecipe::grains_for_layers(r.setup.box, 6.0);
  return r;
}

// On settled beds (2D, 30 D long; 3D, 8 x 8 D; six layers, six seeds each) the rule finds on
// grids of D/2, D/4 and D/8 the surface it finds on the unit grid, within 0.5 D. Why that bound:
// counted by centres the packing is resolved to one grain layer, the slabs' thickness, whatever
// the grid; a finer grid samples the same slab profile more often (the slabs from whole heights are
// the unit grid's slices) and moves only where the profile is interpolated. Where it falls
// monotonically through half the bulk, both crossings lie between the same two unit-grid samples,
// so they differ by less than 1 D; 0.5 D, half a layer, still fails a rule that finds another
// layer, and leaves a margin of nearly 3 over the differences measured: up to 0.18 D (in 2D the
// finer grids put h0 up to 0.18 D lower, in 3D 0.06-0.17 D higher; D/4 and D/8 agree within
// 0.04 D).
TEST(WindGrid, PackingRuleFindsTheSameSurfaceOnEveryGrid) {
  test::TempDir store("wind-grid-bed");
  double worst = 0.0;
  for (const int dimension : {2, 3})
    for (const std::uint64_t seed : {3, 4, 5, 6, 7, 8}) {
      const BedRecipe recipe = dimension == 2 ? test::small_bed_2d(seed) : small_bed_3d(seed);
      const Grains g = settled(recipe, store);
      double unit_grid = NAN;
      for (const double dy : {1.0, 0.5, 0.25, 0.125}) {
        WindField wind(on_grid(dy, wind_with_shields(0.05)), material, recipe.setup.box);
        wind.initialise(g);
        if (dy == 1.0) unit_grid = wind.bed_height();
        EXPECT_NEAR(wind.bed_height(), unit_grid, 0.5) << dimension << "D bed, seed " << seed << ", grid_D = " << dy;
        worst = std::max(worst, std::abs(wind.bed_height() - unit_grid));
      }
    }
  RecordProperty("worst_h0_difference_D", num(worst));
}

// The thesis rule puts h0 on a node of any grid, j Dy: the nodes at and below it hold no wind,
// the next one exceeds 0.1 u*. On grids of 0.5, 0.3 and 0.7 D, over a settled 2D bed: j 0.3 / 0.3
// is not j in floating point for every j, and the rule and the profile compare heights, not
// quotients, so that the node a height came from is found again.
TEST(WindGrid, ThesisRulePutsH0OnANodeOfAnyGrid) {
  test::TempDir store("wind-grid-thesis");
  const BedRecipe recipe = test::small_bed_2d();
  const Grains g = settled(recipe, store);
  for (const double dy : {0.5, 0.3, 0.7}) {
    WindSetup w = on_grid(dy, wind_with_shields(0.05));
    w.bed_height_rule = BedHeightRule::wind_threshold;
    WindField wind(w, material, recipe.setup.box);
    wind.initialise(g);
    const WindProfile& p = wind.profile();
    const double h0 = p.bed_height();
    const auto node = static_cast<std::size_t>(std::lround(h0 / dy));
    ASSERT_EQ(h0, p.node_height(node)) << "grid_D = " << dy << ": h0 is not a node's height";
    for (std::size_t j = 0; j <= node; ++j) EXPECT_EQ(p.velocity()[j], 0.0) << "grid_D = " << dy << ", node " << j;
    EXPECT_GT(p.velocity()[node + 1], 0.1 * p.shear_velocity()) << "grid_D = " << dy;
    RecordProperty("h0_thesis_rule_grid_" + num(dy), num(h0));
  }
}

// --- Convergence under a grain stress ----------------------------------------------------------

double l_of(double y, double h0) { return std::log((y - h0 + y0) / y0); }
double shear_at_stress(double tau) { return u_star * std::sqrt(std::max(0.0, 1.0 - tau / tau_b)); }

// The trapezoid's bound on the integration error at each node: across a cell whose tau_g changes
// the integrand u* - u_tau is monotone (drag of one sign), and the trapezoid of a monotone
// function errs by at most half its change times the interval, here the cell's width in l; summed
// from h0 up, over kappa. From the profile's own tau_g at its nodes (exact there: the drag of the
// cells above), so it holds for any stress of one sign whose cell holding h0 carries none; a
// cell's width in l is ~ Dy / (y - h0 + y0), so the bound is first order in Dy.
std::vector<double> integration_bound(const WindProfile& p) {
  std::vector<double> bound(p.nodes(), 0.0);
  const double h0 = p.bed_height();
  double sum = 0.0;
  for (std::size_t j = 1; j < p.nodes(); ++j) {
    if (p.node_height(j - 1) > h0) {
      const double change = std::abs(shear_at_stress(p.grain_stress()[j]) - shear_at_stress(p.grain_stress()[j - 1]));
      sum += 0.5 * change * (l_of(p.node_height(j), h0) - l_of(p.node_height(j - 1), h0));
    }
    bound[j] = sum / 0.4;
  }
  return bound;
}

struct Drag {
  double y, fx;
};

// The target profile (relaxation weight 1) over h0 for drags binned by the cells of their heights.
WindProfile target(double dy, double h0, double area, const std::vector<Drag>& drags) {
  WindProfile p(60.0, u_star, 0.4, y0, stress_scale, true, dy);
  p.set_log_law(h0);
  for (const Drag& d : drags) p.add_drag(p.cell(d.y), d.fx);
  p.relax(h0, area, 0.0);
  return p;
}

// The profile under a fixed grain stress (relaxation weight 1, h0 = 3.37 between the nodes of
// every grid), against the exact profile, at the whole heights 4-40 D, on grids of D to D/8:
// - eight grains at heights off the nodes, 0.075 tau_b each: u_tau is a staircase, exact between
//   the grains' heights (a difference of logarithms), and the trapezoid across a cell a grain
//   splits errs at first order. Every node's error stays within the bound above (rigorous: the
//   stress at the nodes is exact, the integrand monotone); measured, over u*: 0.050, 0.028,
//   0.011, 0.0058 (the bound 0.21, 0.10, 0.049, 0.025). The ratio of one halving depends on where
//   each grain falls in its cell (1.8, 2.6, 1.9); over two it is 4.6 and 4.9, and at least 3 is
//   asserted (first order gives 4).
// - a smooth stress, 0.6 tau_b up to 4 D and decaying as exp(-(y - 4)/3) above, each cell taking
//   the stress it holds: the trapezoid of a smooth integrand errs at second order; the exact
//   profile is Simpson's rule in l (4000 intervals, to ~1e-12 u*). Measured: 9.9e-3, 2.9e-3,
//   7.7e-4, 2.0e-4 u*, a ratio of 3.4, 3.8, 3.9 per halving (4 asymptotically); at least 3 is
//   asserted. The smooth stress is the one of a cloud of many grains: there the grid's error
//   falls four times as Dy halves, and a grain's own step adds at most the bound above.
TEST(WindGrid, PrescribedStressConvergesAtTheDiscretisationsOrder) {
  const double h0 = 3.37, area = 26.0, decay = 3.0;
  std::vector<Drag> grains;
  for (const double y : {4.3, 4.9, 5.55, 6.2, 6.9, 8.2, 10.7, 13.1}) grains.push_back({y, 0.075 * tau_b * area});
  const auto exact_grains = [&](double y) {
    double u = 0.0, below = h0, stress = 0.6 * tau_b;  // the stress of the grains above `below`
    for (const Drag& d : grains) {
      if (d.y >= y) break;
      u += shear_at_stress(stress) * (l_of(d.y, h0) - l_of(below, h0));
      stress -= d.fx / area, below = d.y;
    }
    return (u + shear_at_stress(stress) * (l_of(y, h0) - l_of(below, h0))) / 0.4;
  };
  const auto smooth_stress = [&](double y) { return 0.6 * tau_b * std::exp(-std::max(y - 4.0, 0.0) / decay); };
  const auto exact_smooth = [&](double y) {
    const double a = l_of(4.0, h0), b = l_of(y, h0);
    const int n = 4000;
    const auto f = [&](double l) { return shear_at_stress(smooth_stress(h0 - y0 + y0 * std::exp(l))); };
    double sum = f(a) + f(b);
    for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * f(a + (b - a) * i / n);
    return (shear_at_stress(0.6 * tau_b) * a + sum * (b - a) / (3.0 * n)) / 0.4;
  };
  std::vector<double> grain_error, smooth_error;
  for (const double dy : {1.0, 0.5, 0.25, 0.125}) {
    const WindProfile p = target(dy, h0, area, grains);
    const std::vector<double> bound = integration_bound(p);
    std::vector<Drag> cells;  // the smooth stress, cell by cell (at each cell's middle)
    for (double y = 4.0; y < 60.0 - 0.5 * dy; y += dy) cells.push_back({y + 0.5 * dy, area * (smooth_stress(y) - smooth_stress(y + dy))});
    const WindProfile q = target(dy, h0, area, cells);
    double worst = 0.0, worst_smooth = 0.0;
    for (double y = 4.0; y <= 40.0; y += 1.0) {
      const auto j = static_cast<std::size_t>(std::lround(y / dy));
      const double error = std::abs(p.velocity()[j] - exact_grains(y));
      EXPECT_LE(error, bound[j] + 1e-12 * u_star) << "grains, grid_D = " << dy << ", y = " << y;
      worst = std::max(worst, error);
      worst_smooth = std::max(worst_smooth, std::abs(q.velocity()[j] - exact_smooth(y)));
    }
    grain_error.push_back(worst / u_star), smooth_error.push_back(worst_smooth / u_star);
    RecordProperty("grains_error_over_u_star_grid_" + num(dy), num(worst / u_star));
    RecordProperty("smooth_error_over_u_star_grid_" + num(dy), num(worst_smooth / u_star));
  }
  for (std::size_t k = 0; k + 1 < smooth_error.size(); ++k)
    EXPECT_GE(smooth_error[k] / smooth_error[k + 1], 3.0) << "smooth stress, halving " << k + 1 << ": not second order";
  for (std::size_t k = 0; k + 2 < grain_error.size(); ++k)
    EXPECT_GE(grain_error[k] / grain_error[k + 2], 3.0) << "grains, halvings " << k + 1 << "-" << k + 2 << ": not first order";
}

// The feedback itself, drag and profile iterated together (WindField::initialise) for the same
// eight grains over the bare wall (h0 = 0 on every grid: no bed), each moving downwind at 0.7 of
// the log law at its height, so that its drag depends on the wind it sees. On grids of D, D/2
// and D/4 the converged profile agrees at the whole heights 4-40 D with the one on D/16 within
// the two grids' integration bounds over the column, B(40 D) (first order, as above; 0.046 u* at
// D). Why that bound: the open loop errs by the integration (at most B) and, at a grain, by the
// interpolation across its cell's other grains (at most half that cell's share of B); the drag's
// response to such an error feeds back against it (a grain in a faster wind takes more stress and
// slows the wind at and above it), so the converged profiles stay within the open loop's error.
// Measured: 0.10, 0.08 and 0.15 of the bound (4.8e-3, 2.2e-3, 2.1e-3 u*).
TEST(WindGrid, FeedbackOfFixedGrainsAgreesBetweenGrids) {
  const Box box = box_2d(20.0, 60.0);
  Grains g;
  int i = 0;
  for (const double y : {4.3, 4.9, 5.55, 6.2, 6.9, 8.2, 10.7, 13.1}) g.add(1.0, 2.0 * i++ + 1.0, y, 0.0, 0.7 * law(y, 0.0));
  struct Converged {
    std::vector<double> u;  // at the whole heights 0-40 D
    double bound;           // B(40 D)
  };
  const auto converged = [&](double dy) {
    WindField wind(on_grid(dy), material, box);
    EXPECT_LT(wind.initialise(g), 100000u) << "grid_D = " << dy << ": the initial iteration did not converge";
    EXPECT_EQ(wind.bed_height(), 0.0);
    const WindProfile& p = wind.profile();
    Converged c;
    for (int y = 0; y <= 40; ++y) c.u.push_back(p.velocity()[static_cast<std::size_t>(std::lround(y / dy))]);
    c.bound = integration_bound(p)[static_cast<std::size_t>(std::lround(40 / dy))];
    return c;
  };
  const Converged fine = converged(1.0 / 16);
  for (const double dy : {1.0, 0.5, 0.25}) {
    const Converged c = converged(dy);
    double worst = 0.0;
    for (std::size_t y = 4; y <= 40; ++y) {
      const double difference = std::abs(c.u[y] - fine.u[y]);
      EXPECT_LE(difference, c.bound + fine.bound) << "grid_D = " << dy << ", y = " << y;
      worst = std::max(worst, difference);
    }
    RecordProperty("feedback_difference_over_bound_grid_" + num(dy), num(worst / (c.bound + fine.bound)));
    RecordProperty("feedback_difference_over_u_star_grid_" + num(dy), num(worst / u_star));
  }
}

}  // namespace
}  // namespace saltation
