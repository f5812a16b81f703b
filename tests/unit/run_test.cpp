// Running scenes (run/scene_run.hpp): a run is a function of its scene, bit for bit; a run
// stopped at a checkpoint and resumed is the same run as one never stopped; a checkpoint is only
// resumed by the scene it belongs to.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/scene.hpp"
#include "run/scene_run.hpp"
#include "simulation.hpp"
#include "threads.hpp"
#include "support/files.hpp"
#include "support/gas.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"
#include "support/threads.hpp"

namespace saltation {
namespace {

using test::DenseGas;
using test::dense_gas;
using test::six_block_gas;

namespace fs = std::filesystem;

using test::expect_same_grains;
using test::SplitAmongThreads;

RunSummary run(const std::string& text, RunOptions options = {}) {
  std::ostringstream log;
  options.log = &log;
  return run_scene(parse_scene(text, "scene.toml"), options);
}

// A 2D bed generated (poured and settled) from the seed, kept moving (zero_velocities = false)
// and run for 0.01 s = 2215 steps with a row of series.tsv every 20 steps.
std::string generated_scene(const fs::path& out, const fs::path& store, int seed) {
  return "[scene]\ndimension = 2\nseed = " + std::to_string(seed) + "\nduration_s = 0.01\n"
         "[domain]\nlength_D = 20\nheight_D = 30\n"
         "[contact]\ntau_c = 0.05\nrestitution = 0.7\n"
         "[bed]\nsource = \"generate\"\nlayers = 3\nzero_velocities = false\nstore = \"" + store.string() + "\"\n"
         "[output]\ndirectory = \"" + out.string() + "\"\nseries_interval_s = 9e-5\nprogress = false\n";
}

// The same seed gives the same bytes in series.tsv and the same final grains, whether the bed was
// settled for the run (first) or read back from the store (second); another seed gives another
// run, so the comparison can tell runs apart.
TEST(Run, SameSeedSameOutput) {
  test::TempDir tmp("run-seed");
  const fs::path store = tmp.path() / "beds";
  run(generated_scene(tmp / "a", store, 5));
  run(generated_scene(tmp / "b", store, 5));
  run(generated_scene(tmp / "c", store, 6));
  // (without the provenance lines: the date of each run)
  const std::string a = test::without_provenance(test::file_bytes(tmp / "a/series.tsv"));
  const std::string b = test::without_provenance(test::file_bytes(tmp / "b/series.tsv"));
  ASSERT_GT(std::count(a.begin(), a.end(), '\n'), 100);
  EXPECT_EQ(a, b) << "series.tsv differs between two runs of the same scene";
  EXPECT_NE(a, test::without_provenance(test::file_bytes(tmp / "c/series.tsv"))) << "another seed gave the same series";
  expect_same_grains(test::read_grains_file(tmp / "a/final.h5"), test::read_grains_file(tmp / "b/final.h5"), "final.h5");
  EXPECT_NE(test::read_grains_file(tmp / "a/final.h5").x, test::read_grains_file(tmp / "c/final.h5").x);
}

// Forty grains thrown about in a 2D box under gravity (explicit [[grain]] list, velocities from
// a fixed-seed generator), 0.01 s = 2215 steps, with checkpoints every 300 steps and snapshots.
std::string colliding_scene(const fs::path& out) {
  std::ostringstream s;
  s << std::setprecision(17);
  s << "[scene]\ndimension = 2\nseed = 9\nduration_s = 0.01\n"
       "[domain]\nlength_D = 20\nheight_D = 30\n"
       "[contact]\ntau_c = 0.05\nrestitution = 0.8\nrestitution_wall = 0.5\n"
       "[bed]\nsource = \"grains\"\n"
       "[output]\ndirectory = \"" << out.string() << "\"\nseries_interval_s = 9e-5\nsnapshot_interval_s = 0.002\n"
       "checkpoint_interval_steps = 300\nprogress = false\n";
  std::mt19937_64 rng(17);
  std::normal_distribution<double> speed(0.0, 3.0);
  std::uniform_real_distribution<double> size(0.8, 1.2);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 5; ++j)
      s << "[[grain]]\nd = " << size(rng) << "\nx = " << 1.25 + 2.5 * i << "\ny = " << 1.5 + 2.5 * j << "\nvx = " << speed(rng)
        << "\nvy = " << speed(rng) << "\n";
  return s.str();
}

std::vector<std::string> snapshot_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir / "snapshots")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// A grain alone in the air, crossing the periodic edge at x = L: the core wraps positions only
// when it rebuilds its pair list, and a lonely grain may move half its gap to the nearest grain
// (here ~10 D) before one, so in memory it ends at x ~ 22 > L = 20. The outputs hold it at
// x ~ 2, inside the box, where a reader of final.h5 or of the snapshots looks for it.
TEST(Run, OutputsHoldEveryGrainInsideThePeriodicBox) {
  test::TempDir tmp("run-wrap");
  // 0.003 s, some 600 steps of dt = t_c/50 = 0.001 sqrt(D/g): the flyer moves ~3 D along x.
  std::ostringstream s;
  s << "[scene]\ndimension = 2\nseed = 1\nduration_s = 0.003\n"
       "[domain]\nlength_D = 20\nheight_D = 30\n"
       "[contact]\ntau_c = 0.05\nrestitution = 0.7\n"
       "[bed]\nsource = \"grains\"\n"
       "[output]\ndirectory = \"" << (tmp / "out").string() << "\"\nsnapshot_interval_s = 0.003\nprogress = false\n"
       "[[grain]]\nd = 1\nx = 10\ny = 0.5\n"
       "[[grain]]\nd = 1\nx = 19\ny = 20\nvx = 5\n";
  const RunSummary summary = run(s.str());
  const double travelled = 5.0 * 0.001 * static_cast<double>(summary.steps);  // no force along x in flight
  ASSERT_GT(19.0 + travelled, 20.5) << "the flyer must cross the edge for the test to mean anything";
  for (const fs::path& file : {tmp / "out/final.h5", tmp / "out/snapshots" / snapshot_files(tmp / "out").back()}) {
    const Grains g = test::read_grains_file(file);
    ASSERT_EQ(g.size(), 2u);
    for (std::size_t i = 0; i < g.size(); ++i) {
      EXPECT_GE(g.x[i], 0.0) << file;
      EXPECT_LT(g.x[i], 20.0) << file;
    }
    EXPECT_NEAR(g.x[1], 19.0 + travelled - 20.0, 1e-9) << file << ": the flyer crossed the edge once";
  }
}

// Stopped at step 1000 (between two checkpoints), resumed, stopped again at 1500, resumed to the
// end: series.tsv (but for its provenance lines, which hold the date), the final grains and the
// snapshots are those of the run that never stopped.
// The scene `scene_of(dir)` run whole into `whole`, and into `pieces` stopped at step 1000
// (between two checkpoints), resumed and stopped at 1500, resumed to the end (2215 steps).
template <class SceneOf>
void run_whole_and_in_pieces(SceneOf scene_of, const fs::path& whole, const fs::path& pieces) {
  const RunSummary w = run(scene_of(whole));
  ASSERT_TRUE(w.completed);
  ASSERT_EQ(w.steps, 2215u);
  const std::string text = scene_of(pieces);
  RunSummary p = run(text, RunOptions{false, 1000, nullptr});
  EXPECT_FALSE(p.completed);
  EXPECT_EQ(p.steps, 1000u);
  EXPECT_TRUE(fs::exists(pieces / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(pieces / "series.tsv")) << "a stopped run must not leave a series under its final name";
  EXPECT_FALSE(fs::exists(pieces / "final.h5"));
  p = run(text, RunOptions{true, 1500, nullptr});
  EXPECT_FALSE(p.completed);
  EXPECT_EQ(p.steps, 1500u);
  p = run(text, RunOptions{true, 0, nullptr});
  EXPECT_TRUE(p.completed);
  EXPECT_EQ(p.steps, 2215u);
}

TEST(Run, ResumedRunIsBitForBitTheUninterruptedRun) {
  test::TempDir tmp("run-resume");
  const fs::path whole = tmp / "whole", pieces = tmp / "pieces";
  run_whole_and_in_pieces(colliding_scene, whole, pieces);

  const std::string series = test::without_provenance(test::file_bytes(whole / "series.tsv"));
  ASSERT_GT(std::count(series.begin(), series.end(), '\n'), 100);
  EXPECT_EQ(series, test::without_provenance(test::file_bytes(pieces / "series.tsv")));
  expect_same_grains(test::read_grains_file(whole / "final.h5"), test::read_grains_file(pieces / "final.h5"), "final.h5");
  const auto names = snapshot_files(whole);
  ASSERT_EQ(names.size(), 6u);  // t = 0, 0.002, ..., 0.01 s
  EXPECT_EQ(snapshot_files(pieces), names);
  for (const auto& name : names)
    expect_same_grains(test::read_grains_file(whole / "snapshots" / name), test::read_grains_file(pieces / "snapshots" / name),
                       name);
  EXPECT_EQ(test::file_bytes(whole / "snapshots.xdmf"), test::file_bytes(pieces / "snapshots.xdmf"));
}

// The colliding scene in the wind, weighed as disks (grain_mass.hpp; the 2D default, written
// out here so that a change of the default does not silently change the test): theta = 0.1 with
// feedback, so that the wind profile, h0 and the bed/mid-air classes (e = 0.8 and 0.5) all carry
// state across the checkpoints.
std::string windy_disk_scene(const fs::path& out) {
  std::string text = colliding_scene(out);
  const std::string wall = "restitution_wall = 0.5\n";
  const auto at = text.find(wall);
  if (at == std::string::npos) throw std::logic_error("colliding_scene has no restitution_wall line");
  text.insert(at + wall.size(), "restitution_midair = 0.5\n");
  return text + "[material]\ngrain_mass = \"disk\"\n[wind]\nshields = 0.1\nfeedback = true\n";
}

// A 2D run in the wind with disk masses, stopped at steps 1000 and 1500 and resumed, writes the
// bytes and grains of the run that never stopped; the grains of final.h5 weigh pi D^2 / 4
// (reduced units, thickness D_mean), not the sphere's pi D^3 / 6 (1.5 / D times as much).
// The masses are compared to a few ulps: the core's grain_mass() rounds the same product of
// pi / 4 and D^2, perhaps in another order (3 roundings, 4 eps relative at most).
TEST(Run, ResumedWindyDiskRunIsBitForBitTheUninterruptedRun) {
  test::TempDir tmp("run-resume-disk");
  const fs::path whole = tmp / "whole", pieces = tmp / "pieces";
  run_whole_and_in_pieces(windy_disk_scene, whole, pieces);

  const std::string series = test::without_provenance(test::file_bytes(whole / "series.tsv"));
  ASSERT_NE(series.find("bed_height_D"), std::string::npos) << "the wind's columns are missing: is the wind on?";
  {  // h0 (the last column) moves during the run: the classes' boundary is part of the state
    std::istringstream rows(series);
    std::string row;
    std::vector<std::string> heights;
    while (std::getline(rows, row))
      if (!row.empty() && row[0] != '#') heights.push_back(row.substr(row.rfind('\t') + 1));
    ASSERT_GT(heights.size(), 100u);
    EXPECT_GT(std::count_if(heights.begin(), heights.end(), [&](const std::string& h) { return h != heights.front(); }), 10)
        << "h0 stayed at " << heights.front() << ": the test would not reach the classes";
  }
  ASSERT_GT(std::count(series.begin(), series.end(), '\n'), 100);
  EXPECT_EQ(series, test::without_provenance(test::file_bytes(pieces / "series.tsv")));
  const Grains a = test::read_grains_file(whole / "final.h5"), b = test::read_grains_file(pieces / "final.h5");
  expect_same_grains(a, b, "final.h5");
  const auto names = snapshot_files(whole);
  ASSERT_EQ(names.size(), 6u);
  EXPECT_EQ(snapshot_files(pieces), names);
  for (const auto& name : names)
    expect_same_grains(test::read_grains_file(whole / "snapshots" / name), test::read_grains_file(pieces / "snapshots" / name),
                       name);

  ASSERT_EQ(b.size(), 40u);
  for (std::size_t i = 0; i < b.size(); ++i) {
    const double d = 2.0 * b.radius[i], disk = M_PI / 4.0 * d * d;
    EXPECT_NEAR(b.mass[i], disk, 4.0 * std::numeric_limits<double>::epsilon() * disk) << "grain " << b.id[i] << ", d = " << d;
    EXPECT_GT(std::abs(b.mass[i] - M_PI / 6.0 * d * d * d), 1e-3 * disk) << "grain " << b.id[i] << " weighs as a sphere";
  }
}

// A checkpoint belongs to its scene: resuming it with a scene text that changed (here one
// restitution) is refused, and so is resuming where there is no checkpoint.
TEST(Run, ResumeRefusesAChangedSceneOrAMissingCheckpoint) {
  test::TempDir tmp("run-refuse");
  const fs::path out = tmp / "out";
  const std::string text = colliding_scene(out);
  run(text, RunOptions{false, 400, nullptr});
  ASSERT_TRUE(fs::exists(out / "checkpoint.h5"));
  std::string changed = text;
  const auto at = changed.find("restitution = 0.8");
  ASSERT_NE(at, std::string::npos);
  changed.replace(at, 17, "restitution = 0.9");
  try {
    run(changed, RunOptions{true, 0, nullptr});
    FAIL() << "a changed scene resumed another scene's checkpoint";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("different scene"), std::string::npos) << e.what();
  }
  // The refused resume left the checkpoint as it was: the right scene still resumes it.
  EXPECT_TRUE(run(text, RunOptions{true, 0, nullptr}).completed);

  const std::string elsewhere = colliding_scene(tmp / "never-run");
  try {
    run(elsewhere, RunOptions{true, 0, nullptr});
    FAIL() << "resumed without a checkpoint";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no checkpoint"), std::string::npos) << e.what();
  }
}

// For a test about the split among threads: loops are split even below parallel_threshold()
// (400 grains are few), and the thread count is restored at the end.
// The core shares work among OpenMP threads so that every sum is taken in the same order
// whatever the thread count (threads.hpp): a dense 3D gas run on one thread and on two ends in
// the same state, bit for bit. (The suite runs tests with OMP_NUM_THREADS=1; this one sets the
// count itself.)
TEST(Run, ResultsDoNotDependOnTheThreadCount) {
  const DenseGas gas = dense_gas(21);
  Grains end[2];
  {
    const SplitAmongThreads split;
    for (int t = 0; t < 2; ++t) end[t] = test::run_on_threads(t + 1, gas.setup, gas.start, 300).grains();
  }
  expect_same_grains(end[0], end[1], "one thread against two");
  EXPECT_EQ(end[0].fx, end[1].fx);
  EXPECT_EQ(end[0].fy, end[1].fy);
}

// The threads' shares of the work blocks move as the run goes (towards the faster vCPU,
// simulation.cpp), so the result must not depend on them either: a gas of six blocks run on one
// thread, and on two with the shares skewed to one block and five, and to five and one, ends in
// the same state to the bit. The shares are what was set (the run moves them only on timings
// that differ by more than a block's worth, and the tallies are folded in any case).
TEST(Run, ResultsDoNotDependOnTheThreadsShares) {
  const DenseGas gas = six_block_gas(8);
  ASSERT_EQ(work_blocks(gas.start.size()), 6u);
  const SplitAmongThreads split;
  omp_set_num_threads(1);
  Simulation one(gas.setup, gas.start);
  one.run(200);
  omp_set_num_threads(2);
  for (const std::vector<std::size_t>& edges : {std::vector<std::size_t>{0, 1, 6}, std::vector<std::size_t>{0, 5, 6}}) {
    Simulation two(gas.setup, gas.start);
    two.share_blocks(edges);
    two.run(200);
    const std::string what = "two threads from shares " + std::to_string(edges[1]) + " + " + std::to_string(6 - edges[1]);
    expect_same_grains(one.grains(), two.grains(), what);
    EXPECT_EQ(one.grains().fx, two.grains().fx) << what;
  }
  Simulation bad(gas.setup, gas.start);
  EXPECT_THROW(bad.share_blocks({0, 3, 3, 6}), std::invalid_argument);
  EXPECT_THROW(bad.share_blocks({0, 5}), std::invalid_argument);
}

// A team of three. On a machine of fewer cores (the project's has two) its steps meet at the
// OpenMP barrier, since a spinning thread would hold a core the others need; on a larger one, at
// the backing-off barrier (backoff_barrier.hpp) with three members. Either way the run ends in
// the same state as on one thread, to the bit; a barrier that let a thread through early would
// show here as a different state (a grain's record read before its drift).
TEST(Run, ResultsDoNotDependOnTheThreadCountAboveTheCores) {
  const DenseGas gas = six_block_gas(9);
  ASSERT_EQ(work_blocks(gas.start.size()), 6u);  // two blocks a thread
  const SplitAmongThreads split;
  const Simulation one = test::run_on_threads(1, gas.setup, gas.start, 200);
  const Simulation three = test::run_on_threads(3, gas.setup, gas.start, 200);
  expect_same_grains(one.grains(), three.grains(), "one thread against three");
  EXPECT_EQ(one.grains().fx, three.grains().fx);
}

// Simulation::run fuses each step's closing pass with the next step's drift, and on several
// threads keeps all its steps in one parallel region; it must end where the same number of
// step() calls ends, bit for bit (the same operations in the same order), on one thread and on
// two, through pair-list rebuilds (a dense gas, fast enough to rebuild often).
TEST(Run, RunOfManyStepsEqualsStepByStep) {
  const DenseGas gas = dense_gas(5);
  const SplitAmongThreads split;
  for (int threads = 1; threads <= 2; ++threads) {
    omp_set_num_threads(threads);
    Simulation by_steps(gas.setup, gas.start), by_run(gas.setup, gas.start);
    for (int s = 0; s < 300; ++s) by_steps.step();
    by_run.run(100), by_run.run(1), by_run.run(199);
    EXPECT_GT(by_run.neighbours().builds(), 3u) << "no rebuilds inside the run: the test would prove little";
    const std::string what = std::to_string(threads) + " thread(s): run(100), run(1), run(199) against 300 steps";
    expect_same_grains(by_steps.grains(), by_run.grains(), what);
    EXPECT_EQ(by_steps.grains().fx, by_run.grains().fx) << what;
    EXPECT_EQ(by_steps.steps(), by_run.steps());
    EXPECT_EQ(by_steps.time(), by_run.time());
    EXPECT_EQ(by_steps.neighbours().builds(), by_run.neighbours().builds());
    EXPECT_EQ(by_steps.max_overlap_seen(), by_run.max_overlap_seen());
  }
}

}  // namespace
}  // namespace saltation
