// A DEM run: grains in a box, their contacts, the walls, gravity and any force fields, advanced
// by velocity Verlet (eqs. 2.8, 2.12).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "box.hpp"
#include "contact/pair_forces.hpp"
#include "contact/restitution_classes.hpp"
#include "force_field.hpp"
#include "grain_mass.hpp"
#include "grains.hpp"
#include "neighbour_list.hpp"
#include "team_size.hpp"
#include "thread_team.hpp"

namespace saltation {

struct SimulationSetup {
  Box box;
  ContactClasses contact;
  double steps_per_contact = 50.0;  // n_c = t_c / dt
  double gravity = 1.0;             // reduced: 1, or 1 - rho_a/rho_s with buoyancy; 0 switches it off
  double neighbour_skin = 0.1;      // D_mean
  // An overlap deeper than this stops the run as failed (blow_up.hpp), D_mean; 0: the default,
  // the largest grain's diameter.
  double max_overlap = 0.0;
  GrainMass grain_mass = GrainMass::sphere;  // how a grain of diameter D_i weighs (grain_mass.hpp)

  // The contact laws of the classes for this time step (restitution calibrated to dt when asked).
  SpringDashpot bed_law() const { return contact.bed(steps_per_contact); }
  SpringDashpot midair_law() const { return contact.midair(steps_per_contact); }
  SpringDashpot wall_law() const { return contact.wall(steps_per_contact); }

  // Throws std::invalid_argument naming the parameter, its value and the valid range.
  void validate() const;
  double time_step() const { return contact.contact_time / steps_per_contact; }
};

// What a drift pass saw: the largest d_i^2 - a_i^2, a grain's squared displacement since the pair
// list was built less its allowance squared (neighbour_list.hpp; > 0: the list must be rebuilt),
// the grains reflected at the lid, and the grains whose new position is not a finite number
// (their velocity or force was not: x += dt (v + dt/2 F/m); blow_up.hpp).
struct DriftTally {
  double largest_excess2 = -std::numeric_limits<double>::infinity();
  std::uint64_t lid_hits = 0;
  std::uint64_t non_finite = 0;
  // The far grains' (NeighbourList::far_grains): the largest |d - c|^2 - b^2, and the box of
  // their displacements, whose midpoint is the next step's c. Minima and maxima: the same
  // whatever the threads' split.
  double largest_far_excess2 = -std::numeric_limits<double>::infinity();
  NeighbourList::Shift far_shift;

  static DriftTally combine(const DriftTally& a, const DriftTally& b) {
    return {std::max(a.largest_excess2, b.largest_excess2), a.lid_hits + b.lid_hits, a.non_finite + b.non_finite,
            std::max(a.largest_far_excess2, b.largest_far_excess2), NeighbourList::Shift::combine(a.far_shift, b.far_shift)};
  }
  bool needs_rebuild() const { return NeighbourList::needs_rebuild(largest_excess2) || largest_far_excess2 > 0.0; }
};

// What the per-grain passes need besides the grains' arrays.
struct GrainPassSetup {
  const NeighbourList* list;
  simd::Record* records;
  const simd::Slot* sums;    // the grains' pair forces, complete
  SpringDashpot wall, wall_tangent;
  double gravity, dt, lid;
  double close_kick;         // closing v += close_kick F / m (dt/2, or 0 when force fields follow)
  std::array<double, 3> far_centre;  // c, the far grains' common shift for this drift (grain_steps)
};

struct GrainPassTally {
  double deepest = 0.0;  // R - y, the deepest reach below the wall
  DriftTally drift;
};

// One thread's tallies of a step, on a cache line of its own: the threads write them as they go,
// and a line shared by two threads would move between their caches at every write.
struct alignas(64) ThreadTallies {
  GrainPassTally pass;
  ContactTally pairs;
  double pair_seconds = 0.0;  // the wall time of the thread's pair stage (for its share's size)
};

// The wall time of the steps' stages as the team's first thread sees them, in seconds, when
// Simulation::time_stages is on (the saltation benchmark's shares of the step): a thread's wait
// at the meeting that ends a stage goes to that stage, so a stage's time is the team's.
// `integration` is the drift (half kick, drift, displacement check) and the close (walls,
// gravity, the closing half kick) of the blocks the pair stage did not close; `pairs` the pair
// forces with the blocks closed among them (with no force field a close is fused with the next
// drift: Simulation::run); `rebuild` the pair list's rebuilds; `fields` the force fields.
struct StageSeconds {
  double integration = 0.0, rebuild = 0.0, pairs = 0.0, fields = 0.0;
};

// What the last step saw, for diagnostics and outputs.
struct StepTally {
  double max_overlap = 0.0;    // largest grain-grain or grain-wall overlap, D_mean
  std::size_t contacts = 0;    // grain-grain pairs in contact
  std::uint64_t non_finite = 0;  // grains whose last drift left a position that is not finite
};

class Simulation {
 public:
  Simulation(SimulationSetup setup, Grains grains);

  // One velocity-Verlet step: half kick, drift, (re)list pairs if needed, forces, half kick.
  // A step that goes wrong (failed()) throws NumericalFailure (exit_codes.hpp) with the
  // diagnosis of blow_up.hpp, at the step where it went wrong.
  // With `drift_next`, when the scene's force fields allow (none of them reads the forces:
  // ForceField::reads_forces), the step's close is one pass with the next step's half kick and
  // drift, the same bits as the two passes of step(): until the next step() the grains then hold the next drift's
  // x(t + dt) and v(t + dt/2), not this step's state, and nothing but set_bed_height and step()
  // may come between (grains() and state() throw std::logic_error); for a caller that neither
  // reads nor changes the grains after this step (SceneSteps::run, where no observer looks).
  void step(bool drift_next = false);
  // `steps` steps, the same as calling step() that often, bit for bit, but faster without force
  // fields (one pass over the grains between two steps' pair forces, one parallel region). Stops
  // and throws as step() does.
  void run(std::uint64_t steps);
  void add_field(std::unique_ptr<ForceField> field);

  // How the threads of run() and step() share the work blocks (thread_team.hpp): thread t takes
  // blocks [edges[t], edges[t + 1]), edges[0] = 0, edges.back() = the block count, each share at
  // least one block. By default equal shares, which the run then moves a block at a time towards
  // the faster thread; results do not depend on them (tests/unit/run_test.cpp sets skewed ones).
  void share_blocks(const std::vector<std::size_t>& edges);
  const std::vector<std::size_t>& block_shares() const { return shares_.edges(); }
  // How many threads the steps have taken lately: all OpenMP allows, or one when one was faster
  // (team_size.hpp).
  const TeamSize& team_size() const { return team_size_; }

  // Bed height h0 used by the bed/mid-air restitution classes (set by the wind's bed-height rule),
  // and for the settled bed of the pair list, the grains more than settled_depth below it.
  void set_bed_height(double h0) { bed_height_ = h0; }
  double bed_height() const { return bed_height_; }

  const SimulationSetup& setup() const { return setup_; }
  const Box& box() const { return setup_.box; }
  const Grains& grains() const { return require_complete("grains"), grains_; }
  Grains& grains() { return require_complete("grains"), grains_; }
  // Whether the last step was fused with the next drift (step(true)).
  bool drift_pending() const { return drift_pending_; }
  const NeighbourList& neighbours() const { return list_; }
  const std::vector<std::unique_ptr<ForceField>>& fields() const { return fields_; }
  double time() const { return time_; }
  double dt() const { return dt_; }
  std::uint64_t steps() const { return steps_; }
  const StepTally& last_step() const { return tally_; }
  double max_overlap_seen() const { return max_overlap_seen_; }
  std::uint64_t lid_hits() const { return lid_hits_; }
  // The overlap beyond which a step fails (SimulationSetup::max_overlap, or its default), and
  // whether the last step did: a grain's position not finite, or an overlap beyond the bound.
  double overlap_bound() const { return overlap_bound_; }
  bool failed() const { return last_step().non_finite > 0 || last_step().max_overlap > overlap_bound_; }

  // The stages' wall times (StageSeconds), summed over the steps while on; off by default, when
  // no clock is read.
  void time_stages(bool on) { timing_ = on; }
  const StageSeconds& stage_seconds() const { return stage_seconds_; }
  void reset_stage_seconds() { stage_seconds_ = {}; }

  // Checkpoint support: the full state, in memory order (io/checkpoint.cpp).
  struct State {
    Grains grains;
    std::vector<double> x_ref, y_ref, z_ref;
    double time = 0.0, bed_height = 0.0, max_overlap_seen = 0.0;
    std::uint64_t steps = 0, lid_hits = 0;
    std::uint64_t settled_grains = 0;  // the pair list's settled bed, grains [0, settled_grains)
    std::vector<std::vector<double>> field_states;
  };
  State state() const;
  // Restores a state taken from a simulation with the same setup, fields and grain columns
  // (Grains::add_column, in the same order): the pair list is rebuilt from the stored reference
  // positions, so the run continues bit for bit.
  void restore(const State& s);

 private:
  // Forces of the current positions and velocities (at the start, and when a field is added).
  void compute_forces();
  // The step's stages (simulation.cpp): the *_stage functions run on a thread's share of the
  // grains, the after_* functions on one thread between them.
  // How a step's grains are closed: v += kick F / m, and with `drift` the next step's drift.
  struct Closing {
    double kick;
    bool drift;
    std::array<double, 3> far_centre = {};  // with `drift`: the far grains' c (GrainPassSetup)
    bool fields_first = false;  // the fields' forces already in g.f (step(), grain_pass)
  };
  // Where grain_steps starts: at the drift; at the rebuild, after the drift fused with the last
  // call's close (pending_drift_); at the pairs, after a call from the drift or the rebuild for
  // no steps, and the fields (step()).
  enum class From { drift, rebuild, pairs };
  bool fields_first() const;  // step() computes the fields before the pairs (none reads the forces)
  void require_complete(const char* what) const;
  GrainPassSetup pass_setup(double close_kick, const std::array<double, 3>& far_centre = {});
  DriftTally drift_stage(std::size_t begin, std::size_t end, const std::array<double, 3>& far_centre, bool fields_first);
  void after_drift(const DriftTally& drift);
  void sync_grains();  // x and v from the pair kernel's records (grain_pass)
  ContactTally pair_stage(std::size_t begin, std::size_t end, const Closing& closing, GrainPassTally& closed);
  void close_stage(std::size_t begin, std::size_t end, const Closing& closing, GrainPassTally& closed);
  GrainPassTally close_block(std::size_t block, const Closing& closing);
  void after_forces(const ContactTally& pairs, const GrainPassTally& closed, double then_kick);
  void record_step(const ContactTally& pairs, const GrainPassTally& closed);
  bool too_deep(const ContactTally& pairs, const GrainPassTally& closed) const;
  void stop_if_failed() const;
  template <class First>
  bool rebuild_if_needed(TeamMember& team, const DriftTally& drift, First first, std::array<double, 3>& far_centre);
  // With `drift_after`, the last step's close is fused with the next drift, whose tally waits in
  // pending_drift_ for the next call (From::rebuild). A call for no steps, or from the rebuild or
  // the pairs, is step()'s with its fields first (grain_pass).
  template <class Between>
  void grain_steps(std::uint64_t steps, double kick, bool fuse, Between between, From from = From::drift, bool drift_after = false);

  SimulationSetup setup_;
  Grains grains_;
  NeighbourList list_;
  std::vector<std::unique_ptr<ForceField>> fields_;
  SpringDashpot bed_law_, midair_law_, wall_law_;
  PairForces pair_forces_;
  std::vector<ThreadTallies> thread_tallies_;  // for grain_steps
  BlockShares shares_;  // grain_steps' shares of the work blocks
  TeamSize team_size_;  // the team for step() and each window of run()
  double dt_;
  double time_ = 0.0;
  double bed_height_ = 0.0;
  // The depth below h0, D_mean, beyond which the pair list keeps the bed between its builds
  // (NeighbourList::settle_below): the grains above it, the bed's top two layers and more, are
  // moved by impacts and rebuilt with the grains in flight.
  static constexpr double settled_depth = 2.0;
  std::uint64_t steps_ = 0;
  std::uint64_t lid_hits_ = 0;
  double max_overlap_seen_ = 0.0;
  double overlap_bound_ = 0.0;
  StepTally tally_;
  bool timing_ = false;
  // step(true): the next drift done with the last close; its tally, and the far grains' c that
  // a call of grain_steps from the drift or the rebuild found for the one from the pairs.
  bool drift_pending_ = false;
  DriftTally pending_drift_;
  std::array<double, 3> next_far_centre_ = {};
  StageSeconds stage_seconds_;
};

}  // namespace saltation
