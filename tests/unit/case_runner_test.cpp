// The case runner's gate (cases/common/case_runner.hpp), on the committed results of the 2D case
// re-checked without running (--check-only, seconds): a missing regression reference fails the
// case (exit 1, a test that cannot pass by accident), a present one that the results meet passes
// (exit 0), a reference the results miss fails (exit 1), and a bad option is an error naming it
// (exit 2). The thesis targets never decide the exit status: they are reported in check.tsv.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>
#include <string>

#include "support/damage.hpp"
#include "video_bursts.hpp"
#include "support/program.hpp"
#include "support/temp_dir.hpp"

#ifndef CASE_BINARY
#error "CASE_BINARY (the path of a case program) must be defined by the build"
#endif
#ifndef SOURCE_DIR
#error "SOURCE_DIR (the project's root) must be defined by the build"
#endif

namespace saltation {
namespace {

namespace fs = std::filesystem;

int run(const std::string& arguments, const fs::path& log) { return test::run_program(CASE_BINARY, arguments, log); }

std::string text(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(CaseRunner, TheRegressionGateFailsWithoutAReferenceAndPassesOrFailsOnOne) {
  test::TempDir dir("case-runner");
  const fs::path root = SOURCE_DIR, reference = root / "reference" / "jump_metastability_2d";
  const fs::path results = root / "cases" / "jump_metastability_2d" / "results" / "ci";
  const std::string check = "--preset ci --check-only --results " + results.string() + " --out " + (dir.path() / "out").string();

  // Only the thesis targets, no ci.tsv.
  fs::create_directories(dir.path() / "no_reference");
  fs::copy_file(reference / "targets.tsv", dir.path() / "no_reference" / "targets.tsv");
  EXPECT_EQ(run(check + " --reference " + (dir.path() / "no_reference").string(), dir.path() / "a.log"), 1);
  EXPECT_NE(text(dir.path() / "a.log").find("no regression reference"), std::string::npos) << text(dir.path() / "a.log");

  EXPECT_EQ(run(check + " --reference " + reference.string(), dir.path() / "b.log"), 0) << text(dir.path() / "b.log");

  // The same reference with q~(0.10) moved by ten of its tolerances.
  fs::create_directories(dir.path() / "moved");
  fs::copy_file(reference / "targets.tsv", dir.path() / "moved" / "targets.tsv");
  std::ifstream in(reference / "ci.tsv");
  std::ofstream out(dir.path() / "moved" / "ci.tsv");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("q_theta_0.100\t", 0) == 0) line = "q_theta_0.100\tci run\t1.0\t0.01\tmoved by the test";
    out << line << "\n";
  }
  out.close();
  EXPECT_EQ(run(check + " --reference " + (dir.path() / "moved").string(), dir.path() / "c.log"), 1) << text(dir.path() / "c.log");

  // --write-reference drafts <preset>.tsv.received beside the reference, with this run's values,
  // and leaves the reference itself alone (a person renames it).
  EXPECT_EQ(run(check + " --reference " + (dir.path() / "moved").string() + " --write-reference", dir.path() / "e.log"), 1);
  const std::string received = text(dir.path() / "moved" / "ci.tsv.received");
  EXPECT_NE(received.find("q_theta_0.100\tci run\t0.0"), std::string::npos) << "our value, not the reference's 1.0:\n" << received;
  EXPECT_NE(text(dir.path() / "moved" / "ci.tsv").find("q_theta_0.100\tci run\t1.0"), std::string::npos);

  EXPECT_EQ(run("--preset nosuch --check-only", dir.path() / "d.log"), 2);
  EXPECT_NE(text(dir.path() / "d.log").find("PRESET = nosuch is not a preset"), std::string::npos) << text(dir.path() / "d.log");
}

// A run stopped with a checkpoint (exit 3) and started again continues from it, and what it keeps
// is the run an uninterrupted invocation keeps, number for number (only its wall time and its
// provenance line, which holds the date, differ):
// the flux series, the stop test's state and the profile sums go through the checkpoint with the
// grains and the random stream. One short 2D run at theta = 0.1, stopped at about a third.
TEST(CaseRunner, AnInterruptedRunContinuesFromItsCheckpointToTheSameRun) {
  test::TempDir dir("case-runner-resume");
  const std::string custom =
      "--preset ci --workers 1 --no-figures --bed-store " + (dir.path() / "beds").string() +
      " --param sweep=[0.1] series=[] grain_check=[] bed_height_check=[] perturbed_of_theta_c=[] settling_of_theta_c=[]"
      " transient_s=0.1 --set scene.duration_s=0.3";
  const auto store = [&](const char* name) { return " --run-store " + (dir.path() / name).string() + " --out " + (dir.path() / name / "out").string(); };
  ASSERT_EQ(run(custom + store("whole"), dir.path() / "whole.log"), 0) << text(dir.path() / "whole.log");
  ASSERT_EQ(run(custom + store("pieces") + " --stop-after-steps 20000", dir.path() / "first.log"), 3) << text(dir.path() / "first.log");
  const auto files = [&](const char* name, const std::string& ending) {
    std::vector<fs::path> found;
    for (const auto& f : fs::directory_iterator(dir.path() / name))
      if (f.path().string().size() > ending.size() && f.path().string().ends_with(ending)) found.push_back(f.path());
    return found;
  };
  ASSERT_EQ(files("pieces", ".checkpoint.h5").size(), 1u) << "the interrupted run left its checkpoint";
  ASSERT_EQ(run(custom + store("pieces"), dir.path() / "second.log"), 0) << text(dir.path() / "second.log");
  EXPECT_TRUE(files("pieces", ".checkpoint.h5").empty()) << "a finished run removes its checkpoint";
  const auto kept = [&](const char* name) {
    const auto runs = files(name, ".tsv");
    EXPECT_EQ(runs.size(), 1u);
    std::istringstream in(runs.empty() ? "" : text(runs[0]));
    std::string without_wall;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("scalar\twall_seconds", 0) != 0 && line.rfind("# provenance: ", 0) != 0) without_wall += line + "\n";
    return without_wall;
  };
  const std::string whole = kept("whole"), pieces = kept("pieces");
  EXPECT_GT(whole.size(), 1000u);
  EXPECT_EQ(whole, pieces);
}

// The preset's laser sheet (case_runner.hpp: `laser_sheet`) films a run without entering its key:
// the kept run has the file name and the numbers of the same run unfilmed (the camera changes
// nothing it films), and the series kept beside it is, stopped at a checkpoint and continued, the
// series of an uninterrupted run, one sample a frame with none repeated or lost; with
// --laser-sheet-frames its PNG frames, through the tunnel's pipeline (tools/video: grey, binary at
// 0.06, white pixels), count what the series says, frame by frame. A second invocation reuses the
// filmed run; a run kept unfilmed is filmed again. The 2D run of the test above, a frame every 0.01 s.
TEST(CaseRunner, ThePresetsLaserSheetFilmsARunOutsideItsKeyAndAcrossACheckpoint) {
  test::TempDir dir("case-runner-camera");
  const std::string params =
      "--preset ci --workers 1 --no-figures --bed-store " + (dir.path() / "beds").string() +
      " --param sweep=[0.1] series=[] grain_check=[] bed_height_check=[] perturbed_of_theta_c=[] settling_of_theta_c=[]"
      " transient_s=0.1";
  const std::string camera = " 'laser_sheet=[\"measure.laser_sheet_interval_s = 0.01\"]'";
  const std::string plain = params + " --set scene.duration_s=0.3", filmed = params + camera + " --set scene.duration_s=0.3";
  const auto store = [&](const char* name) { return " --run-store " + (dir.path() / name).string() + " --out " + (dir.path() / name / "out").string(); };
  // The camera may set nothing but the sheet (it is outside the run's key): an error naming it.
  EXPECT_EQ(run(params + " 'laser_sheet=[\"wind.shields = 0.2\"]'" + store("bad"), dir.path() / "bad.log"), 2);
  EXPECT_NE(text(dir.path() / "bad.log").find("'wind.shields = 0.2' is not a setting measure.laser_sheet_<key> = value"),
            std::string::npos) << text(dir.path() / "bad.log");
  ASSERT_EQ(run(plain + store("plain"), dir.path() / "plain.log"), 0) << text(dir.path() / "plain.log");
  ASSERT_EQ(run(filmed + store("whole"), dir.path() / "whole.log"), 0) << text(dir.path() / "whole.log");
  ASSERT_EQ(run(filmed + store("pieces") + " --stop-after-steps 20000", dir.path() / "first.log"), 3) << text(dir.path() / "first.log");
  ASSERT_EQ(run(filmed + store("pieces"), dir.path() / "second.log"), 0) << text(dir.path() / "second.log");
  EXPECT_NE(text(dir.path() / "second.log").find("continued from its checkpoint"), std::string::npos)
      << "continued, not started over:\n" << text(dir.path() / "second.log");
  ASSERT_EQ(run(filmed + store("frames") + " --laser-sheet-frames", dir.path() / "frames.log"), 0) << text(dir.path() / "frames.log");
  const auto file = [&](const char* name, const std::string& ending, bool directory = false) {
    std::vector<fs::path> found;
    for (const auto& f : fs::directory_iterator(dir.path() / name)) {
      const std::string p = f.path().string();
      if (p.ends_with(ending) && f.is_directory() == directory && !(ending == ".tsv" && p.ends_with(".laser_sheet.tsv")))
        found.push_back(f.path());
    }
    EXPECT_EQ(found.size(), 1u) << name << ": " << ending;
    return found.empty() ? fs::path() : found[0];
  };
  const auto numbers = [&](const fs::path& f) {  // the file without its wall time and provenance
    std::istringstream in(text(f));
    std::string kept;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("scalar\twall_seconds", 0) != 0 && line.rfind("# provenance: ", 0) != 0) kept += line + "\n";
    return kept;
  };
  EXPECT_EQ(file("whole", ".tsv").filename(), file("plain", ".tsv").filename()) << "the camera is not in the run's key";
  EXPECT_EQ(numbers(file("whole", ".tsv")), numbers(file("plain", ".tsv")));
  EXPECT_EQ(numbers(file("whole", ".laser_sheet.tsv")), numbers(file("pieces", ".laser_sheet.tsv")));
  EXPECT_EQ(numbers(file("whole", ".laser_sheet.tsv")), numbers(file("frames", ".laser_sheet.tsv")));

  // The series: t_s and white_pixels, one row per 0.01 s from 0 to 0.3 s.
  std::istringstream in(text(file("pieces", ".laser_sheet.tsv")));
  std::vector<double> t, white;
  for (std::string line; std::getline(in, line);)
    if (line.rfind("table\tlaser_sheet\t", 0) == 0) {
      std::size_t rows = std::stoul(line.substr(18));
      EXPECT_NE(line.find("\tt_s\twhite_pixels"), std::string::npos) << line;
      for (double a, b; rows-- && in >> a >> b;) t.push_back(a), white.push_back(b);
    }
  // Frame k at step k x (0.01 s in whole steps): the interval within half a step (dt < 1e-4 s) of
  // 0.01 s, the times its multiples to rounding, with no frame repeated or skipped, to the end.
  ASSERT_GE(t.size(), 30u);
  EXPECT_NEAR(t[1], 0.01, 1e-4);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(t[k], double(k) * t[1], 1e-12) << "frame " << k;
  EXPECT_GT(t.back() + t[1], 0.3 - 1e-4) << "the run was filmed to its end";
  double lit = 0;
  for (double w : white) lit += w;
  EXPECT_GT(lit, 0) << "grains in flight are seen";
  const video::WhiteSeries counted = video::count_white(video::frame_files(file("frames", ".frames", true).string()), 0.06);
  EXPECT_EQ(counted.white, white);

  ASSERT_EQ(run(filmed + store("whole"), dir.path() / "again.log"), 0) << text(dir.path() / "again.log");
  EXPECT_NE(text(dir.path() / "again.log").find("reusing 1 of 1"), std::string::npos) << text(dir.path() / "again.log");
  ASSERT_EQ(run(filmed + store("plain"), dir.path() / "refilm.log"), 0) << text(dir.path() / "refilm.log");
  EXPECT_EQ(text(dir.path() / "refilm.log").find("reusing"), std::string::npos) << "a run kept unfilmed is filmed again";
  EXPECT_EQ(numbers(file("plain", ".laser_sheet.tsv")), numbers(file("whole", ".laser_sheet.tsv")));
}

// A run's checkpoint damaged (one NaN in grains/y) is refused, exit 4, not resumed into NaN; a
// checkpoint another build wrote beside the run's file (its key's build token another; its
// checksum, which covers the key, does not match either) is no checkpoint of this run: the run
// starts over, as before checkpoints had checksums, and completes.
TEST(CaseRunner, ADamagedCheckpointIsRefusedAndAnotherBuildsIsStartedOver) {
  test::TempDir dir("case-runner-damaged");
  const std::string custom =
      "--preset ci --workers 1 --no-figures --bed-store " + (dir.path() / "beds").string() + " --run-store " +
      (dir.path() / "runs").string() + " --out " + (dir.path() / "out").string() +
      " --param sweep=[0.1] series=[] grain_check=[] bed_height_check=[] perturbed_of_theta_c=[] settling_of_theta_c=[]"
      " transient_s=0.1 --set scene.duration_s=0.3";
  ASSERT_EQ(run(custom + " --stop-after-steps 2000", dir.path() / "first.log"), 3) << text(dir.path() / "first.log");
  fs::path checkpoint;
  for (const auto& f : fs::directory_iterator(dir.path() / "runs"))
    if (f.path().string().ends_with(".checkpoint.h5")) checkpoint = f.path();
  ASSERT_FALSE(checkpoint.empty());
  fs::copy_file(checkpoint, dir.path() / "good.h5");

  test::set_value(checkpoint, "grains/y", 3, NAN);
  EXPECT_EQ(run(custom, dir.path() / "nan.log"), 4) << text(dir.path() / "nan.log");
  EXPECT_NE(text(dir.path() / "nan.log").find("do not match its checksum"), std::string::npos) << text(dir.path() / "nan.log");
  EXPECT_NE(text(dir.path() / "nan.log").find("--fresh"), std::string::npos) << text(dir.path() / "nan.log");

  fs::copy_file(dir.path() / "good.h5", checkpoint, fs::copy_options::overwrite_existing);
  std::string key;
  {
    auto f = h5::open_file(checkpoint);
    key = h5::read_attribute_string(f.id(), "scene_fingerprint");
  }
  ASSERT_EQ(key.rfind("build=", 0), 0u) << key;
  test::set_attribute(checkpoint, "scene_fingerprint", "build=0000000000000000" + key.substr(key.find('\n')));
  EXPECT_EQ(run(custom, dir.path() / "other.log"), 0) << text(dir.path() / "other.log");
  EXPECT_FALSE(fs::exists(checkpoint)) << "the completed run removes the checkpoint beside its file";
}

// A run continued from its checkpoint starts from the checkpoint's grains, not from a bed, so the
// runner settles none for it: with the bed store emptied, the continued run completes and the
// store stays empty. A bed of another build (this build's own, its recorded physics and its name
// made another's) is not reused: the runner settles its own beside it and says so; with
// --reuse-beds-of-any-build, or --reuse-runs-of-any-build, it starts from the other build's bed.
// (--stop-after-steps 1: each invocation only needs its bed; --fresh: and it does need one.)
TEST(CaseRunner, AContinuedRunSettlesNoBedAndAnotherBuildsBedIsNotReused) {
  test::TempDir dir("case-runner-beds");
  const fs::path beds = dir.path() / "beds";
  const std::string custom =
      "--preset ci --workers 1 --no-figures --bed-store " + beds.string() + " --run-store " +
      (dir.path() / "runs").string() + " --out " + (dir.path() / "out").string() +
      " --param sweep=[0.1] series=[] grain_check=[] bed_height_check=[] perturbed_of_theta_c=[] settling_of_theta_c=[]"
      " transient_s=0.1 --set scene.duration_s=0.3";
  ASSERT_EQ(run(custom + " --stop-after-steps 2000", dir.path() / "first.log"), 3) << text(dir.path() / "first.log");
  EXPECT_NE(text(dir.path() / "first.log").find("bed: "), std::string::npos) << text(dir.path() / "first.log");
  fs::remove_all(beds);
  ASSERT_EQ(run(custom, dir.path() / "continued.log"), 0) << text(dir.path() / "continued.log");
  const std::string continued = text(dir.path() / "continued.log");
  EXPECT_NE(continued.find("continued from its checkpoint"), std::string::npos) << continued;
  EXPECT_EQ(continued.find("bed: "), std::string::npos) << continued;
  EXPECT_FALSE(fs::exists(beds)) << "a continued run settles no bed";

  const auto bed_files = [&] {
    std::vector<fs::path> found;
    for (const auto& f : fs::directory_iterator(beds))
      if (f.path().extension() == ".h5") found.push_back(f.path());
    return found;
  };
  const std::string once = custom + " --fresh --stop-after-steps 1";
  ASSERT_EQ(run(once, dir.path() / "own.log"), 3) << text(dir.path() / "own.log");
  ASSERT_EQ(bed_files().size(), 1u);
  const fs::path own = bed_files()[0];
  const std::string name = own.filename().string();  // bed-2d-<recipe>-<this build>.h5
  const std::string build = name.substr(name.rfind('-') + 1, name.size() - name.rfind('-') - 4);
  ASSERT_EQ(build.size(), 16u) << name;
  const fs::path other = beds / (name.substr(0, name.rfind('-') + 1) + "0000000000000000.h5");
  const auto settled_at = fs::last_write_time(own);  // kept: the store orders its beds by when they were settled
  test::set_attribute(own, "physics", "0000000000000000");
  fs::rename(own, other);
  fs::last_write_time(other, settled_at);

  ASSERT_EQ(run(once, dir.path() / "afresh.log"), 3) << text(dir.path() / "afresh.log");
  const std::string afresh = text(dir.path() / "afresh.log");
  EXPECT_NE(afresh.find("settled afresh into " + own.string()), std::string::npos) << afresh;
  EXPECT_NE(afresh.find("(the store's bed of this recipe is of physics 0000000000000000, this build is " + build + ")"),
            std::string::npos) << afresh;
  EXPECT_EQ(bed_files().size(), 2u) << "this build's bed beside the other's";

  for (const char* option : {" --reuse-beds-of-any-build", " --reuse-runs-of-any-build"}) {
    ASSERT_EQ(run(once + option, dir.path() / "any.log"), 3) << option << "\n" << text(dir.path() / "any.log");
    const std::string any = text(dir.path() / "any.log");
    EXPECT_NE(any.find("reused from " + other.string() + ", of physics 0000000000000000 (this build is " + build +
                       "; any build's bed allowed)"), std::string::npos) << option << "\n" << any;
    EXPECT_EQ(bed_files().size(), 2u) << option;
  }
  ASSERT_EQ(run(once, dir.path() / "again.log"), 3) << text(dir.path() / "again.log");
  const std::string again = text(dir.path() / "again.log");
  EXPECT_NE(again.find("reused from " + own.string() + "\n"), std::string::npos) << again;
}

}  // namespace
}  // namespace saltation
