// Random configurations: a dilute-to-dense gas of grains with random diameters and velocities,
// placed without overlaps, and the mechanical energy of a configuration.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "box.hpp"
#include "contact/spring_dashpot.hpp"
#include "grains.hpp"
#include "simulation.hpp"

namespace saltation::test {

struct GasSpec {
  std::size_t grains = 100;
  double y_low = 0.0, y_high = 10.0;  // centres in [y_low, y_high)
  double diameter_sigma = 0.15;       // relative; diameters cut at +-3 sigma, as in the core
  double speed = 1.0;                 // standard deviation of each velocity component
  bool equal_speeds = false;          // instead: every grain at |v| = speed, in a random direction
  std::uint64_t seed = 1;
};

// Grains at random non-overlapping positions (rejection sampling, minimum image in x and z) with
// Gaussian velocities (or equal speeds), the total momentum removed so the centre of mass is at rest.
inline Grains random_gas(const Box& box, const GasSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  Grains g;
  g.reserve(spec.grains);
  std::size_t attempts = 0;
  while (g.size() < spec.grains) {
    if (++attempts > 1000 * spec.grains) throw std::runtime_error("random_gas: no room for the grains");
    double z_score;
    do z_score = n01(rng); while (std::abs(z_score) > 3.0);
    const double d = 1.0 + spec.diameter_sigma * z_score;
    const double x = u(rng) * box.length, y = spec.y_low + u(rng) * (spec.y_high - spec.y_low);
    const double z = box.dimension == 3 ? u(rng) * box.width : 0.0;
    bool free = true;
    for (std::size_t j = 0; j < g.size() && free; ++j) {
      const double dx = minimum_image(x - g.x[j], box.length, box.inv_length()), dy = y - g.y[j];
      const double dz = minimum_image(z - g.z[j], box.width_periodic(), box.inv_width_periodic());
      const double touch = 0.5 * d + g.radius[j];
      free = dx * dx + dy * dy + dz * dz > touch * touch;
    }
    if (!free) continue;
    double vx = n01(rng), vy = n01(rng), vz = box.dimension == 3 ? n01(rng) : 0.0;
    const double scale = spec.equal_speeds ? spec.speed / std::sqrt(vx * vx + vy * vy + vz * vz) : spec.speed;
    g.add(d, x, y, z, scale * vx, scale * vy, scale * vz);
  }
  double px = 0, py = 0, pz = 0;
  const double m = g.total_mass();
  for (std::size_t i = 0; i < g.size(); ++i) px += g.mass[i] * g.vx[i], py += g.mass[i] * g.vy[i], pz += g.mass[i] * g.vz[i];
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] -= px / m, g.vy[i] -= py / m, g.vz[i] -= pz / m;
  return g;
}

// Kinetic energy + elastic energy of every overlap (1/2 m_ij k xi^2 for a pair, 1/2 m k_w (R - y)^2
// for the wall, whose force is m k_w (R - y)) + gravitational energy m g y. Brute force over all
// pairs, independent of the neighbour list. Valid for a uniform contact law (one stiffness).
// A dense 3D gas of 400 grains low in a tall periodic box: many contacts, pair-list rebuilds.
struct DenseGas {
  SimulationSetup setup;
  Grains start;
};
inline DenseGas dense_gas(std::uint64_t seed) {
  DenseGas d;
  d.setup.box.dimension = 3;
  d.setup.box.length = d.setup.box.width = 10.0;
  d.setup.box.height = 40.0;
  d.setup.contact.restitution_bed = d.setup.contact.restitution_midair = 0.7;
  test::GasSpec spec;
  spec.grains = 400, spec.y_low = 1.0, spec.y_high = 11.0, spec.speed = 1.0, spec.seed = seed;
  d.start = test::random_gas(d.setup.box, spec);
  return d;
}

// The same gas, 1,400 grains in a box three times as long: six work blocks, enough to share
// unevenly or among three threads.
inline DenseGas six_block_gas(std::uint64_t seed) {
  DenseGas d = dense_gas(seed);
  test::GasSpec spec;
  spec.grains = 1400, spec.y_low = 1.0, spec.y_high = 11.0, spec.speed = 1.0, spec.seed = seed;
  d.setup.box.length = 30.0;
  d.start = test::random_gas(d.setup.box, spec);
  return d;
}

inline double mechanical_energy(const Grains& g, const SimulationSetup& setup) {
  const Box& box = setup.box;
  const double k = setup.bed_law().stiffness, k_wall = setup.wall_law().stiffness;
  double e = g.kinetic_energy();
  for (std::size_t i = 0; i < g.size(); ++i) {
    e += g.mass[i] * setup.gravity * g.y[i];
    const double depth = g.radius[i] - g.y[i];
    if (depth > 0) e += 0.5 * g.mass[i] * k_wall * depth * depth;
    for (std::size_t j = i + 1; j < g.size(); ++j) {
      const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length()), dy = g.y[i] - g.y[j];
      const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
      const double xi = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (xi > 0) e += 0.5 * (g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j])) * k * xi * xi;
    }
  }
  return e;
}

}  // namespace saltation::test
