// A case's stored runs (cases/common/run_store.hpp) come back exactly as they were written, so a
// resumed preset analyses the same numbers as a fresh one; a file written under another key is
// not used; a damaged file is an error that names its line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "common/run_store.hpp"
#include "support/temp_dir.hpp"

namespace saltation::cases {
namespace {

SaltationRunResult sample_result() {
  SaltationRunResult r;
  for (int k = 0; k < 50; ++k) r.t_s.push_back(0.01 * k + 1e-17 * k), r.flux.push_back(std::sin(0.3 * k) / 3.0);
  r.stopped = true, r.stopped_since_s = 0.1 / 3.0, r.bed_height_D = 6.123456789012345, r.max_overlap = 0.0123;
  r.lid_hits = 7, r.particle_steps = 8325186000ull, r.wall_seconds = 12.5;
  r.profiles.slice_D = 1.0;
  for (int k = 0; k < 20; ++k) {
    r.profiles.y_D.push_back(k + 0.5), r.profiles.packing_fraction.push_back(1.0 / (k + 1));
    r.profiles.mean_vx.push_back(k == 3 ? std::numeric_limits<double>::quiet_NaN() : std::exp(-k));
    r.profiles.flux.push_back(-1e-300 * k), r.profiles.momentum_transfer.push_back(M_PI * k);
    r.profiles.wind.push_back(std::sqrt(k + 0.1));
  }
  return r;
}

// Bit for bit: 17 significant digits round-trip every double (IEEE 754), and nan stays nan.
TEST(RunStore, ReadsBackExactlyWhatItWrote) {
  test::TempDir dir("run-store");
  const SaltationRunResult r = sample_result();
  save_run(dir.path() / "runs" / "a.tsv", "theta=0.1 seed=1", r);
  const auto back = load_run(dir.path() / "runs" / "a.tsv", "theta=0.1 seed=1");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->t_s, r.t_s);
  EXPECT_EQ(back->flux, r.flux);
  EXPECT_EQ(back->stopped, r.stopped);
  EXPECT_EQ(back->stopped_since_s, r.stopped_since_s);
  EXPECT_EQ(back->bed_height_D, r.bed_height_D);
  EXPECT_EQ(back->max_overlap, r.max_overlap);
  EXPECT_EQ(back->lid_hits, r.lid_hits);
  EXPECT_EQ(back->particle_steps, r.particle_steps);
  EXPECT_EQ(back->wall_seconds, r.wall_seconds);
  EXPECT_EQ(back->profiles.y_D, r.profiles.y_D);
  EXPECT_EQ(back->profiles.packing_fraction, r.profiles.packing_fraction);
  EXPECT_EQ(back->profiles.flux, r.profiles.flux);
  EXPECT_EQ(back->profiles.momentum_transfer, r.profiles.momentum_transfer);
  EXPECT_EQ(back->profiles.wind, r.profiles.wind);
  for (std::size_t k = 0; k < r.profiles.mean_vx.size(); ++k) {
    if (std::isnan(r.profiles.mean_vx[k])) EXPECT_TRUE(std::isnan(back->profiles.mean_vx[k]));
    else EXPECT_EQ(back->profiles.mean_vx[k], r.profiles.mean_vx[k]);
  }
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "runs" / "a.tsv.partial"));
}

TEST(RunStore, AnotherKeyOrNoFileMeansRunAgain) {
  test::TempDir dir("run-store");
  save_run(dir.path() / "a.tsv", "theta=0.1 seed=1", sample_result());
  EXPECT_FALSE(load_run(dir.path() / "a.tsv", "theta=0.1 seed=2").has_value());
  EXPECT_FALSE(load_run(dir.path() / "absent.tsv", "theta=0.1 seed=1").has_value());
}

// Runs kept by another build are reused only when asked (any_build), and then only if everything
// but the build fingerprint matches.
TEST(RunStore, AnyBuildIgnoresOnlyTheFingerprint) {
  test::TempDir dir("run-store");
  save_run(dir.path() / "a.tsv", "case v1 build=00aa grains=500 theta=0.1", sample_result());
  const std::string rebuilt = "case v1 build=00bb grains=500 theta=0.1";
  EXPECT_FALSE(load_run(dir.path() / "a.tsv", rebuilt).has_value());
  EXPECT_TRUE(load_run(dir.path() / "a.tsv", rebuilt, /*any_build=*/true).has_value());
  EXPECT_FALSE(load_run(dir.path() / "a.tsv", "case v1 build=00bb grains=500 theta=0.2", true).has_value());
  EXPECT_EQ(key_without_build("case v1 build=00aa grains=500"), "case v1 grains=500");
}

TEST(RunStore, DamagedFileNamesTheLine) {
  test::TempDir dir("run-store");
  const auto file = dir.path() / "a.tsv";
  save_run(file, "k", sample_result());
  // Cut the file in the middle of the series: the error names the first missing line.
  std::ifstream in(file);
  std::string text, line;
  for (int k = 0; k < 10 && std::getline(in, line); ++k) text += line + "\n";
  in.close();
  std::ofstream(file) << text;
  try {
    load_run(file, "k");
    FAIL() << "a truncated run file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a.tsv:11: ends before the end of the series"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace saltation::cases
