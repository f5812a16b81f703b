// The measurements of a windy run under fused steps (Simulation::step(true), SceneSteps::run):
// every observer declares the steps after which it reads the state (Observer::reads_after), and
// the loop fuses the steps after which none does. Each of them (the flux series, the slice
// profiles, ch. 7's granular profiles, hops with their launches, mid-air collision counts, the
// laser sheet), alone in a windy run with fused steps, measures bit for bit what it measures in
// the same run step by step: one that read at a step it had not declared would throw (a pending
// drift makes grains() and state() throw) or, where it reads only tallies, see other numbers.
// Alone, so that no other's samples keep its steps unfused: a granular profile that declared
// only every other sample of its own makes the test fail.
#include <gtest/gtest.h>

#include <iomanip>
#include <random>
#include <sstream>

#include "io/scene.hpp"
#include "run/granular_profiles.hpp"
#include "run/hops.hpp"
#include "run/laser_sheet.hpp"
#include "run/midair_collisions.hpp"
#include "run/observers.hpp"
#include "run/scene_run.hpp"
#include "run/scene_steps.hpp"

namespace saltation {
namespace {

// Forty grains thrown about in a 2D box in the wind with its feedback and mid-air collisions,
// 0.01 s = 2215 steps: samples every 20 steps (flux, profiles, ch. 7), hops every 10 with their
// launches looked at every floor(n_c / 2) = 25 steps, and the sheet every 44; most steps between
// are fused.
std::string windy_measured_scene() {
  std::ostringstream s;
  s << std::setprecision(17)
    << "[scene]\ndimension = 2\nseed = 9\nduration_s = 0.01\n"
       "[domain]\nlength_D = 20\nheight_D = 30\n"
       "[contact]\ntau_c = 0.05\nrestitution = 0.8\nrestitution_wall = 0.5\nrestitution_midair = 0.5\n"
       "[bed]\nsource = \"grains\"\n"
       "[material]\ngrain_mass = \"disk\"\n"
       "[wind]\nshields = 0.1\nfeedback = true\n"
       "[measure]\nflux_interval_s = 9e-5\nprofiles_from_s = 0.002\nprofiles_interval_s = 9e-5\n"
       "granular_profiles = true\nhops_interval_s = 4.5e-5\nhop_launches = true\nmidair_collision_counts = true\n"
       "laser_sheet_interval_s = 2e-4\nlaser_sheet_y_from_D = -10\nlaser_sheet_y_to_D = 20\n"
       "[output]\nprogress = false\n";
  // A bed of two rows at rest (h0 about 2 D by the packing rule), twenty grains flying above it.
  for (int row = 0; row < 2; ++row)
    for (int i = 0; i < 20; ++i) s << "[[grain]]\nx = " << 0.25 + i + 0.5 * row << "\ny = " << 0.5 + 0.87 * row << "\n";
  std::mt19937_64 rng(17);
  std::normal_distribution<double> speed(0.0, 6.0);
  std::uniform_real_distribution<double> size(0.8, 1.2);
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 2; ++j)
      s << "[[grain]]\nd = " << size(rng) << "\nx = " << 1.0 + 2.0 * i << "\ny = " << 4.0 + 3.0 * j << "\nvx = " << speed(rng)
        << "\nvy = " << speed(rng) << "\n";
  return s.str();
}

// Counts the steps left with a pending drift (fused with the next); with `every_step`, reads
// after every step, so that no step is fused.
class FusedStepCount : public Observer {
 public:
  explicit FusedStepCount(bool every_step) : every_step_(every_step) {}
  bool reads_after(std::uint64_t) const override { return every_step_; }
  void after_step(const SceneSteps& s) override { fused += s.sim().drift_pending(); }
  std::uint64_t fused = 0;

 private:
  bool every_step_;
};

struct Measured {
  std::vector<double> state;  // of the observer
  std::vector<double> x;      // the grains' at the end
  std::uint64_t fused = 0;
  RunRecord record;
};

enum class Measurement { flux, profiles, granular_profiles, hops, midair_collisions, laser_sheet };
const char* name(Measurement m) {
  const char* names[] = {"flux", "profiles", "granular profiles", "hops", "mid-air collisions", "laser sheet"};
  return names[int(m)];
}

// The scene run with one measurement alone (so that no other's samples keep its steps unfused).
Measured measure(const Scene& scene, Measurement which, bool step_by_step) {
  std::ostringstream log;
  SceneSteps steps(scene, initial_grains(scene, log));
  FluxSeries flux;
  ProfileMean profiles;
  GranularProfileMean granular;
  HopTracker hops;
  MidairCollisionCount collisions;
  LaserSheetCamera camera(scene.measure.laser_sheet, {});
  Observer* const observer[] = {&flux, &profiles, &granular, &hops, &collisions, &camera};
  FusedStepCount count(step_by_step);
  steps.run(steps.total_steps(), {observer[int(which)], &count});
  Measured m{observer[int(which)]->state(), steps.sim().state().grains.x, count.fused, {}};
  granular.record(m.record), hops.record(m.record), collisions.record(m.record);
  return m;
}

// An observer's state holds what it measured (its sums, series and histograms): equal vectors of
// doubles are the same measurement bit for bit. The fusion changes no operation of the step
// (WindFusedSteps in wind_test.cpp), so nothing but an observer reading a half step, or not
// reading where it should, can differ.
TEST(FusedObservers, WindyRunMeasuresWhatTheStepByStepRunMeasures) {
  const Scene scene = parse_scene(windy_measured_scene(), "windy-measured.toml");
  ASSERT_TRUE(scene.wind_on);
  for (Measurement which : {Measurement::flux, Measurement::profiles, Measurement::granular_profiles, Measurement::hops,
                            Measurement::midair_collisions, Measurement::laser_sheet}) {
    const Measured fused = measure(scene, which, false), plain = measure(scene, which, true);
    EXPECT_EQ(plain.fused, 0u) << name(which);
    // Samples every 10 to 44 steps: most of the 2215 steps are fused, or the test proves little.
    EXPECT_GT(fused.fused, 1000u) << name(which);
    EXPECT_FALSE(plain.state.empty()) << name(which) << ": nothing measured";
    EXPECT_EQ(fused.state, plain.state) << name(which);
    EXPECT_EQ(fused.x, plain.x) << name(which);
    // What the observers saw, so that equal states are no two empty measurements: hops, mid-air
    // contacts and a hop launched by one (the flying grains meet above the bed).
    if (which == Measurement::granular_profiles) {
      EXPECT_GT(fused.record.scalar("granular_profile_samples"), 0.0);
    }
    if (which == Measurement::hops) {
      EXPECT_GT(fused.record.scalar("hops_counted"), 0.0);
      EXPECT_GT(fused.record.scalar("hops_launched_midair"), 0.0);
    }
    if (which == Measurement::midair_collisions) {
      EXPECT_GT(fused.record.scalar("midair_contacts_counted"), 0.0);
    }
  }
}

}  // namespace
}  // namespace saltation
