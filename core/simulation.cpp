#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/pair_forces.hpp"
#include "contact/time_step.hpp"
#include "walls.hpp"

namespace saltation {

namespace {
void require(bool ok, const std::string& key, double value, const std::string& range) {
  if (ok) return;
  std::ostringstream msg;
  msg << key << " = " << value << " is out of range: " << range;
  throw std::invalid_argument(msg.str());
}
}  // namespace

void SimulationSetup::validate() const {
  require(box.dimension == 2 || box.dimension == 3, "dimension", box.dimension, "2 or 3");
  require(box.length > 0, "length_D", box.length, "> 0");
  require(box.height > 0, "height_D", box.height, "> 0");
  require(box.width > 0, "width_D", box.width, "> 0");
  require(contact.contact_time > 0 && std::isfinite(contact.contact_time), "tau_c", contact.contact_time, "> 0");
  for (auto [key, e] : {std::pair{"restitution", contact.restitution_bed},
                        std::pair{"restitution_midair", contact.restitution_midair},
                        std::pair{"restitution_wall", contact.restitution_wall}})
    require(e > 0.0 && e <= 1.0, key, e, "0 < e <= 1 (e = 0 would need an infinite dashpot)");
  require(neighbour_skin > 0 && neighbour_skin <= 1.0, "neighbour_skin_D", neighbour_skin, "0 < skin <= 1");
  require(gravity >= 0, "gravity", gravity, ">= 0");
  // The stiffest class sets the bound (smallest e has the strongest dashpot).
  const double e_min = std::min({contact.restitution_bed, contact.restitution_midair, contact.restitution_wall});
  const double n_min = min_steps_per_contact(e_min);
  if (!(steps_per_contact >= n_min)) {
    std::ostringstream msg;
    msg << "steps_per_contact = " << steps_per_contact << " is too coarse a time step: with restitution "
        << e_min << " velocity Verlet needs at least " << n_min << " steps per contact ("
        << stability_margin << " x the single-contact stability limit " << n_min / stability_margin
        << "); 50 is the accurate default";
    throw std::invalid_argument(msg.str());
  }
}

Simulation::Simulation(SimulationSetup setup, Grains grains)
    : setup_(setup), grains_(std::move(grains)), list_(setup.neighbour_skin) {
  setup_.validate();
  bed_law_ = setup_.contact.bed();
  midair_law_ = setup_.contact.midair();
  wall_law_ = setup_.contact.wall();
  dt_ = setup_.time_step();
  list_.build(grains_, setup_.box);
  // The first step's half kick needs forces; the dashpot sees the initial velocities here.
  compute_forces();
}

void Simulation::add_field(std::unique_ptr<ForceField> field) {
  fields_.push_back(std::move(field));
  compute_forces();  // the next half kick must include it
}

void Simulation::compute_forces() {
  Grains& g = grains_;
  const std::size_t n = g.size();
  const double gravity = setup_.gravity;
  for (std::size_t i = 0; i < n; ++i) {
    g.fx[i] = 0.0;
    g.fy[i] = -gravity * g.mass[i];
    g.fz[i] = 0.0;
  }
  const ContactTally pairs = setup_.contact.uniform()
                                 ? add_pair_forces(g, list_, setup_.box, UniformContact{bed_law_})
                                 : add_pair_forces(g, list_, setup_.box,
                                                   BedOrMidairContact{bed_law_, midair_law_, bed_height_});
  const double wall_overlap = add_bottom_wall_forces(g, wall_law_);
  for (auto& field : fields_) field->add_forces(g, setup_.box, time_);
  tally_.max_overlap = std::max(pairs.max_overlap, wall_overlap);
  tally_.contacts = pairs.contacts;
  max_overlap_seen_ = std::max(max_overlap_seen_, tally_.max_overlap);
}

void Simulation::step() {
  Grains& g = grains_;
  const std::size_t n = g.size();
  const double h = dt_, half = 0.5 * dt_;
  for (std::size_t i = 0; i < n; ++i) {
    const double k = half * g.inv_mass[i];
    g.vx[i] += k * g.fx[i], g.vy[i] += k * g.fy[i], g.vz[i] += k * g.fz[i];
    g.x[i] += h * g.vx[i], g.y[i] += h * g.vy[i], g.z[i] += h * g.vz[i];
  }
  lid_hits_ += reflect_at_lid(g, setup_.box.height);
  if (list_.needs_rebuild(g)) list_.build(g, setup_.box);
  time_ = static_cast<double>(steps_ + 1) * h;  // no accumulated round-off in t
  compute_forces();
  for (std::size_t i = 0; i < n; ++i) {
    const double k = half * g.inv_mass[i];
    g.vx[i] += k * g.fx[i], g.vy[i] += k * g.fy[i], g.vz[i] += k * g.fz[i];
  }
  ++steps_;
}

Simulation::State Simulation::state() const {
  State s;
  s.grains = grains_;
  s.x_ref = list_.x_ref, s.y_ref = list_.y_ref, s.z_ref = list_.z_ref;
  s.time = time_, s.bed_height = bed_height_, s.max_overlap_seen = max_overlap_seen_;
  s.steps = steps_, s.lid_hits = lid_hits_;
  for (const auto& f : fields_) s.field_states.push_back(f->state());
  return s;
}

void Simulation::restore(const State& s) {
  if (s.field_states.size() != fields_.size())
    throw std::invalid_argument("checkpoint has " + std::to_string(s.field_states.size()) +
                                " force fields, the scene has " + std::to_string(fields_.size()));
  grains_ = s.grains;
  list_.x_ref = s.x_ref, list_.y_ref = s.y_ref, list_.z_ref = s.z_ref;
  list_.rebuild_from_reference(grains_, setup_.box);
  time_ = s.time, bed_height_ = s.bed_height, max_overlap_seen_ = s.max_overlap_seen;
  steps_ = s.steps, lid_hits_ = s.lid_hits;
  for (std::size_t k = 0; k < fields_.size(); ++k) fields_[k]->restore(s.field_states[k]);
}

}  // namespace saltation
