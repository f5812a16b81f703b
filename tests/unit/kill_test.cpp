// Runs killed as a cluster or a user kills them, then resumed, are the run that was never
// stopped: SIGKILL (nothing written at the kill: the resume continues from the last periodic
// checkpoint, and cuts the series back to it) and SIGTERM (the run writes a checkpoint at the end
// of its step and exits with exit_code::interrupted), for the scene runner and for a case
// program, whose runs by workers each checkpoint. Compared are the datasets and the series
// rows, not the files' bytes: HDF5 files and the provenance lines hold dates.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"

#ifndef SALTATION_BINARY
#error "SALTATION_BINARY (the path of the saltation runner) must be defined by the build"
#endif
#ifndef CASE_BINARY
#error "CASE_BINARY (the path of a case program) must be defined by the build"
#endif

namespace saltation {
namespace {

namespace fs = std::filesystem;

const std::string saltation_program = test::program(SALTATION_BINARY, "SALTATION_TEST_BINARY");
const std::string case_program = test::program(CASE_BINARY, "SALTATION_TEST_CASE_BINARY");

// A 2D bed of four layers in the wind at theta = 0.1 with feedback and five grains dropped on it:
// saltation starts, so that grains, the wind's profile, h0 and the random stream all carry state
// across the kill. 0.2 s = 44,294 steps, about a second on one thread, a row of series.tsv every
// 1 ms, a snapshot every 20 ms, slice profiles every 2000 steps from 0.05 s on (the measurement
// a checkpoint must carry: on the steps of the checkpoints); `checkpoint_every` steps between
// checkpoints (0: none).
fs::path windy_scene(const test::TempDir& tmp, const std::string& name, int checkpoint_every) {
  const fs::path file = tmp / (name + ".toml");
  test::write_text(file, "[scene]\ndimension = 2\nseed = 3\nduration_s = 0.2\n"
                         "[domain]\nlength_D = 75\nheight_D = 60\n"
                         "[contact]\ntau_c = 0.05\nrestitution = 0.7\n"
                         "[bed]\nsource = \"generate\"\nlayers = 4\nstore = \"" + (tmp / "beds").string() + "\"\n"
                         "[trigger]\ngrains = 5\n"
                         "[wind]\nshields = 0.1\nfeedback = true\n"
                         "[measure]\nprofiles_from_s = 0.05\nprofiles_interval_s = 0.00903\n"
                         "[output]\ndirectory = \"" + (tmp / name).string() + "\"\nseries_interval_s = 0.001\n"
                         "snapshot_interval_s = 0.02\ncheckpoint_interval_steps = " + std::to_string(checkpoint_every) +
                         "\nprogress = false\n");
  return file;
}

std::vector<std::string> snapshot_names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir / "snapshots")) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The run in `pieces` ended as the run in `whole`: the series row for row, the profiles, the
// final grains and every snapshot's, and an index listing the same snapshots.
void expect_same_run(const fs::path& whole, const fs::path& pieces) {
  const std::string series = test::without_provenance(test::file_bytes(whole / "series.tsv"));
  ASSERT_GT(std::count(series.begin(), series.end(), '\n'), 150);
  EXPECT_EQ(series, test::without_provenance(test::file_bytes(pieces / "series.tsv")));
  const std::string profiles = test::without_provenance(test::file_bytes(whole / "profiles.tsv"));
  EXPECT_GT(std::count(profiles.begin(), profiles.end(), '\n'), 20);
  EXPECT_EQ(profiles, test::without_provenance(test::file_bytes(pieces / "profiles.tsv")));
  test::expect_same_grains(test::read_grains_file(whole / "final.h5"), test::read_grains_file(pieces / "final.h5"),
                           "final.h5");
  const auto names = snapshot_names(whole);
  ASSERT_EQ(names.size(), 11u);  // t = 0, 0.02, ..., 0.2 s
  EXPECT_EQ(snapshot_names(pieces), names);
  for (const auto& name : names)
    test::expect_same_grains(test::read_grains_file(whole / "snapshots" / name),
                             test::read_grains_file(pieces / "snapshots" / name), name);
  EXPECT_EQ(test::file_bytes(whole / "snapshots.xdmf"), test::file_bytes(pieces / "snapshots.xdmf"));
  EXPECT_FALSE(fs::exists(pieces / "checkpoint.h5")) << "a completed run keeps no checkpoint to resume by mistake";
}

// The series' length on disk (its partial file while the run goes).
std::uintmax_t series_bytes(const fs::path& dir) {
  std::error_code e;
  const auto n = fs::file_size(dir / "series.tsv.partial", e);
  return e ? 0 : n;
}

// The run never stopped, into `whole`, for the interrupted one to be compared with.
void run_whole(const test::TempDir& tmp, int checkpoint_every) {
  ASSERT_EQ(test::run_child(saltation_program, {windy_scene(tmp, "whole", checkpoint_every).string()}, tmp / "whole.log"),
            exit_code::ok)
      << test::text_of(tmp / "whole.log");
}

// The interrupted run of `scene` in `pieces` resumed to its end is the run in `whole`.
void resume_to_the_whole_run(const test::TempDir& tmp, const fs::path& scene) {
  ASSERT_FALSE(fs::exists(tmp / "pieces/final.h5"));
  ASSERT_EQ(test::run_child(saltation_program, {scene.string(), "--resume"}, tmp / "resumed.log"), exit_code::ok)
      << test::text_of(tmp / "resumed.log");
  expect_same_run(tmp / "whole", tmp / "pieces");
}

TEST(Kill, ASigkilledRunResumesToTheUninterruptedRun) {
  test::TempDir tmp("kill-9");
  ASSERT_NO_FATAL_FAILURE(run_whole(tmp, 2000));
  const fs::path scene = windy_scene(tmp, "pieces", 2000), pieces = tmp / "pieces";
  {
    test::Child run(saltation_program, {scene.string()}, tmp / "killed.log");
    // Killed once the profiles are being measured (the snapshot of t = 0.06 s is written, past a
    // checkpoint at step 12,000 or later) and the series has grown past the checkpoint: the
    // resume must cut the rows written after it (and a row perhaps half written) and redo them.
    std::uintmax_t at_snapshot = 0;
    ASSERT_TRUE(test::wait_until([&] { return fs::exists(pieces / "snapshots/snap_000003.h5") && (at_snapshot = series_bytes(pieces)) > 0; }, run));
    ASSERT_TRUE(test::wait_until([&] { return series_bytes(pieces) > at_snapshot + 2000; }, run));
    run.signal(SIGKILL);
    ASSERT_EQ(run.wait(), 128 + SIGKILL) << "the run ended before the kill: " << test::text_of(tmp / "killed.log");
  }
  resume_to_the_whole_run(tmp, scene);
}

// Without periodic checkpoints: the one the resume continues from is the one SIGTERM made.
TEST(Kill, ASigtermedRunCheckpointsExitsAsInterruptedAndResumesToTheUninterruptedRun) {
  test::TempDir tmp("kill-term");
  ASSERT_NO_FATAL_FAILURE(run_whole(tmp, 0));
  const fs::path scene = windy_scene(tmp, "pieces", 0), pieces = tmp / "pieces";
  {
    test::Child run(saltation_program, {scene.string()}, tmp / "terminated.log");
    ASSERT_TRUE(test::wait_until([&] { return fs::exists(pieces / "snapshots/snap_000002.h5"); }, run));
    run.signal(SIGTERM);
    ASSERT_EQ(run.wait(), exit_code::interrupted) << test::text_of(tmp / "terminated.log");
  }
  EXPECT_NE(test::text_of(tmp / "terminated.log").find("interrupted by SIGTERM"), std::string::npos)
      << test::text_of(tmp / "terminated.log");
  ASSERT_TRUE(fs::exists(pieces / "checkpoint.h5"));
  EXPECT_FALSE(fs::exists(pieces / "series.tsv")) << "an interrupted run leaves no series under its final name";
  resume_to_the_whole_run(tmp, scene);
}

// A case program's workers: SIGINT (Ctrl-C) while two runs are in progress on two workers. Each
// writes a checkpoint and the program exits as interrupted; started again, it continues both and
// keeps the runs an uninterrupted invocation keeps, number for number (only the wall time and the
// provenance lines differ).
TEST(Kill, ACaseProgramInterruptedCheckpointsEveryRunInProgressAndContinuesThem) {
  test::TempDir dir("kill-case");
  const auto arguments = [&](const char* store) {
    std::vector<std::string> a = {"--preset", "ci", "--workers", "2", "--no-figures", "--bed-store", (dir / "beds").string(),
                                  "--run-store", (dir / store).string(), "--out", (dir / store / "out").string(), "--param",
                                  "sweep=[0.1,0.2]", "series=[]", "grain_check=[]", "bed_height_check=[]",
                                  "perturbed_of_theta_c=[]", "settling_of_theta_c=[]", "transient_s=0.1", "--set",
                                  "scene.duration_s=0.6"};
    return a;
  };
  ASSERT_EQ(test::run_child(case_program, arguments("whole"), dir / "whole.log"), 0) << test::text_of(dir / "whole.log");
  const auto checkpoints = [&] {
    std::vector<fs::path> found;
    for (const auto& f : fs::directory_iterator(dir / "pieces"))
      if (f.path().string().ends_with(".checkpoint.h5")) found.push_back(f.path());
    return found;
  };
  {
    // Both runs are in progress once their first periodic checkpoint (every 0.6 s) is written.
    std::vector<std::string> a = arguments("pieces");
    a.insert(a.end(), {"--checkpoint-minutes", "0.01"});
    test::Child run(case_program, a, dir / "interrupted.log");
    ASSERT_TRUE(test::wait_until([&] { return fs::exists(dir / "pieces") && checkpoints().size() == 2; }, run))
        << test::text_of(dir / "interrupted.log");
    const std::string before = test::text_of(dir / "interrupted.log");
    run.signal(SIGINT);
    ASSERT_EQ(run.wait(), exit_code::interrupted) << test::text_of(dir / "interrupted.log");
    const std::string after = test::text_of(dir / "interrupted.log").substr(before.size());
    const std::regex written("checkpoint written");
    // (a periodic one may fall between the look at the log and the signal)
    EXPECT_GE(std::distance(std::sregex_iterator(after.begin(), after.end(), written), std::sregex_iterator()), 2)
        << "each run in progress writes its checkpoint at the signal:\n" << after;
    EXPECT_NE(after.find("interrupted by SIGINT: 2 run(s) stopped with a checkpoint"), std::string::npos) << after;
  }
  ASSERT_EQ(checkpoints().size(), 2u);
  ASSERT_EQ(test::run_child(case_program, arguments("pieces"), dir / "continued.log"), 0)
      << test::text_of(dir / "continued.log");
  EXPECT_TRUE(checkpoints().empty()) << "finished runs remove their checkpoints";
  const auto kept = [&](const char* store) {
    std::vector<std::string> runs;
    for (const auto& f : fs::directory_iterator(dir / store))
      if (f.path().extension() == ".tsv") {
        std::istringstream in(test::text_of(f.path()));
        std::string without;
        for (std::string line; std::getline(in, line);)
          if (line.rfind("scalar\twall_seconds", 0) != 0 && line.rfind("# provenance: ", 0) != 0) without += line + "\n";
        runs.push_back(without);
      }
    std::sort(runs.begin(), runs.end());
    return runs;
  };
  const auto whole = kept("whole"), pieces = kept("pieces");
  ASSERT_EQ(whole.size(), 2u);
  EXPECT_GT(whole[0].size(), 1000u);
  EXPECT_EQ(whole, pieces);
}

}  // namespace
}  // namespace saltation
