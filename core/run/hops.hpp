// Hops (thesis L4028-4041, MODEL.md §5): "each time a particle crosses a certain height
// approximately above the surface of the particle bed, we save the highest position the particle
// reached and how long it took until the particle crossed the same height with a descending
// velocity. When the particle returns to the particle bed, we reset the counter". The reference
// height is h0 + [measure] hop_reference_D (1 D: above the bed's top grains, whose centres rock
// about h0); a hop starts when a grain's centre is found above it after being below, and ends
// when it is found below again: its maximum height (above h0, the largest centre height seen)
// and its flight time go into histograms. Grains are checked every [measure] hops_interval_s
// (asked for by a value > 0; otherwise no observer exists: no cost), from profiles_from_s on; a
// hop under way at the first check is not counted (its start is unknown). Checking at an interval
// dt_h instead of every step misses the apex by at most g dt_h^2 / 8 in height (5e-4 D at
// dt_h = 2e-4 s, D = 0.2 mm) and the crossings by dt_h in time; hops shorter than dt_h are missed.
// Grains are told apart by id, so the pair search's reordering does not matter.
//
// Launches ([measure] hop_launches): how many grains leave the bed through a mid-air collision.
// Each hop is told by its grain's last contact before it crossed the reference height: with a
// partner at or below h0 (a bed contact: the splash, a rebound), or with both centres above h0 (a
// mid-air pair of restitution_classes.hpp), and then whether the partner was itself in flight
// (above the reference height: a grain struck upwards by one in the air) or not (two grains of
// the soft bed's top, whose centres rock about h0, in contact). The listed pairs are looked at
// every half contact time, floor(t_c / 2 dt) steps: a contact of the linear law lasts t_c whatever
// the impact (every pair has the same t_c, MODEL.md §2), so every contact is seen at least once.
// When one look finds a grain in several kinds, the one from higher up is taken (in flight, then
// mid-air, then bed): a top grain rests on its neighbours in lasting contacts, the blow from the
// air is what changes its motion. Off, nothing is looked at (no cost).
#pragma once

#include <cstdint>
#include <vector>

#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

class HopTracker : public Observer {
 public:
  // Histogram bins of the maximum height above h0, D_mean.
  static constexpr double bin_D = 0.5;

  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  bool reads_after(std::uint64_t step) const override {
    return (launches_ && step + contacts_every_ >= from_ && step % contacts_every_ == 0) || (step >= from_ && step % every_ == 0);
  }
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  // Table `hops`: max_height_D (bin centres above h0), hops, flight_time_sum_s,
  // flight_time_sq_sum_s2 and, with launches, launched_midair (a mid-air pair) and
  // launched_from_flight (of those, the partner in flight); scalars hops_counted, hop_reference_D
  // and, with launches, hops_launched_midair and hops_launched_from_flight.
  void record(RunRecord& r) const;

  // One check of every grain at time t (s) with bed height h0 (D): what after_step does at its
  // interval; public for the tests.
  void check(const Grains& g, double t, double h0);
  // One look at the simulation's listed pairs in contact, with bed height h0: each grain above h0
  // in contact remembers the kind of its contact (what after_step does every half contact time
  // when launches are asked for; public for the tests, which also switch launches on with it).
  void see_contacts(const Simulation& sim, double h0);

 private:
  enum Phase : int { unknown = 0, below = 1, flying = 2, flying_uncounted = 3 };
  enum Contact : int { none = 0, bed = 1, midair = 2, from_flight = 3 };
  std::uint64_t from_ = 0, every_ = 1, contacts_every_ = 1;
  double reference_D_ = 1.0;
  bool launches_ = false;
  std::vector<double> phase_, start_s_, top_D_;  // by grain id (doubles: they go into the checkpoint)
  std::vector<double> hops_, time_sum_, time_sq_sum_;  // by height bin
  std::vector<double> last_contact_, launch_;  // by grain id, with launches
  std::vector<double> launched_midair_, launched_from_flight_;  // by height bin, with launches
  std::vector<char> seen_now_;                 // by grain id: in a contact at this look
  void count(double height, double flight, double launch);
  void ensure_grains(std::size_t ids);
};

}  // namespace saltation
