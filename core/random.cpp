#include "random.hpp"

#include <gsl/gsl_randist.h>

#include <cmath>
#include <cstring>
#include <stdexcept>

namespace saltation {

Random::Random(std::uint64_t seed) : rng_(gsl_rng_alloc(gsl_rng_mt19937)) {
  gsl_rng_set(rng_, static_cast<unsigned long>(seed));
}
Random::~Random() { gsl_rng_free(rng_); }

double Random::uniform() { return gsl_rng_uniform(rng_); }
double Random::uniform(double lo, double hi) { return lo + (hi - lo) * gsl_rng_uniform(rng_); }
double Random::gaussian(double sigma) { return gsl_ran_gaussian_ziggurat(rng_, sigma); }

double Random::diameter(double mean, double sigma_rel) {
  if (sigma_rel <= 0.0) return mean;
  for (;;) {
    const double d = gsl_ran_gaussian_ziggurat(rng_, 1.0);
    if (std::abs(d) <= 3.0) return mean * (1.0 + sigma_rel * d);
  }
}

std::vector<unsigned char> Random::state() const {
  const auto* p = static_cast<const unsigned char*>(gsl_rng_state(rng_));
  return {p, p + gsl_rng_size(rng_)};
}

void Random::restore(const std::vector<unsigned char>& s) {
  if (s.size() != gsl_rng_size(rng_)) throw std::invalid_argument("random-number state has the wrong size");
  std::memcpy(gsl_rng_state(rng_), s.data(), s.size());
}

}  // namespace saltation
