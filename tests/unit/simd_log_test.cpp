// simd_log (core/simd_log.hpp), the logarithm the wind's drag pass takes per grain, against the
// logarithm in extended precision over the whole double range, near 1 and near the reduction's
// ends sqrt(1/2) and sqrt(2), and over the drag pass's arguments; and against std::log.
//
// ## The bound: under 1 ulp of the exact logarithm
// Each rounding to nearest errs by at most half an ulp of the value it rounds; carried to the
// result with its weight, and summed (first order; the products of two errors are ~2^-100):
//   - the last operation, half an ulp of the result (k = 0: (hf - t) - f; k != 0: k ln2_hi - w,
//     exact when w lies in the result's binade or above, since k ln2_hi is a multiple of 2^-32);
//   - for k = 0, the rest at most 0.42 ulp, worst where m -> sqrt(2) (f = 0.414, ln m = 0.347,
//     an ulp 2^-54): hf - t 0.125, f f 0.104, 2 + f and the division 0.078, hf + R and
//     s (hf + R) 0.053, t 0.031, Horner's ten steps and the rounded coefficients 0.017, the
//     series' truncation after z^10, 2 |s|^23 / (23 (1 - s^2)) = 2.3e-19, 0.004;
//   - for k = +-1, w = ln m + k ln2_lo rounds to half an ulp of ln m, a quarter of the result's
//     ulp at most when the last operation rounds too: at most 0.42 ulp besides the last rounding
//     (worst at m = 1.284, k = -1: w 0.25, hf - t 0.06, f f 0.055, the rest 0.05);
//   - for |k| >= 2 the terms of ln m shrink against k ln 2: at most 0.23 ulp besides, and
//     k (ln 2 - ln2_hi - ln2_lo) < 1024 2^-86 is negligible.
// The budget, evaluated over m in [sqrt(1/2), sqrt(2)) on a fine grid for each k
// (simd_log_budget.py, next to this file, term by term), peaks at 0.923 ulp (k = -1,
// m = 1.284); the assertion is max error < 1 ulp. The reference, std::log in long double (64
// significant bits), is within 2^-11 of a double's ulp: it moves the measured error by no more.
// Against std::log (glibc's, < 0.52 ulp) the two then differ by less than 1.45 ulp, and, both
// being doubles, by at most one ulp of the result.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "simd_log.hpp"

namespace saltation {
namespace {

// The error bound derived above, in ulps of the exact result.
constexpr double bound_ulps = 1.0;

// An ulp of the exact logarithm `exact`: 2^(e - 52) for |exact| in [2^e, 2^(e+1)).
long double ulp_of(long double exact) { return std::ldexp(1.0L, std::ilogb(exact) - 52); }

struct Worst {
  double error = 0.0, x_error = 1.0;  // error in ulps of the exact result, and where
  double vs_std = 0.0, x_std = 1.0;  // |simd_log - std::log| in ulps, and where
  std::size_t agree = 0, count = 0;  // how often simd_log(x) == std::log(x)
  void check(double x) {
    const long double exact = std::log(static_cast<long double>(x));
    const double got = simd_log(x), library = std::log(x);
    ++count;
    if (got == library) ++agree;
    if (exact == 0.0L) {  // x = 1
      if (got != 0.0) error = INFINITY, x_error = x;
      return;
    }
    const long double ulp = ulp_of(exact);
    const double e = static_cast<double>(std::fabs((static_cast<long double>(got) - exact) / ulp));
    const double d = static_cast<double>(std::fabs(static_cast<long double>(got) - library) / ulp);
    if (e > error) error = e, x_error = x;
    if (d > vs_std) vs_std = d, x_std = x;
  }
  std::string report(const std::string& range) const {
    std::ostringstream s;
    s.precision(17);
    s << range << ": worst error " << error << " ulp at x = " << x_error << " (bound " << bound_ulps
      << "); worst |simd_log - std::log| " << vs_std << " ulp at x = " << x_std << "; equal to std::log in "
      << agree << " of " << count;
    return s.str();
  }
};

void expect_within_bound(const Worst& w, const std::string& range) {
  EXPECT_LT(w.error, bound_ulps) << w.report(range);
  EXPECT_LE(w.vs_std, 1.0) << w.report(range);
  std::cout << w.report(range) << "\n";
}

// Every decade of the normal doubles, 2.2e-308 to 1.8e308: log-uniform x.
TEST(SimdLog, WithinOneUlpOverTheWholeRange) {
  std::mt19937_64 random(20261220);
  std::uniform_real_distribution<double> exponent(std::log(std::numeric_limits<double>::min()),
                                                  std::log(std::numeric_limits<double>::max()));
  Worst w;
  for (int i = 0; i < 2'000'000; ++i) w.check(std::exp(exponent(random)));
  for (double x : {std::numeric_limits<double>::min(), std::numeric_limits<double>::max(), 0.5, 2.0, 1e-300, 1e300})
    w.check(x);
  for (int k = -1022; k <= 1023; ++k) w.check(std::ldexp(1.0, k));  // k ln 2 from the split alone
  expect_within_bound(w, "2.2e-308 to 1.8e308");
}

// Near 1, where ln x -> x - 1 and a relative error shows undiluted: x = 1 +- d for d from 1e-16
// to 0.1, and the doubles next to 1; ln 1 = 0 exactly.
TEST(SimdLog, WithinOneUlpNearOne) {
  EXPECT_EQ(simd_log(1.0), 0.0);
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> decade(-16.0, -1.0);
  Worst w;
  for (int i = 0; i < 1'000'000; ++i) {
    const double d = std::pow(10.0, decade(random));
    w.check(1.0 + d), w.check(1.0 - d);
  }
  double up = 1.0, down = 1.0;
  for (int i = 0; i < 1000; ++i) {
    up = std::nextafter(up, 2.0), down = std::nextafter(down, 0.0);
    w.check(up), w.check(down);
  }
  expect_within_bound(w, "near 1");
}

// Around the ends of the reduction, m = sqrt(1/2) and sqrt(2) (k changes there, and |s| is
// largest), in several binades.
TEST(SimdLog, WithinOneUlpAtTheReductionsEnds) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> offset(-1e-3, 1e-3);
  Worst w;
  for (int k : {-3, -1, 0, 1, 2, 10, 500}) {
    for (int i = 0; i < 100'000; ++i) {
      w.check(std::ldexp(std::sqrt(0.5) * (1.0 + offset(random)), k));
      w.check(std::ldexp(std::sqrt(2.0) * (1.0 + offset(random)), k));
    }
    double below = std::ldexp(std::sqrt(2.0), k), above = below;
    for (int i = 0; i < 100; ++i) {
      below = std::nextafter(below, 0.0), above = std::nextafter(above, INFINITY);
      w.check(below), w.check(above);
    }
  }
  expect_within_bound(w, "around sqrt(1/2) 2^k and sqrt(2) 2^k");
}

// The drag pass's arguments, (max(y - h0, 0) + y0) / y0: from a rounding below 1 (a grain at or
// under h0) to (lid + y0) / y0 for a lid of a few thousand diameters and y0 = D/30.
TEST(SimdLog, WithinOneUlpOverTheDragPasssArguments) {
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> height(0.0, 3000.0);
  const double y0 = 1.0 / 30.0, inv_y0 = 1.0 / y0;
  Worst w;
  for (int i = 0; i < 1'000'000; ++i) w.check((height(random) + y0) * inv_y0);
  w.check(y0 * inv_y0);
  w.check(std::nextafter(1.0, 0.0));
  expect_within_bound(w, "(y - h0 + y0) / y0");
}

}  // namespace
}  // namespace saltation
