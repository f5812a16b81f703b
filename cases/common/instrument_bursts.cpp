#include "instrument_bursts.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "saltation_analysis.hpp"
#include "video_bursts.hpp"

namespace saltation::cases {

namespace fs = std::filesystem;

double pearson(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() != y.size())
    throw std::invalid_argument("pearson: series of " + std::to_string(x.size()) + " and " + std::to_string(y.size()) + " values");
  const std::size_t n = x.size();
  if (n < 3) return NAN;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < n; ++k) mx += x[k], my += y[k];
  mx /= double(n), my /= double(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx), syy += (y[k] - my) * (y[k] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : NAN;
}

std::vector<double> block_means(const std::vector<double>& x, std::size_t n) {
  std::vector<double> m;
  if (n == 0) throw std::invalid_argument("block_means: blocks of 0 values");
  for (std::size_t k = 0; k + n <= x.size(); k += n) {
    double sum = 0;
    for (std::size_t j = k; j < k + n; ++j) sum += x[j];
    m.push_back(sum / double(n));
  }
  return m;
}

std::vector<double> sample_at(const std::vector<double>& t, const std::vector<double>& q, const std::vector<double>& at) {
  if (t.size() != q.size() || t.size() < 2) throw std::invalid_argument("sample_at: a series needs as many q as t, at least 2");
  const double slack = 1e-6 * (t[1] - t[0]);
  std::vector<double> v;
  std::size_t k = 0;
  for (double a : at) {
    if (a < t.front() - slack) throw std::invalid_argument("sample_at: t = " + std::to_string(a) + " before the series");
    while (k + 1 < t.size() && t[k + 1] <= a + slack) ++k;
    v.push_back(q[k]);
  }
  return v;
}

std::vector<InstrumentRule> instrument_rules(const std::vector<double>& jumps, std::size_t pixels, double pixel_D) {
  std::vector<InstrumentRule> rules;
  for (double j : jumps) {
    std::ostringstream name;
    name << j << "px";
    rules.push_back({name.str(), j});
  }
  const double grain = std::numbers::pi * std::pow(0.5 / pixel_D, 2);  // a grain of D_mean in the sheet
  rules.push_back({"grain", grain});
  video::PipelineSettings tunnel;  // the tunnel's 70 of a 1920 x 1080 frame
  rules.push_back({"tunnel_scaled", tunnel.jump_pixels(pixels)});
  return rules;
}

InstrumentComparison::InstrumentComparison(const fs::path& out, std::vector<InstrumentRule> rules, double from_s,
                                           std::size_t block_samples, const std::string& how)
    : out_(out), rules_(std::move(rules)), from_s_(from_s), block_(block_samples),
      table_(out / "instrument_vs_detector.tsv"), events_(out / "instrument_bursts.tsv") {
  fs::create_directories(out / "laser_sheet");
  const std::string what =
      "# the tunnel's instrument (the laser sheet's white pixels n_k through tools/video's pipeline: a burst where |n_k - "
      "n_{k-1}| > jump, its size sum n_k dt in pixel s) against the flux detector (its size in kg/m), from t = " +
      std::to_string(from_s) + " s on; agreement: the fraction of the sheet's samples at which both say burst or both quiet; "
      "r: Pearson's r of n_k with the airborne flux at the sheet's times, sample by sample and in blocks of " +
      std::to_string(block_samples) + " samples\n";
  table_.stream() << how << what
                  << "# label\tinstrument\tjump_pixels\tobserved_s\tactive_fraction\tbursts\tmean_size\tsize_unit\tmean_duration_s\t"
                     "mean_waiting_s\tagreement\tmean_white_pixels\tr_flux\tr_flux_blocks\n";
  events_.stream() << what << "# label\tinstrument\tstart_s\tend_s\tsize_pixel_s\tpeak_pixels\tcomplete\n";
}

void InstrumentComparison::add(const std::string& label, const std::string& tag, const RunRecord& record,
                               const std::vector<double>& t_s, const std::vector<double>& q, const BurstStatistics& detector,
                               std::map<std::string, double>& values) {
  const Table& sheet = record.table("laser_sheet");
  std::vector<double> t, n;
  for (std::size_t k = 0; k < sheet.rows(); ++k)
    if (sheet["t_s"][k] >= from_s_ - 1e-9) t.push_back(sheet["t_s"][k]), n.push_back(sheet["white_pixels"][k]);
  if (n.size() < 3) throw std::invalid_argument("run " + label + ": " + std::to_string(n.size()) + " laser-sheet samples after the transient");
  const double dt = t[1] - t[0];
  const std::vector<double> flux = sample_at(t_s, q, t);
  // The detector's word at each of the sheet's times: inside one of its bursts (censored ones too).
  std::vector<int> detected(t.size(), 0);
  for (std::size_t k = 0; k < t.size(); ++k)
    for (const Burst& b : detector.bursts) detected[k] |= t[k] >= b.start_s - 1e-9 && t[k] < b.end_s - 1e-9;
  double mean_white = 0;
  for (double x : n) mean_white += x / double(n.size());
  const double r = pearson(n, flux), r_blocks = pearson(block_means(n, block_), block_means(flux, block_));
  values["instrument_flux_r_" + tag] = r, values["instrument_flux_r_blocks_" + tag] = r_blocks;
  values["instrument_mean_white_pixels_" + tag] = mean_white;

  std::ostringstream series;
  series << "# " << label << ": the laser sheet's white pixels n and the airborne flux q at its times; active: 1 in a "
         << "burst by each rule (the detector's last)\n# t_s\twhite_pixels\tchange\tq_airborne_kg_m_s";
  for (const InstrumentRule& rule : rules_) series << "\tactive_" << rule.name;
  series << "\tactive_detector\n";
  std::vector<std::vector<int>> active;
  for (const InstrumentRule& rule : rules_) {
    const std::vector<video::Burst> kept = video::tunnel_bursts(n, rule.jump_pixels, dt);
    std::vector<int> on(n.size(), 0);
    for (const video::Burst& b : kept)
      for (std::size_t k = b.start; k <= b.end; ++k) on[k] = 1;
    const video::BurstSummary s = video::summarise(kept, n.size(), dt);
    double duration = 0, agree = 0;
    for (const video::Burst& b : kept)
      if (b.complete) duration += double(b.end - b.start + 1) * dt / double(s.complete);
    for (std::size_t k = 0; k < n.size(); ++k) agree += (on[k] == detected[k]) / double(n.size());
    table_.stream() << label << '\t' << rule.name << '\t' << rule.jump_pixels << '\t' << double(n.size()) * dt << '\t'
                    << s.active_fraction
                    << '\t' << s.complete << '\t' << (s.complete ? s.mean_size : NAN) << "\tpixel_s\t"
                    << (s.complete ? duration : NAN) << '\t' << (s.waits ? s.mean_wait_s : NAN) << '\t' << agree << '\t'
                    << mean_white << '\t' << r << '\t' << r_blocks << '\n';
    for (const video::Burst& b : kept)
      events_.stream() << label << '\t' << rule.name << '\t' << t[b.start] << '\t' << t[b.end] + dt << '\t' << b.size << '\t'
                       << b.peak << '\t' << b.complete << '\n';
    const std::string k = "_" + rule.name + "_" + tag;
    values["instrument_active_fraction" + k] = s.active_fraction, values["instrument_bursts" + k] = double(s.complete);
    values["instrument_mean_size_pixel_s" + k] = s.complete ? s.mean_size : NAN;
    values["instrument_mean_waiting_s" + k] = s.waits ? s.mean_wait_s : NAN;
    values["instrument_agreement" + k] = agree;
    active.push_back(on);
  }
  table_.stream() << label << "\tdetector\tnan\t" << detector.observed_s << '\t' << detector.active_fraction << '\t'
                  << detector.sizes.size() << '\t' << mean_of(detector.sizes) << "\tkg_m\t" << mean_of(detector.durations) << '\t'
                  << mean_of(detector.waiting_times) << "\t1\t" << mean_white << '\t' << r << '\t' << r_blocks << '\n';
  for (std::size_t k = 0; k < n.size(); ++k) {
    series << t[k] << '\t' << n[k] << '\t' << n[k] - (k > 0 ? n[k - 1] : 0.0) << '\t' << flux[k];
    for (const std::vector<int>& on : active) series << '\t' << on[k];
    series << '\t' << detected[k] << '\n';
  }
  AtomicTextFile file(out_ / "laser_sheet" / (label + ".tsv"));
  file.stream() << series.str();
  file.commit();
}

void InstrumentComparison::commit() { table_.commit(), events_.commit(); }

}  // namespace saltation::cases
