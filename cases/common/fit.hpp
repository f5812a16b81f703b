// Weighted least-squares fits with GSL (gsl_multifit_nlinear, trust region with a
// finite-difference Jacobian), for the laws the thesis fits to its results.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace saltation::cases {

struct FitResult {
  std::vector<double> parameters, errors;  // errors: sqrt(diag(covariance)) scaled by sqrt(chi2/dof)
  double chi2 = 0.0;
  std::size_t dof = 0;
  bool converged = false;
};

// Fits y ~ model(x, p) with weights 1/sigma^2, starting from `start`. Throws std::runtime_error
// when there are fewer points than parameters.
FitResult fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
              const std::function<double(double, const std::vector<double>&)>& model, std::vector<double> start);

struct LineFit {
  double intercept = 0.0, slope = 0.0;
  double slope_error = 0.0;  // from the scatter of the points about the line (no error bars)
};

// Unweighted straight line y ~ intercept + slope x (gsl_fit_linear). Throws std::runtime_error
// with fewer than three points (the scatter needs one degree of freedom).
LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace saltation::cases
