// Isolated contacts, measured the way an experimentalist would: two grains colliding head-on in
// free space, or one grain hitting the bottom wall, without gravity. The measured restitution,
// contact time and peak overlap are compared with the spring-dashpot's analytic values
// (contact/spring_dashpot.hpp) by contact_test.cpp and the stability tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "simulation.hpp"
#include "units.hpp"

namespace saltation::test {

// A 3D box with room for an isolated contact, no gravity, one restitution for every class.
inline SimulationSetup free_space(double contact_time, double restitution, double steps_per_contact = 50.0) {
  SimulationSetup s;
  s.box.dimension = 3;
  s.box.length = 12.0, s.box.height = 12.0, s.box.width = 12.0;
  s.contact.contact_time = contact_time;
  s.contact.restitution_bed = s.contact.restitution_midair = s.contact.restitution_wall = restitution;
  s.steps_per_contact = steps_per_contact;
  s.gravity = 0.0;
  return s;
}

struct Collision {
  double restitution = NAN;   // -v_n(after) / v_n(before), velocities once the grains are apart
  double contact_time = NAN;  // between the zero crossings of the overlap, linearly interpolated
  int steps_in_contact = 0;   // steps that ended with the grains overlapping
  double max_overlap = NAN;   // largest overlap at the end of a step (grain-grain xi; wall: 2 (R - y))
  double approach_speed = 0;  // normal approach speed of the contact pair (wall: 2 v, the mirror pair)
  double dt = 0;
  bool finite = true;         // every position and velocity stayed finite
};

namespace detail {
// Advances `sim` until the signed overlap `xi(sim)` has been positive and has then stayed
// non-positive for two steps (after which no force acts, so the velocities are final).
template <class Overlap>
Collision follow_contact(Simulation& sim, Overlap xi, std::uint64_t max_steps) {
  Collision c;
  c.dt = sim.dt();
  double t_start = NAN, t_end = NAN, previous = xi(sim), previous_t = sim.time(), peak = 0.0;
  int after = 0;
  for (std::uint64_t s = 0; s < max_steps && after < 2; ++s) {
    sim.step();
    const double now = xi(sim), t = sim.time();
    if (!std::isfinite(now)) {
      c.finite = false;
      return c;
    }
    if (now > 0.0) {
      if (previous <= 0.0) t_start = previous_t + (t - previous_t) * previous / (previous - now);
      ++c.steps_in_contact;
      peak = std::max(peak, now);
    } else if (previous > 0.0) {
      t_end = previous_t + (t - previous_t) * previous / (previous - now);
    }
    if (std::isfinite(t_end)) ++after;
    previous = now, previous_t = t;
  }
  if (!std::isfinite(t_end)) throw std::runtime_error("contact did not end within the step budget");
  c.contact_time = t_end - t_start;
  c.max_overlap = peak;
  return c;
}

inline std::size_t index_of(const Grains& g, std::uint32_t id) {
  for (std::size_t i = 0; i < g.size(); ++i)
    if (g.id[i] == id) return i;
  throw std::logic_error("no grain with that id");
}
}  // namespace detail

// Two grains of diameters d1, d2 approach head-on at relative speed `speed` along a direction
// with components in x, y and z, their centre of mass at rest in the middle of the box. They
// touch `lead_steps + phase` time steps after the start, so `phase` in [0, 1) sets where within
// a step the contact begins. The pair's restitution class is set by the bed height h0
// (restitution_classes.hpp): with the default h0 = 0 both centres are above it (a mid-air pair);
// grain 1 is the upper one (y = height/2 + 0.64 a1 at the start), grain 2 the lower.
inline Collision head_on(const SimulationSetup& setup, double d1, double d2, double speed, double phase,
                         int lead_steps = 3, double bed_height = 0.0) {
  const double nx = 0.6, ny = 0.64, nz = 0.48;  // unit vector (0.36 + 0.4096 + 0.2304 = 1)
  const double m1 = sphere_mass(d1), m2 = sphere_mass(d2), M = m1 + m2;
  const double gap = speed * setup.time_step() * (lead_steps + phase);
  const double sep = 0.5 * (d1 + d2) + gap;
  const double cx = 0.5 * setup.box.length, cy = 0.5 * setup.box.height, cz = 0.5 * setup.box.width;
  Grains g;
  const double a1 = sep * m2 / M, a2 = sep * m1 / M, u1 = speed * m2 / M, u2 = speed * m1 / M;
  g.add(d1, cx + a1 * nx, cy + a1 * ny, cz + a1 * nz, -u1 * nx, -u1 * ny, -u1 * nz);
  g.add(d2, cx - a2 * nx, cy - a2 * ny, cz - a2 * nz, u2 * nx, u2 * ny, u2 * nz);
  Simulation sim(setup, std::move(g));
  sim.set_bed_height(bed_height);  // the grains are apart: the forces computed at construction are zero
  const Box& box = setup.box;
  auto separation = [&](const Simulation& s, double& dx, double& dy, double& dz) {
    const Grains& gr = s.grains();
    const std::size_t i = detail::index_of(gr, 0), j = detail::index_of(gr, 1);
    dx = minimum_image(gr.x[i] - gr.x[j], box.length, box.inv_length());
    dy = gr.y[i] - gr.y[j];
    dz = minimum_image(gr.z[i] - gr.z[j], box.width_periodic(), box.inv_width_periodic());
  };
  auto xi = [&](const Simulation& s) {
    double dx, dy, dz;
    separation(s, dx, dy, dz);
    return 0.5 * (d1 + d2) - std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  const auto budget = static_cast<std::uint64_t>(lead_steps + 4 * setup.steps_per_contact + 10);
  Collision c = detail::follow_contact(sim, xi, budget);
  c.approach_speed = speed;
  if (!c.finite) return c;
  const Grains& gr = sim.grains();
  const std::size_t i = detail::index_of(gr, 0), j = detail::index_of(gr, 1);
  double dx, dy, dz;
  separation(sim, dx, dy, dz);
  const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double vn = ((gr.vx[i] - gr.vx[j]) * dx + (gr.vy[i] - gr.vy[j]) * dy + (gr.vz[i] - gr.vz[j]) * dz) / r;
  c.restitution = vn / speed;  // v_n before is -speed
  return c;
}

// One grain of diameter d falls onto the bottom wall at speed `speed` (gravity off), touching it
// `lead_steps + phase` steps after the start.
inline Collision onto_wall(const SimulationSetup& setup, double d, double speed, double phase, int lead_steps = 3) {
  const double gap = speed * setup.time_step() * (lead_steps + phase);
  Grains g;
  g.add(d, 0.5 * setup.box.length, 0.5 * d + gap, 0.5 * setup.box.width, 0.0, -speed, 0.0);
  Simulation sim(setup, std::move(g));
  auto xi = [&](const Simulation& s) { return 2.0 * (0.5 * d - s.grains().y[0]); };  // mirror-pair overlap
  const auto budget = static_cast<std::uint64_t>(lead_steps + 4 * setup.steps_per_contact + 10);
  Collision c = detail::follow_contact(sim, xi, budget);
  c.approach_speed = 2.0 * speed;
  if (c.finite) c.restitution = sim.grains().vy[0] / speed;
  return c;
}

}  // namespace saltation::test
