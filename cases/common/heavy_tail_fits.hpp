// Maximum-likelihood fits of the two laws the thesis and the bursts paper give for burst sizes
// and waiting times (ch. 5: exponentials; Sci. Rep. 5, 11109: power laws, exponents -0.7 and
// -1.5), on the tail x >= xmin, and the likelihood-ratio test between them (Vuong 1989, as
// Clauset, Shalizi & Newman, SIAM Rev. 51, 661 (2009) use it for heavy tails).
//   exponential  p(x) = lambda exp(-lambda (x - xmin)),        lambda = 1 / (<x> - xmin)
//   power law    p(x) = ((alpha - 1) / xmin) (x / xmin)^-alpha, alpha = 1 + n / sum ln(x / xmin)
// Both maximum-likelihood estimators are closed forms; their standard errors lambda / sqrt(n) and
// (alpha - 1) / sqrt(n) are the inverse Fisher information (Clauset et al. eq. 3.2). A continuous
// power law needs alpha > 1: the paper's -0.7 (a histogram's slope over a bounded range) cannot be
// a normalisable tail, so a fit here always returns alpha > 1 (the case README says so).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace saltation::cases {

struct TailFit {
  double xmin = 0.0;
  std::size_t n = 0;          // samples with x >= xmin
  double parameter = 0.0;     // lambda (1 / the unit of x) or alpha
  double error = 0.0;         // its standard error
  double log_likelihood = 0.0;
  double ks_distance = 0.0;   // sup |F_empirical - F_fit| on the tail
};

// Throw std::invalid_argument when fewer than two samples are >= xmin, xmin is not finite (or,
// for the power law, not > 0), or every tail sample equals xmin (no scale to fit).
TailFit fit_exponential(const std::vector<double>& x, double xmin);
TailFit fit_power_law(const std::vector<double>& x, double xmin);

// The power law's xmin by Clauset et al.: of the distinct sample values leaving at least
// min_tail samples in the tail, the one whose fitted tail has the smallest KS distance.
double power_law_xmin(const std::vector<double>& x, std::size_t min_tail = 10);

struct LikelihoodRatio {
  double log_ratio = 0.0;     // R = sum of ln p_power(x_i) - ln p_exp(x_i) over the tail; > 0 favours the power law
  double statistic = 0.0;     // Vuong's z = R / (sqrt(n) sd(l_i)), standard normal when neither is closer
  double p_value = 1.0;       // two-sided: the chance of |z| this large if both laws are equally far from the data
  std::string favoured;       // "power_law", "exponential", or "neither" when p_value > significance
};

// Vuong's test of the two fits on the same tail (the same xmin; throws otherwise).
LikelihoodRatio vuong_test(const std::vector<double>& x, const TailFit& power_law, const TailFit& exponential,
                           double significance = 0.05);

// Both fits and the test on one sample of a run (`what`: "size" or "waiting"), when it holds at
// least min_samples values (xmin by power_law_xmin with a tail of at least min_samples / 2, 5 at
// least): a row of a fits table (tag, what, samples, xmin, tail_n, alpha, its error, KS, lambda,
// its error, KS, log ratio, Vuong's z, p, favoured) and the values <what>_power_alpha_<tag>,
// _power_alpha_error_, _exponential_rate_, _xmin_, _tail_n_, _vuong_z_ and _law_ (-1 exponential,
// 0 neither, +1 power law).
void fit_tails(const std::string& what, const std::string& tag, const std::vector<double>& x, std::size_t min_samples,
               AtomicTextFile& out, std::map<std::string, double>& values);

}  // namespace saltation::cases
