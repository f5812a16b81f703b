// The natural logarithm of a positive normal double in plain arithmetic, so that a loop calling it
// vectorises (`#pragma omp simd`; with -march=native, eight lanes of AVX-512). GCC 12 vectorises
// no loop that calls std::log: the wind's drag pass with log interpolation (wind_profile.hpp)
// took the logarithm grain by grain, and the wind's share of a step rose from ~18% to ~48%.
//
// ## Method (the steps of fdlibm's e_log.c, with the Taylor series of atanh)
// 1. x = m 2^k with m in [sqrt(1/2), sqrt(2)), from the bits: subtracting the bits of sqrt(1/2)
//    leaves k in the exponent field (its 12 bits in two's complement, negative k too), and taking
//    k from the exponent field of x gives m. Integer operations only, exact; none needs AVX-512
//    (a logical shift and a sign extension by hand, k to a double by exact_conversions.hpp), so
//    the loop vectorises with AVX2 as well.
// 2. ln m = ln(1 + f), f = m - 1 (exact: m lies within a factor 2 of 1), written with
//    s = f / (2 + f), |s| <= 3 - 2 sqrt(2) = 0.1716, as
//        ln(1 + f) = 2 atanh(s) = 2s + s R(s^2),   R(z) = sum_{j>=1} 2 z^j / (2j + 1),
//    and, since 2s = f - s f = f - hf + s hf with hf = f^2/2,
//        ln(1 + f) = f - (hf - s (hf + R)),
//    so that the leading term f enters unrounded and the rounding errors of the rest are taken
//    on terms at most a quarter of the result.
// 3. ln x = k ln2_hi + (ln m + k ln2_lo): ln 2 split into a high part with 21 trailing zero bits
//    (k ln2_hi exact for |k| < 2^21, the whole double range) and the low part.
//
// R is the series itself cut after z^10: the tail is below 2 |s|^23 / (23 (1 - s^2)) = 2.3e-19,
// under 2^-60 of |ln m| (>= 2 |s|), i.e. under 0.01 ulp of the result. With the roundings of
// every step, at most 0.923 ulp of the exact logarithm over the whole range (the budget in
// tests/unit/simd_log_test.cpp, which asserts < 1 ulp; 0.74 ulp measured).
//
// ## Domain
// Positive normal finite x only (2.2e-308 <= x < inf). Zero, subnormals, negatives, infinities
// and NaN give a finite number that is not their logarithm: there is no test for them, which
// would cost the loop. The drag pass passes (max(y - h0, 0) + y0) / y0 >= 1 (up to one rounding
// below), at most (lid + y0) / y0.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

#include "exact_conversions.hpp"

namespace saltation {

inline double simd_log(double x) {
  constexpr std::uint64_t sqrt_half_bits = 0x3fe6a09e667f3bcdull;  // sqrt(1/2), rounded
  constexpr double ln2_hi = 6.93147180369123816490e-01;             // 0x3fe62e42fee00000
  constexpr double ln2_lo = 1.90821492927058770002e-10;             // ln 2 - ln2_hi, rounded
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  // k's 12 bits, two's complement, by a logical shift: AVX2 has no 64-bit arithmetic shift, and
  // k to a double by exact_conversions.hpp (no 64-bit conversion either), so the loop around
  // this still vectorises there. Subtracting k 2^52 (mod 2^64) takes k out of x's exponent.
  const std::uint64_t k_field = (bits - sqrt_half_bits) >> 52;
  const double m = std::bit_cast<double>(bits - (k_field << 52));
  const double dk = signed_small_to_double((k_field ^ 0x800u) - 0x800u);  // k sign-extended from 12 bits
  const double f = m - 1.0, hf = 0.5 * f * f, s = f / (2.0 + f), z = s * s;
  // R(z) = sum_{j=1}^{10} 2 z^j / (2j + 1), by Horner's rule in fused steps.
  double r = 2.0 / 21.0;
  r = std::fma(r, z, 2.0 / 19.0);
  r = std::fma(r, z, 2.0 / 17.0);
  r = std::fma(r, z, 2.0 / 15.0);
  r = std::fma(r, z, 2.0 / 13.0);
  r = std::fma(r, z, 2.0 / 11.0);
  r = std::fma(r, z, 2.0 / 9.0);
  r = std::fma(r, z, 2.0 / 7.0);
  r = std::fma(r, z, 2.0 / 5.0);
  r = std::fma(r, z, 2.0 / 3.0);
  r *= z;
  return dk * ln2_hi - ((hf - (s * (hf + r) + dk * ln2_lo)) - f);
}

}  // namespace saltation
