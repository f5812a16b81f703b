// The maximum-likelihood tail fits of the cases (cases/common/heavy_tail_fits.hpp): on seeded
// samples of an exponential and of a power law they recover the parameter within the MLE's own
// standard error; the likelihood-ratio (Vuong) test picks the law the samples were drawn from;
// Clauset's xmin finds where a power-law tail starts; bad input is refused by name.
#include <gtest/gtest.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/heavy_tail_fits.hpp"

namespace saltation::cases {
namespace {

using Rng = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;
Rng rng(unsigned long seed) {
  Rng r(gsl_rng_alloc(gsl_rng_mt19937), gsl_rng_free);
  gsl_rng_set(r.get(), seed);
  return r;
}

// x = xmin + Exp(lambda)
std::vector<double> exponential_sample(std::size_t n, double lambda, double xmin, unsigned long seed) {
  Rng r = rng(seed);
  std::vector<double> x;
  for (std::size_t i = 0; i < n; ++i) x.push_back(xmin + gsl_ran_exponential(r.get(), 1.0 / lambda));
  return x;
}

// x = xmin (1 - u)^(-1/(alpha - 1)), the inverse of the power law's CDF
std::vector<double> power_law_sample(std::size_t n, double alpha, double xmin, unsigned long seed) {
  Rng r = rng(seed);
  std::vector<double> x;
  for (std::size_t i = 0; i < n; ++i) x.push_back(xmin * std::pow(1.0 - gsl_rng_uniform(r.get()), -1.0 / (alpha - 1.0)));
  return x;
}

// 3.5 standard errors: the MLE is asymptotically normal, so a correct estimator misses by more
// with probability 5e-4 per test, and the seeds are fixed (a pass is reproducible, not lucky twice).
constexpr double z = 3.5;

TEST(HeavyTailFits, ExponentialRecoversLambdaWithinItsStandardError) {
  for (unsigned long seed : {1ul, 2ul, 3ul}) {
    const std::vector<double> x = exponential_sample(2000, 2.0, 0.5, seed);
    const TailFit f = fit_exponential(x, 0.5);
    EXPECT_EQ(f.n, 2000u);
    EXPECT_NEAR(f.error, 2.0 / std::sqrt(2000.0), 0.1 * f.error);  // lambda / sqrt(n) at the estimate
    EXPECT_NEAR(f.parameter, 2.0, z * f.error) << "seed " << seed;
    // KS distance of the right law: ~ 0.87 / sqrt(n) typically; 1.63 / sqrt(n) is its 1% point
    EXPECT_LT(f.ks_distance, 1.63 / std::sqrt(2000.0));
  }
}

TEST(HeavyTailFits, PowerLawRecoversAlphaWithinItsStandardError) {
  for (double alpha : {1.5, 2.5}) {
    const std::vector<double> x = power_law_sample(2000, alpha, 1.0, 7);
    const TailFit f = fit_power_law(x, 1.0);
    EXPECT_NEAR(f.error, (alpha - 1.0) / std::sqrt(2000.0), 0.1 * f.error);
    EXPECT_NEAR(f.parameter, alpha, z * f.error) << "alpha " << alpha;
    EXPECT_LT(f.ks_distance, 1.63 / std::sqrt(2000.0));
  }
}

TEST(HeavyTailFits, VuongPicksTheLawTheSamplesCameFrom) {
  // 300 samples, as a long series' bursts: enough for the test to decide at 5%
  for (unsigned long seed : {11ul, 12ul}) {
    const std::vector<double> e = exponential_sample(300, 1.0, 1.0, seed);
    const LikelihoodRatio re = vuong_test(e, fit_power_law(e, 1.0), fit_exponential(e, 1.0));
    EXPECT_EQ(re.favoured, "exponential") << "seed " << seed << " z = " << re.statistic;
    EXPECT_LT(re.log_ratio, 0.0);
    const std::vector<double> p = power_law_sample(300, 1.5, 1.0, seed);
    const LikelihoodRatio rp = vuong_test(p, fit_power_law(p, 1.0), fit_exponential(p, 1.0));
    EXPECT_EQ(rp.favoured, "power_law") << "seed " << seed << " z = " << rp.statistic;
    EXPECT_GT(rp.statistic, 0.0);
    EXPECT_LT(rp.p_value, 0.05);
  }
}

TEST(HeavyTailFits, XminFindsWhereThePowerLawStarts) {
  // A uniform body on [0, 1) under a power-law tail from 1 on (half the samples each): the KS
  // rule must put xmin near 1. Its spread is set by the body's top samples, a few percent.
  std::vector<double> x = power_law_sample(1000, 2.0, 1.0, 21);
  Rng r = rng(22);
  for (int i = 0; i < 1000; ++i) x.push_back(gsl_rng_uniform(r.get()));
  const double xmin = power_law_xmin(x, 50);
  EXPECT_GT(xmin, 0.9);
  EXPECT_LT(xmin, 1.3);
}

TEST(HeavyTailFits, BadInputIsRefusedByName) {
  const std::vector<double> x = {1.0, 2.0, 3.0};
  EXPECT_THROW(fit_exponential(x, 5.0), std::invalid_argument);   // no tail
  EXPECT_THROW(fit_power_law(x, 0.0), std::invalid_argument);     // xmin must be > 0
  EXPECT_THROW(fit_power_law({2.0, 2.0}, 2.0), std::invalid_argument);  // no scale
  EXPECT_THROW(power_law_xmin(x, 10), std::invalid_argument);
  try {
    fit_power_law(x, -1.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("xmin = -1"), std::string::npos);
  }
  EXPECT_THROW(vuong_test(x, fit_power_law(x, 1.0), fit_exponential(x, 2.0)), std::invalid_argument);
}

}  // namespace
}  // namespace saltation::cases
