// The burst detector of the cases (cases/common/bursts.hpp): on a synthetic flux series whose
// bursts are known by construction it finds exactly those, with their start, end, size, waiting
// times, censoring, the fraction of time with transport and the regime; a short excursion is not
// a burst, a short dip does not split one; bad definitions and series are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/bursts.hpp"

namespace saltation::cases {
namespace {

constexpr double dt = 0.01;  // the case's flux interval

// 10 s of q = 0 sampled every dt, with q = value on the samples of [from, to) (in samples).
struct Series {
  std::vector<double> t, q;
  Series() {
    for (int k = 0; k < 1000; ++k) t.push_back(k * dt), q.push_back(0.0);
  }
  void set(int from, int to, double value) {
    for (int k = from; k < to; ++k) q[k] = value;
  }
};

// Sizes and times are sums of a few hundred products of exact decimals: rounding only.
constexpr double exact = 1e-12;

TEST(Bursts, SyntheticSeriesIsDetectedExactly) {
  Series s;
  s.set(0, 20, 0.002);      // censored: from the first sample, 0.2 s
  s.set(100, 150, 0.003);   // 0.5 s, size 0.0015
  s.set(300, 302, 0.005);   // 0.02 s: shorter than min_duration, not a burst
  s.set(400, 440, 0.004);   // 0.4 s ...
  s.set(442, 460, 0.002);   // ... a 0.02 s dip, then 0.18 s more: one burst 400-460, 0.6 s
  s.set(700, 800, 0.001);   // 1 s, size 0.001
  s.set(990, 1000, 0.01);   // censored: to the end
  const BurstStatistics b = find_bursts(s.t, s.q, {0.0005, 0.05, 0.05});
  ASSERT_EQ(b.bursts.size(), 5u);
  const double start[] = {0.0, 1.0, 4.0, 7.0, 9.9}, end[] = {0.2, 1.5, 4.6, 8.0, 10.0};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(b.bursts[i].start_s, start[i], exact) << i;
    EXPECT_NEAR(b.bursts[i].end_s, end[i], exact) << i;
  }
  EXPECT_TRUE(b.bursts[0].censored);
  EXPECT_TRUE(b.bursts[4].censored);
  ASSERT_EQ(b.sizes.size(), 3u);
  EXPECT_NEAR(b.sizes[0], 50 * dt * 0.003, exact);
  EXPECT_NEAR(b.sizes[1], 40 * dt * 0.004 + 18 * dt * 0.002, exact);  // the dip's samples carry q = 0
  EXPECT_NEAR(b.sizes[2], 100 * dt * 0.001, exact);
  EXPECT_NEAR(b.durations[1], 0.6, exact);
  EXPECT_NEAR(b.bursts[2].peak, 0.004, exact);
  ASSERT_EQ(b.waiting_times.size(), 4u);
  const double wait[] = {0.8, 2.5, 2.4, 1.9};
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(b.waiting_times[i], wait[i], exact) << i;
  EXPECT_NEAR(b.observed_s, 10.0, exact);
  EXPECT_NEAR(b.active_fraction, (0.2 + 0.5 + 0.6 + 1.0 + 0.1) / 10.0, exact);
  EXPECT_EQ(b.regime, Regime::intermittent);
}

TEST(Bursts, WithoutMinimumGapADipSplitsTheBurst) {
  Series s;
  s.set(400, 440, 0.004), s.set(442, 460, 0.002);
  const BurstStatistics b = find_bursts(s.t, s.q, {0.0005, 0.05, 0.0});
  ASSERT_EQ(b.bursts.size(), 2u);  // 0.4 s and 0.18 s, both longer than min_duration
  EXPECT_NEAR(b.bursts[0].end_s, 4.4, exact);
  EXPECT_NEAR(b.bursts[1].start_s, 4.42, exact);
  ASSERT_EQ(b.waiting_times.size(), 1u);
  EXPECT_NEAR(b.waiting_times[0], 0.02, exact);
}

TEST(Bursts, TheTransientIsDropped) {
  Series s;
  s.set(0, 300, 0.01), s.set(500, 600, 0.01);
  const BurstStatistics b = find_bursts(s.t, s.q, {0.0005, 0.05, 0.0}, 3.0);
  ASSERT_EQ(b.bursts.size(), 1u);
  EXPECT_NEAR(b.bursts[0].start_s, 5.0, exact);
  EXPECT_FALSE(b.bursts[0].censored);
  EXPECT_NEAR(b.observed_s, 7.0, exact);
  EXPECT_NEAR(b.active_fraction, 1.0 / 7.0, exact);
}

TEST(Bursts, RegimesFollowTheActiveFraction) {
  Series none, continuous;
  none.set(100, 120, 0.01);  // 0.2 s of 10 s: 2%
  continuous.set(0, 1000, 0.01);
  continuous.set(500, 520, 0.0);  // a 0.2 s pause: 98%
  const BurstDefinition d{0.0005, 0.05, 0.0};
  EXPECT_EQ(find_bursts(none.t, none.q, d).regime, Regime::none);
  EXPECT_EQ(find_bursts(continuous.t, continuous.q, d).regime, Regime::continuous);
  EXPECT_EQ(regime_name(Regime::intermittent), "intermittent");
}

// Two series of one setting pooled: the two bursts of each side by side, no waiting time from the
// end of one series to the start of the other, the fraction and flux weighted by span (the spans
// differ: 7 s after a 3 s transient, and 10 s), the regime of the pooled fraction.
TEST(Bursts, SeriesOfOneSettingArePooled) {
  Series a, b;
  a.set(400, 450, 0.004), a.set(600, 700, 0.004);  // two bursts from t = 3 s: 1.5 of 7 s, waiting 1.5 s
  b.set(100, 200, 0.002), b.set(500, 900, 0.002);  // 5 of 10 s, waiting 3 s
  const BurstDefinition d{0.0005, 0.05, 0.0};
  const BurstStatistics first = find_bursts(a.t, a.q, d, 3.0), second = find_bursts(b.t, b.q, d);
  const BurstStatistics p = pool_bursts({&first, &second});
  EXPECT_EQ(p.bursts.size(), 4u);
  ASSERT_EQ(p.waiting_times.size(), 2u);
  EXPECT_NEAR(p.waiting_times[0], 1.5, exact);
  EXPECT_NEAR(p.waiting_times[1], 3.0, exact);
  EXPECT_EQ(p.sizes.size(), 4u);
  EXPECT_NEAR(p.observed_s, 17.0, exact);
  EXPECT_NEAR(p.active_fraction, (1.5 + 5.0) / 17.0, exact);
  EXPECT_NEAR(p.mean_flux, (1.5 * 0.004 + 5.0 * 0.002) / 17.0, exact);
  EXPECT_EQ(p.regime, Regime::intermittent);
  const BurstStatistics alone = pool_bursts({&second});
  EXPECT_EQ(alone.waiting_times, second.waiting_times);
  EXPECT_NEAR(alone.active_fraction, second.active_fraction, exact);
  EXPECT_THROW(pool_bursts({}), std::invalid_argument);
}

TEST(Bursts, BadInputIsRefusedByName) {
  Series s;
  const auto message = [&](const BurstDefinition& d, std::vector<double> t, std::vector<double> q) -> std::string {
    try {
      find_bursts(t, q, d);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message({0.0, -1.0, 0.0}, s.t, s.q).find("min_duration_s = -1"), std::string::npos);
  EXPECT_NE(message({0.0, 0.0, -2.0}, s.t, s.q).find("min_gap_s = -2"), std::string::npos);
  EXPECT_NE(message({NAN, 0.0, 0.0}, s.t, s.q).find("level"), std::string::npos);
  EXPECT_NE(message({0.0, 0.0, 0.0}, {0.0, 0.01}, {0.0}).find("samples"), std::string::npos);
  EXPECT_NE(message({0.0, 0.0, 0.0}, {0.0, 0.01, 0.01}, {0.0, 0.0, 0.0}).find("does not rise"), std::string::npos);
  EXPECT_NE(message({0.0, 0.0, 0.0}, {0.0}, {0.0}).find("fewer than two"), std::string::npos);
}

}  // namespace
}  // namespace saltation::cases
