// e^x in plain arithmetic, so that a loop calling it vectorises (`#pragma omp simd`): GCC 12
// vectorises no loop that calls std::exp (simd_log.hpp says the same of std::log). The turbulence
// tracer takes two exponentials per grain and step (turbulence/tracer.hpp).
//
// ## Method
// x = k ln 2 + r with k = round(x / ln 2), |r| <= ln 2 / 2 (ln 2 in a high part with trailing zero
// bits, so that k ln2_hi is exact for |k| < 2^20, and a low part); e^r by its Taylor series to
// r^13 (the first term left out, (0.347)^14 / 14! = 4.1e-18, is under 0.05 ulp of e^r >= 0.707);
// then e^x = 2^k e^r, 2^k from the exponent bits.
//
// ## Domain
// |x| <= 700 (e^x a normal double). The tracer passes chi/2 and 3/4 of a step's change of chi,
// both within a few tens at the most (chi is Gaussian with a standard deviation of order 1).
// Outside that range the result is not e^x and nothing tests for it, which would cost the loop.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

namespace saltation {

inline double simd_exp(double x) {
  constexpr double log2e = 1.4426950408889634074;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 0x3fe62e42fee00000
  constexpr double ln2_lo = 1.90821492927058770002e-10;  // ln 2 - ln2_hi, rounded
  // round(x log2 e) by the 1.5 2^52 trick: exact for |x log2 e| < 2^51, no call to nearbyint.
  constexpr double shifter = 6755399441055744.0;  // 1.5 * 2^52
  const double kd = (x * log2e + shifter) - shifter;
  const double r = (x - kd * ln2_hi) - kd * ln2_lo;
  // sum_{j=0}^{13} r^j / j! by Horner's rule in fused steps.
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = std::fma(p, r, 1.0 / 479001600.0);
  p = std::fma(p, r, 1.0 / 39916800.0);
  p = std::fma(p, r, 1.0 / 3628800.0);
  p = std::fma(p, r, 1.0 / 362880.0);
  p = std::fma(p, r, 1.0 / 40320.0);
  p = std::fma(p, r, 1.0 / 5040.0);
  p = std::fma(p, r, 1.0 / 720.0);
  p = std::fma(p, r, 1.0 / 120.0);
  p = std::fma(p, r, 1.0 / 24.0);
  p = std::fma(p, r, 1.0 / 6.0);
  p = std::fma(p, r, 0.5);
  p = std::fma(p, r, 1.0);
  p = std::fma(p, r, 1.0);
  // 2^k: k + 1023 in the exponent field, read exactly from the bits of kd + 1.5 2^52 + 1023 (an
  // integer whose unit in the last place is 1) rather than by a cast to int64, for which AVX2 has
  // no instruction (the tracer's loop stayed scalar there; exact_conversions.hpp).
  const std::uint64_t biased = std::bit_cast<std::uint64_t>(kd + (shifter + 1023.0)) - std::bit_cast<std::uint64_t>(shifter);
  const double two_k = std::bit_cast<double>(biased << 52);
  return p * two_k;
}

}  // namespace saltation
