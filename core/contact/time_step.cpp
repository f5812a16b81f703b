#include "time_step.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace saltation {

namespace {
// Spectral radius of one velocity-Verlet step (kick with the old acceleration, drift, force with
// the half-step velocity, kick) on xi'' = -K xi - G xi', in units where omega = 1 (t_c = pi).
double step_spectral_radius(double eta, double h) {
  const double K = 1.0 + eta * eta, G = 2.0 * eta;
  // state (x, v, a):  v_h = v + h/2 a;  x' = x + h v_h;  a' = -K x' - G v_h;  v' = v_h + h/2 a'
  const Eigen::RowVector3d vh(0.0, 1.0, 0.5 * h);
  const Eigen::RowVector3d xn = Eigen::RowVector3d(1.0, 0.0, 0.0) + h * vh;
  const Eigen::RowVector3d an = -K * xn - G * vh;
  const Eigen::RowVector3d vn = vh + 0.5 * h * an;
  Eigen::Matrix3d step;
  step.row(0) = xn, step.row(1) = vn, step.row(2) = an;
  return step.eigenvalues().cwiseAbs().maxCoeff();
}
}  // namespace

double single_contact_stability_limit(double restitution) {
  const double eta = -std::log(restitution) / M_PI;
  auto stable = [&](double n_c) { return step_spectral_radius(eta, M_PI / n_c) <= 1.0 + 1e-9; };
  double lo = 0.05, hi = 1000.0;  // unstable at lo, stable at hi
  for (int it = 0; it < 60; ++it) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace saltation
