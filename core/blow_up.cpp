#include "blow_up.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "exit_codes.hpp"
#include "simulation.hpp"

namespace saltation {

double default_overlap_bound(const Grains& g) {
  const double r_max = g.radius.empty() ? 0.5 : *std::max_element(g.radius.begin(), g.radius.end());
  return 2.0 * r_max;
}

namespace {

bool finite_grain(const Grains& g, std::size_t i) {
  for (const auto* a : {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.fx, &g.fy, &g.fz})
    if (!std::isfinite((*a)[i])) return false;
  return true;
}

std::string triple(double a, double b, double c) {
  std::ostringstream o;
  o.precision(6);
  o << "(" << a << ", " << b << ", " << c << ")";
  return o.str();
}

// R_i + R_j - |d| for the minimum image of the pair.
double overlap(const Grains& g, const Box& box, std::size_t i, std::size_t j) {
  const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length());
  const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
  return g.radius[i] + g.radius[j] - std::sqrt(dx * dx + (g.y[i] - g.y[j]) * (g.y[i] - g.y[j]) + dz * dz);
}

// One grain: its state and the grains listed with it at the last pair-list build (up to eight),
// with their positions and overlaps.
void describe(std::ostream& out, const Simulation& sim, std::size_t i) {
  const Grains& g = sim.grains();
  out << "  grain " << g.id[i] << " (d = " << 2.0 * g.radius[i] << ") at " << triple(g.x[i], g.y[i], g.z[i])
      << ", v = " << triple(g.vx[i], g.vy[i], g.vz[i]) << ", F = " << triple(g.fx[i], g.fy[i], g.fz[i]) << "\n";
  const NeighbourList& list = sim.neighbours();
  std::vector<std::size_t> near;
  for (std::size_t a = 0; a + 1 < list.start.size(); ++a)
    for (std::uint32_t k = list.start[a]; k < list.start[a + 1]; ++k)
      if (a == i || list.partners[k] == i) near.push_back(a == i ? list.partners[k] : a);
  out << "    listed neighbours: " << (near.empty() ? "none" : std::to_string(near.size())) << "\n";
  for (std::size_t k = 0; k < std::min<std::size_t>(near.size(), 8); ++k) {
    const std::size_t j = near[k];
    out << "      grain " << g.id[j] << " at " << triple(g.x[j], g.y[j], g.z[j]) << ", overlap "
        << overlap(g, sim.box(), i, j) << " D_mean\n";
  }
}

}  // namespace

std::string blow_up_report(const Simulation& sim) {
  const Grains& g = sim.grains();
  const StepTally& last = sim.last_step();
  std::ostringstream out;
  // The step in progress: a drift that went wrong has set the clock of its step, not yet counted.
  out << "the run went wrong at step " << std::llround(sim.time() / sim.dt()) << " (t = " << sim.time()
      << " sqrt(D_mean/g)):\n";
  std::vector<std::size_t> broken;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!finite_grain(g, i)) broken.push_back(i);
  if (!broken.empty()) {
    out << "  " << broken.size() << " grain(s) with a position, velocity or force that is not finite";
    if (broken.size() > 5) out << " (the first five by memory order)";
    out << "\n";
    for (std::size_t k = 0; k < std::min<std::size_t>(broken.size(), 5); ++k) describe(out, sim, broken[k]);
  }
  // The deepest overlap now, of a listed pair or of a grain with the wall (its mirror image).
  double deepest = -INFINITY;
  std::size_t a = 0, b = g.size();  // b == size: the wall
  const NeighbourList& list = sim.neighbours();
  for (std::size_t i = 0; i + 1 < list.start.size(); ++i) {
    if (2.0 * (g.radius[i] - g.y[i]) > deepest) deepest = 2.0 * (g.radius[i] - g.y[i]), a = i, b = g.size();
    for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k)
      if (const double xi = overlap(g, sim.box(), i, list.partners[k]); xi > deepest) deepest = xi, a = i, b = list.partners[k];
  }
  out << "  largest overlap of the step " << last.max_overlap << " D_mean; the bound ([contact] max_overlap_D) is "
      << sim.overlap_bound() << (sim.setup().max_overlap > 0 ? "" : " (the default: the largest diameter)") << "\n";
  if (std::isfinite(deepest) && !g.empty()) {
    out << "  deepest overlap now " << deepest << " D_mean, between grain " << g.id[a] << " and "
        << (b == g.size() ? std::string("the bottom wall") : "grain " + std::to_string(g.id[b])) << ":\n";
    describe(out, sim, a);
    if (b < g.size()) describe(out, sim, b);
  }
  out << "  (the usual causes: contacts too soft for the impacts, [contact] tau_c; grains placed on top of each other)";
  return out.str();
}

void require_finite_state(const Simulation& sim) {
  const Grains& g = sim.grains();
  for (std::size_t i = 0; i < g.size(); ++i)
    if (!finite_grain(g, i)) throw NumericalFailure(blow_up_report(sim));
}

}  // namespace saltation
