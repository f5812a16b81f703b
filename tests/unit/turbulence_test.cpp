// The turbulence tracer (core/turbulence/tracer.hpp): its own statistics, against what eq. 2.41
// implies, with tolerances from the sample size; its random numbers, the same on any thread count
// and memory order and after a resume; its step's convergence as dt -> 0; its stability at extreme
// <eps>; the scene keys that switch it on.
//
// The tracers are run on their own (no contacts, no wind): a bank of grains whose forces nobody
// integrates, stepped with add_forces at times k dt, with dt a fraction of the Kolmogorov time
// t_eta (the tracer's own scale; in a run, dt is the DEM's, some 1e-3 t_eta). Grains are
// independent tracers, so a statistic over grains at one time has the error of that many
// independent draws; where a statistic's spread is not known in closed form (kurtosis, a
// correlation integral), the grains are split into batches and its error is the batches' spread.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/scene.hpp"
#include "run/scene_steps.hpp"
#include "support/temp_dir.hpp"
#include "support/threads.hpp"
#include "support/wind_beds.hpp"
#include "counter_random.hpp"
#include "simd_exp.hpp"
#include "turbulence/tracer.hpp"
#include "turbulence/turbulence_field.hpp"

namespace saltation {
namespace {

// k sigma of a statistic: 4.5 sigma per check, so that the ~30 checks of this file fail by chance
// with a probability below 1e-4 together.
constexpr double k_sigma = 4.5;

struct Moments {
  double mean = 0, variance = 0, skewness = 0, kurtosis = 0;
};
Moments moments(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= n;
  double m2 = 0, m3 = 0, m4 = 0;
  for (double v : x) {
    const double d = v - m.mean, d2 = d * d;
    m2 += d2, m3 += d2 * d, m4 += d2 * d2;
  }
  m2 /= n, m3 /= n, m4 /= n;
  m.variance = m2, m.skewness = m3 / std::pow(m2, 1.5), m.kurtosis = m4 / (m2 * m2);
  return m;
}
// The mean of f over `batches` batches of x, and its standard error from their spread.
template <class F>
std::pair<double, double> batched(const std::vector<double>& x, std::size_t batches, F f) {
  std::vector<double> values;
  const std::size_t size = x.size() / batches;
  for (std::size_t b = 0; b < batches; ++b)
    values.push_back(f(std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(b * size),
                                           x.begin() + static_cast<std::ptrdiff_t>((b + 1) * size))));
  const Moments m = moments(values);
  return {m.mean, std::sqrt(m.variance / static_cast<double>(batches - 1))};
}

// A bank of n tracers, the defaults of the case (u* = 0.17 m/s, sigma_u = u*) unless changed.
struct Bank {
  Material material;
  TurbulenceSetup setup;
  TracerParameters p;
  double dt;
  std::unique_ptr<TurbulenceField> field;
  Grains g;
  Box box;
  std::uint64_t k = 0;

  Bank(std::size_t n, TurbulenceSetup s, double dt_over_t_eta, int dimension = 3, std::uint64_t seed = 7)
      : setup(s), p(TracerParameters::from(s, material, 0.17)), dt(dt_over_t_eta * p.t_eta_mean) {
    field = std::make_unique<TurbulenceField>(setup, p, dt, dimension, seed);
    for (std::size_t i = 0; i < n; ++i) g.add(1.0, static_cast<double>(i), 1.0, 0.0);
    field->add_columns(g);
    field->add_forces(g, box, 0.0);  // the stationary draw
  }
  std::vector<double>& chi() { return g.column(field->chi_column()); }
  std::vector<double>& u(int c) { return g.column(field->velocity_columns()[static_cast<std::size_t>(c)]); }
  std::vector<double>& a(int c) { return g.column(field->acceleration_columns()[static_cast<std::size_t>(c)]); }
  // Every tracer away from the stationary law (chi = 0, u = a = 0), so that what is measured
  // after `run` is what the dynamics made of it, not the initial draw.
  void reset() {
    std::fill(chi().begin(), chi().end(), 0.0);
    for (int c = 0; c < 3; ++c) std::fill(u(c).begin(), u(c).end(), 0.0), std::fill(a(c).begin(), a(c).end(), 0.0);
  }
  void run(double t) {
    const auto steps = static_cast<std::uint64_t>(std::ceil(t / dt));
    for (std::uint64_t s = 0; s < steps; ++s) field->add_forces(g, box, static_cast<double>(++k) * dt);
  }
  // The three components of u (or a) of every grain, in one sample.
  std::vector<double> all(bool velocity) {
    std::vector<double> x;
    for (int c = 0; c < 3; ++c) {
      const auto& v = velocity ? u(c) : a(c);
      x.insert(x.end(), v.begin(), v.end());
    }
    return x;
  }
};

TurbulenceSetup at(double eps) {
  TurbulenceSetup s;
  s.dissipation = eps;
  return s;
}

// Philox4x32-10 is the published generator: Random123's known-answer vectors (kat_vectors,
// philox4x32_10). A single wrong constant or word order changes every word.
TEST(Turbulence, PhiloxMatchesItsKnownAnswers) {
  using counter_random::philox;
  using counter_random::Words;
  const auto same = [](const Words& a, const Words& b) { return a.w0 == b.w0 && a.w1 == b.w1 && a.w2 == b.w2 && a.w3 == b.w3; };
  EXPECT_TRUE(same(philox({0, 0, 0, 0}, 0, 0), {0x6627e8d5u, 0xe169c58du, 0xbc57ac4cu, 0x9b00dbd8u}));
  EXPECT_TRUE(same(philox({0xffffffffu, 0xffffffffu, 0xffffffffu, 0xffffffffu}, 0xffffffffu, 0xffffffffu),
                   {0x408f276du, 0x41c83b0eu, 0xa20bc7c6u, 0x6d5451fdu}));
  EXPECT_TRUE(same(philox({0x243f6a88u, 0x85a308d3u, 0x13198a2eu, 0x03707344u}, 0xa4093822u, 0x299f31d0u),
                   {0xd16cfe09u, 0x94fdccebu, 0x5001e420u, 0x24126ea1u}));
}

// The plain-arithmetic exponential (simd_exp.hpp) against the library's, over the range the tracer
// uses and beyond: within 2 ulp (the Taylor remainder is 0.05 ulp, the rest a few roundings).
TEST(Turbulence, SimdExpIsTheExponential) {
  double worst = 0;
  for (double x = -60.0; x <= 60.0; x += 0.001237) {
    const double e = std::exp(x);
    worst = std::max(worst, std::abs(simd_exp(x) - e) / (e * 2.220446049250313e-16));
  }
  std::cout << "simd_exp: worst error " << worst << " ulp\n";
  EXPECT_LT(worst, 2.0);
}

// Box-Muller from Philox words: N(0, 1) by its first four moments over 4e5 draws (standard errors
// 1/sqrt(n), sqrt(2/n), sqrt(6/n), sqrt(24/n)).
TEST(Turbulence, GaussiansAreStandardNormal) {
  std::vector<double> x;
  for (std::uint64_t id = 0; id < 100000; ++id) {
    const counter_random::Words w = counter_random::philox({5, 0, id, 0}, 11, 12);
    const counter_random::Pair p = counter_random::gaussian_pair(w.w0, w.w1), q = counter_random::gaussian_pair(w.w2, w.w3);
    x.insert(x.end(), {p.first, p.second, q.first, q.second});
  }
  const Moments m = moments(x);
  const double n = static_cast<double>(x.size());
  EXPECT_NEAR(m.mean, 0.0, k_sigma / std::sqrt(n));
  EXPECT_NEAR(m.variance, 1.0, k_sigma * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.skewness, 0.0, k_sigma * std::sqrt(6.0 / n));
  EXPECT_NEAR(m.kurtosis, 3.0, k_sigma * std::sqrt(24.0 / n));
}

// The parameters of MODEL.md §4 at the case's setting, by hand: sigma_u = u* = 0.17 m/s,
// <eps> = 0.03 m^2/s^3, nu = 1.8702e-5 / 1.174 m^2/s.
TEST(Turbulence, ParametersAreThoseOfTheEquations) {
  const Material m;
  const TracerParameters p = TracerParameters::from(at(0.03), m, 0.17);
  const double nu = 1.8702e-5 / 1.174, su2 = 0.17 * 0.17;
  const double re = su2 * su2 / (0.03 * nu), r_lambda = std::sqrt(15.0 * re);
  // Round-off of a few operations (the conversions to reduced units and back).
  constexpr double round_off = 1e-12;
  EXPECT_NEAR(p.r_lambda / r_lambda, 1.0, round_off);
  EXPECT_NEAR(p.sigma_chi2, -0.354 + 0.289 * std::log(r_lambda), round_off);
  EXPECT_NEAR(p.t_l_mean * m.time_scale() / (2 * su2 / (7.0 * 0.03)), 1.0, round_off);
  EXPECT_NEAR(p.t_eta_mean * m.time_scale() / (7.0 * std::sqrt(nu) / (2 * 3.3 * std::sqrt(0.03))), 1.0, round_off);
  // sigma^2_{a|eps} = a0 eps^{3/2} nu^{-1/2} (the corrected exponent), in g^2.
  EXPECT_NEAR(p.sigma_a_mean * p.sigma_a_mean * m.gravity * m.gravity / (3.3 * std::pow(0.03, 1.5) / std::sqrt(nu)), 1.0,
              round_off);
  // ... which is sigma_u^2 / (T_L t_eta).
  EXPECT_NEAR(p.sigma_a_mean * p.sigma_a_mean / (p.sigma_u * p.sigma_u / (p.t_l_mean * p.t_eta_mean)), 1.0, round_off);
  TurbulenceSetup ten = at(0.03);
  ten.log = TurbulenceLog::base10;
  EXPECT_NEAR(TracerParameters::from(ten, m, 0.17).sigma_chi2, -0.354 + 0.289 * std::log10(r_lambda), round_off);
  TurbulenceSetup reduced = at(0.03 / (m.gravity * m.velocity_scale()));
  reduced.dissipation_units = DissipationUnits::reduced;
  EXPECT_NEAR(TracerParameters::from(reduced, m, 0.17).eps_mean / p.eps_mean, 1.0, round_off);
}

// chi: <e^chi> = 1 and Var chi = sigma_chi^2, reached from chi = 0 everywhere. chi's update is
// its Ornstein-Uhlenbeck process' exact one, so after t the law is known exactly whatever dt:
// N(<chi> (1 - d), sigma_chi^2 (1 - d^2)), d = e^{-t/T_chi}; after 6 T_chi, <e^chi> = 1 - 0.14%.
TEST(Turbulence, DissipationIsLogNormalWithTheMeanItIsGiven) {
  Bank b(20000, at(0.03), 0.25);
  b.reset();
  b.run(6 * b.p.t_chi);
  const double t = static_cast<double>(b.k) * b.dt, d = std::exp(-t / b.p.t_chi);
  const double s2 = b.p.sigma_chi2, mean_chi = b.p.chi_mean() * (1 - d), var_chi = s2 * (1 - d * d);
  const double mean_e = std::exp(mean_chi + 0.5 * var_chi);
  std::vector<double> e(b.chi().size());
  std::transform(b.chi().begin(), b.chi().end(), e.begin(), [](double c) { return std::exp(c); });
  const double n = static_cast<double>(e.size());
  const Moments mc = moments(b.chi()), me = moments(e);
  // Independent grains: the standard error of a mean is sigma/sqrt(n) (Var e^chi = mean_e^2
  // (e^{var_chi} - 1) for a log-normal); of a Gaussian's variance, var sqrt(2/n).
  const double se_e = mean_e * std::sqrt((std::exp(var_chi) - 1.0) / n), se_var = var_chi * std::sqrt(2.0 / n);
  std::cout << "chi after " << t / b.p.t_chi << " T_chi: <e^chi> " << me.mean << " (" << mean_e << " +- " << se_e
            << "), Var chi " << mc.variance << " (" << var_chi << " +- " << se_var << "), <chi> " << mc.mean << "\n";
  EXPECT_NEAR(me.mean, mean_e, k_sigma * se_e);
  EXPECT_NEAR(mean_e, 1.0, 0.002);  // the start forgotten: the check above is of <e^chi> = 1
  EXPECT_NEAR(mc.variance, var_chi, k_sigma * se_var);
  EXPECT_NEAR(mc.mean, mean_chi, k_sigma * std::sqrt(var_chi / n));
  EXPECT_GT(s2, 0.5);  // a spread that matters (sigma_chi^2 = 1.12 at this setting)
}


// u_t: Gaussian with variance sigma_u^2 per component, reached from u = a = 0 after 6 T_L, at
// dt = t_eta / 20 (its bias on Var u, measured by DtToZeroConvergesToTheModelsStatistics, is below
// 0.5% there and is added to the tolerance).
TEST(Turbulence, VelocityIsGaussianWithTheVarianceItIsGiven) {
  Bank b(8000, at(0.03), 0.05);
  b.reset();
  b.run(6 * b.p.t_l_mean);
  const std::vector<double> u = b.all(true);
  // The three components of a grain share its eps but are uncorrelated: 3n draws for the mean
  // and variance; the errors of skewness and kurtosis from the batches' spread.
  const double n = static_cast<double>(u.size()), su2 = b.p.sigma_u * b.p.sigma_u;
  const Moments m = moments(u);
  const auto [skew, skew_se] = batched(u, 24, [](const std::vector<double>& x) { return moments(x).skewness; });
  const auto [kurt, kurt_se] = batched(u, 24, [](const std::vector<double>& x) { return moments(x).kurtosis; });
  const double dt_bias = 0.005;
  std::cout << "u: Var u / sigma_u^2 " << m.variance / su2 << " +- " << std::sqrt(2.0 / n) << ", skewness " << skew
            << " +- " << skew_se << ", kurtosis " << kurt << " +- " << kurt_se << "\n";
  EXPECT_NEAR(m.variance / su2, 1.0, k_sigma * std::sqrt(2.0 / n) + dt_bias);
  EXPECT_NEAR(m.mean / b.p.sigma_u, 0.0, k_sigma / std::sqrt(n));
  EXPECT_NEAR(skew, 0.0, k_sigma * skew_se);
  EXPECT_NEAR(kurt, 3.0, k_sigma * kurt_se);
  EXPECT_LT(kurt_se, 0.1);  // the check above can tell a Gaussian from a heavy tail
}

// The flatness of a_t (a component) at R_lambda = 10 and 100 (set directly: sigma_chi^2 = 0.31
// and 0.98), 4 T_L after a start from chi = 0, u = a = 0. With eps frozen it would be
// 3 e^{9 sigma_chi^2 / 4} (6.0 and 27); eps moving on T_chi = 11 t_eta lowers it. Heavy-tailed:
// above 3 by far more than its error; and growing with R_lambda.
TEST(Turbulence, AccelerationIsHeavyTailedTheMoreTheLargerRLambda) {
  std::vector<double> kurt, se;
  for (double r_lambda : {10.0, 100.0}) {
    TurbulenceSetup s = at(0.03);
    s.r_lambda = r_lambda;
    Bank b(8000, s, 0.05);
    b.reset();
    b.run(4 * b.p.t_l_mean);
    const auto [k, k_se] = batched(b.all(false), 24, [](const std::vector<double>& x) { return moments(x).kurtosis; });
    std::cout << "a: R_lambda " << r_lambda << ", sigma_chi^2 " << b.p.sigma_chi2 << ": kurtosis " << k << " +- " << k_se
              << " (frozen eps: " << 3 * std::exp(2.25 * b.p.sigma_chi2) << ")\n";
    kurt.push_back(k), se.push_back(k_se);
  }
  EXPECT_GT(kurt[0], 3.0 + k_sigma * se[0] + 1.0);  // "well above 3": at least 4, and by its error
  EXPECT_GT(kurt[1], kurt[0] + k_sigma * std::hypot(se[0], se[1]));
}

// The correlation time of u_t. At fixed eps (sigma_chi^2 = 0, R_lambda = 1) the Sawford model's
// velocity autocorrelation integrates to T_L + t_eta exactly; with the log-normal eps of the
// default setting it is of order T_L (within a factor 2). The integral is taken to 6 T_L
// (truncation below e^-6) from each grain's u(0) u(tau), the error from the batches' spread.
TEST(Turbulence, VelocityCorrelationTimeIsOfOrderTL) {
  for (bool frozen : {true, false}) {
    TurbulenceSetup s = at(0.03);
    if (frozen) s.r_lambda = 1.0;
    Bank b(4000, s, 0.1);
    const std::size_t n = b.g.size();
    const std::vector<double> u0 = b.u(0);
    std::vector<double> integral(n, 0.0);
    const double lag = b.p.t_eta_mean;  // the integral by the trapezoidal rule on steps of t_eta
    const auto lags = static_cast<std::size_t>(6 * b.p.t_l_mean / lag);
    const double su2 = b.p.sigma_u * b.p.sigma_u;
    for (std::size_t i = 0; i < n; ++i) integral[i] = 0.5 * lag * u0[i] * u0[i] / su2;
    for (std::size_t k = 1; k <= lags; ++k) {
      b.run(lag);
      for (std::size_t i = 0; i < n; ++i) integral[i] += lag * u0[i] * b.u(0)[i] / su2;
    }
    const Moments m = moments(integral);
    const double se = std::sqrt(m.variance / static_cast<double>(n));
    const double expected = b.p.t_l_mean + b.p.t_eta_mean;
    std::cout << "u: correlation time / T_L " << m.mean / b.p.t_l_mean << " +- " << se / b.p.t_l_mean
              << (frozen ? " (fixed eps; T_L + t_eta = " : " (log-normal eps; fixed eps: ") << expected / b.p.t_l_mean
              << " T_L)\n";
    if (frozen) {
      // The trapezoidal rule on steps of t_eta: its error is below 1% of T_L (R is smooth on t_eta).
      EXPECT_NEAR(m.mean, expected, k_sigma * se + 0.01 * b.p.t_l_mean);
    } else {
      EXPECT_GT(m.mean, 0.5 * b.p.t_l_mean + k_sigma * se);
      EXPECT_LT(m.mean, 2.0 * b.p.t_l_mean - k_sigma * se);
    }
  }
}

// dt -> 0: Var u / sigma_u^2 and <a^2> / sigma_{a|eps}^2 at fixed eps (known exactly: 1 and 1),
// and Var u with the log-normal eps, at dt = t_eta / 2, / 4, / 8, / 16. The step is first order:
// the error must fall with dt, and be within its statistical error of 0 at the finest dt.
TEST(Turbulence, DtToZeroConvergesToTheModelsStatistics) {
  for (bool frozen : {true, false}) {
    std::vector<double> err_u, err_a, se_u, se_a;
    for (double fraction : {0.5, 0.25, 0.125, 0.0625}) {
      TurbulenceSetup s = at(0.03);
      if (frozen) s.r_lambda = 1.0;
      // From the stationary law of the equations: the step's own law sets in over 5 T_L (a
      // restart from u = 0 would leave the slow tracers, those of small eps with T_L up to
      // e^{2 sigma_chi} T_L, still on their way and hide the step's error behind the start's).
      Bank b(6000, s, fraction);
      b.run(5 * b.p.t_l_mean);
      const std::vector<double> u = b.all(true), a = b.all(false);
      const double n = static_cast<double>(u.size());
      const double su2 = b.p.sigma_u * b.p.sigma_u, sa2 = b.p.sigma_a_mean * b.p.sigma_a_mean;
      err_u.push_back(moments(u).variance / su2 - 1.0), se_u.push_back(std::sqrt(2.0 / n));
      if (frozen) err_a.push_back(moments(a).variance / sa2 - 1.0), se_a.push_back(std::sqrt(2.0 / n));
      std::cout << (frozen ? "fixed eps" : "log-normal eps") << ", dt = t_eta * " << fraction << ": Var u / sigma_u^2 - 1 = "
                << err_u.back() << (frozen ? ", <a^2> / sigma_a^2 - 1 = " + std::to_string(err_a.back()) : std::string())
                << " (+- " << se_u.back() << ")\n";
    }
    // The coarsest error is well outside the noise (the test can tell a biased step), the finest
    // is within it.
    if (frozen) {
      EXPECT_GT(std::abs(err_a.front()), 4 * k_sigma * se_a.front());
      EXPECT_LT(std::abs(err_a.back()), std::abs(err_a.front()) / 4);
      EXPECT_NEAR(err_a.back(), 0.0, k_sigma * se_a.back() + std::abs(err_a.front()) / 8 / 2);
    }
    EXPECT_NEAR(err_u.back(), 0.0, k_sigma * se_u.back() + std::abs(err_u.front()) / 8 / 2);
  }
}

// Extreme <eps>, 1e-5 to 1 m^2/s^3 (t_eta from 1.3 s down to 4 ms), with tracer steps of the DEM's
// time step of the case (4.5 us, update_t_eta = 0) and of 1000 of them: every tracer stays finite
// and Var u stays sigma_u^2 (no growing mode), over 2000 tracer steps.
TEST(Turbulence, ExtremeDissipationIsStable) {
  const Material m;
  for (double eps : {1e-5, 1e-3, 1e-1, 1.0}) {
    for (double dt_s : {4.5e-6, 4.5e-3}) {
      TurbulenceSetup s = at(eps);
      s.update_t_eta = 0.0;
      const TracerParameters p = TracerParameters::from(s, m, 0.17);
      Bank b(2048, s, dt_s / m.time_scale() / p.t_eta_mean);
      ASSERT_EQ(b.field->steps_per_update(), 1u);
      b.run(2000 * b.dt);
      std::size_t bad = 0;
      for (double v : b.all(true)) bad += !std::isfinite(v);
      for (double v : b.all(false)) bad += !std::isfinite(v);
      for (double v : b.chi()) bad += !std::isfinite(v);
      const double var = moments(b.all(true)).variance / (b.p.sigma_u * b.p.sigma_u);
      std::cout << "<eps> " << eps << ", dt " << dt_s << " s = " << b.dt / b.p.t_eta_mean << " t_eta: Var u / sigma_u^2 " << var
                << "\n";
      EXPECT_EQ(bad, 0u) << "<eps> " << eps << " dt " << dt_s;
      // 6144 draws: 4.5 sigma = 8%; the step's own bias at dt = 1.1 t_eta (eps = 1, the coarse
      // step) is -20% (DtToZero... at t_eta / 2 gives the trend), so the band is wide on the low side.
      EXPECT_LT(var, 1.0 + k_sigma * std::sqrt(2.0 / 6144.0)) << "<eps> " << eps << " dt " << dt_s;
      EXPECT_GT(var, 0.6) << "<eps> " << eps << " dt " << dt_s;
    }
  }
}

// The same numbers on one thread and on two, and whatever the grains' memory order: a tracer's
// numbers are a function of (seed, step, id) only.
TEST(Turbulence, SameStreamOnAnyThreadCountAndMemoryOrder) {
  const test::SplitAmongThreads split;
  auto run = [](int threads, bool reversed) {
    omp_set_num_threads(threads);
    Bank b(1000, at(0.03), 0.1);
    if (reversed) {
      std::vector<std::uint32_t> order(b.g.size());
      std::iota(order.rbegin(), order.rend(), 0u);
      b.g.permute(order);
    }
    b.run(40 * b.dt);
    const std::vector<std::uint32_t> by_id = b.g.order_by_id();
    std::vector<double> out;
    for (std::size_t c = 0; c < b.g.columns().size(); ++c)
      for (std::uint32_t i : by_id) out.push_back(b.g.column(c)[i]);
    for (std::uint32_t i : by_id) out.push_back(b.g.fx[i]), out.push_back(b.g.fy[i]), out.push_back(b.g.fz[i]);
    return out;
  };
  const std::vector<double> one = run(1, false), two = run(2, false), reversed = run(2, true);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)), 0) << "1 and 2 threads differ";
  EXPECT_EQ(std::memcmp(one.data(), reversed.data(), one.size() * sizeof(double)), 0) << "the memory order matters";
  // ... and another seed draws other numbers (the comparison above is not of constants).
  Bank other(1000, at(0.03), 0.1, 3, 8);
  other.run(40 * other.dt);
  EXPECT_NE(other.u(0)[0], one[1000 + 0]);
}

// Tracer steps of k DEM steps (update_t_eta) are the steps of a tracer run at k dt, bit for bit,
// and the force m a_t acts at every DEM step in between.
TEST(Turbulence, TracerStepsOfSeveralDemStepsAreTracerStepsOfTheirLength) {
  const Material m;
  TurbulenceSetup s = at(0.03);
  const TracerParameters p = TracerParameters::from(s, m, 0.17);
  const double dem_dt = 1e-3 * p.t_eta_mean;  // update_t_eta = 0.01: ten DEM steps a tracer step
  TurbulenceField sub(s, p, dem_dt, 3, 7), whole(s, p, 10 * dem_dt, 3, 7);
  ASSERT_EQ(sub.steps_per_update(), 10u);
  ASSERT_EQ(whole.steps_per_update(), 1u);
  Grains a, b;
  for (int i = 0; i < 64; ++i) a.add(1.0, i, 1.0, 0.0), b.add(1.0, i, 1.0, 0.0);
  sub.add_columns(a), whole.add_columns(b);
  const Box box;
  sub.add_forces(a, box, 0.0), whole.add_forces(b, box, 0.0);
  for (int k = 1; k <= 300; ++k) {
    std::fill(a.fx.begin(), a.fx.end(), 0.0);
    sub.add_forces(a, box, k * dem_dt);
    if (k % 10 == 0) whole.add_forces(b, box, (k / 10) * 10 * dem_dt);
    // Between updates the force is that of the tracers as they stand.
    ASSERT_EQ(a.fx[5], a.mass[5] * a.column(sub.acceleration_columns()[0])[5]) << "step " << k;
  }
  EXPECT_EQ(sub.updates(), 30u);
  for (std::size_t c = 0; c < a.columns().size(); ++c)
    EXPECT_EQ(std::memcmp(a.column(c).data(), b.column(c).data(), a.size() * sizeof(double)), 0) << "column " << c;
}

// The drag coupling (eq. 2.40): the wind's drag on a grain is Cheng's law on its slip through the
// air u(y) x + u_t, with u_t read from the columns the wind was given, in x, y and z; a grain
// without fluctuation gets the mean wind's drag.
TEST(Turbulence, DragCouplingAddsTheFluctuationToTheAir) {
  const Material m;
  const Box box = test::box_2d(20.0, 60.0);
  WindSetup w = test::wind_with_shields(0.1);
  w.feedback = false;
  WindField wind(w, m, box);
  Grains g = test::lattice_bed(box.length, 4);
  const std::size_t first = g.size();
  g.add(1.0, 3.0, 10.0, 0.0), g.add(1.0, 7.0, 10.0, 0.0, 0.5, -0.2, 0.0);
  const std::array<std::size_t, 3> columns = {g.add_column("fx_air"), g.add_column("fy_air"), g.add_column("fz_air")};
  const double ut[3] = {0.7, -0.4, 0.3};
  for (int c = 0; c < 3; ++c) g.column(columns[static_cast<std::size_t>(c)])[first] = ut[c];
  wind.add_fluctuation(columns);
  ASSERT_TRUE(wind.fluctuating());
  wind.add_forces(g, box, 0.0);
  const double u = wind.profile().at(10.0);
  // Grain `first` at rest: v_r = -(u + u_t); the 2D drag has no z part.
  const double sx = -(u + ut[0]), sy = -ut[1];
  const double k = wind.drag_law().factor(1.0, sx * sx + sy * sy);
  // A few roundings of the same arithmetic in SIMD lanes.
  EXPECT_NEAR(g.fx[first], -k * sx, 1e-13 * k * std::abs(sx));
  EXPECT_NEAR(g.fy[first], -k * sy, 1e-13 * k * std::abs(sx));
  // Grain first + 1, moving, without fluctuation: the mean wind's drag.
  const double mx = 0.5 - u, my = -0.2, km = wind.drag_law().factor(1.0, mx * mx + my * my);
  EXPECT_NEAR(g.fx[first + 1], -km * mx, 1e-13 * km * std::abs(mx));
  EXPECT_NEAR(g.fy[first + 1], -km * my, 1e-13 * km * std::abs(mx));
}

// A scene with the tracer on (both couplings), stopped and resumed through a checkpoint file as
// the scene runner does it, continues bit for bit: grains, the tracers' columns, the field's state;
// so do the same scene run with fused steps (SceneSteps::run: every step but the last fused with
// the next drift, the tracer and the wind before the contacts) from the start and from the
// checkpoint. A tracer that advanced twice or not at all in a fused step would change its step
// count, its random numbers and the grains.
TEST(Turbulence, CheckpointAndResumeAreBitIdentical) {
  for (const char* coupling : {"force", "drag"}) {
    test::TempDir tmp("turbulence-resume");
    std::string text =
        "[scene]\nseed = 3\nduration_s = 1.0\n[domain]\nlength_D = 6\nheight_D = 40\nwidth_D = 6\n"
        "[bed]\nsource = \"grains\"\n[wind]\nshear_velocity_m_s = 0.3\n[turbulence]\ndissipation = 0.5\ncoupling = \"";
    text += coupling;
    text += "\"\n";
    for (int i = 0; i < 24; ++i)
      text += "[[grain]]\nx = " + std::to_string(0.5 + (i % 4) * 1.4) + "\ny = " + std::to_string(0.6 + (i / 16) * 1.2) +
              "\nz = " + std::to_string(0.5 + ((i / 4) % 4) * 1.4) + "\n";
    const Scene scene = parse_scene(text, "resume.toml");
    ASSERT_TRUE(scene.turbulence_on);
    Grains start;
    for (const ExplicitGrain& e : scene.grains) start.add(e.diameter, e.x, e.y, e.z);
    SceneSteps whole(scene, start);
    ASSERT_NE(whole.turbulence(), nullptr);
    for (int k = 0; k < 300; ++k) whole.step();
    {
      Checkpoint c;
      c.state = whole.sim().state(), c.random_state = whole.random().state();
      write_checkpoint(tmp / "checkpoint.h5", c);
    }
    const Checkpoint back = read_checkpoint(tmp / "checkpoint.h5");
    SceneSteps resumed(scene, back.state.grains, false);
    resumed.sim().restore(back.state), resumed.random().restore(back.random_state);
    SceneSteps resumed_fused(scene, back.state.grains, false);
    resumed_fused.sim().restore(back.state), resumed_fused.random().restore(back.random_state);
    SceneSteps whole_fused(scene, start);
    for (int k = 0; k < 300; ++k) whole.step(), resumed.step();
    EXPECT_FALSE(resumed_fused.run(600, {})) << coupling;
    EXPECT_FALSE(whole_fused.run(600, {})) << coupling;
    for (const SceneSteps* other : {&resumed, &resumed_fused, &whole_fused}) {
      const std::string what = std::string(coupling) + (other == &resumed ? ", resumed" : other == &resumed_fused ? ", resumed fused" : ", fused");
      EXPECT_EQ(other->sim().steps(), 600u) << what;
      EXPECT_EQ(whole.sim().grains().state_checksum(), other->sim().grains().state_checksum()) << what;
      for (std::size_t c = 0; c < whole.sim().grains().columns().size(); ++c) {
        const auto &x = whole.sim().grains().column(c), &y = other->sim().grains().column(c);
        EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << what << " column " << c;
      }
      EXPECT_EQ(whole.turbulence()->state(), other->turbulence()->state()) << what;
      EXPECT_EQ(whole.wind()->state(), other->wind()->state()) << what;
    }
    EXPECT_EQ(whole.turbulence()->steps(), 600u) << coupling;
    EXPECT_GT(whole.turbulence()->updates(), 1u) << coupling;
    // The tracer acted: the run with it is not the run without it.
    std::string off = text.substr(0, text.find("[turbulence]")) + text.substr(text.find("[[grain]]"));
    const Scene quiet = parse_scene(off, "quiet.toml");
    SceneSteps without(quiet, start);
    for (int k = 0; k < 600; ++k) without.step();
    EXPECT_NE(without.sim().grains().state_checksum(), whole.sim().grains().state_checksum()) << coupling;
  }
}

// The scene keys: the section switches the tracer on, its values reach the setup, and bad values
// are refused naming the key, the value and the range.
TEST(Turbulence, SceneKeysSwitchItOnAndRefuseBadValues) {
  const std::string base = "[bed]\nsource = \"grains\"\n[[grain]]\ny = 0.5\n[wind]\nshields = 0.01\n";
  EXPECT_FALSE(parse_scene(base, "s.toml").turbulence_on);
  const Scene s = parse_scene(base + "[turbulence]\ndissipation = 0.02\nlog = \"base10\"\nsigma_a_step = \"euler\"\n"
                                     "coupling = \"drag\"\nsigma_u_ustar = 1.5\nr_lambda = 200\n",
                              "s.toml");
  EXPECT_TRUE(s.turbulence_on);
  EXPECT_EQ(s.turbulence.dissipation, 0.02);
  EXPECT_EQ(s.turbulence.log, TurbulenceLog::base10);
  EXPECT_EQ(s.turbulence.sigma_a_step, SigmaAStep::euler);
  EXPECT_EQ(s.turbulence.coupling, TurbulenceCoupling::drag);
  EXPECT_EQ(s.turbulence.sigma_u_ustar, 1.5);
  EXPECT_EQ(s.turbulence.r_lambda, 200.0);
  EXPECT_NE(canonical_text(s).find("turbulence.dissipation = 0.02"), std::string::npos);
  const auto refused = [&](const std::string& extra, const std::string& words) {
    try {
      parse_scene(base + extra, "s.toml");
      ADD_FAILURE() << extra << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused("[turbulence]\ndissipation = 1000\n", "[turbulence] dissipation: value 1000 is out of range: 1e-8 to 100");
  refused("[turbulence]\ndissipation = 0.01\nlog = \"ln\"\n", "value \"ln\" is not one of \"natural\", \"base10\"");
  refused("[turbulence]\nlog = \"natural\"\n", "[turbulence] needs 'dissipation'");
  refused("[turbulence]\ndissipation = 0.01\nstrength = 2\n", "unknown key");
  refused("[turbulence]\ndissipation = 0.01\nsigma_u_ustar = -1\n", "sigma_u_ustar: value -1 is out of range");
  try {
    parse_scene("[bed]\nsource = \"grains\"\n[[grain]]\ny = 0.5\n[turbulence]\ndissipation = 0.01\n", "s.toml");
    ADD_FAILURE() << "no wind and no sigma_u_m_s: accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma_u_m_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace saltation
