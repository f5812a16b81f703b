// The fits of the cases (cases/common/fit.hpp): the weighted nonlinear least-squares fit of the
// saturated-flux law q = q0 + A (theta - theta_c) sqrt(theta) (thesis ch. 4.1) recovers known
// parameters, reports errors that are the covariance of its parameters and a chi2 that follows the
// chi2 distribution, refuses too few points, and says when it has not converged; the straight
// line's slope and its error from the scatter; the power law T_max ~ theta^n (fig. 7.16); the
// maximum of q(e) between grid points (curve_maximum.hpp, fig. 7.8); the hops' max-height laws
// and the soft bed's top (hop_height_fits.hpp, fig. 7.17).
#include <gtest/gtest.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "common/curve_maximum.hpp"
#include "common/fit.hpp"
#include "common/hop_height_fits.hpp"

namespace saltation::cases {
namespace {

// q~ = q0 + A (theta - theta_c) theta^1/2, the law jump_metastability_2d fits (p = {q0, A, theta_c}).
double flux_law(double theta, const std::vector<double>& p) { return p[0] + p[1] * (theta - p[2]) * std::sqrt(theta); }

// The thesis' 2D values (q~0 ~ 0.02, A = 1.52, theta_c = 0.048) and the case's start, far from them.
const std::vector<double> truth = {0.02, 1.52, 0.048};
const std::vector<double> start = {0.01, 1.0, 0.03};

// n Shields numbers evenly spaced over the sustained branch, 0.05 to 0.25.
std::vector<double> thetas(int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(0.05 + 0.2 * i / (n - 1));
  return t;
}

using Rng = std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)>;

// The covariance of the parameters of a weighted fit, (J^T W J)^{-1}, from the law's analytic
// Jacobian at p (dq/dq0 = 1, dq/dA = (theta - theta_c) sqrt(theta), dq/dtheta_c = -A sqrt(theta)),
// inverted by cofactors: independent of GSL's finite differences and QR.
std::vector<double> covariance_diagonal(const std::vector<double>& x, const std::vector<double>& sigma,
                                        const std::vector<double>& p) {
  double m[3][3] = {};
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double j[3] = {1.0, (x[i] - p[2]) * std::sqrt(x[i]), -p[1] * std::sqrt(x[i])};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) m[a][b] += j[a] * j[b] / (sigma[i] * sigma[i]);
  }
  const auto cof = [&](int a, int b) {
    const int a1 = (a + 1) % 3, a2 = (a + 2) % 3, b1 = (b + 1) % 3, b2 = (b + 2) % 3;
    return m[a1][b1] * m[a2][b2] - m[a1][b2] * m[a2][b1];
  };
  const double det = m[0][0] * cof(0, 0) + m[0][1] * cof(0, 1) + m[0][2] * cof(0, 2);
  return {cof(0, 0) / det, cof(1, 1) / det, cof(2, 2) / det};
}

// Points exactly on the law: the fit ends at the truth. The driver stops when a step changes
// every parameter by less than xtol = 1e-10 of itself, or when the gradient J^T f is below
// gtol = 1e-10; on a zero-residual problem Gauss-Newton converges quadratically (linearly at a
// rate of the finite-difference Jacobian's relative error, ~1e-8), so what is left after the last
// step is smaller than that step: 1e-10 relative; a gradient below 1e-10 leaves at most
// sqrt(3) |cov| 1e-10 ~ 3e-13 (the largest variance here is 1.6e-3). Rounding: the residuals at the truth are ~eps |q| / sigma,
// amplified by the condition of J (~1e3): 1e-13. 1e-8 relative is 100 xtol above all of these;
// a fit stopped early, at the iteration cap below, is off by 3% to 25%.
TEST(Fit, NoiseFreeSaturatedFluxRecoversTheParameters) {
  const std::vector<double> x = thetas(12);
  std::vector<double> y, sigma;
  for (double t : x) y.push_back(flux_law(t, truth)), sigma.push_back(1e-3);
  const FitResult f = fit(x, y, sigma, flux_law, start);
  ASSERT_TRUE(f.converged) << "after " << f.iterations << " iterations";
  ASSERT_EQ(f.parameters.size(), 3u);
  ASSERT_EQ(f.errors.size(), 3u);
  EXPECT_EQ(f.dof, 9u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.parameters[k], truth[k], 1e-8 * std::abs(truth[k])) << "parameter " << k;
  // chi2 at the truth is the rounding of the residuals: (eps |q| / sigma)^2 per point, ~1e-27.
  EXPECT_LT(f.chi2, 1e-12);
}

// Points with Gaussian noise of known sigma (GSL's MT19937, fixed seed), 40 points, 37 degrees
// of freedom. For a correct fit each parameter lies within 3 of its errors of the truth with
// probability 99.73% (the fit is linear in q0 and A and nearly so in theta_c at this noise), and
// chi2 follows the chi2 distribution with 37 degrees of freedom: it is asked to lie between its
// 0.05% and 99.95% quantiles (gsl_cdf_chisq_Pinv: 15.0 and 72.0), which a correct fit leaves
// with probability 1e-3. The errors must be the covariance of the parameters, (J^T W J)^{-1}
// from the law's analytic Jacobian at the fitted parameters, scaled by sqrt(chi2/dof) when that is
// above 1 (fit.hpp): GSL's forward-difference Jacobian has a relative error ~sqrt(eps) |p| q'' / q'
// ~ 1e-7, so 1e-5 relative. Errors too large would make the 3-sigma check pass for any fit.
TEST(Fit, NoisySaturatedFluxWithinItsErrorsAndChi2Plausible) {
  const std::vector<double> x = thetas(40);
  Rng rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 20261220);
  std::vector<double> y, sigma;
  for (double t : x) {
    const double s = 0.05 * flux_law(t, truth);  // 5%, as the case floors its points' errors
    sigma.push_back(s), y.push_back(flux_law(t, truth) + gsl_ran_gaussian(rng.get(), s));
  }
  const FitResult f = fit(x, y, sigma, flux_law, start);
  ASSERT_TRUE(f.converged);
  ASSERT_EQ(f.dof, 37u);
  for (int k = 0; k < 3; ++k)
    EXPECT_LE(std::abs(f.parameters[k] - truth[k]), 3.0 * f.errors[k])
        << "parameter " << k << ": " << f.parameters[k] << " +- " << f.errors[k] << ", truth " << truth[k];
  const double dof = static_cast<double>(f.dof);
  EXPECT_GT(f.chi2, gsl_cdf_chisq_Pinv(0.0005, dof));
  EXPECT_LT(f.chi2, gsl_cdf_chisq_Pinv(0.9995, dof));
  const std::vector<double> cov = covariance_diagonal(x, sigma, f.parameters);
  const double scale = std::sqrt(std::max(1.0, f.chi2 / dof));
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(f.errors[k], scale * std::sqrt(cov[k]), 1e-5 * scale * std::sqrt(cov[k])) << "error of parameter " << k;
}

// Fewer points than parameters cannot be fitted; x, y and sigma of different lengths are refused.
TEST(Fit, TooFewPointsOrUnequalLengthsThrow) {
  const std::vector<double> x = {0.1, 0.2}, y = {flux_law(0.1, truth), flux_law(0.2, truth)}, sigma = {1e-3, 1e-3};
  EXPECT_THROW(fit(x, y, sigma, flux_law, start), std::runtime_error);
  EXPECT_THROW(fit({0.1, 0.2, 0.3}, {0.1, 0.2}, {1e-3, 1e-3, 1e-3}, flux_law, start), std::runtime_error);
  EXPECT_THROW(fit({0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, {1e-3, 1e-3}, flux_law, start), std::runtime_error);
}

// A fit that cannot converge says so. With one iteration allowed, the trust-region step from
// the start (q0 50%, A 34% and theta_c 38% off) cannot meet the step test (a change below 1e-10 of each
// parameter): the driver returns GSL_EMAXITER and converged is false, while the same points with
// the default cap converge (first test). A model whose residuals are NaN can make no progress
// at all: not converged either.
TEST(Fit, ReportsNotConvergedAtTheIterationCapOrWithNoProgress) {
  const std::vector<double> x = thetas(12);
  std::vector<double> y, sigma;
  for (double t : x) y.push_back(flux_law(t, truth)), sigma.push_back(1e-3);
  const FitResult capped = fit(x, y, sigma, flux_law, start, 1);
  EXPECT_FALSE(capped.converged);
  EXPECT_EQ(capped.iterations, 1u);
  EXPECT_GT(std::abs(capped.parameters[1] - truth[1]), 1e-8 * truth[1]) << "one iteration reached the truth";
  const FitResult enough = fit(x, y, sigma, flux_law, start, 200);
  EXPECT_TRUE(enough.converged);
  EXPECT_GT(enough.iterations, 1u);

  const auto undefined = [](double, const std::vector<double>&) { return NAN; };
  EXPECT_FALSE(fit(x, y, sigma, undefined, start).converged);
}

// The straight-line fit behind "the momentum peak grows with theta": points on y = 2 + 3x with
// residuals +-0.1 placed symmetrically, so that the line is exactly y = 2 + 3x and the slope's
// error follows by hand: s^2 = 0.04 / (4 - 2), var(slope) = s^2 / sum (x - 1.5)^2 = 0.02 / 5.
// 1e-12: a handful of roundings of numbers of order 1.
TEST(FitLine, SlopeAndItsErrorFromTheScatter) {
  const LineFit f = fit_line({0, 1, 2, 3}, {2.1, 4.9, 7.9, 11.1});
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_NEAR(f.slope_error, std::sqrt(0.004), 1e-12);
  EXPECT_THROW(fit_line({0, 1}, {0, 1}), std::runtime_error);
  EXPECT_THROW(fit_line({0, 1, 2}, {0, 1}), std::runtime_error);
}

// With Gaussian noise of sigma = 0.1 on 30 points (fixed seed), the slope lies within 3 of its
// error of the truth (99.73% for a correct fit), and its error, s / sqrt(Sxx), estimates
// sigma / sqrt(Sxx): (n - 2) s^2 / sigma^2 follows chi2 with 28 degrees of freedom, so the ratio
// lies between the square roots of its 0.05% and 99.95% quantiles over 28 (0.59 and 1.46) but
// for a probability 1e-3.
TEST(FitLine, NoisySlopeWithinItsErrorAndTheErrorEstimatesTheNoise) {
  Rng rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 7);
  constexpr double sigma = 0.1;
  std::vector<double> x, y;
  double mean = 0.0;
  for (int i = 0; i < 30; ++i) x.push_back(0.1 * i), mean += 0.1 * i / 30.0;
  for (double xi : x) y.push_back(2.0 + 3.0 * xi + gsl_ran_gaussian(rng.get(), sigma));
  double sxx = 0.0;
  for (double xi : x) sxx += (xi - mean) * (xi - mean);
  const LineFit f = fit_line(x, y);
  EXPECT_LE(std::abs(f.slope - 3.0), 3.0 * f.slope_error) << f.slope << " +- " << f.slope_error;
  const double ratio = f.slope_error / (sigma / std::sqrt(sxx));
  EXPECT_GT(ratio, std::sqrt(gsl_cdf_chisq_Pinv(0.0005, 28.0) / 28.0));
  EXPECT_LT(ratio, std::sqrt(gsl_cdf_chisq_Pinv(0.9995, 28.0) / 28.0));
}

// T_max = 3 theta^(1/2) on the paper grid: ln T is exactly linear in ln theta, so the exponent and
// the prefactor come back to rounding (1e-12: a few roundings of logarithms of order 1) and the
// scatter, hence the error, is zero to the same order. A point at or below zero has no logarithm.
TEST(FitPowerLaw, RecoversExponentAndPrefactor) {
  const std::vector<double> theta = {0.10, 0.20, 0.32, 0.44};
  std::vector<double> T;
  for (double t : theta) T.push_back(3.0 * std::sqrt(t));
  const PowerLawFit f = fit_power_law(theta, T);
  EXPECT_NEAR(f.exponent, 0.5, 1e-12);
  EXPECT_NEAR(f.prefactor, 3.0, 1e-11);
  EXPECT_LT(f.exponent_error, 1e-10);
  EXPECT_THROW(fit_power_law({0.1, 0.2, 0.3}, {1.0, 0.0, 2.0}), std::runtime_error);
  EXPECT_THROW(fit_power_law({0.1, 0.2}, {1.0, 2.0}), std::runtime_error);
}

// q(e) = 0.06 - 0.08 (e - 0.72)^2 on the paper's e grid (0.5 ... 1.0), errors 1%: noise-free, so
// the parabola through the top five points ends at e_max = 0.72 (1e-8: a hundred times the fit's
// xtol, as NoiseFreeSaturatedFluxRecoversTheParameters). A tail outside those points (q at e = 1.0
// raised halfway to the top, off the parabola by five errors) leaves the peak where it was, to the
// same 1e-8; a maximum at the edge of the grid is no interior peak.
TEST(CurveMaximum, FindsTheInteriorPeakAndIgnoresTheTails) {
  const std::vector<double> e = {0.5, 0.6, 0.7, 0.75, 0.8, 0.9, 1.0};
  std::vector<double> q, s;
  for (double x : e) q.push_back(0.06 - 0.08 * (x - 0.72) * (x - 0.72)), s.push_back(0.0006);
  const CurveMaximum p = curve_maximum(e, q, s);
  ASSERT_TRUE(p.found);
  EXPECT_NEAR(p.x, 0.72, 1e-8);
  EXPECT_NEAR(p.y, 0.06, 1e-8);
  std::vector<double> tail = q;
  tail.back() = 0.5 * (tail.back() + 0.06);
  const CurveMaximum t = curve_maximum(e, tail, s);
  ASSERT_TRUE(t.found);
  EXPECT_NEAR(t.x, 0.72, 1e-8);
  std::vector<double> rising;
  for (double x : e) rising.push_back(0.05 + 0.01 * x);
  EXPECT_FALSE(curve_maximum(e, rising, s).found);
  EXPECT_FALSE(curve_maximum({0.6, 0.7, 0.8}, {1.0, 2.0, 1.0}, {0.1, 0.1, 0.1}).found);  // too few points
}

// The thesis' fit with mid-air collisions, 0.6365 e^(-0.15 h) + 0.02 e^(-0.026 h) (fig. 7.17, L4179),
// as a noise-free pdf in 2 D bins from 1 D to 81 D with 1% errors: the two-exponential fit returns
// its rates with the faster as l1 (1e-6 relative: the rates are correlated in the fit, so a
// hundred times looser than the single law's 1e-8), and the soft bed's top
// ln(0.6365 / 0.02) / (0.15 - 0.026) = 27.9 D (MODEL.md s.5). The one-exponential fit to the
// thesis' law without collisions, 0.041 e^(-0.052 h), returns 0.052 to 1e-8.
TEST(HopHeightFits, RecoverTheThesisRatesAndTheSoftBedTop) {
  HeightPdf two, one;
  for (double h = 2.0; h <= 80.0; h += 2.0) {
    const double p2 = 0.6365 * std::exp(-0.15 * h) + 0.02 * std::exp(-0.026 * h), p1 = 0.041 * std::exp(-0.052 * h);
    two.h.push_back(h), two.p.push_back(p2), two.sigma.push_back(0.01 * p2);
    one.h.push_back(h), one.p.push_back(p1), one.sigma.push_back(0.01 * p1);
  }
  const HopHeightFits f = fit_hop_heights(two);
  ASSERT_TRUE(f.two.converged);
  EXPECT_NEAR(f.l1, 0.15, 1e-6 * 0.15);
  EXPECT_NEAR(f.l2, 0.026, 1e-6 * 0.026);
  EXPECT_NEAR(f.soft_bed_top, std::log(0.6365 / 0.02) / (0.15 - 0.026), 1e-4);
  EXPECT_NEAR(f.soft_bed_top, 27.9, 0.05);
  const HopHeightFits g = fit_hop_heights(one);
  ASSERT_TRUE(g.one.converged);
  EXPECT_NEAR(g.parameter(g.one, 1), 0.052, 1e-8);
}

}  // namespace
}  // namespace saltation::cases
