// A stronger wind first ([wind] start_shields, start_s, start_ramp_s): the wind blows at
// start_shields until start_s, then at shields (at once, or lowered linearly over start_ramp_s);
// nothing else about the run changes, and a run continued from a checkpoint past the start, or
// within the ramp, lowers its wind as the uninterrupted run did.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/scene.hpp"
#include "run/scene_run.hpp"
#include "run/scene_steps.hpp"
#include "support/files.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"

namespace saltation {
namespace {

// A small 2D bed (3 layers, 20 D) in a wind, 0.02 s = ~4400 steps; `wind` adds lines to [wind].
std::string wind_scene(const std::string& store, const std::string& wind) {
  return "[scene]\ndimension = 2\nseed = 3\nduration_s = 0.02\n"
         "[domain]\nlength_D = 20\nheight_D = 40\n"
         "[contact]\ntau_c = 0.05\nrestitution = 0.7\n"
         "[bed]\nsource = \"generate\"\nlayers = 3\nstore = \"" + store + "\"\n"
         "[trigger]\ngrains = 3\n"
         "[wind]\nshields = 0.05\n" + wind;
}

struct WindRun {
  Grains grains;
  double shields_at_start, shields_at_end;
};

// Steps the scene to its end, reading the wind's theta after the first step and at the end.
WindRun run_steps(const Scene& scene) {
  std::ostringstream log;
  SceneSteps steps(scene, initial_grains(scene, log));
  steps.step();
  const double first = steps.wind()->shields();
  while (steps.sim().steps() < steps.total_steps()) steps.step();
  return {steps.sim().grains(), first, steps.wind()->shields()};
}

TEST(WindStart, BlowsAtStartShieldsThenAtShields) {
  test::TempDir dir;
  const Scene scene = parse_scene(wind_scene(dir.path().string(), "start_shields = 0.2\nstart_s = 0.01\n"), "s.toml");
  const WindRun r = run_steps(scene);
  // theta from u* and back: equal to round-off (a few ulp of the square and the square root).
  EXPECT_NEAR(r.shields_at_start, 0.2, 1e-12);
  EXPECT_NEAR(r.shields_at_end, 0.05, 1e-12);
}

// A start as strong as the wind after it changes nothing: the mechanism itself (the profile's
// new u*, set at the start's end) leaves every grain's state bit for bit where the plain wind
// puts it; a start at a stronger wind does move the grains (so the comparison can tell).
TEST(WindStart, AStartAtTheSameWindIsThePlainWind) {
  test::TempDir dir;
  const std::string store = dir.path().string();
  const WindRun plain = run_steps(parse_scene(wind_scene(store, ""), "plain.toml"));
  const WindRun same = run_steps(parse_scene(wind_scene(store, "start_shields = 0.05\nstart_s = 0.01\n"), "same.toml"));
  test::expect_same_grains(plain.grains, same.grains);
  const WindRun stronger = run_steps(parse_scene(wind_scene(store, "start_shields = 0.3\nstart_s = 0.01\n"), "strong.toml"));
  double largest = 0.0;
  for (std::size_t i = 0; i < plain.grains.size(); ++i) largest = std::max(largest, std::abs(plain.grains.vx[i] - stronger.grains.vx[i]));
  EXPECT_GT(largest, 1e-6);
}

// A run of the scene with `wind` lines, interrupted after `stop_after` steps and continued from
// its checkpoint, against the same run uninterrupted: the same series and final state.
void expect_resumed_run_is_the_same(const std::string& wind, std::uint64_t stop_after) {
  test::TempDir dir;
  const auto text = [&](const std::string& out) {
    return wind_scene(dir.path().string(), wind) + "[output]\ndirectory = \"" + (dir.path() / out).string() +
           "\"\nprogress = false\n";
  };
  std::ostringstream log;
  RunOptions options;
  options.log = &log;
  run_scene(parse_scene(text("whole"), "whole.toml"), options);
  options.stop_after_steps = stop_after;
  run_scene(parse_scene(text("pieces"), "pieces.toml"), options);
  options.stop_after_steps = 0, options.resume = true;
  run_scene(parse_scene(text("pieces"), "pieces.toml"), options);
  // The series without its provenance lines (each run's date and scene file name).
  EXPECT_EQ(test::without_provenance(test::file_bytes(dir.path() / "whole" / "series.tsv")),
            test::without_provenance(test::file_bytes(dir.path() / "pieces" / "series.tsv")));
  test::expect_same_grains(test::read_grains_file(dir.path() / "whole" / "final.h5"),
                           test::read_grains_file(dir.path() / "pieces" / "final.h5"));
}

// Interrupted after the start's end (~1100 of ~4400 steps) and continued: the same run.
TEST(WindStart, AResumedRunPastTheStartIsTheSameRun) {
  expect_resumed_run_is_the_same("start_shields = 0.2\nstart_s = 0.005\n", 3000);
}

// The ramp: theta falls linearly in time from start_shields to shields over start_ramp_s. Each
// step's theta is a function of its step count alone, so the middle of the ramp is the mean of
// the two to round-off, and the ramp's steps fall monotonically.
TEST(WindStart, TheRampLowersThetaLinearly) {
  test::TempDir dir;
  const Scene scene =
      parse_scene(wind_scene(dir.path().string(), "start_shields = 0.2\nstart_s = 0.005\nstart_ramp_s = 0.01\n"), "s.toml");
  std::ostringstream log;
  SceneSteps steps(scene, initial_grains(scene, log));
  const std::uint64_t start = steps.steps_in(0.005), ramp = steps.steps_in(0.01);
  ASSERT_GT(ramp, 100u);
  double previous = 0.2, middle = NAN;
  while (steps.sim().steps() < start + ramp + 10) {
    const std::uint64_t k = steps.sim().steps();  // the step about to run: its wind is set before it
    steps.step();
    const double theta = steps.wind()->shields();
    if (k < start) {
      EXPECT_NEAR(theta, 0.2, 1e-12) << "step " << k;
    } else {
      EXPECT_LE(theta, previous + 1e-12) << "step " << k;
    }
    if (k == start + ramp / 2) middle = theta;
    if (k >= start + ramp) {
      EXPECT_NEAR(theta, 0.05, 1e-12) << "step " << k;
    }
    previous = theta;
  }
  // ramp / 2 rounds down for an odd ramp: half a step's change, 0.15 / ramp, at most.
  EXPECT_NEAR(middle, 0.125, 0.15 / static_cast<double>(ramp) + 1e-12);
  // A sudden drop and a ramp of zero are the same run.
  const WindRun sudden = run_steps(parse_scene(wind_scene(dir.path().string(), "start_shields = 0.2\nstart_s = 0.005\n"), "a.toml"));
  const WindRun zero =
      run_steps(parse_scene(wind_scene(dir.path().string(), "start_shields = 0.2\nstart_s = 0.005\nstart_ramp_s = 0\n"), "b.toml"));
  test::expect_same_grains(sudden.grains, zero.grains);
}

// Interrupted within the ramp (from ~1100 to ~3300 of ~4400 steps) and continued: the same run.
TEST(WindStart, AResumedRunWithinTheRampIsTheSameRun) {
  expect_resumed_run_is_the_same("start_shields = 0.2\nstart_s = 0.005\nstart_ramp_s = 0.01\n", 2000);
}

TEST(WindStart, BadKeysAreNamed) {
  struct Case {
    std::string wind, key;
  };
  for (const Case& c : {Case{"start_s = 0.01\n", "start_s"}, Case{"start_shields = 0.2\n", "start_s"},
                        Case{"start_shields = 0.2\nstart_s = 0.05\n", "start_s"},
                        Case{"start_shields = -1\nstart_s = 0.01\n", "start_shields"},
                        Case{"start_ramp_s = 0.01\n", "start_ramp_s"},
                        Case{"start_shields = 0.2\nstart_s = 0.005\nstart_ramp_s = -1\n", "start_ramp_s"}}) {
    try {
      parse_scene(wind_scene("/nonexistent", c.wind), "s.toml");
      ADD_FAILURE() << c.wind << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace saltation
