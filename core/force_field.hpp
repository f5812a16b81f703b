// A force that acts on each grain from outside the contacts: wind drag, lift, turbulent
// fluctuations. A scene holds only the fields it switches on, so a field that is off is not
// there at all and costs nothing; the call is one virtual dispatch per step, never per grain.
#pragma once

#include <string>
#include <vector>

#include "box.hpp"
#include "grains.hpp"

namespace saltation {

class ForceField {
 public:
  virtual ~ForceField() = default;
  virtual std::string name() const = 0;
  // Adds this field's force to g.f{x,y,z} at time t (reduced units).
  virtual void add_forces(Grains& g, const Box& box, double time) = 0;
  // Whether add_forces reads the forces already in g.f (the contacts', the walls', gravity's, or
  // another field's) for what it computes; adding its own force to them (fx += f) is no reading.
  // When no field of a simulation reads them, the fields are computed before the contacts, in
  // their order, into cleared forces, which lets a step's close be fused with the next drift
  // (Simulation::step). A field may read what an earlier one wrote elsewhere (the wind reads the
  // tracer's u_t columns with the drag coupling): the order is kept either way.
  virtual bool reads_forces() const { return true; }
  // Internal state a checkpoint must keep (a relaxing wind profile, tracer variables...), so that
  // a resumed run continues bit for bit. Fields without memory keep nothing.
  virtual std::vector<double> state() const { return {}; }
  virtual void restore(const std::vector<double>& /*state*/) {}
  // Per-grain state (a tracer's fluctuating velocity, a hop's take-off time) is not in state()
  // but in grain columns (Grains::add_column), which move with their grains and which
  // checkpoints keep: a field adds its columns here (Grains::ensure_column), once, when it joins
  // a simulation (Simulation::add_field), and keeps their indices. A resumed run's grains come
  // from the checkpoint with the columns already there, and it adds its fields before it
  // restores, so the field finds its columns and the restore finds the same ones.
  virtual void add_columns(Grains& /*g*/) {}
};

}  // namespace saltation
