// Conversions between 64-bit integers and doubles in plain arithmetic, giving exactly what the
// C++ casts give, so that a per-grain loop that needs one still vectorises on AVX2; and a select
// in bits, for the same reason.
//
// AVX2 has no instruction converting 64-bit integers to doubles or back (AVX-512DQ has), and
// GCC 12 then leaves the whole loop scalar: on a Zen 3 the wind's drag pass (cube root of the
// drag law, logarithm of the interpolation) and the tracer's step (random words to uniform
// numbers, 2^k of the exponential) ran grain by grain, the drag pass alone 41% of a bursts run.
// These helpers use the double 2^52 (or 1.5 2^52), whose unit in the last place is 1: adding an
// integer of fewer than 52 bits to it puts that integer in the low bits of the sum, exactly, and
// integer addition and bit casts vectorise everywhere.
//
// Each is exact on its stated domain (tests/unit/exact_conversions_test.cpp compares them with
// the casts), so a loop written with them computes the same numbers as with the casts.
#pragma once

#include <bit>
#include <cstdint>

namespace saltation {

inline constexpr std::uint64_t two52_bits = 0x4330000000000000ull;  // the bits of 2^52

// static_cast<double>(w) for w < 2^52.
inline double small_to_double(std::uint64_t w) { return std::bit_cast<double>(w | two52_bits) - 0x1p52; }

// static_cast<std::uint64_t>(d) for an integer-valued d in [0, 2^52).
inline std::uint64_t small_from_double(double d) { return std::bit_cast<std::uint64_t>(d + 0x1p52) - two52_bits; }

// static_cast<std::uint64_t>(x) (truncation) for 0 <= x < 2^52: x rounded to the nearest integer
// by the 2^52 trick, less one where that rounded up. The correction is an integer: as a double
// subtraction under a condition, GCC keeps a branch in the loop and does not vectorise it.
inline std::uint64_t small_floor(double x) {
  const double nearest = (x + 0x1p52) - 0x1p52;
  return small_from_double(nearest) - static_cast<std::uint64_t>(nearest > x);
}

// static_cast<double>(w) for w < 2^63, correctly rounded like the cast: both 32-bit halves are
// exact as doubles, the high half times 2^32 too, and their sum is rounded once.
inline double to_double(std::uint64_t w) { return small_to_double(w >> 32) * 0x1p32 + small_to_double(w & 0xffffffffull); }

// static_cast<std::uint64_t>(x) (truncation) for 0 <= x < 2^62: the high half floor(x / 2^32)
// (x / 2^32 exact), then the rest x - high 2^32, which is exact (a multiple of x's unit in the last
// place below 2^32) and whose floor is the low half.
inline std::uint64_t to_word(double x) {
  const std::uint64_t high = small_floor(x * 0x1p-32);
  return (high << 32) + small_floor(x - small_to_double(high) * 0x1p32);
}

// static_cast<double>(k) for a signed k, |k| < 2^51, given as its two's-complement bits: 1.5 2^52
// has the same unit in the last place and room for a negative k below it.
inline double signed_small_to_double(std::uint64_t k_bits) {
  constexpr std::uint64_t shifter_bits = 0x4338000000000000ull;  // 1.5 2^52
  return std::bit_cast<double>(k_bits + shifter_bits) - 0x1.8p52;
}

// c ? a : b, chosen in bits by a mask: both a and b are computed whatever c. Written as a ternary,
// GCC may move the computation of a or b under the condition (a division, a series), a branch
// that keeps the loop out of AVX2's lanes (AVX-512 predicates it instead).
inline double select_bits(bool c, double a, double b) {
  const std::uint64_t mask = 0 - static_cast<std::uint64_t>(c);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) | (std::bit_cast<std::uint64_t>(b) & ~mask));
}

}  // namespace saltation
