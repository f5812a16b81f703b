// Where a measured curve y(x) peaks between its grid points: a parabola y = y_max - k (x - x_max)^2
// fitted (weights 1/sigma^2, fit.hpp) to the largest y and its two neighbours on each side, so
// that the curvature is measured where it acts and the tails, which need not be parabolic, do not
// pull the peak (the flux against the mid-air restitution, thesis fig. 7.8).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "fit.hpp"

namespace saltation::cases {

struct CurveMaximum {
  double x = NAN, error = NAN, y = NAN;  // x_max with the fit's error, y_max
  bool found = false;
};

// x ascending. Needs an interior maximum (not at either end of the grid) and at least four points
// around it (one degree of freedom); otherwise, or when the fit has no maximum (k <= 0: a minimum
// or a line) or does not converge, found = false.
inline CurveMaximum curve_maximum(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma) {
  CurveMaximum p;
  if (x.size() < 4) return p;
  const std::size_t top = std::size_t(std::max_element(y.begin(), y.end()) - y.begin());
  if (top == 0 || top + 1 == x.size()) return p;  // at the edge of the grid: no interior maximum
  const std::size_t from = top >= 2 ? top - 2 : 0, to = std::min(x.size(), top + 3);
  const std::vector<double> xs(x.begin() + long(from), x.begin() + long(to)), ys(y.begin() + long(from), y.begin() + long(to)),
      ss(sigma.begin() + long(from), sigma.begin() + long(to));
  if (xs.size() < 4) return p;
  const FitResult f = fit(xs, ys, ss, [](double xi, const std::vector<double>& a) { return a[0] - a[1] * (xi - a[2]) * (xi - a[2]); },
                          {y[top], y[top], x[top]});
  if (!f.converged || !(f.parameters[1] > 0.0)) return p;
  p.x = f.parameters[2], p.error = f.errors[2], p.y = f.parameters[0], p.found = true;
  return p;
}

}  // namespace saltation::cases
