#include "heavy_tail_fits.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace saltation::cases {

namespace {

std::vector<double> tail(const std::vector<double>& x, double xmin, const char* law) {
  if (!std::isfinite(xmin)) throw std::invalid_argument(std::string(law) + " fit: xmin is not finite");
  std::vector<double> t;
  for (double v : x)
    if (v >= xmin) t.push_back(v);
  std::sort(t.begin(), t.end());
  if (t.size() < 2) {
    std::ostringstream s;
    s << law << " fit: " << t.size() << " sample(s) >= xmin = " << xmin << ", at least 2 needed";
    throw std::invalid_argument(s.str());
  }
  if (t.back() == xmin) {
    std::ostringstream s;
    s << law << " fit: every sample >= xmin equals xmin = " << xmin << " (no scale to fit)";
    throw std::invalid_argument(s.str());
  }
  return t;
}

// sup |F_n - F| over the sorted tail, F the fitted CDF.
template <class Cdf>
double ks(const std::vector<double>& sorted, Cdf cdf) {
  const double n = double(sorted.size());
  double d = 0.0;
  for (std::size_t i = 0; i < sorted.size(); ++i) {
    const double f = cdf(sorted[i]);
    d = std::max({d, std::abs(double(i + 1) / n - f), std::abs(double(i) / n - f)});
  }
  return d;
}

double exp_log_pdf(double x, const TailFit& f) { return std::log(f.parameter) - f.parameter * (x - f.xmin); }
double power_log_pdf(double x, const TailFit& f) {
  return std::log((f.parameter - 1.0) / f.xmin) - f.parameter * std::log(x / f.xmin);
}

}  // namespace

TailFit fit_exponential(const std::vector<double>& x, double xmin) {
  const std::vector<double> t = tail(x, xmin, "exponential");
  TailFit f;
  f.xmin = xmin, f.n = t.size();
  const double mean = gsl_stats_mean(t.data(), 1, t.size());
  f.parameter = 1.0 / (mean - xmin);
  f.error = f.parameter / std::sqrt(double(f.n));
  for (double v : t) f.log_likelihood += exp_log_pdf(v, f);
  f.ks_distance = ks(t, [&](double v) { return 1.0 - std::exp(-f.parameter * (v - xmin)); });
  return f;
}

TailFit fit_power_law(const std::vector<double>& x, double xmin) {
  if (!(xmin > 0.0)) {
    std::ostringstream s;
    s << "power-law fit: xmin = " << xmin << " is out of range (> 0)";
    throw std::invalid_argument(s.str());
  }
  const std::vector<double> t = tail(x, xmin, "power-law");
  TailFit f;
  f.xmin = xmin, f.n = t.size();
  double logs = 0.0;
  for (double v : t) logs += std::log(v / xmin);
  f.parameter = 1.0 + double(f.n) / logs;
  f.error = (f.parameter - 1.0) / std::sqrt(double(f.n));
  for (double v : t) f.log_likelihood += power_log_pdf(v, f);
  f.ks_distance = ks(t, [&](double v) { return 1.0 - std::pow(v / xmin, 1.0 - f.parameter); });
  return f;
}

double power_law_xmin(const std::vector<double>& x, std::size_t min_tail) {
  std::vector<double> s;
  for (double v : x)
    if (v > 0.0 && std::isfinite(v)) s.push_back(v);
  std::sort(s.begin(), s.end());
  if (min_tail < 2 || s.size() < min_tail)
    throw std::invalid_argument("power_law_xmin: " + std::to_string(s.size()) + " positive samples, min_tail = " +
                                std::to_string(min_tail) + " (at least 2, at most the samples)");
  double best = s.front(), best_d = INFINITY;
  for (std::size_t i = 0; i + min_tail <= s.size(); ++i) {
    if (i > 0 && s[i] == s[i - 1]) continue;
    if (s.back() == s[i]) break;
    const double d = fit_power_law(s, s[i]).ks_distance;
    if (d < best_d) best_d = d, best = s[i];
  }
  return best;
}

LikelihoodRatio vuong_test(const std::vector<double>& x, const TailFit& power_law, const TailFit& exponential,
                           double significance) {
  if (power_law.xmin != exponential.xmin) throw std::invalid_argument("vuong_test: the two fits have different xmin");
  if (!(significance > 0.0 && significance < 1.0)) throw std::invalid_argument("vuong_test: significance outside (0, 1)");
  std::vector<double> l;
  for (double v : x)
    if (v >= power_law.xmin) l.push_back(power_log_pdf(v, power_law) - exp_log_pdf(v, exponential));
  if (l.size() < 2) throw std::invalid_argument("vuong_test: fewer than two samples in the tail");
  LikelihoodRatio r;
  for (double v : l) r.log_ratio += v;
  const double sd = gsl_stats_sd(l.data(), 1, l.size());
  r.statistic = sd > 0.0 ? r.log_ratio / (std::sqrt(double(l.size())) * sd) : 0.0;
  r.p_value = 2.0 * gsl_cdf_ugaussian_Q(std::abs(r.statistic));
  r.favoured = r.p_value > significance ? "neither" : r.log_ratio > 0.0 ? "power_law" : "exponential";
  return r;
}

namespace {
double law_code(const std::string& favoured) { return favoured == "power_law" ? 1.0 : favoured == "exponential" ? -1.0 : 0.0; }
}  // namespace

void fit_tails(const std::string& what, const std::string& tag, const std::vector<double>& x, std::size_t min_samples,
               AtomicTextFile& out, std::map<std::string, double>& values) {
  if (x.size() < min_samples) return;
  const double xmin = power_law_xmin(x, std::max<std::size_t>(min_samples / 2, 5));
  const TailFit pl = fit_power_law(x, xmin), ex = fit_exponential(x, xmin);
  const LikelihoodRatio lr = vuong_test(x, pl, ex);
  out.stream() << tag << '\t' << what << '\t' << x.size() << '\t' << xmin << '\t' << pl.n << '\t' << pl.parameter << '\t'
               << pl.error << '\t' << pl.ks_distance << '\t' << ex.parameter << '\t' << ex.error << '\t' << ex.ks_distance
               << '\t' << lr.log_ratio << '\t' << lr.statistic << '\t' << lr.p_value << '\t' << lr.favoured << '\n';
  const std::string k = what + "_";
  values[k + "power_alpha_" + tag] = pl.parameter, values[k + "power_alpha_error_" + tag] = pl.error;
  values[k + "exponential_rate_" + tag] = ex.parameter, values[k + "xmin_" + tag] = xmin;
  values[k + "tail_n_" + tag] = double(pl.n), values[k + "vuong_z_" + tag] = lr.statistic;
  values[k + "law_" + tag] = law_code(lr.favoured);
}

}  // namespace saltation::cases
