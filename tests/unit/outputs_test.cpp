// What a run leaves in its [output] directory cannot be confused with another run's or lost:
// a directory holding another scene's outputs is refused (--overwrite clears them first, and
// nothing but the run's own files); the snapshot index lists exactly the run's snapshots; a
// resume continues only the series of the run it continues (after a completed run, or with a
// stale checkpoint, it refuses); a corrupted checkpoint is refused, not resumed into NaN; and
// every output says where it comes from (program, commit, date, threads, seed, scene). Each test
// runs the scene runner as a user does (the exit status and the message are part of it).
#include <gtest/gtest.h>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "io/hdf5.hpp"
#include "support/damage.hpp"
#include "support/files.hpp"
#include "support/process.hpp"
#include "support/same_grains.hpp"
#include "support/temp_dir.hpp"

#ifndef SALTATION_BINARY
#error "SALTATION_BINARY (the path of the saltation runner) must be defined by the build"
#endif

namespace saltation {
namespace {

namespace fs = std::filesystem;

const std::string saltation_program = test::program(SALTATION_BINARY, "SALTATION_TEST_BINARY");

// Forty grains thrown about in a 2D box (0.01 s = 2215 steps), a row of series.tsv every 20
// steps, snapshots every `snapshot_s`, checkpoints every 300 steps; `restitution` tells two
// scenes apart.
fs::path colliding_scene(const test::TempDir& tmp, const std::string& name, const fs::path& out, double restitution = 0.8,
                         double snapshot_s = 0.002) {
  std::ostringstream s;
  s << std::setprecision(17) << "[scene]\ndimension = 2\nseed = 9\nduration_s = 0.01\n"
    << "[domain]\nlength_D = 20\nheight_D = 30\n"
    << "[contact]\ntau_c = 0.05\nrestitution = " << restitution << "\n"
    << "[bed]\nsource = \"grains\"\n"
    << "[measure]\nprofiles_from_s = 0.005\nprofiles_interval_s = 0.001\n"
    << "[output]\ndirectory = \"" << out.string() << "\"\nseries_interval_s = 9e-5\nsnapshot_interval_s = " << snapshot_s
    << "\ncheckpoint_interval_steps = 300\nprogress = false\n";
  std::mt19937_64 rng(17);
  std::normal_distribution<double> speed(0.0, 3.0);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 5; ++j)
      s << "[[grain]]\nx = " << 1.25 + 2.5 * i << "\ny = " << 1.5 + 2.5 * j << "\nvx = " << speed(rng) << "\nvy = " << speed(rng)
        << "\n";
  const fs::path file = tmp / (name + ".toml");
  test::write_text(file, s.str());
  return file;
}

struct Ran {
  int status;
  std::string log;
};
Ran saltation(const test::TempDir& tmp, std::vector<std::string> arguments) {
  static int n = 0;
  const fs::path log = tmp / ("run" + std::to_string(n++) + ".log");
  return {test::run_child(saltation_program, arguments, log), test::text_of(log)};
}

std::set<std::string> snapshot_files(const fs::path& dir) {
  std::set<std::string> names;
  if (fs::is_directory(dir / "snapshots"))
    for (const auto& entry : fs::directory_iterator(dir / "snapshots")) names.insert("snapshots/" + entry.path().filename().string());
  return names;
}

// The files snapshots.xdmf points to (each named once per dataset).
std::set<std::string> indexed_snapshots(const fs::path& dir) {
  const std::string index = test::file_bytes(dir / "snapshots.xdmf");
  std::set<std::string> names;
  const std::regex file(R"((snapshots/snap_\d+\.h5):/x<)");
  for (auto it = std::sregex_iterator(index.begin(), index.end(), file); it != std::sregex_iterator(); ++it)
    names.insert((*it)[1]);
  EXPECT_TRUE(index.ends_with("</Xdmf>\n")) << "the index is whole";
  return names;
}

std::string attribute(const fs::path& file, const std::string& name) {
  auto f = h5::open_file(file);
  return h5::read_attribute_string(f.id(), name);
}

// Another scene's outputs (here, scene A's, run to its end) are refused without a change to them;
// --overwrite removes them and only them (a user's note stays), and the directory then holds the
// new run's outputs: its 3 snapshots, listed exactly by the index, not A's 6.
TEST(Outputs, ADirectoryHoldingAnotherScenesOutputsIsRefusedUnlessOverwrite) {
  test::TempDir tmp("outputs-reuse");
  const fs::path out = tmp / "out";
  const fs::path a = colliding_scene(tmp, "a", out), b = colliding_scene(tmp, "b", out, 0.5, 0.004);
  ASSERT_EQ(saltation(tmp, {a.string()}).status, exit_code::ok);
  ASSERT_EQ(snapshot_files(out).size(), 6u);
  test::write_text(out / "notes.txt", "mine");
  const std::string series_a = test::file_bytes(out / "series.tsv");

  const Ran refused = saltation(tmp, {b.string()});
  EXPECT_EQ(refused.status, exit_code::bad_input) << refused.log;
  EXPECT_NE(refused.log.find("[output] directory = " + out.string() + " holds the outputs of another scene (" + a.string()),
            std::string::npos)
      << refused.log;
  EXPECT_NE(refused.log.find("--overwrite"), std::string::npos) << refused.log;
  EXPECT_EQ(test::file_bytes(out / "series.tsv"), series_a) << "a refused run changed another run's outputs";
  EXPECT_EQ(snapshot_files(out).size(), 6u);

  const Ran overwritten = saltation(tmp, {b.string(), "--overwrite"});
  ASSERT_EQ(overwritten.status, exit_code::ok) << overwritten.log;
  EXPECT_EQ(test::text_of(out / "notes.txt"), "mine") << "--overwrite removes the runs' outputs only";
  const auto files = snapshot_files(out);
  EXPECT_EQ(files.size(), 3u);  // t = 0, 0.004, 0.008 s
  EXPECT_EQ(indexed_snapshots(out), files);
  EXPECT_NE(attribute(out / "final.h5", "scene").find("contact.restitution = 0.5"), std::string::npos);
  EXPECT_NE(test::file_bytes(out / "series.tsv"), series_a);

  // The same scene again: its own completed outputs are replaced, nothing refused.
  EXPECT_EQ(saltation(tmp, {b.string()}).status, exit_code::ok);
  EXPECT_EQ(indexed_snapshots(out), snapshot_files(out));

  // Outputs that no provenance.txt claims (an older saltation's, or copied in) are refused too.
  const fs::path old = tmp / "old";
  fs::create_directories(old);
  test::write_text(old / "series.tsv", "# t_s\tsteps\n0\t0\n");
  const fs::path c = colliding_scene(tmp, "c", old);
  const Ran unknown = saltation(tmp, {c.string()});
  EXPECT_EQ(unknown.status, exit_code::bad_input) << unknown.log;
  EXPECT_NE(unknown.log.find("no provenance.txt says whose"), std::string::npos) << unknown.log;
}

// An unfinished run (stopped with a checkpoint) is not restarted over by mistake: a fresh run
// of the same scene is refused and told to --resume or --overwrite.
TEST(Outputs, AFreshRunDoesNotStartOverAnUnfinishedOne) {
  test::TempDir tmp("outputs-unfinished");
  const fs::path out = tmp / "out", a = colliding_scene(tmp, "a", out);
  ASSERT_EQ(saltation(tmp, {a.string(), "--stop-after-steps", "1000"}).status, exit_code::interrupted);
  const Ran refused = saltation(tmp, {a.string()});
  EXPECT_EQ(refused.status, exit_code::bad_input);
  EXPECT_NE(refused.log.find("holds an unfinished run of this scene"), std::string::npos) << refused.log;
  EXPECT_TRUE(fs::exists(out / "checkpoint.h5"));
  EXPECT_EQ(saltation(tmp, {a.string(), "--resume"}).status, exit_code::ok);
}

// `saltation s.toml; saltation s.toml --resume` resumed the completed run's last checkpoint and
// appended to a series of NUL bytes; now it refuses, and the completed outputs stay as they are.
// A stale checkpoint (of an earlier run of the scene, at step 1500) beside the series of a later
// run (stopped at 600) is refused too, the later run's series untouched.
TEST(Outputs, AResumeContinuesOnlyTheSeriesOfItsOwnRun) {
  test::TempDir tmp("outputs-resume");
  const fs::path out = tmp / "out", a = colliding_scene(tmp, "a", out);
  ASSERT_EQ(saltation(tmp, {a.string()}).status, exit_code::ok);
  const std::string series = test::file_bytes(out / "series.tsv");
  const Ran after_completed = saltation(tmp, {a.string(), "--resume"});
  EXPECT_EQ(after_completed.status, exit_code::bad_input) << after_completed.log;
  EXPECT_NE(after_completed.log.find("has completed"), std::string::npos) << after_completed.log;
  EXPECT_EQ(test::file_bytes(out / "series.tsv"), series);
  EXPECT_EQ(series.find('\0'), std::string::npos);

  ASSERT_EQ(saltation(tmp, {a.string(), "--stop-after-steps", "1500"}).status, exit_code::interrupted);
  fs::copy_file(out / "checkpoint.h5", tmp / "stale.h5");
  ASSERT_EQ(saltation(tmp, {a.string(), "--overwrite", "--stop-after-steps", "600"}).status, exit_code::interrupted);
  const std::string later = test::file_bytes(out / "series.tsv.partial");
  fs::copy_file(tmp / "stale.h5", out / "checkpoint.h5", fs::copy_options::overwrite_existing);
  const Ran stale = saltation(tmp, {a.string(), "--resume"});
  EXPECT_EQ(stale.status, exit_code::bad_input) << stale.log;
  EXPECT_NE(stale.log.find("checkpoint.h5 is stale"), std::string::npos) << stale.log;
  EXPECT_EQ(test::file_bytes(out / "series.tsv.partial"), later) << "a refused resume changed the series";
  EXPECT_FALSE(fs::exists(out / "final.h5"));
}

// A checkpoint with one NaN in grains/y (a valid HDF5 file: only its checksum can tell), with
// 4 KiB of garbage inside it, or replaced by 4 KiB of garbage, is refused with an I/O failure;
// the run's files stay as they were, and the intact checkpoint still resumes.
TEST(Outputs, ACorruptedCheckpointIsRefused) {
  test::TempDir tmp("outputs-corrupt");
  const fs::path out = tmp / "out", a = colliding_scene(tmp, "a", out);
  ASSERT_EQ(saltation(tmp, {a.string(), "--stop-after-steps", "1000"}).status, exit_code::interrupted);
  fs::copy_file(out / "checkpoint.h5", tmp / "good.h5");
  const std::string series = test::file_bytes(out / "series.tsv.partial");
  const auto corrupted = [&](const std::string& how, const auto& corrupt) {
    fs::copy_file(tmp / "good.h5", out / "checkpoint.h5", fs::copy_options::overwrite_existing);
    corrupt(out / "checkpoint.h5");
    const Ran r = saltation(tmp, {a.string(), "--resume"});
    EXPECT_EQ(r.status, exit_code::io_failure) << how << ":\n" << r.log;
    EXPECT_NE(r.log.find("checkpoint " + (out / "checkpoint.h5").string() + " is corrupted"), std::string::npos)
        << how << ":\n" << r.log;
    EXPECT_FALSE(fs::exists(out / "final.h5")) << how;
    EXPECT_EQ(test::file_bytes(out / "series.tsv.partial"), series) << how;
    return r.log;
  };
  const std::string nan = corrupted("a NaN in grains/y", [](const fs::path& f) { test::set_value(f, "grains/y", 7, NAN); });
  EXPECT_NE(nan.find("do not match its checksum"), std::string::npos) << nan;
  corrupted("4 KiB of garbage at 4 KiB", [](const fs::path& f) { test::overwrite_bytes(f, 4096, 4096); });
  corrupted("4 KiB of garbage for a file", [](const fs::path& f) {
    fs::resize_file(f, 0);
    test::overwrite_bytes(f, 0, 4096);
  });
  fs::copy_file(tmp / "good.h5", out / "checkpoint.h5", fs::copy_options::overwrite_existing);
  EXPECT_EQ(saltation(tmp, {a.string(), "--resume"}).status, exit_code::ok);
}

// Each output says which program of which commit wrote it, when, on how many threads, from which
// scene (its file, seed and resolved text); final.h5 also the box and the units; --version the
// program and the commit.
TEST(Outputs, EveryOutputCarriesItsProvenance) {
  test::TempDir tmp("outputs-provenance");
  setenv("OMP_NUM_THREADS", "1", 1);  // as ctest runs the tests: the thread count recorded is known
  const Ran version = saltation(tmp, {"--version"});
  EXPECT_EQ(version.status, exit_code::ok);
  const std::regex version_line(R"(^saltation \S+ \(commit \S+\)\n$)");
  EXPECT_TRUE(std::regex_match(version.log, version_line)) << version.log;
  const std::string program = version.log.substr(0, version.log.find(" (commit"));
  const std::string commit = version.log.substr(version.log.find("(commit ") + 8, version.log.find(')') -
                                                                                       version.log.find("(commit ") - 8);

  const fs::path out = tmp / "out", a = colliding_scene(tmp, "a", out);
  ASSERT_EQ(saltation(tmp, {a.string(), "--stop-after-steps", "1000"}).status, exit_code::interrupted);
  fs::copy_file(out / "checkpoint.h5", tmp / "checkpoint.h5");
  ASSERT_EQ(saltation(tmp, {a.string(), "--resume"}).status, exit_code::ok);

  const std::regex line("# provenance: " + program + R"(, commit \S+; started \d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ on 1 thread; seed 9; scene )" +
                        a.string() + "\n");
  for (const char* table : {"series.tsv", "profiles.tsv"}) {
    const std::string text = test::file_bytes(out / table);
    EXPECT_TRUE(std::regex_search(text, line)) << table << ":\n" << text.substr(0, 600);
    EXPECT_NE(text.find("# scene: contact.restitution = 0.80000000000000004\n"), std::string::npos) << table;
  }
  for (const fs::path& file : {out / "final.h5", out / "snapshots/snap_000000.h5", tmp / "checkpoint.h5"}) {
    auto f = h5::open_file(file);
    EXPECT_EQ(h5::read_attribute_string(f.id(), "program"), program) << file;
    EXPECT_EQ(h5::read_attribute_string(f.id(), "commit"), commit) << file;
    EXPECT_EQ(h5::read_attribute_string(f.id(), "date").size(), 20u) << file;
    EXPECT_EQ(h5::read_attribute_u64(f.id(), "threads"), 1u) << file;  // the tests run on one OpenMP thread
    EXPECT_EQ(h5::read_attribute_u64(f.id(), "seed"), 9u) << file;
    EXPECT_EQ(h5::read_attribute_string(f.id(), "scene_file"), a.string()) << file;
    EXPECT_NE(h5::read_attribute_string(f.id(), "scene").find("scene.seed = 9\n"), std::string::npos) << file;
  }
  auto f = h5::open_file(out / "final.h5");
  EXPECT_EQ(h5::read_attribute_double(f.id(), "box_length_D"), 20.0);
  EXPECT_EQ(h5::read_attribute_double(f.id(), "box_height_D"), 30.0);
  EXPECT_EQ(h5::read_attribute_double(f.id(), "dimension"), 2.0);
  EXPECT_GT(h5::read_attribute_double(f.id(), "length_unit_m"), 0.0);
  EXPECT_GT(h5::read_attribute_double(f.id(), "time_unit_s"), 0.0);
  EXPECT_GT(h5::read_attribute_double(f.id(), "velocity_unit_m_s"), 0.0);
  EXPECT_NE(h5::read_attribute_string(f.id(), "units").find("lengths in D_mean"), std::string::npos);
  const std::string owner = test::file_bytes(out / "provenance.txt");
  EXPECT_NE(owner.find("program: " + program + "\ncommit: " + commit + "\n"), std::string::npos) << owner;
  EXPECT_NE(owner.find("# The scene as written:\n[scene]\n"), std::string::npos) << owner;
}

}  // namespace
}  // namespace saltation
