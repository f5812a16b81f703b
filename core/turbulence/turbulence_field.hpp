// The turbulence tracer as a force field (tracer.hpp): each step it advances every grain's tracer
// by one time step and, with the force coupling, adds m a_t to the grain's force. With the drag
// coupling it adds no force: the wind reads u_t from the grains' columns (wind/drag_stages.hpp).
// A scene without a [turbulence] section has no such field at all (force_field.hpp).
//
// The tracer's state is in seven grain columns (turbulence_chi, turbulence_u{x,y,z},
// turbulence_a{x,y,z}), which move with their grains and which checkpoints keep; its random
// numbers are Philox's of (seed, step, grain id) (counter_random.hpp), so the field's own state is
// the step count: a resumed run draws what the uninterrupted one drew, on any thread count, in
// any memory order of the grains.
//
// The field is called once every step with the step's new time t + dt (after the drift: before
// the contacts, or after them when another field reads the forces, Simulation::step), and once
// more at the start and whenever a field joins the simulation (Simulation::add_field) with a time
// it has seen: it counts a step only when the time has moved on, advances the tracers by one
// tracer step (k DEM steps, tracer.hpp) every k-th step, and adds the force of the tracers as
// they are at every call. Its first call draws every tracer from the stationary law.
//
// Cost per tracer step and grain: one Philox call (four 32-bit words: four Gaussians), two
// exponentials, one square root and one division, in SIMD lanes, split among threads in whole
// work blocks (threads.hpp), plus the seven columns' loads and stores; per DEM step and grain,
// with the force coupling, the force m a_t (bench/turbulence_cost.sh).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../force_field.hpp"
#include "../units.hpp"
#include "tracer.hpp"

namespace saltation {

class TurbulenceField : public ForceField {
 public:
  // dt in reduced units (the simulation's); dimension 2 leaves z alone (no u_z, a_z, f_z).
  TurbulenceField(const TurbulenceSetup& setup, const TracerParameters& parameters, double dt, int dimension,
                  std::uint64_t seed);

  std::string name() const override { return "turbulence"; }
  void add_columns(Grains& g) override;
  void add_forces(Grains& g, const Box& box, double time) override;
  // m a_t from the tracer's own columns, added to g.f: no force read.
  bool reads_forces() const override { return false; }
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;

  const TurbulenceSetup& setup() const { return setup_; }
  const TracerParameters& parameters() const { return parameters_; }
  std::uint64_t steps() const { return steps_; }        // DEM steps seen
  std::uint64_t updates() const { return updates_; }    // tracer steps taken
  std::uint64_t steps_per_update() const { return steps_per_update_; }
  // The columns of u_t (x, y, z) and a_t, for the drag coupling and for tests.
  std::array<std::size_t, 3> velocity_columns() const { return {column_[1], column_[2], column_[3]}; }
  std::array<std::size_t, 3> acceleration_columns() const { return {column_[4], column_[5], column_[6]}; }
  std::size_t chi_column() const { return column_[0]; }

 private:
  template <int Components, SigmaAStep Step>
  void advance_block(Grains& g, std::size_t begin, std::size_t end) const;
  void draw_stationary(Grains& g) const;
  void add_force_block(Grains& g, std::size_t begin, std::size_t end) const;

  TurbulenceSetup setup_;
  TracerParameters parameters_;
  std::uint64_t steps_per_update_ = 1;  // DEM steps per tracer step (TurbulenceSetup::update_t_eta)
  TracerStep kernel_;                   // for a tracer step of steps_per_update_ DEM steps
  int dimension_;
  std::uint64_t key0_, key1_;  // Philox key from the scene's seed
  std::array<std::size_t, 7> column_{};
  bool started_ = false;
  std::uint64_t steps_ = 0;    // DEM steps seen since the start
  std::uint64_t updates_ = 0;  // tracer steps taken: the counter of their random numbers
  double time_ = 0.0;        // the time of the tracers' state
};

}  // namespace saltation
