// Random numbers as a function of (key, counter), not of a stream's past: Philox4x32-10
// (Salmon, Moraes, Dror & Shaw, "Parallel random numbers: as easy as 1, 2, 3", SC 2011; the
// generator of Random123, cuRAND and NumPy's Philox, which passes TestU01's BigCrush). The
// turbulence tracer draws grain i's numbers of step n from counter (n, id_i, stream), so that
//   - they do not depend on the thread that computes grain i, nor on the grains' memory order
//     (the pair search re-sorts them), nor on the order in which grains are visited;
//   - a checkpoint keeps only the step count n: a resumed run draws the same numbers;
//   - the loop over the grains vectorises (no state carried from one grain to the next), which a
//     serial stream (random.hpp, MT19937) would not: four Gaussians per grain and step from it
//     would cost about as much as the rest of the step.
//
// Every 32-bit word is held in a 64-bit integer (the upper half zero), so that a product of two
// words is exact in 64 bits and the loop runs in the same eight lanes as the doubles around it.
//
// Gaussians by Box-Muller from two 32-bit words: the radius from u1 = (w + 1) 2^-32 in (0, 1]
// reaches sqrt(-2 ln 2^-32) = 6.66 at the most, so the draws miss the tails beyond 6.66 sigma
// (a probability of 2.7e-11 per draw); the angle in 2^32 steps. sin and cos in plain arithmetic
// (Taylor series on [-pi/4, pi/4] and the quadrant from the word's top two bits), so that the
// loop vectorises.
#pragma once

#include <cstdint>

#include "exact_conversions.hpp"
#include "simd_log.hpp"

namespace saltation::counter_random {

// Four 32-bit words (each in the low half of a 64-bit integer).
struct Words {
  std::uint64_t w0, w1, w2, w3;
};

// One Philox round: two 32x32 -> 64-bit multiplications (Salmon et al. 2011, table 2 constants).
inline Words philox_round(const Words& c, std::uint64_t k0, std::uint64_t k1) {
  constexpr std::uint64_t m0 = 0xD2511F53u, m1 = 0xCD9E8D57u, low = 0xFFFFFFFFu;
  const std::uint64_t p0 = m0 * c.w0, p1 = m1 * c.w2;
  return {((p1 >> 32) ^ c.w1 ^ k0) & low, p1 & low, ((p0 >> 32) ^ c.w3 ^ k1) & low, p0 & low};
}

// Philox4x32-10: ten rounds, the key bumped by Weyl constants between them. Written out, not as a
// loop: GCC 12 does not vectorise the grain loop around an inner loop (control flow).
inline Words philox(Words c, std::uint64_t k0, std::uint64_t k1) {
  constexpr std::uint64_t weyl0 = 0x9E3779B9u, weyl1 = 0xBB67AE85u, low = 0xFFFFFFFFu;
  const auto key = [&](std::uint64_t r, std::uint64_t k, std::uint64_t weyl) { return (k + r * weyl) & low; };
  c = philox_round(c, key(0, k0, weyl0), key(0, k1, weyl1));
  c = philox_round(c, key(1, k0, weyl0), key(1, k1, weyl1));
  c = philox_round(c, key(2, k0, weyl0), key(2, k1, weyl1));
  c = philox_round(c, key(3, k0, weyl0), key(3, k1, weyl1));
  c = philox_round(c, key(4, k0, weyl0), key(4, k1, weyl1));
  c = philox_round(c, key(5, k0, weyl0), key(5, k1, weyl1));
  c = philox_round(c, key(6, k0, weyl0), key(6, k1, weyl1));
  c = philox_round(c, key(7, k0, weyl0), key(7, k1, weyl1));
  c = philox_round(c, key(8, k0, weyl0), key(8, k1, weyl1));
  return philox_round(c, key(9, k0, weyl0), key(9, k1, weyl1));
}

struct Pair {
  double first, second;
};

// Two independent N(0, 1) from two words (Box-Muller).
inline Pair gaussian_pair(std::uint64_t radius_word, std::uint64_t angle_word) {
  constexpr double two_m32 = 1.0 / 4294967296.0;
  const double u1 = (small_to_double(radius_word) + 1.0) * two_m32;  // (0, 1]
  const double radius = std::sqrt(-2.0 * simd_log(u1));
  // The angle: quadrant q = top two bits, and t in [-pi/4, pi/4) from the other thirty, so that
  // q pi/2 + t covers the circle uniformly.
  const std::uint64_t q = angle_word >> 30;
  const double t = (small_to_double(angle_word & 0x3FFFFFFFu) + 0.5) * (1.0 / 1073741824.0) * 1.5707963267948966 -
                   0.78539816339744831;
  const double t2 = t * t;
  // sin t and cos t: Taylor series to t^15 and t^16; the first term left out, |t|^17/17! = 4.6e-17.
  double s = -1.0 / 1307674368000.0;  // -1/15!
  s = std::fma(s, t2, 1.0 / 6227020800.0);
  s = std::fma(s, t2, -1.0 / 39916800.0);
  s = std::fma(s, t2, 1.0 / 362880.0);
  s = std::fma(s, t2, -1.0 / 5040.0);
  s = std::fma(s, t2, 1.0 / 120.0);
  s = std::fma(s, t2, -1.0 / 6.0);
  s = std::fma(s * t2, t, t);
  double c = 1.0 / 20922789888000.0;  // 1/16!
  c = std::fma(c, t2, -1.0 / 87178291200.0);
  c = std::fma(c, t2, 1.0 / 479001600.0);
  c = std::fma(c, t2, -1.0 / 3628800.0);
  c = std::fma(c, t2, 1.0 / 40320.0);
  c = std::fma(c, t2, -1.0 / 720.0);
  c = std::fma(c, t2, 1.0 / 24.0);
  c = std::fma(c, t2, -0.5);
  c = std::fma(c, t2, 1.0);
  // cos and sin of q pi/2 + t: (c, s), (-s, c), (-c, -s), (s, -c) for q = 0 .. 3; one select and
  // one sign each, in bits, so that the loop has no branch: the select a mask (as a ternary, the
  // 2D tracer, which uses one of the two numbers, had the series of s or c computed in a branch),
  // the sign its bit flipped (what a product by -1 does; a product under a condition became a
  // branch too). Either way AVX2 lanes, which cannot take a branch, left the loop scalar.
  const bool odd = (q & 1u) != 0;
  const auto flip = [](double v, std::uint64_t sign) { return std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) ^ sign); };
  const double cq = flip(select_bits(odd, s, c), ((q ^ (q >> 1)) & 1u) << 63), sq = flip(select_bits(odd, c, s), (q & 2u) << 62);
  return {radius * cq, radius * sq};
}

}  // namespace saltation::counter_random
