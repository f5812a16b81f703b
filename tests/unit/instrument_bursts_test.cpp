// The tunnel's instrument beside the detector (cases/common/instrument_bursts.hpp): on a synthetic
// run whose flux carries one burst and whose laser sheet sees it as a step of its white-pixel
// count, the instrument finds what the tunnel's rule says by its letter (a burst at the jump up and
// one at the jump down, a second apart), agrees with the detector everywhere but inside the burst,
// and its count correlates perfectly with the flux; the helpers (Pearson's r, block means, a series
// at given times) on series whose answers are known; bad series are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <vector>

#include "common/instrument_bursts.hpp"
#include "support/temp_dir.hpp"

namespace saltation::cases {
namespace {

// Sums of a few dozen exact decimals: rounding only.
constexpr double exact = 1e-12;

TEST(InstrumentBursts, PearsonBlockMeansAndSamplesAtTimes) {
  const std::vector<double> x{1, 2, 3, 4, 5}, up{3, 5, 7, 9, 11}, down{5, 4, 3, 2, 1};
  EXPECT_NEAR(pearson(x, up), 1.0, exact);
  EXPECT_NEAR(pearson(x, down), -1.0, exact);
  EXPECT_TRUE(std::isnan(pearson(x, {2, 2, 2, 2, 2})));  // a constant has no correlation
  EXPECT_THROW(pearson(x, {1, 2}), std::invalid_argument);
  EXPECT_EQ(block_means(x, 2), (std::vector<double>{1.5, 3.5}));  // the incomplete block dropped
  // q_k = k every 0.01 s: at 0.04 (a multiple computed apart: 4 x 0.01 != 0.04 in binary) the
  // sample 4, at 0.045 still 4, at 0.05 the sample 5.
  std::vector<double> t, q;
  for (int k = 0; k < 10; ++k) t.push_back(k * 0.01), q.push_back(k);
  EXPECT_EQ(sample_at(t, q, {0.0, 0.04, 0.045, 0.05, 0.2}), (std::vector<double>{0, 4, 4, 5, 9}));
  EXPECT_THROW(sample_at(t, q, {-0.5}), std::invalid_argument);
}

TEST(InstrumentBursts, OneBurstSeenByTheDetectorAndByTheTunnelsRule) {
  test::TempDir dir("instrument-bursts");
  // The flux: 4 s every 0.01 s, q = 1 on [1, 2) s; the detector's burst is that second.
  std::vector<double> t, q;
  for (int k = 0; k < 400; ++k) t.push_back(k * 0.01), q.push_back(k >= 100 && k < 200 ? 1.0 : 0.0);
  const BurstStatistics detector = find_bursts(t, q, {0.5, 0.1, 0.05}, 0.5);
  ASSERT_EQ(detector.bursts.size(), 1u);
  // The sheet: a frame every 0.04 s, 100 white pixels while the flux is on (samples 25-49).
  RunRecord run;
  Table& sheet = run.tables["laser_sheet"];
  std::vector<double> ts, white;
  for (int k = 0; k < 100; ++k) ts.push_back(k * 0.04), white.push_back(k >= 25 && k < 50 ? 100.0 : 0.0);
  sheet.add("t_s") = ts;
  sheet.add("white_pixels") = white;

  InstrumentComparison compare(dir.path(), instrument_rules({70}, 250 * 100, 0.2), 0.5, 5, "# test\n");
  std::map<std::string, double> v;
  compare.add("run_seed1", "run", run, t, q, detector, v);
  compare.commit();
  // From 0.5 s on: samples 13-99, 87 of them. The count jumps by 100 > 70 at sample 25 (up) and
  // 50 (down): by the letter of the rule two bursts of one sample each, (50 - 25) x 0.04 = 1 s
  // apart, of sizes 100 x 0.04 and 0 x 0.04 pixel s. One grain image (19.6) and the scaled 70
  // (0.84) see the same two jumps.
  for (const char* rule : {"70px", "grain", "tunnel_scaled"}) {
    const std::string k = std::string("_") + rule + "_run";
    EXPECT_EQ(v.at("instrument_bursts" + k), 2) << rule;
    EXPECT_NEAR(v.at("instrument_active_fraction" + k), 2.0 / 87.0, exact) << rule;
    EXPECT_NEAR(v.at("instrument_mean_waiting_s" + k), 1.0, exact) << rule;
    EXPECT_NEAR(v.at("instrument_mean_size_pixel_s" + k), 2.0, exact) << rule;
    // Both quiet or both on, but for the detector's burst after its first sample (24 samples)
    // and the jump down, just after it.
    EXPECT_NEAR(v.at("instrument_agreement" + k), (87.0 - 25.0) / 87.0, exact) << rule;
  }
  EXPECT_NEAR(v.at("instrument_flux_r_run"), 1.0, exact);  // the count is 100 q at every frame
  EXPECT_NEAR(v.at("instrument_flux_r_blocks_run"), 1.0, exact);
  EXPECT_NEAR(v.at("instrument_mean_white_pixels_run"), 2500.0 / 87.0, exact);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "instrument_vs_detector.tsv"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "laser_sheet" / "run_seed1.tsv"));

  // A run without a sheet's series, or with too few samples after the transient, is named.
  RunRecord bare;
  EXPECT_THROW(compare.add("bare", "bare", bare, t, q, detector, v), std::out_of_range);
  RunRecord short_run;
  short_run.tables["laser_sheet"].add("t_s") = {0.0, 0.04};
  short_run.tables["laser_sheet"].add("white_pixels") = {0.0, 0.0};
  try {
    compare.add("short", "short", short_run, t, q, detector, v);
    FAIL() << "a series of 0 samples after the transient was taken";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run short: 0 laser-sheet samples after the transient"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace saltation::cases
