// A run that goes wrong says so, and stops (core/blow_up.hpp): two grains placed at the same
// point give forces that are not numbers, and a grain shot at 1e4 sqrt(g D) into a soft bed
// overlaps far beyond anything the contact law describes. Before this check both runs went on to
// their end and exited 0, with NaN or a 2,149 D overlap in every output (issue #17). Each is
// stopped at the step it went wrong, on one thread and on two alike, with a diagnosis naming the
// step, the grains and their neighbours; the runner exits 5 (exit_codes.hpp) and keeps the last
// good checkpoint. Every check is exact: there is no tolerance in this file.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "blow_up.hpp"
#include "exit_codes.hpp"
#include "io/checkpoint.hpp"
#include "simulation.hpp"
#include "support/files.hpp"
#include "support/gas.hpp"
#include "support/program.hpp"
#include "support/temp_dir.hpp"
#include "support/threads.hpp"

namespace saltation {
namespace {

namespace fs = std::filesystem;

// What `work` throws as a NumericalFailure; empty when it does not.
template <class Work>
std::string failure_of(Work work) {
  try {
    work();
  } catch (const NumericalFailure& e) {
    return e.what();
  }
  return "";
}

SimulationSetup quiet_2d() {
  SimulationSetup s;
  s.box.dimension = 2, s.box.length = 10.0, s.box.height = 200.0, s.box.width = 1.3;
  return s;
}

// Two grains at one point: r = 0, the normal d / |d| is 0/0. The first step's drift carries the
// NaN force into their positions, and the step stops there: step 1, before any pair list is
// built from a position that is not a number.
TEST(BlowUp, TwoGrainsAtOnePointStopTheFirstStep) {
  for (bool by_run : {false, true}) {
    Grains g;
    g.add(1.0, 5.0, 2.0, 0.0);
    g.add(1.0, 5.0, 2.0, 0.0);
    g.add(1.0, 8.0, 0.5, 0.0);  // a grain at rest on the wall, untouched
    Simulation sim(quiet_2d(), g);
    const std::string what = failure_of([&] { by_run ? sim.run(100) : sim.step(); });
    ASSERT_FALSE(what.empty()) << "the run went on with grains that are not finite";
    EXPECT_TRUE(sim.failed());
    EXPECT_EQ(sim.last_step().non_finite, 2u);
    EXPECT_EQ(sim.steps(), 0u) << "stopped in the first step's drift";
    for (const char* part : {"at step 1 ", "2 grain(s) with a position, velocity or force that is not finite", "grain 0 (d = 1)",
                             "grain 1 (d = 1)", "listed neighbours: 1"})
      EXPECT_NE(what.find(part), std::string::npos) << part << " not in:\n" << what;
  }
}

// The dense gas of run_test.cpp with one more grain shot down at 1e4 sqrt(g D) from above it.
test::DenseGas gas_with_a_shot_grain() {
  test::DenseGas gas = test::dense_gas(3);
  gas.start.add(1.0, 5.0, 30.0, 5.0, 0.0, -1e4, 0.0);
  return gas;
}

// The shot grain passes through the gas (tau_c = 0.05: a soft contact for that speed) and into
// the wall, whose mirror image it overlaps beyond the largest diameter. run(n) stops at the step
// where step() stops, on one thread and on two: the team decides from the same tallies.
TEST(BlowUp, AGrainShotIntoASoftBedStopsAtTheStepItsOverlapPassesTheBound) {
  const test::DenseGas gas = gas_with_a_shot_grain();
  const test::SplitAmongThreads split;
  std::uint64_t failed_at = 0;
  {
    omp_set_num_threads(1);
    Simulation by_steps(gas.setup, gas.start);
    const std::string what = failure_of([&] {
      while (by_steps.steps() < 10000) by_steps.step();
    });
    ASSERT_FALSE(what.empty()) << "the shot grain went through unnoticed";
    EXPECT_GT(by_steps.last_step().max_overlap, by_steps.overlap_bound());
    EXPECT_EQ(by_steps.overlap_bound(), default_overlap_bound(gas.start));
    EXPECT_NE(what.find("the bound ([contact] max_overlap_D) is"), std::string::npos) << what;
    EXPECT_NE(what.find("grain 400 "), std::string::npos) << "the shot grain (id 400) is named:\n" << what;
    failed_at = by_steps.steps();
  }
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation by_run(gas.setup, gas.start);
    EXPECT_FALSE(failure_of([&] { by_run.run(10000); }).empty()) << threads << " thread(s)";
    EXPECT_EQ(by_run.steps(), failed_at) << threads << " thread(s): run(n) stops where step() stops";
  }
}

// A 2D scene of explicit grains, 0.01 s (2,215 steps), a checkpoint every `checkpoint_every` steps.
std::string scene(const fs::path& out, const std::string& grains, const std::string& contact = "", int checkpoint_every = 1) {
  return "[scene]\ndimension = 2\nduration_s = 0.01\n[domain]\nlength_D = 10\nheight_D = 200\n[contact]\ntau_c = 0.05\n" +
         contact + "[bed]\nsource = \"grains\"\n[output]\ndirectory = \"" + out.string() +
         "\"\nprogress = false\ncheckpoint_interval_steps = " + std::to_string(checkpoint_every) + "\n" + grains;
}

std::string grain(double x, double y, double vy = 0.0) {
  return "[[grain]]\nx = " + std::to_string(x) + "\ny = " + std::to_string(y) + "\nvy = " + std::to_string(vy) + "\n";
}

// The runner's view: exit 5, the diagnosis, no output under a final name.
TEST(BlowUp, TheRunnerExitsNumericalFailureWithTheDiagnosis) {
  test::TempDir dir("blow-up-nan");
  test::write_text(dir / "scene.toml", scene(dir / "out", grain(5, 2) + grain(5, 2) + grain(8, 0.5)));
  EXPECT_EQ(test::run_saltation((dir / "scene.toml").string(), dir / "log"), exit_code::numerical_failure) << test::file_bytes(dir / "log");
  const std::string log = test::file_bytes(dir / "log");
  for (const char* part : {"saltation: error: ", "went wrong at step 1 ", "not finite", "grain 0 ", "grain 1 ", "listed neighbours",
                           "no checkpoint was written"})
    EXPECT_NE(log.find(part), std::string::npos) << part << " not in:\n" << log;
  EXPECT_FALSE(fs::exists(dir / "out" / "series.tsv"));
  EXPECT_FALSE(fs::exists(dir / "out" / "final.h5"));
  EXPECT_FALSE(fs::exists(dir / "out" / "checkpoint.h5"));
}

// A soft bed of nine grains (two layers) and a grain shot down at it at 1e4 sqrt(g D), with a
// checkpoint every step: the run stops when the overlap passes the bound, and the checkpoint it
// leaves is the step before, every grain finite (the failed step did not replace it).
TEST(BlowUp, AGrainShotIntoASoftBedStopsTheRunAndKeepsTheLastGoodCheckpoint) {
  test::TempDir dir("blow-up-shot");
  std::string bed;
  for (int k = 0; k < 5; ++k) bed += grain(2.0 + k, 0.5);
  for (int k = 0; k < 4; ++k) bed += grain(2.5 + k, 1.36);
  test::write_text(dir / "scene.toml", scene(dir / "out", bed + grain(4.0, 100.0, -1e4)));
  EXPECT_EQ(test::run_saltation((dir / "scene.toml").string(), dir / "log"), exit_code::numerical_failure) << test::file_bytes(dir / "log");
  const std::string log = test::file_bytes(dir / "log");
  for (const char* part : {"went wrong at step ", "largest overlap of the step", "the bound ([contact] max_overlap_D) is 1 (the default",
                           "grain 9 ", "listed neighbours", "the last good checkpoint is"})
    EXPECT_NE(log.find(part), std::string::npos) << part << " not in:\n" << log;
  const auto at = log.find("went wrong at step ") + 19;
  const std::uint64_t failed_step = std::stoull(log.substr(at));
  ASSERT_TRUE(fs::exists(dir / "out" / "checkpoint.h5"));
  const Checkpoint kept = read_checkpoint(dir / "out" / "checkpoint.h5");
  EXPECT_EQ(kept.state.steps + 1, failed_step) << "the checkpoint of the step before the failure";
  for (std::size_t i = 0; i < kept.state.grains.size(); ++i)
    EXPECT_TRUE(std::isfinite(kept.state.grains.y[i] + kept.state.grains.vy[i])) << "grain " << i;
  EXPECT_FALSE(fs::exists(dir / "out" / "series.tsv"));
  EXPECT_FALSE(fs::exists(dir / "out" / "final.h5"));
  EXPECT_TRUE(fs::exists(dir / "out" / "series.tsv.partial")) << "the series up to the failure is kept, as partial";
}

// The bound is the scene's key: a grain dropped from 2 D onto the wall overlaps it by some 0.05 D,
// beyond a bound set to 0.001 D, and within the default (1 D) the same scene runs to its end.
TEST(BlowUp, TheBoundIsTheScenesKey) {
  test::TempDir dir("blow-up-key");
  test::write_text(dir / "tight.toml", scene(dir / "tight", grain(5, 2), "max_overlap_D = 0.001\n", 1000));
  EXPECT_EQ(test::run_saltation((dir / "tight.toml").string(), dir / "tight.log"), exit_code::numerical_failure);
  const std::string tight = test::file_bytes(dir / "tight.log");
  EXPECT_NE(tight.find("max_overlap_D) is 0.001"), std::string::npos) << tight;
  test::write_text(dir / "default.toml", scene(dir / "default", grain(5, 2), "", 1000));
  EXPECT_EQ(test::run_saltation((dir / "default.toml").string(), dir / "default.log"), exit_code::ok)
      << test::file_bytes(dir / "default.log");
}

}  // namespace
}  // namespace saltation
