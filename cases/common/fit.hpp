// Weighted least-squares fits with GSL (gsl_multifit_nlinear, trust region with a
// finite-difference Jacobian), for the laws the thesis fits to its results.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace saltation::cases {

struct FitResult {
  // errors: sqrt(diag(covariance)), scaled by sqrt(chi2/dof) when that is above 1
  std::vector<double> parameters, errors;
  double chi2 = 0.0;
  std::size_t dof = 0;
  // true only when GSL's driver reported convergence (its step, gradient or cost test met, status
  // GSL_SUCCESS) and the parameters, errors and chi2 are finite. false: the iteration cap was
  // reached, or the solver could make no progress from the start; the parameters are then where
  // it stopped and mean nothing. Callers must check it before using any other member.
  bool converged = false;
  std::size_t iterations = 0;
};

// Fits y ~ model(x, p) with weights 1/sigma^2, starting from `start`, with at most
// `max_iterations` trust-region iterations. The driver stops when one of GSL's tests is met with
// xtol = gtol = ftol = 1e-10 (a step below 1e-10 of every parameter, a vanishing scaled
// gradient, a vanishing change of the residuals). Throws std::runtime_error when there are fewer
// points than parameters or x, y and sigma differ in length. Check FitResult::converged.
FitResult fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
              const std::function<double(double, const std::vector<double>&)>& model, std::vector<double> start,
              std::size_t max_iterations = 200);

struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double slope_error = 0.0;  // from the scatter of the points about the line (no error bars)
};

// Unweighted straight line y ~ intercept + slope x (gsl_fit_linear). Throws std::runtime_error
// with fewer than three points (the scatter needs one degree of freedom).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// A power law y = prefactor x^exponent: the straight line of ln y against ln x (fit_line, so the
// exponent's error is from the scatter of the points about the line). Throws std::runtime_error
// with fewer than three points or a point with x or y not positive (no logarithm).
struct PowerLawFit {
  double prefactor = 0.0, exponent = 0.0, exponent_error = 0.0;
};
PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace saltation::cases
