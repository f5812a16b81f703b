// The one random-number stream of a run (GSL's MT19937), seeded from the scene's seed, with its
// state savable so a resumed run draws the same numbers as an uninterrupted one.
#pragma once

#include <gsl/gsl_rng.h>

#include <cstdint>
#include <vector>

namespace saltation {

class Random {
 public:
  explicit Random(std::uint64_t seed);
  ~Random();
  Random(const Random&) = delete;
  Random& operator=(const Random&) = delete;

  double uniform();                       // [0, 1)
  double uniform(double lo, double hi);   // [lo, hi)
  double gaussian(double sigma);          // N(0, sigma^2)
  // Diameter drawn from N(mean, (sigma_rel mean)^2), redrawn outside +-3 sigma (MODEL.md §1).
  double diameter(double mean, double sigma_rel);

  std::vector<unsigned char> state() const;
  void restore(const std::vector<unsigned char>& s);

 private:
  gsl_rng* rng_;
};

}  // namespace saltation
