#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "blow_up.hpp"
#include "contact/pair_forces.hpp"
#include "contact/time_step.hpp"
#include "exit_codes.hpp"
#include "require.hpp"
#include "thread_team.hpp"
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
  require(max_overlap >= 0 && std::isfinite(max_overlap), "max_overlap_D", max_overlap, ">= 0 (0: the largest diameter)");
  if (grain_mass == GrainMass::disk && box.dimension != 2)
    throw std::invalid_argument("grain_mass = \"disk\" is a 2D rule (a disk of thickness D_mean); a 3D grain is a sphere");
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
  // Every grain weighed by the scene's rule: a checkpoint or a bed settled under another rule
  // comes back with the masses this run uses.
  weigh(grains_, setup_.grain_mass);
  bed_law_ = setup_.bed_law();
  midair_law_ = setup_.midair_law();
  wall_law_ = setup_.wall_law();
  dt_ = setup_.time_step();
  overlap_bound_ = setup_.max_overlap > 0 ? setup_.max_overlap : default_overlap_bound(grains_);
  list_.build(grains_, setup_.box);
  // The first step's half kick needs forces; the dashpot sees the initial velocities here.
  compute_forces();
}

void Simulation::add_field(std::unique_ptr<ForceField> field) {
  require_complete("add_field");
  field->add_columns(grains_);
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

// One pass over grains [begin, end), in the order of the velocity-Verlet step:
//  - `close`: the total force, bottom wall and gravity and the pair forces, then the closing half
//    kick (with close_kick);
//  - `drift`: the next step's opening half kick and drift, with what must see the new positions in
//    the same pass: the lid, the displacement since the pair list was built, the kernel's records.
// Both in one pass when no force field comes between them (Simulation::run): the same operations
// in the same order as two passes, so the same result bit for bit, with one sweep over the grains.
//
// Where the state lives: a drift leaves each grain's x and v in its pair-kernel record, and a
// close, which always follows one (or pack_records), reads them there. The fused pass then
// touches neither the grains' x, y, z, vx, vy, vz nor their radius and 1/m arrays: 72 bytes a
// grain less to pass through the cache each step (+5% on 4,500 grains, +11% on 18,000:
// bench/JOURNAL.md). It leaves those arrays behind; a close alone, the last pass of every run()
// and step(), writes them, and so does Simulation::sync_grains before a rebuild.
//
// `fields_first`: the force fields' forces (Simulation::step), computed after the drift into
// g.f{x,y,z}, which the drift cleared to -0 (x + -0 = x for every x, 0 and -0 included), are
// there when the close comes: the close adds them last, (walls + gravity + pairs) + fields. The
// fields read the drifted x and v from the grains' arrays, which the fused pass then writes too.
template <bool close, bool drift, bool fields_first = false>
GrainPassTally grain_pass(Grains& g, const GrainPassSetup& c, std::size_t begin, std::size_t end) {
  const double half = 0.5 * c.dt, dt = c.dt, lid = c.lid, gravity = c.gravity, close_kick = c.close_kick;
  const SpringDashpot wall = c.wall, wall_tangent = c.wall_tangent;
  double *x = g.x.data(), *y = g.y.data(), *z = g.z.data();
  double *vx = g.vx.data(), *vy = g.vy.data(), *vz = g.vz.data();
  double *fx = g.fx.data(), *fy = g.fy.data(), *fz = g.fz.data();
  const double *radius = g.radius.data(), *mass = g.mass.data(), *inv_mass = g.inv_mass.data();
  const double *x_ref = c.list->x_ref.data(), *y_ref = c.list->y_ref.data(), *z_ref = c.list->z_ref.data();
  const double* allowance2 = c.list->allowance2.data();
  const double* pair = c.sums ? c.sums[0].v : nullptr;  // grain i's pair force at pair[4 i .. 4 i + 2]
  simd::Record* records = c.records;
  double deepest = 0.0, excess2 = -std::numeric_limits<double>::infinity();
  // 32-bit counts (a block has fewer grains): AVX2 has no sum of 64-bit lanes that GCC 12 reduces
  // a loop with, and the whole pass then ran grain by grain there (15% of a bursts run).
  std::uint32_t hits = 0, non_finite = 0;
#pragma omp simd reduction(max : deepest, excess2) reduction(+ : hits, non_finite)
  for (std::size_t i = begin; i < end; ++i) {
    // Each grain's state in locals, loaded and stored once: the compiler cannot tell that the
    // arrays do not overlap, and would store and reload them between the two halves.
    double x_i, y_i, z_i, r_i, v_x, v_y, v_z, w_i, f_x, f_y, f_z;  // w = 1/m
    if constexpr (close) {
      const double* r = records[i].v;
      x_i = r[0], y_i = r[1], z_i = r[2], r_i = r[3], v_x = r[4], v_y = r[5], v_z = r[6], w_i = r[7];
      const double depth = r_i - y_i;
      const double drag = bottom_wall_drag(wall_tangent, mass[i], depth);
      f_x = drag * v_x + pair[4 * i];
      f_y = (bottom_wall_force(wall, mass[i], depth, v_y) - gravity * mass[i]) + pair[4 * i + 1];
      f_z = drag * v_z + pair[4 * i + 2];
      if constexpr (fields_first) f_x = f_x + fx[i], f_y = f_y + fy[i], f_z = f_z + fz[i];
      // Fused with the drift, the force is used at once and not stored: the next close pass
      // computes it afresh, and run() ends with a close pass alone, which stores it.
      if constexpr (!drift) fx[i] = f_x, fy[i] = f_y, fz[i] = f_z;
      if constexpr (drift && fields_first) fx[i] = -0.0, fy[i] = -0.0, fz[i] = -0.0;
      const double k = close_kick * w_i;
      v_x += k * f_x, v_y += k * f_y, v_z += k * f_z;
      deepest = std::max(deepest, depth);
    } else {
      x_i = x[i], y_i = y[i], z_i = z[i], r_i = radius[i], v_x = vx[i], v_y = vy[i], v_z = vz[i], w_i = inv_mass[i];
      f_x = fx[i], f_y = fy[i], f_z = fz[i];
      if constexpr (fields_first) fx[i] = -0.0, fy[i] = -0.0, fz[i] = -0.0;
    }
    if constexpr (drift) {
      const double k = half * w_i;
      v_x += k * f_x, v_y += k * f_y, v_z += k * f_z;
      x_i += dt * v_x, y_i += dt * v_y, z_i += dt * v_z;
      hits += reflect_at_lid(y_i, v_y, r_i, lid);
      const double dx = x_i - x_ref[i], dy = y_i - y_ref[i], dz = z_i - z_ref[i];
      const double excess = dx * dx + dy * dy + dz * dz - allowance2[i];
      excess2 = std::max(excess2, excess);
      // A position that is not finite (nor then its displacement) is counted in the same pass:
      // std::max drops a NaN, and no pair list can be built from it (blow_up.hpp). One compare
      // and one add per SIMD lane of grains, in a pass that loads and stores each grain anyway.
      non_finite += !(excess < std::numeric_limits<double>::infinity());
      records[i] = simd::make_record(x_i, y_i, z_i, r_i, v_x, v_y, v_z, w_i);
    }
    if constexpr (!(close && drift) || fields_first) x[i] = x_i, y[i] = y_i, z[i] = z_i, vx[i] = v_x, vy[i] = v_y, vz[i] = v_z;
  }
  GrainPassTally tally{deepest, {excess2, hits, non_finite, -std::numeric_limits<double>::infinity(), {}}};
  if constexpr (drift) {
    // The far grains of the block (a few of the thousands), from the records just written: their
    // displacements less c (NeighbourList::far_grains), and the box of them for the next c.
    const std::vector<std::uint32_t>& far = c.list->far_grains;
    const double* far_allowance2 = c.list->far_allowance2.data();
    const auto [cx, cy, cz] = c.far_centre;
    for (auto k = static_cast<std::size_t>(std::lower_bound(far.begin(), far.end(), begin) - far.begin()); k < far.size() && far[k] < end; ++k) {
      const std::uint32_t i = far[k];
      const double* r = records[i].v;
      const double dx = r[0] - x_ref[i], dy = r[1] - y_ref[i], dz = r[2] - z_ref[i];
      tally.drift.far_shift.add(dx, dy, dz);
      const double ex = dx - cx, ey = dy - cy, ez = dz - cz;
      tally.drift.largest_far_excess2 = std::max(tally.drift.largest_far_excess2, ex * ex + ey * ey + ez * ez - far_allowance2[k]);
    }
  }
  return tally;
}

GrainPassTally combine(const GrainPassTally& a, const GrainPassTally& b) {
  return {std::max(a.deepest, b.deepest), DriftTally::combine(a.drift, b.drift)};
}
ContactTally combine(const ContactTally& a, const ContactTally& b) { return ContactTally::combine(a, b); }

// Laps of the stages' wall time (Simulation::time_stages): each lap adds the time since the last
// one to a stage's sum. Off, it reads no clock.
class StageClock {
 public:
  explicit StageClock(bool on) : on_(on) {
    if (on_) last_ = std::chrono::steady_clock::now();
  }
  void lap(double& seconds) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    seconds += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

// The threads' tallies (one member of them) folded in thread order, as for_blocks does.
template <class Tally>
Tally fold(const ThreadTallies* tallies, int team, Tally ThreadTallies::*member) {
  Tally total = tallies[0].*member;
  for (int t = 1; t < team; ++t) total = combine(total, tallies[t].*member);
  return total;
}
}  // namespace

// The step in stages, each a function of a thread's share [begin, end) of the grains, so that one
// thread runs them on all the grains and a team on its shares, in one parallel region for a whole
// run of steps (grain_steps) or for one computation of the forces (compute_forces).

GrainPassSetup Simulation::pass_setup(double close_kick, const std::array<double, 3>& far_centre) {
  // Off, the tangential wall drag is multiplied by zero: one multiply-add per grain, no branch.
  const SpringDashpot wall_tangent = setup_.contact.wall_tangential_damping ? wall_law_ : SpringDashpot{};
  return {&list_,           pair_forces_.records.data(), pair_forces_.sums.data(), wall_law_, wall_tangent,
          setup_.gravity, dt_,  setup_.box.height,           close_kick, far_centre};
}

DriftTally Simulation::drift_stage(std::size_t begin, std::size_t end, const std::array<double, 3>& far_centre, bool fields_first) {
  const GrainPassSetup setup = pass_setup(0.0, far_centre);
  return (fields_first ? grain_pass<false, true, true>(grains_, setup, begin, end)
                       : grain_pass<false, true>(grains_, setup, begin, end)).drift;
}

// Between drift and forces, on one thread: the lid count and the clock (after the pair list, if
// it was rebuilt: grain_steps).
// Writes only what no stage reads, so that the next step's stages may start alongside it.
void Simulation::after_drift(const DriftTally& drift) {
  lid_hits_ += drift.lid_hits;
  tally_.non_finite = drift.non_finite;
  time_ = static_cast<double>(steps_ + 1) * dt_;  // no accumulated round-off in t
}

// The grains' positions and velocities from the records, where a fused pass left them.
void Simulation::sync_grains() {
  Grains& g = grains_;
  const simd::Record* records = pair_forces_.records.data();
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double* r = records[i].v;
    g.x[i] = r[0], g.y[i] = r[1], g.z[i] = r[2], g.vx[i] = r[4], g.vy[i] = r[5], g.vz[i] = r[6];
  }
}

// A thread's pairs, with each block of its share closed as soon as its forces are complete
// (pair_forces_of_blocks), and its closing tally added to `closed`.
ContactTally Simulation::pair_stage(std::size_t begin, std::size_t end, const Closing& closing, GrainPassTally& closed) {
  const auto close = [&](std::size_t block) { closed = combine(closed, close_block(block, closing)); };
  // The class rule and the tangential dashpot are chosen here: the pair loop is compiled once for
  // each of the four combinations and never tests them.
  const auto pairs_with = [&](const auto& rule) {
    const Box& box = setup_.box;
    if (setup_.contact.tangential_dashpot)
      return pair_forces_of_blocks<true>(list_, box, rule, pair_forces_, begin, end, close);
    return pair_forces_of_blocks<false>(list_, box, rule, pair_forces_, begin, end, close);
  };
  return setup_.contact.uniform() ? pairs_with(UniformContact{bed_law_})
                                  : pairs_with(BedOrMidairContact{bed_law_, midair_law_, bed_height_});
}

// The blocks of the share that pair_stage left open, once every thread's pairs are done.
void Simulation::close_stage(std::size_t begin, std::size_t end, const Closing& closing, GrainPassTally& closed) {
  close_remaining_blocks(list_, begin, end,
                         [&](std::size_t block) { closed = combine(closed, close_block(block, closing)); });
}

// One work block closed: its grains' pair forces completed (the outer pairs they are second in),
// then the bottom wall, gravity and the pair forces, in that order, and v += kick F / m; with
// `drift`, the next step's drift in the same pass (no force fields between them).
GrainPassTally Simulation::close_block(std::size_t block, const Closing& closing) {
  const std::size_t begin = block * work_block, end = std::min(grains_.size(), begin + work_block);
  subtract_incoming_pair_forces(list_, pair_forces_, begin, end);
  const GrainPassSetup setup = pass_setup(closing.kick, closing.far_centre);
  if (closing.fields_first)
    return closing.drift ? grain_pass<true, true, true>(grains_, setup, begin, end)
                         : grain_pass<true, false, true>(grains_, setup, begin, end);
  return closing.drift ? grain_pass<true, true>(grains_, setup, begin, end)
                       : grain_pass<true, false>(grains_, setup, begin, end);
}

// The deepest overlap of a step: of a pair, or of a grain and its mirror image, 2 (R - y).
double deepest_overlap(const ContactTally& pairs, const GrainPassTally& closed) {
  return std::max(pairs.max_overlap, 2.0 * closed.deepest);
}

// After the grains' own forces: the force fields, the closing half kick if they delayed it, tallies.
void Simulation::after_forces(const ContactTally& pairs, const GrainPassTally& closed, double then_kick) {
  StageClock clock(timing_ && !fields_.empty());
  for (auto& field : fields_) field->add_forces(grains_, setup_.box, time_);
  clock.lap(stage_seconds_.fields);
  if (!fields_.empty() && then_kick > 0.0)
    for_grains(grains_.size(), [&](std::size_t begin, std::size_t end) { half_kick(grains_, then_kick, begin, end); });
  clock.lap(stage_seconds_.integration);
  record_step(pairs, closed);
}

// The step's tallies, from its pairs and its close.
void Simulation::record_step(const ContactTally& pairs, const GrainPassTally& closed) {
  tally_.max_overlap = deepest_overlap(pairs, closed);
  tally_.contacts = pairs.contacts;
  tally_.non_finite = closed.drift.non_finite;  // the next step's drift, when fused with this close
  max_overlap_seen_ = std::max(max_overlap_seen_, tally_.max_overlap);
}

// The forces of the current state, with no kick: at the start, and when a field is added.
void Simulation::compute_forces() {
  const std::size_t n = grains_.size();
  pair_forces_.records.resize(n);
  prepare_pair_forces(grains_, list_, pair_forces_);
  ContactTally pairs;
  GrainPassTally closed;
  on_grain_team(n, [&](std::size_t begin, std::size_t end) {
    pack_records(grains_, pair_forces_.records, begin, end);
#pragma omp barrier
    GrainPassTally mine;
    const ContactTally my_pairs = pair_stage(begin, end, {0.0, false}, mine);
#pragma omp barrier
    close_stage(begin, end, {0.0, false}, mine);
#pragma omp critical
    pairs = ContactTally::combine(pairs, my_pairs), closed = combine(closed, mine);
  });
  after_forces(pairs, closed, 0.0);
}

// A step whose overlap went beyond the bound; every thread of a team asks with the same tallies.
bool Simulation::too_deep(const ContactTally& pairs, const GrainPassTally& closed) const {
  return deepest_overlap(pairs, closed) > overlap_bound_;
}

void Simulation::stop_if_failed() const {
  if (failed()) throw NumericalFailure(blow_up_report(*this));
}

// After a drift (the opening half kick and drift of a step), on every thread of the team: the
// pair list rebuilt if a grain has moved too far, its search shared by the team
// (NeighbourList::search_pairs), then after_drift; `first` (the last step's tallies) runs on one
// thread before them. Every thread folds the same tallies, so all take the same branch. Without a
// rebuild the other threads go on at once (nowait): the next step's stages read nothing that
// `first` and after_drift write, and write their tallies to the other set (grain_steps); the
// team's meeting after the next pair stage waits for the single thread.
// Returns false, with no rebuild, when a grain's new position is not finite: no list can be
// built from it, and the steps stop there (grain_steps), with the grains' arrays brought up to
// date for the diagnosis (blow_up.hpp).
template <class First>
bool Simulation::rebuild_if_needed(TeamMember& team, const DriftTally& drift, First first, std::array<double, 3>& far_centre) {
  if (drift.non_finite > 0) {
#pragma omp single
    first(), after_drift(drift), sync_grains();
    return false;
  }
  if (!drift.needs_rebuild()) {
#pragma omp single nowait
    first(), after_drift(drift);
    far_centre = drift.far_shift.centre();
    return true;
  }
  const auto parts = static_cast<std::size_t>(team.team());
#pragma omp single
  {
    first();
    sync_grains();
    // A grain of an unknown bed (h0 not set, 0) is never settled.
    list_.settle_below(bed_height_ > 0.0 ? bed_height_ - settled_depth : -std::numeric_limits<double>::infinity());
    list_.sort_grains(grains_, setup_.box);  // reorders the grains: the records are packed afresh
    list_.index_cells(grains_, setup_.box);
    list_.prepare_parts(parts);
  }
  list_.search_pairs(grains_, setup_.box, team.begin(), team.end(), team.thread());
  team.meet();
#pragma omp single
  {
    list_.finish_pairs(grains_, setup_.box, parts);
    prepare_pair_forces(grains_, list_, pair_forces_);
    pack_records(grains_, pair_forces_.records, 0, grains_.size());
    after_drift(drift);
  }
  far_centre = list_.far_shift(grains_.x.data(), grains_.y.data(), grains_.z.data()).centre();  // 0: all at their references
  return true;
}

// The grains' part of `steps` velocity-Verlet steps: half kick and drift, the pair list rebuilt
// if needed, the pair forces, then the walls, gravity and the closing half kick, block by block
// (close_block, in the pair stage for the blocks it completes, in the close stage for the rest);
// `between` runs on one thread after each step's close, with its tallies. With `fuse`, the close
// of each step but the last and the next step's half kick and drift are one pass (close_block).
// A step that goes wrong, an overlap beyond the bound or a drift that leaves a position not
// finite, is the last (blow_up.hpp): every thread folds the same tallies, so all stop together.
// On several threads it is all one parallel region (on_grain_team), each thread a TeamMember
// (thread_team.hpp) on its share of the blocks; the barrier and single directives bind to the
// region, and on one thread, called outside any region, they are a no-op and a plain block.
template <class Between>
void Simulation::grain_steps(std::uint64_t steps, double kick, bool fuse, Between between, From from, bool drift_after) {
  const std::size_t n = grains_.size();
  // step() with its fields between the rebuild and the pairs: its first call (no steps: the drift
  // and the rebuild), its second (from the pairs); run() starts at the drift with steps to do.
  const bool fields_first = from != From::drift || steps == 0;
  // Two records per thread, kept between calls (step() with force fields comes here every
  // step): a step writes one set, by its parity, while the last step's single thread may still
  // be reading the other (rebuild_if_needed).
  std::vector<ThreadTallies>& tallies = thread_tallies_;
  const auto max_team = static_cast<std::size_t>(omp_get_max_threads());
  tallies.resize(2 * max_team);
  const auto set = [&](std::uint64_t parity) { return tallies.data() + parity * max_team; };
  BackoffBarrier barrier;  // shared by the team
  on_grain_team(n, [&](std::size_t, std::size_t) {
    TeamMember team(shares_, barrier, n);
    const std::size_t t = team.thread();
    StageClock clock(timing_ && t == 0);
    StageSeconds& spent = stage_seconds_;  // written by thread 0 only
    bool sound = true;
    // The far grains' common shift c for each drift: the midpoint of their displacements at the
    // drift before, which left the positions that the grains' arrays hold here (a function of the
    // state: the same after a checkpoint restore); from pairs, the one the call before found.
    std::array<double, 3> far_centre = next_far_centre_;
    if (from != From::pairs) {
      DriftTally drift = pending_drift_;  // From::rebuild: the drift fused with the last close
      if (from == From::drift) {
        far_centre = list_.far_shift(grains_.x.data(), grains_.y.data(), grains_.z.data()).centre();
        // Half kick and drift (the first step's; a fused close does the next ones').
        set(0)[t].pass.drift = drift_stage(team.begin(), team.end(), far_centre, fields_first);
        team.meet();  // once per call: every step of a run driven by step() (force fields)
        clock.lap(spent.integration);
        drift = fold(set(0), team.team(), &ThreadTallies::pass).drift;
      }
      sound = rebuild_if_needed(team, drift, [] {}, far_centre);
      clock.lap(spent.rebuild);
    }
    for (std::uint64_t s = 0; sound && s < steps; ++s) {
      const bool last = s + 1 == steps;
      const Closing closing{kick, last ? drift_after : fuse, far_centre, fields_first};
      ThreadTallies* mine = set((s + 1) % 2);
      GrainPassTally closed;  // a local: it changes with every block closed
      // Pair forces; the walls, gravity and the closing half kick of each block they complete.
      mine[t].pairs = team.timed(mine[t].pair_seconds, [&] { return pair_stage(team.begin(), team.end(), closing, closed); });
      team.meet();
      clock.lap(spent.pairs);
      // The walls, gravity and the closing half kick of the blocks at the shares' edges.
      close_stage(team.begin(), team.end(), closing, closed);
      mine[t].pass = closed;
      team.meet();
      clock.lap(spent.integration);
      team.balance(s + 1, [&](std::size_t k) { return mine[k].pair_seconds; });
      const auto after_step = [&] {
        between(fold(mine, team.team(), &ThreadTallies::pairs), fold(mine, team.team(), &ThreadTallies::pass), last);
      };
      sound = !too_deep(fold(mine, team.team(), &ThreadTallies::pairs), fold(mine, team.team(), &ThreadTallies::pass));
      if (closing.drift && sound && !last) {
        const DriftTally drift = fold(mine, team.team(), &ThreadTallies::pass).drift;
        sound = rebuild_if_needed(team, drift, after_step, far_centre);  // the next step's drift was fused with the close
        clock.lap(spent.rebuild);
      } else {
#pragma omp single
        {
          after_step();
          if (closing.drift && last && sound) {
            // The next step's drift, fused with this close: its rebuild waits for the next call
            // (From::rebuild), after what comes between the steps (the bed height).
            pending_drift_ = fold(mine, team.team(), &ThreadTallies::pass).drift, drift_pending_ = true;
          } else if (closing.drift && !fields_first) {
            sync_grains();  // the fused pass left x and v in the records only
          }
        }
      }
    }
    // For the call that goes on from the pairs (step() with force fields).
    if (steps == 0 && t == 0) next_far_centre_ = far_centre;
    team.leave();
  });
}

void Simulation::share_blocks(const std::vector<std::size_t>& edges) { shares_.set(edges, work_blocks(grains_.size())); }

// Half kick and drift, the pair list rebuilt if needed, pair forces, walls and gravity
// (grain_steps), then the force fields and the closing half kick (after_forces).
//
// When no field reads the forces (ForceField::reads_forces), the fields are computed instead
// between the rebuild and the pairs, in their order and at the same time t, from the same drifted
// x and v, into forces the drift cleared, and the close adds their sum to the walls', gravity's
// and pairs' sum; the close is then complete, with its half kick, in the pass that may also do
// the next step's drift (drift_next: the same bits as two passes). Against the fields after the
// close, the force differs by roundings: there the sum was ((contacts + f1) + f2), each field's
// fx += m a or fx += -k s contracted into one fused multiply-add onto the sum before it (g++
// -march=native); here it is contacts + ((-0 + f1) + f2), each product rounded before its sum
// (bench/JOURNAL.md).
void Simulation::step(bool drift_next) {
  if (fields_.empty()) return run(1);
  const OnChosenTeam team(team_size_, 1);
  if (!fields_first()) {
    // The fields come after the grains' part and open their own parallel regions; the closing
    // half kick waits for their forces.
    ContactTally pairs;
    GrainPassTally closed;
    grain_steps(1, 0.0, false, [&](const ContactTally& p, const GrainPassTally& pass, bool) { pairs = p, closed = pass; });
    if (tally_.non_finite > 0) stop_if_failed();  // before the fields see a grain that is not finite
    after_forces(pairs, closed, 0.5 * dt_);
    ++steps_;
    stop_if_failed();
    return;
  }
  // The drift (or the tally of the one fused with the last close) and the rebuild, the fields,
  // then the pairs and the close.
  grain_steps(0, 0.0, false, [](const ContactTally&, const GrainPassTally&, bool) {}, drift_pending_ ? From::rebuild : From::drift);
  drift_pending_ = false;
  if (tally_.non_finite > 0) stop_if_failed();  // before the fields see a grain that is not finite
  StageClock clock(timing_);
  for (auto& field : fields_) field->add_forces(grains_, setup_.box, time_);
  clock.lap(stage_seconds_.fields);
  grain_steps(1, 0.5 * dt_, false, [&](const ContactTally& pairs, const GrainPassTally& pass, bool) {
    record_step(pairs, pass);
    ++steps_;
  }, From::pairs, drift_next);
  if (drift_pending_ && pending_drift_.non_finite > 0) {
    // Where the next step would stop, before its fields: the same state and count (grain_steps).
    drift_pending_ = false;
    after_drift(pending_drift_);
  }
  stop_if_failed();
}

bool Simulation::fields_first() const {
  return !fields_.empty() && std::none_of(fields_.begin(), fields_.end(), [](const auto& f) { return f->reads_forces(); });
}

void Simulation::require_complete(const char* what) const {
  if (drift_pending_)
    throw std::logic_error(std::string("Simulation::") + what +
                           ": the last step was fused with the next drift (step(true)); only step() may follow");
}

// Without force fields, the closing pass of each step and the drift of the next are one pass
// (close_block), and with more than one thread the steps of a ~20 ms window are one parallel
// region on the team chosen for it (team_size.hpp), with three barriers a step: the same
// operations in the same order as `steps` calls of a step, so the same result bit for bit
// (tests/unit/run_test.cpp).
void Simulation::run(std::uint64_t steps) {
  if (steps == 0) return;
  if (!fields_.empty()) {
    for (std::uint64_t s = 0; s < steps; ++s) step();
    return;
  }
  const double kick = 0.5 * dt_;
  // A window's last step is not fused with the next drift, which changes no bit.
  const bool one_thread = omp_get_max_threads() == 1;
  for (std::uint64_t done = 0; done < steps;) {
    const std::uint64_t window = one_thread ? steps : std::min(steps - done, team_size_.window_steps());
    {
      const OnChosenTeam team(team_size_, window);
      grain_steps(window, kick, true, [&](const ContactTally& pairs, const GrainPassTally& pass, bool) {
        after_forces(pairs, pass, kick);
        ++steps_;
      });
    }
    stop_if_failed();  // grain_steps ends a window early at the step that went wrong
    done += window;
  }
}

Simulation::State Simulation::state() const {
  require_complete("state");
  State s;
  s.grains = grains_;
  s.x_ref = list_.x_ref, s.y_ref = list_.y_ref, s.z_ref = list_.z_ref;
  s.time = time_, s.bed_height = bed_height_, s.max_overlap_seen = max_overlap_seen_;
  s.steps = steps_, s.lid_hits = lid_hits_;
  s.settled_grains = list_.settled();
  for (const auto& f : fields_) s.field_states.push_back(f->state());
  return s;
}

void Simulation::restore(const State& s) {
  if (s.field_states.size() != fields_.size())
    throw std::invalid_argument("checkpoint has " + std::to_string(s.field_states.size()) +
                                " force fields, the scene has " + std::to_string(fields_.size()));
  // The models hold their columns by index: the state must hold the same columns in that order.
  const auto names = [](const Grains& g) {
    std::string list;
    for (const GrainColumn& c : g.columns()) list += " " + c.name;
    return list.empty() ? std::string(" (none)") : list;
  };
  if (names(s.grains) != names(grains_))
    throw std::invalid_argument("checkpoint has the grain columns" + names(s.grains) + ", the scene has" + names(grains_));
  drift_pending_ = false;
  grains_ = s.grains;
  weigh(grains_, setup_.grain_mass);  // the same rule as at construction: the same bits
  if (!(setup_.max_overlap > 0)) overlap_bound_ = default_overlap_bound(grains_);
  list_.x_ref = s.x_ref, list_.y_ref = s.y_ref, list_.z_ref = s.z_ref;
  list_.rebuild_from_reference(grains_, setup_.box, s.settled_grains);
  prepare_pair_forces(grains_, list_, pair_forces_);
  time_ = s.time, bed_height_ = s.bed_height, max_overlap_seen_ = s.max_overlap_seen;
  steps_ = s.steps, lid_hits_ = s.lid_hits;
  for (std::size_t k = 0; k < fields_.size(); ++k) fields_[k]->restore(s.field_states[k]);
}

}  // namespace saltation
