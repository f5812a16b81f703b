// burst_statistics: the burst detector and the tail fits of the cases on any two-column series.
//
//   build/bin/burst_statistics --level 1e-4 --min-duration 0.1 < series.tsv
//
// reads `t q` rows from standard input ('#' lines and further columns ignored; --column picks
// another column for q), finds the bursts (cases/common/bursts.hpp: q > level for at least
// min-duration, dips shorter than min-gap inside one), and prints the fraction of time with
// transport, the regime, every burst, and the exponential and power-law maximum-likelihood fits of
// the burst sizes and the waiting times with Vuong's likelihood-ratio test
// (cases/common/heavy_tail_fits.hpp; xmin by the power law's KS rule unless --xmin-size or
// --xmin-waiting are given). Exit status 2 on bad input, naming the parameter or the line.
#include <CLI/CLI.hpp>

#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "bursts.hpp"
#include "heavy_tail_fits.hpp"

using namespace saltation::cases;

namespace {

void report_fits(const std::string& what, const std::vector<double>& x, double xmin, std::size_t min_tail) {
  std::cout << "# " << what << ": " << x.size() << " samples";
  if (x.size() < min_tail) {
    std::cout << ", fewer than --min-tail " << min_tail << ": not fitted\n";
    return;
  }
  if (std::isnan(xmin)) xmin = power_law_xmin(x, min_tail);
  const TailFit pl = fit_power_law(x, xmin), ex = fit_exponential(x, xmin);
  const LikelihoodRatio lr = vuong_test(x, pl, ex);
  std::cout << ", xmin = " << xmin << " (" << pl.n << " in the tail)\n"
            << what << "\tpower_law\talpha = " << pl.parameter << " +- " << pl.error << "\tKS = " << pl.ks_distance << '\n'
            << what << "\texponential\tlambda = " << ex.parameter << " +- " << ex.error << "\tKS = " << ex.ks_distance << '\n'
            << what << "\tvuong\tR = " << lr.log_ratio << "\tz = " << lr.statistic << "\tp = " << lr.p_value
            << "\tfavoured: " << lr.favoured << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"burst_statistics: bursts of a series `t q` on standard input, their sizes and waiting times fitted"};
  BurstDefinition d;
  RegimeBounds bounds;
  double from = -1e300, xmin_size = NAN, xmin_wait = NAN;
  std::size_t column = 2, min_tail = 10;
  bool list = false;
  app.add_option("--level", d.level, "q above this is transport (the series' units)")->required();
  app.add_option("--min-duration", d.min_duration_s, "shortest burst, in the units of t (default 0)");
  app.add_option("--min-gap", d.min_gap_s, "shorter dips below the level do not end a burst (default 0)");
  app.add_option("--from", from, "drop the samples before this t (a transient)");
  app.add_option("--column", column, "the column of q (1-based; t is column 1)")->check(CLI::Range(2, 1000));
  app.add_option("--none-below", bounds.none_below, "regime none below this fraction of time in bursts (default 0.05)");
  app.add_option("--continuous-from", bounds.continuous_from, "regime continuous from this fraction on (default 0.9)");
  app.add_option("--min-tail", min_tail, "fewest samples in a fitted tail (default 10)")->check(CLI::Range(2, 1000000));
  app.add_option("--xmin-size", xmin_size, "xmin of the burst-size fits (default: the KS rule)");
  app.add_option("--xmin-waiting", xmin_wait, "xmin of the waiting-time fits (default: the KS rule)");
  app.add_flag("--list", list, "print every burst");
  CLI11_PARSE(app, argc, argv);
  try {
    std::vector<double> t, q;
    std::string line;
    for (std::size_t n = 1; std::getline(std::cin, line); ++n) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream in(line);
      std::vector<double> cells;
      for (double v; in >> v;) cells.push_back(v);
      if (!in.eof() || cells.size() < column) {
        std::cerr << "burst_statistics: error: line " << n << " of standard input is not " << column
                  << " numbers or more: '" << line << "'\n";
        return 2;
      }
      t.push_back(cells[0]), q.push_back(cells[column - 1]);
    }
    const BurstStatistics b = find_bursts(t, q, d, from, bounds);
    std::size_t used = 0;
    for (double x : t) used += x >= from;
    std::cout << "# " << used << " samples from t = " << (from > -1e300 ? from : t.front()) << " on; span " << b.observed_s << "; bursts " << b.bursts.size() << " ("
              << b.sizes.size() << " uncensored)\n"
              << "active_fraction\t" << b.active_fraction << "\nregime\t" << regime_name(b.regime) << "\nmean_q\t"
              << b.mean_flux << '\n';
    if (list) {
      std::cout << "# start\tend\tsize\tpeak\tcensored\n";
      for (const Burst& e : b.bursts)
        std::cout << e.start_s << '\t' << e.end_s << '\t' << e.size << '\t' << e.peak << '\t' << e.censored << '\n';
    }
    report_fits("size", b.sizes, xmin_size, min_tail);
    report_fits("waiting", b.waiting_times, xmin_wait, min_tail);
  } catch (const std::invalid_argument& e) {
    std::cerr << "burst_statistics: error: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
