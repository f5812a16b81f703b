#include "tracer.hpp"

#include <sstream>
#include <stdexcept>

#include "../require.hpp"

namespace saltation {

namespace {
void require_turbulence(bool ok, const std::string& key, double value, const std::string& range) {
  require(ok, "[turbulence] " + key, value, range);
}
}  // namespace

void TurbulenceSetup::validate() const {
  // 1e-8 to 100 m^2/s^3: far beyond the thesis' 0.001-0.05 both ways; the tracer is stable over the
  // whole range (tests/unit/turbulence_test.cpp runs 1e-5 to 1).
  require_turbulence(dissipation >= 1e-8 && dissipation <= 100.0, "dissipation", dissipation,
                     "1e-8 to 100 (<eps>, m^2/s^3 or reduced; the thesis uses 0.001 to 0.05)");
  if (std::isnan(sigma_u_m_s))
    require_turbulence(sigma_u_ustar > 0 && sigma_u_ustar <= 10.0, "sigma_u_ustar", sigma_u_ustar, "0 < sigma_u / u* <= 10");
  else
    require_turbulence(sigma_u_m_s > 0 && sigma_u_m_s <= 100.0, "sigma_u_m_s", sigma_u_m_s, "0 < sigma_u <= 100 m/s");
  if (!std::isnan(r_lambda))
    require_turbulence(r_lambda >= 1.0 && r_lambda <= 1e6, "r_lambda", r_lambda, "1 to 1e6");
  require_turbulence(a0 > 0 && a0 <= 100.0, "a0", a0, "0 < a0 <= 100 (3.3 in L2391)");
  require_turbulence(c0 > 0 && c0 <= 100.0, "c0", c0, "0 < C0 <= 100 (7.0 in L2391)");
  require_turbulence(update_t_eta >= 0 && update_t_eta <= 1.0, "update_t_eta", update_t_eta,
                     "0 to 1 (the tracers' step / t_eta; 0: every DEM step)");
}

TracerParameters TracerParameters::from(const TurbulenceSetup& setup, const Material& m, double u_star_m_s) {
  setup.validate();
  const double sigma_u_m_s = std::isnan(setup.sigma_u_m_s) ? setup.sigma_u_ustar * u_star_m_s : setup.sigma_u_m_s;
  if (!(sigma_u_m_s > 0))
    throw std::invalid_argument("[turbulence] sigma_u = sigma_u_ustar u* = 0: with u* = 0 set sigma_u_m_s");
  const double eps_scale = m.gravity * m.velocity_scale();  // g^{3/2} D^{1/2}, m^2/s^3
  TracerParameters p;
  p.a0 = setup.a0, p.c0 = setup.c0;
  p.sigma_u = sigma_u_m_s / m.velocity_scale();
  p.eps_mean = setup.dissipation_units == DissipationUnits::si ? setup.dissipation / eps_scale : setup.dissipation;
  p.nu = m.kinematic_viscosity() / (m.velocity_scale() * m.length_scale());
  const double su2 = p.sigma_u * p.sigma_u;
  const double re = su2 * su2 / (p.eps_mean * p.nu);
  p.r_lambda = std::isnan(setup.r_lambda) ? std::sqrt(15.0 * re) : setup.r_lambda;
  const double log_r = setup.log == TurbulenceLog::natural ? std::log(p.r_lambda) : std::log10(p.r_lambda);
  p.sigma_chi2 = std::max(0.0, -0.354 + 0.289 * log_r);
  p.t_chi = 2.0 * su2 / (p.c0 * p.eps_mean);
  p.t_l_mean = p.t_chi;
  p.t_eta_mean = p.c0 * std::sqrt(p.nu) / (2.0 * p.a0 * std::sqrt(p.eps_mean));
  p.sigma_a_mean = std::sqrt(p.a0 * std::pow(p.eps_mean, 1.5) / std::sqrt(p.nu));
  return p;
}

std::string TracerParameters::describe(const Material& m) const {
  std::ostringstream o;
  o.precision(4);
  o << "sigma_u " << sigma_u * m.velocity_scale() << " m/s, <eps> " << eps_mean * m.gravity * m.velocity_scale()
    << " m^2/s^3, R_lambda " << r_lambda << ", sigma_chi^2 " << sigma_chi2 << ", T_L " << t_l_mean * m.time_scale()
    << " s, t_eta " << t_eta_mean * m.time_scale() << " s, sigma_a " << sigma_a_mean << " g";
  return o.str();
}

TracerStep TracerStep::of(const TracerParameters& p, double dt) {
  TracerStep k;
  k.dt = dt;
  k.chi_mean = p.chi_mean();
  k.chi_keep = std::exp(-dt / p.t_chi);
  k.chi_kick = std::sqrt(p.sigma_chi2 * -std::expm1(-2.0 * dt / p.t_chi));
  k.rate_l = p.c0 * p.eps_mean / (2.0 * p.sigma_u * p.sigma_u);
  k.rate_eta = 2.0 * p.a0 * std::sqrt(p.eps_mean) / (p.c0 * std::sqrt(p.nu));
  k.two_var_u_dt = 2.0 * p.sigma_u * p.sigma_u * dt;
  k.sigma_u = p.sigma_u;
  return k;
}

}  // namespace saltation
