// The conversions of core/exact_conversions.hpp against the C++ casts they stand in for: equal to
// the last bit on every value of their stated domains. Exactness is the whole claim (the drag law's
// cube root, the logarithm, the exponential and the random numbers keep their results), so the
// assertions are equalities: over each domain's edges (0, the powers of two and their neighbours,
// the largest value), and over 10^6 random values drawn uniformly in bits and in magnitude.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "exact_conversions.hpp"
#include "wind/drag.hpp"

namespace saltation {
namespace {

// Integers below 2^bits: the edges, then random ones of random length (so that small ones are as
// frequent as large ones).
std::vector<std::uint64_t> words_below(int bits) {
  std::vector<std::uint64_t> w{0, 1, 2, 3};
  for (int b = 1; b < bits; ++b) {
    const std::uint64_t p = std::uint64_t{1} << b;
    w.insert(w.end(), {p - 1, p, p + 1});
  }
  w.push_back((std::uint64_t{1} << bits) - 1);
  std::mt19937_64 random(20261221);
  for (int i = 0; i < 1000000; ++i) {
    const int length = 1 + static_cast<int>(random() % static_cast<std::uint64_t>(bits));
    w.push_back(random() >> (64 - length));
  }
  return w;
}

TEST(ExactConversions, SmallWordsToDoubleAndBackAreTheCasts) {
  for (const std::uint64_t w : words_below(52)) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(small_to_double(w)), std::bit_cast<std::uint64_t>(static_cast<double>(w))) << w;
    ASSERT_EQ(small_from_double(static_cast<double>(w)), w) << w;
  }
}

TEST(ExactConversions, WordsBelow2To63RoundLikeTheCast) {
  // Above 2^53 the cast rounds (to nearest, ties to even): the halves' sum must round the same way.
  for (const std::uint64_t w : words_below(63))
    ASSERT_EQ(std::bit_cast<std::uint64_t>(to_double(w)), std::bit_cast<std::uint64_t>(static_cast<double>(w))) << w;
}

TEST(ExactConversions, TruncationIsTheCast) {
  // Doubles in [0, 2^62) drawn uniformly in their bits (every binade alike, fractions included),
  // their neighbours across each integer, and the floor's own domain [0, 2^52).
  std::mt19937_64 random(7);
  const double top = std::nextafter(0x1p62, 0.0);
  std::vector<double> xs{0.0, 0.5, std::nextafter(1.0, 0.0), 1.0, 1.5, 2.5, 0x1p52 - 0.5, top};
  for (int b = 0; b < 62; ++b) {
    const double p = std::ldexp(1.0, b);
    xs.insert(xs.end(), {std::nextafter(p, 0.0), p, std::nextafter(p, 1e300), p + 0.5});
  }
  for (int i = 0; i < 1000000; ++i) xs.push_back(std::bit_cast<double>(random() % std::bit_cast<std::uint64_t>(top)));
  for (const double x : xs) {
    ASSERT_EQ(to_word(x), static_cast<std::uint64_t>(x)) << x;
    if (x < 0x1p52) {
      ASSERT_EQ(small_floor(x), static_cast<std::uint64_t>(x)) << x;
    }
  }
}

TEST(ExactConversions, SignedSmallIntegersToDouble) {
  std::mt19937_64 random(11);
  std::vector<std::int64_t> ks{0, 1, -1, 1023, -1023, 2047, -2048, (std::int64_t{1} << 51) - 1, -(std::int64_t{1} << 51) + 1};
  for (int i = 0; i < 1000000; ++i) ks.push_back(static_cast<std::int64_t>(random() >> 13) - (std::int64_t{1} << 50));
  for (const std::int64_t k : ks)
    ASSERT_EQ(signed_small_to_double(static_cast<std::uint64_t>(k)), static_cast<double>(k)) << k;
}

TEST(ExactConversions, SelectInBitsIsTheTernary) {
  // Bit for bit, signed zeros and a NaN's payload included (a select does no arithmetic).
  const double values[] = {0.0, -0.0, 1.0, -2.5, 1e-310, std::numeric_limits<double>::infinity(),
                           std::bit_cast<double>(0x7ff8dead00000001ull)};
  for (const double a : values)
    for (const double b : values)
      for (const bool c : {false, true})
        ASSERT_EQ(std::bit_cast<std::uint64_t>(select_bits(c, a, b)), std::bit_cast<std::uint64_t>(c ? a : b)) << a << " " << b;
}

// The drag law's cube root as it was written with the casts (the guess bits / 3 through a double).
double cube_root_with_casts(double q) {
  const auto bits = static_cast<std::uint64_t>(static_cast<double>(std::bit_cast<std::uint64_t>(q)) * (1.0 / 3.0));
  double y = std::bit_cast<double>(0x553ef0ff289dd796ull - bits);
  for (int k = 0; k < 4; ++k) y = (y * (1.0 / 3.0)) * std::fma(-(q * y), y * y, 4.0);
  return q * y * y;
}

TEST(ExactConversions, CubeRootOfTheDragLawIsTheOneWithCasts) {
  // wind/drag.hpp's cube_root with the conversions is the same function, bit for bit, for every q
  // the drag pass can pass (>= 0 and finite, subnormals included).
  std::mt19937_64 random(13);
  const std::uint64_t finite = std::bit_cast<std::uint64_t>(std::numeric_limits<double>::max());
  for (int i = 0; i < 1000000; ++i) {
    const double q = std::bit_cast<double>(random() % (finite + 1));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(cube_root(q)), std::bit_cast<std::uint64_t>(cube_root_with_casts(q))) << q;
  }
}

}  // namespace
}  // namespace saltation
