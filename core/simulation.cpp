#include "simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "contact/pair_forces.hpp"
#include "contact/time_step.hpp"
#include "require.hpp"
#include "threads.hpp"
#include "walls.hpp"

namespace saltation {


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
  // A dashpot along the sliding direction (grain pairs or the wall) adds the sliding modes' bound.
  const bool sliding = contact.tangential_dashpot || contact.wall_tangential_damping;
  const double n_min = min_steps_per_contact(e_min, sliding);
  if (!(steps_per_contact >= n_min)) {
    std::ostringstream msg;
    msg << "steps_per_contact = " << steps_per_contact << " is too coarse a time step: with restitution "
        << e_min << " velocity Verlet needs at least " << n_min << " steps per contact ("
        << stability_margin << " x the single-contact stability limit "
        << single_contact_stability_limit(e_min);
    if (sliding) msg << ", and 10 ln(1/e) = " << sliding_damping_limit(e_min) << " for the tangential dashpot";
    msg << "); 50 is the accurate default";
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

namespace {
// The loops over grains are functions of a block [begin, end) that take the arrays as their own
// locals: the compiler then knows that a store to v cannot move the arrays, and vectorises with
// plain loads (through a lambda's captures it reloaded them, with gathers, 4x slower).

// v += (dt/2) F / m for grains [begin, end).
void half_kick(Grains& g, double half_dt, std::size_t begin, std::size_t end) {
  double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  const double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *inv_mass = g.inv_mass.data();
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    const double k = half_dt * inv_mass[i];
    vx[i] += k * fx[i], vy[i] += k * fy[i], vz[i] += k * fz[i];
  }
}

struct DriftTally {
  double max_displacement2 = 0.0;  // largest squared displacement since the pair list was built
  std::uint64_t lid_hits = 0;

  static DriftTally combine(const DriftTally& a, const DriftTally& b) {
    return {std::max(a.max_displacement2, b.max_displacement2), a.lid_hits + b.lid_hits};
  }
};

// Half kick and drift of grains [begin, end), with what must see the new positions in the same
// pass: the lid, the displacement since the pair list was built, and the kernel's packed records.
DriftTally kick_and_drift(Grains& g, const NeighbourList& list, simd::Record* records, double dt, double lid,
                          std::size_t begin, std::size_t end) {
  const double half = 0.5 * dt;
  double *x = g.x.data(), *y = g.y.data(), *z = g.z.data();
  double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  const double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data(), *inv_mass = g.inv_mass.data();
  const double *radius = g.radius.data();
  const double *x_ref = list.x_ref.data(), *y_ref = list.y_ref.data(), *z_ref = list.z_ref.data();
  double moved2 = 0.0;
  std::uint64_t hits = 0;
#pragma omp simd reduction(max : moved2) reduction(+ : hits)
  for (std::size_t i = begin; i < end; ++i) {
    const double k = half * inv_mass[i];
    vx[i] += k * fx[i], vy[i] += k * fy[i], vz[i] += k * fz[i];
    x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
    hits += reflect_at_lid(y[i], vy[i], radius[i], lid);
    const double dx = x[i] - x_ref[i], dy = y[i] - y_ref[i], dz = z[i] - z_ref[i];
    moved2 = std::max(moved2, dx * dx + dy * dy + dz * dz);
    records[i] = simd::make_record(x[i], y[i], z[i], radius[i], vx[i], vy[i], vz[i], inv_mass[i]);
  }
  return {moved2, hits};
}

// The total force on grains [begin, end): the bottom wall, gravity and the pair forces (`sums`,
// complete), then v += kick F / m (the step's closing half kick, or none with kick = 0).
// Returns the deepest reach below the wall, R - y.
double close_forces(Grains& g, const simd::Slot* sums, const SpringDashpot& wall, const SpringDashpot& wall_tangent,
                    double gravity, double kick, std::size_t begin, std::size_t end) {
  double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data();
  const double *y = g.y.data(), *radius = g.radius.data(), *mass = g.mass.data(), *inv_mass = g.inv_mass.data();
  const double *pair = sums[0].v;  // grain i's pair force at pair[4 i .. 4 i + 2]
  double deepest = 0.0;
#pragma omp simd reduction(max : deepest)
  for (std::size_t i = begin; i < end; ++i) {
    const double depth = radius[i] - y[i];
    const double drag = bottom_wall_drag(wall_tangent, mass[i], depth);
    const double f_x = drag * vx[i] + pair[4 * i];
    const double f_y = (bottom_wall_force(wall, mass[i], depth, vy[i]) - gravity * mass[i]) + pair[4 * i + 1];
    const double f_z = drag * vz[i] + pair[4 * i + 2];
    fx[i] = f_x, fy[i] = f_y, fz[i] = f_z;
    const double k = kick * inv_mass[i];
    vx[i] += k * f_x, vy[i] += k * f_y, vz[i] += k * f_z;
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

double larger(double a, double b) { return std::max(a, b); }
}  // namespace

void Simulation::compute_forces(bool records_packed, double then_kick) {
  Grains& g = grains_;
  if (!records_packed) {
    pair_forces_.records.resize(g.size());
    for_grains(g.size(), [&](std::size_t begin, std::size_t end) { pack_records(g, pair_forces_.records, begin, end); });
  }
  // The class rule and the tangential dashpot are chosen here, once per step: the pair loop is
  // compiled once for each of the four combinations and never tests them.
  const auto pairs_with = [&](const auto& rule) {
    const Box& box = setup_.box;
    if (setup_.contact.tangential_dashpot) return compute_pair_forces<true>(g, list_, box, rule, pair_forces_);
    return compute_pair_forces<false>(g, list_, box, rule, pair_forces_);
  };
  const ContactTally pairs = setup_.contact.uniform()
                                 ? pairs_with(UniformContact{bed_law_})
                                 : pairs_with(BedOrMidairContact{bed_law_, midair_law_, bed_height_});
  // Per grain: its pair forces completed (the outer pairs it is second in), then the bottom wall,
  // gravity and the pair forces, in that order. Without force fields
  // the step's closing half kick is done in the same pass (then_kick = dt/2), saving one sweep
  // over the grains; with fields it must wait until they have added their forces.
  const std::size_t n = g.size();
  const double gravity = setup_.gravity;
  const SpringDashpot wall = wall_law_;
  const double kick_here = fields_.empty() ? then_kick : 0.0;
  // Off, the tangential wall drag is multiplied by zero: one multiply-add per grain, no branch.
  const SpringDashpot wall_tangent = setup_.contact.wall_tangential_damping ? wall : SpringDashpot{};
  const double wall_depth = for_grains(
      n,
      [&](std::size_t begin, std::size_t end) {
        subtract_incoming_pair_forces(list_, pair_forces_, begin, end);
        return close_forces(g, pair_forces_.sums.data(), wall, wall_tangent, gravity, kick_here, begin, end);
      },
      larger);
  for (auto& field : fields_) field->add_forces(g, setup_.box, time_);
  if (!fields_.empty() && then_kick > 0.0)
    for_grains(n, [&](std::size_t begin, std::size_t end) { half_kick(g, then_kick, begin, end); });
  tally_.max_overlap = std::max(pairs.max_overlap, 2.0 * wall_depth);  // a grain overlaps its image by 2(R - y)
  tally_.contacts = pairs.contacts;
  max_overlap_seen_ = std::max(max_overlap_seen_, tally_.max_overlap);
}


void Simulation::step() {
  Grains& g = grains_;
  simd::Record* records = pair_forces_.records.data();
  const auto [max_displacement2, lid_hits] = for_grains(
      g.size(),
      [&](std::size_t begin, std::size_t end) {
        return kick_and_drift(g, list_, records, dt_, setup_.box.height, begin, end);
      },
      DriftTally::combine);
  lid_hits_ += lid_hits;
  const bool rebuild = list_.needs_rebuild(max_displacement2);
  if (rebuild) list_.build(g, setup_.box);  // reorders the grains: the records are packed afresh
  time_ = static_cast<double>(steps_ + 1) * dt_;  // no accumulated round-off in t
  compute_forces(/*records_packed=*/!rebuild, /*then_kick=*/0.5 * dt_);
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
