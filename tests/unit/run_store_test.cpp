// A case's stored runs (cases/common/run_store.hpp) come back exactly as they were written, so a
// resumed preset analyses the same numbers as a fresh one; a file written under another key (or
// in another format version) is not used; a damaged file is an error that names its line.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "common/run_store.hpp"
#include "support/temp_dir.hpp"

namespace saltation::cases {
namespace {

// A record as observers write it: scalars and two tables, with numbers that need all 17 digits,
// a nan, a denormal-scale value and an integer beyond 2^32.
RunRecord sample_result() {
  RunRecord r;
  Table& flux = r.tables["flux"];
  flux.add("t_s"), flux.add("q");
  for (int k = 0; k < 50; ++k) flux.columns[0].push_back(0.01 * k + 1e-17 * k), flux.columns[1].push_back(std::sin(0.3 * k) / 3.0);
  r.scalars = {{"stopped", 1.0}, {"stopped_since_s", 0.1 / 3.0}, {"bed_height_D", 6.123456789012345},
               {"max_overlap_D", 0.0123}, {"lid_hits", 7}, {"particle_steps", 8325186000.0}, {"wall_seconds", 12.5}};
  Table& p = r.tables["profiles"];
  for (const char* name : {"y_D", "packing_fraction", "mean_vx_m_s", "flux_kg_m2_s"}) p.add(name);
  for (int k = 0; k < 20; ++k) {
    p.columns[0].push_back(k + 0.5), p.columns[1].push_back(1.0 / (k + 1));
    p.columns[2].push_back(k == 3 ? std::numeric_limits<double>::quiet_NaN() : std::exp(-k));
    p.columns[3].push_back(-1e-300 * k);
  }
  return r;
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Bit for bit: 17 significant digits round-trip every double (IEEE 754), and nan stays nan.
TEST(RunStore, ReadsBackExactlyWhatItWrote) {
  test::TempDir dir("run-store");
  const RunRecord r = sample_result();
  const std::string key = "case c build=00aa\nscene.seed = 1\nwind.shields = 0.10000000000000001\n";
  save_run(dir.path() / "runs" / "a.tsv", key, r);
  const auto back = load_run(dir.path() / "runs" / "a.tsv", key);
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->scalars, r.scalars);
  ASSERT_EQ(back->tables.size(), r.tables.size());
  for (const auto& [name, table] : r.tables) {
    const Table& b = back->table(name);
    EXPECT_EQ(b.names, table.names) << name;
    ASSERT_EQ(b.rows(), table.rows()) << name;
    for (std::size_t k = 0; k < table.columns.size(); ++k)
      for (std::size_t row = 0; row < table.rows(); ++row)
        EXPECT_TRUE(same(b.columns[k][row], table.columns[k][row])) << name << " " << table.names[k] << " row " << row;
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
  // Cut the file in the middle of the flux table: the error names the first missing line.
  std::ifstream in(file);
  std::string text, line;
  for (int k = 0; k < 10 && std::getline(in, line); ++k) text += line + "\n";
  in.close();
  std::ofstream(file) << text;
  try {
    load_run(file, "k");
    FAIL() << "a truncated run file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("a.tsv:11: ends before the end of the table"), std::string::npos)
        << e.what();
  }
}

// The store names a run's file by its scene alone: another build of the same scene finds (and
// replaces) the same file, another scene another file; and the physics fingerprint is one per
// build, the same in every program linked against it.
TEST(RunStore, ARunsFileIsNamedByItsSceneNotItsBuild) {
  const std::filesystem::path store = "store";
  const auto a = kept_run_file(store, "build=00aa\ntheta = 0.1\n"), b = kept_run_file(store, "build=00bb\ntheta = 0.1\n");
  EXPECT_EQ(a, b);
  EXPECT_NE(a, kept_run_file(store, "build=00aa\ntheta = 0.2\n"));
  EXPECT_EQ(a.parent_path(), store);
  EXPECT_EQ(physics_fingerprint().size(), 16u);
  EXPECT_EQ(physics_fingerprint().find_first_not_of("0123456789abcdef"), std::string::npos);
}

}  // namespace
}  // namespace saltation::cases
