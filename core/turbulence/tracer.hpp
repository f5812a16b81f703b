// The turbulence tracer (thesis ch. 2.3, L2293-2414; Reynolds 2003 on Sawford 1991; MODEL.md §4):
// every grain carries a Lagrangian fluid tracer, the logarithm of the dissipation it sees,
// chi = ln(eps / <eps>), and per component a fluctuating velocity u_t and acceleration a_t,
//
//   d chi = -(chi - <chi>) dt / T_chi + sqrt(2 sigma_chi^2 / T_chi) dW1                 (2.41a)
//   d a   = -(1/T_L + 1/t_eta - (d sigma_{a|eps}/dt) / sigma_{a|eps}) a dt - u dt / (T_L t_eta)
//           + sqrt(2 sigma_u^2 (1/T_L + 1/t_eta) / (T_L t_eta)) dW2                      (2.41b)
//   d u   = a dt                                                                          (2.41c)
//
// with <chi> = -sigma_chi^2 / 2 (so that <e^chi> = 1), T_chi = 2 sigma_u^2 / (C0 <eps>), and at the
// tracer's own eps = <eps> e^chi: T_L = 2 sigma_u^2 / (C0 eps), t_eta = C0 nu^{1/2} / (2 a0 eps^{1/2}),
// sigma^2_{a|eps} = a0 eps^{3/2} nu^{-1/2} (the dump's nu^{+1/2}, L2386, is a typo: only -1/2 has
// the units of an acceleration squared, and it equals sigma_u^2 / (T_L t_eta), the stationary
// variance of a in the Sawford model at fixed eps). a0 = 3.3, C0 = 7.0 (L2391).
// sigma_chi^2 = -0.354 + 0.289 log R_lambda, R_lambda = sqrt(15 Re) (L2373-2377).
//
// With eps frozen, (u, a) is Sawford's (1991) second-order model: u Gaussian with variance
// sigma_u^2, correlation time of order T_L, a Gaussian with variance sigma^2_{a|eps}. With eps
// log-normal, a is a Gaussian of random variance: heavy-tailed, the more the larger R_lambda
// (flatness 3 e^{9 sigma_chi^2 / 4} when eps changes slowly against t_eta). The term in
// d sigma_{a|eps}/dt keeps a at the variance of the eps it sees as eps moves (Reynolds 2003).
//
// ## Choices (the thesis leaves these open; MODEL.md §4), each a scene key where it moves results
// - sigma_u: sigma_u = u* (`sigma_u_ustar = 1`). The thesis never gives it. u* is the velocity
//   scale of the wall layer the grains move in; measured near-wall r.m.s. fluctuations are
//   2-2.5 u* streamwise, 1.2-1.3 u* vertical and 1.5-1.9 u* spanwise, about 1.8 u* per component
//   on average, so u* is at the low end: the scale, not a fit. Isotropic: one sigma_u for all
//   components, as eq. 2.41 is written. `sigma_u_m_s` fixes it in m/s instead.
// - Re: Re = sigma_u^4 / (<eps> nu), the Reynolds number of the energy-containing eddies
//   (k^2 / (eps nu) with k ~ sigma_u^2), the standard reading, which leaves sigma_u the only free
//   parameter. `r_lambda` sets R_lambda directly instead (any other reading of "Re").
// - log: natural (`log = "natural"`). The fit is Yeung & Pope's (1989) DNS variance of ln eps, as
//   Pope & Chen (1990) and Sawford's school write it, in ln R_lambda; it gives sigma_chi^2 = 0.98 at
//   R_lambda = 100, the order of the DNS' values, where base 10 (`log = "base10"`) gives 0.22.
//   sigma_chi^2 below 0 (R_lambda < 3.4, natural) is taken as 0: eps is then constant.
// - d sigma_{a|eps}/dt: sigma_{a|eps} ~ eps^{3/4} = <eps>^{3/4} e^{3 chi/4}, so the term is
//   a (3/4) d chi. Discretised as the exact rescaling a <- a sigma_{a|eps}(chi_{n+1}) / sigma_{a|eps}(chi_n)
//   = a e^{3 (chi_{n+1} - chi_n)/4} (`sigma_a_step = "exact"`): a / sigma_{a|eps} is then untouched by
//   a change of eps whatever its size, which is what the term is for. The alternative, the
//   Euler step a <- a (1 + 3/4 (chi_{n+1} - chi_n)) (`"euler"`), differs from it at second order in
//   d chi, i.e. at first order in dt (d chi^2 ~ 2 sigma_chi^2 dt / T_chi): a drift of a^2 of
//   -(9/16)(2 sigma_chi^2/T_chi) per unit time, small against the relaxation 2/t_eta of a^2.
// - units of <eps>: m^2/s^3 (`dissipation_units = "SI"`), as the thesis' range 0.001-0.05 reads
//   for the outer part of a wind-tunnel boundary layer (u*^3 / (kappa z) = 0.03 m^2/s^3 at
//   z = 0.4 m for u* = 0.17 m/s). `"reduced"`: in the core's unit g^{3/2} D_mean^{1/2}
//   (0.434 m^2/s^3 for the default grains).
// - Integration, per step dt (the DEM step): chi by the exact update of its Ornstein-Uhlenbeck
//   process (no error in dt, chi does not depend on u, a); then the sigma_{a|eps} rescaling; then
//   (u, a) by a step implicit in the drift, a_{n+1} (1 + alpha dt + beta dt^2) = a* - beta dt u_n
//   + sqrt(2 sigma_u^2 alpha beta dt) xi, u_{n+1} = u_n + dt a_{n+1}, with alpha = 1/T_L + 1/t_eta,
//   beta = 1/(T_L t_eta) at eps_{n+1}. Backward Euler on the damped oscillator is stable at any
//   alpha dt (an extreme eps makes t_eta short: at <eps> = 1 m^2/s^3 and e^chi = 20, t_eta = 1 ms),
//   and first order in dt, as Euler-Maruyama is: the variances converge as dt -> 0
//   (tests/unit/turbulence_test.cpp).
// - The tracers' step: t_eta / 100 at <eps> (`update_t_eta = 0.01`), a whole number k of DEM
//   steps, u_t and a_t held between updates. The DEM's step (~5 us) is 1/5000 of t_eta at
//   <eps> = 0.03 m^2/s^3: updating every step would spend the tracer's cost 50 times for nothing
//   (bench/turbulence_cost.sh measures both). The step's bias at t_eta / 100 is a few 0.1% of
//   <a^2> (-2% at t_eta / 16, DtToZeroConvergesToTheModelsStatistics), more for the tracers
//   of large eps, whose own t_eta is shorter (e^chi = 10: t_eta / 32, about -1%).
//   `update_t_eta = 0` updates every DEM step.
// - Initial state: each grain's tracer drawn from the stationary law (chi ~ N(<chi>, sigma_chi^2),
//   u ~ N(0, sigma_u^2), a ~ N(0, sigma^2_{a|eps})), so that a run starts in developed turbulence,
//   not from u = a = 0 and a transient of T_L.
// - How the tracer acts on its grain: the force m a_t (`coupling = "force"`, the thesis' "the
//   accelerations are turned into forces and added to the net force", L2412), or u_t added to
//   the air's velocity in the drag (`coupling = "drag"`, eq. 2.40, wind/drag_stages.hpp).
// - Every grain carries a tracer, buried ones too (the thesis attaches one "to every particle",
//   L2408; with the force coupling the bed is shaken as a whole).
//
// ## Units
// The kernel runs in the core's reduced units (units.hpp): times in sqrt(D_mean/g), velocities in
// sqrt(g D_mean), accelerations in g; TracerParameters::from converts.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "../counter_random.hpp"
#include "../simd_exp.hpp"
#include "../units.hpp"

namespace saltation {

enum class TurbulenceLog { natural, base10 };
enum class SigmaAStep { exact, euler };
enum class TurbulenceCoupling { force, drag };
enum class DissipationUnits { si, reduced };

// The [turbulence] section of a scene (io/scene.cpp), as written.
struct TurbulenceSetup {
  double dissipation = NAN;  // <eps>, in dissipation_units
  DissipationUnits dissipation_units = DissipationUnits::si;
  double sigma_u_ustar = 1.0;  // sigma_u / u* (when sigma_u_m_s is not set)
  double sigma_u_m_s = NAN;    // sigma_u in m/s, instead of sigma_u_ustar
  double r_lambda = NAN;       // NaN: R_lambda = sqrt(15 Re), Re = sigma_u^4 / (<eps> nu)
  TurbulenceLog log = TurbulenceLog::natural;
  SigmaAStep sigma_a_step = SigmaAStep::exact;
  TurbulenceCoupling coupling = TurbulenceCoupling::force;
  double a0 = 3.3, c0 = 7.0;  // Lagrangian structure constants (L2391)
  // The tracers' own step, as a fraction of t_eta at <eps>, rounded down to a whole number of the
  // DEM's steps (at least one); 0: every DEM step.
  double update_t_eta = 0.01;

  // Throws std::invalid_argument naming the key, its value and the valid range.
  void validate() const;
};

// The tracer's parameters of a run, in reduced units (but r_lambda, sigma_chi2: pure numbers).
struct TracerParameters {
  double sigma_u = 0, eps_mean = 0, nu = 0, a0 = 3.3, c0 = 7.0;
  double r_lambda = 0, sigma_chi2 = 0;
  double t_chi = 0;         // 2 sigma_u^2 / (C0 <eps>)
  double t_l_mean = 0;      // T_L at eps = <eps> (equal to T_chi)
  double t_eta_mean = 0;    // t_eta at eps = <eps>
  double sigma_a_mean = 0;  // sigma_{a|eps} at eps = <eps>
  double chi_mean() const { return -0.5 * sigma_chi2; }

  // u_star_m_s: the wind's u*, for sigma_u_ustar (ignored when sigma_u_m_s is set).
  static TracerParameters from(const TurbulenceSetup& setup, const Material& material, double u_star_m_s);
  // A description in SI, for logs and the run record.
  std::string describe(const Material& material) const;
};

// One grain's tracer over one step of dt: the constants of the kernel, then the kernel itself in
// three parts (chi; the rates at the new eps; one component of u and a), so that the grain loop
// calls them in SIMD lanes (turbulence_field.cpp).
struct TracerStep {
  double dt = 0;
  double chi_mean = 0, chi_keep = 1, chi_kick = 0;  // chi' = <chi> + (chi - <chi>) keep + kick xi
  double rate_l = 0;    // 1/T_L = rate_l e^chi      (C0 <eps> / (2 sigma_u^2))
  double rate_eta = 0;  // 1/t_eta = rate_eta e^{chi/2}  (2 a0 <eps>^{1/2} / (C0 nu^{1/2}))
  double two_var_u_dt = 0;  // 2 sigma_u^2 dt
  double sigma_u = 0;

  static TracerStep of(const TracerParameters& p, double dt);

  // chi after the step: the exact Ornstein-Uhlenbeck update.
  double chi_after(double chi, double xi) const { return chi_mean + (chi - chi_mean) * chi_keep + chi_kick * xi; }
  // sigma_{a|eps} after / before (the d sigma_{a|eps}/dt term), exactly or as its Euler step.
  template <SigmaAStep Step>
  double sigma_a_ratio(double chi, double chi_new) const {
    const double change = 0.75 * (chi_new - chi);
    if constexpr (Step == SigmaAStep::exact) return simd_exp(change);
    else return 1.0 + change;
  }
  // The rates at eps = <eps> e^chi: alpha = 1/T_L + 1/t_eta, beta = 1/(T_L t_eta).
  struct Rates {
    double alpha, beta, divide, noise;  // divide = 1 / (1 + alpha dt + beta dt^2), noise = sqrt(2 sigma_u^2 alpha beta dt)
  };
  Rates rates(double chi) const {
    const double half = simd_exp(0.5 * chi);  // (eps / <eps>)^{1/2}
    const double l = rate_l * half * half, eta = rate_eta * half;
    const double alpha = l + eta, beta = l * eta;
    return {alpha, beta, 1.0 / (1.0 + dt * (alpha + dt * beta)), std::sqrt(two_var_u_dt * alpha * beta)};
  }
  // One component: a rescaled by `ratio`, then the step implicit in the drift, then u.
  void component(double& u, double& a, double ratio, const Rates& r, double xi) const {
    a = (a * ratio - r.beta * dt * u + r.noise * xi) * r.divide;
    u += dt * a;
  }
  // The stationary law's a standard deviation at chi (sigma_u^2 beta = sigma^2_{a|eps}).
  double sigma_a(double chi) const { return sigma_u * std::sqrt(rates(chi).beta); }
};

}  // namespace saltation
