#include "fit.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saltation::cases {

namespace {
struct Data {
  const std::vector<double>*x, *y, *sigma;
  const std::function<double(double, const std::vector<double>&)>* model;
  std::size_t p;
};

int residuals(const gsl_vector* params, void* data, gsl_vector* f) {
  const Data& d = *static_cast<Data*>(data);
  std::vector<double> p(d.p);
  for (std::size_t k = 0; k < d.p; ++k) p[k] = gsl_vector_get(params, k);
  for (std::size_t i = 0; i < d.x->size(); ++i)
    gsl_vector_set(f, i, ((*d.model)((*d.x)[i], p) - (*d.y)[i]) / (*d.sigma)[i]);
  return GSL_SUCCESS;
}
}  // namespace

FitResult fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& sigma,
              const std::function<double(double, const std::vector<double>&)>& model, std::vector<double> start,
              std::size_t max_iterations) {
  const std::size_t n = x.size(), p = start.size();
  if (y.size() != n || sigma.size() != n)
    throw std::runtime_error("fit: " + std::to_string(n) + " x, " + std::to_string(y.size()) + " y and " +
                             std::to_string(sigma.size()) + " sigma");
  if (n < p || p == 0)
    throw std::runtime_error("fit: " + std::to_string(n) + " points for " + std::to_string(p) + " parameters");
  Data data{&x, &y, &sigma, &model, p};
  gsl_multifit_nlinear_fdf fdf{};
  fdf.f = residuals, fdf.df = nullptr, fdf.fvv = nullptr, fdf.n = n, fdf.p = p, fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  gsl_vector_view p0 = gsl_vector_view_array(start.data(), p);
  gsl_multifit_nlinear_init(&p0.vector, &fdf, w);
  int info = 0;
  // GSL_SUCCESS: one of the three tests met (info says which); GSL_EMAXITER: the cap reached, or
  // no step from the start reduced the cost; anything else: an error of the solver.
  const int status = gsl_multifit_nlinear_driver(max_iterations, 1e-10, 1e-10, 1e-10, nullptr, nullptr, &info, w);
  FitResult r;
  r.iterations = gsl_multifit_nlinear_niter(w);
  gsl_matrix* covariance = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, covariance);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  gsl_blas_ddot(f, f, &r.chi2);
  r.dof = n - p;
  const double scale = r.dof > 0 ? std::sqrt(std::max(1.0, r.chi2 / static_cast<double>(r.dof))) : 1.0;
  for (std::size_t k = 0; k < p; ++k) {
    r.parameters.push_back(gsl_vector_get(gsl_multifit_nlinear_position(w), k));
    r.errors.push_back(scale * std::sqrt(gsl_matrix_get(covariance, k, k)));
  }
  gsl_matrix_free(covariance);
  gsl_multifit_nlinear_free(w);
  bool finite = std::isfinite(r.chi2);
  for (std::size_t k = 0; k < p; ++k) finite = finite && std::isfinite(r.parameters[k]) && std::isfinite(r.errors[k]);
  r.converged = status == GSL_SUCCESS && finite;
  return r;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size() || x.size() < 3)
    throw std::runtime_error("fit_line: needs three or more (x, y) points, got " + std::to_string(x.size()) + " x and " +
                             std::to_string(y.size()) + " y");
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  return {c0, c1, std::sqrt(cov11)};
}

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size()) throw std::runtime_error("fit_power_law: " + std::to_string(x.size()) + " x and " + std::to_string(y.size()) + " y");
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!(x[k] > 0.0 && y[k] > 0.0))
      throw std::runtime_error("fit_power_law: point " + std::to_string(k) + " (" + std::to_string(x[k]) + ", " + std::to_string(y[k]) +
                               ") is not positive");
    lx.push_back(std::log(x[k])), ly.push_back(std::log(y[k]));
  }
  const LineFit line = fit_line(lx, ly);
  return {std::exp(line.intercept), line.slope, line.slope_error};
}

}  // namespace saltation::cases
