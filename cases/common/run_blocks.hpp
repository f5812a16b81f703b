// A run's height-resolved tables as one block of a case's text file: the case's own leading
// columns (theta, e, ...) on every row, then the table's columns with heights above h0, and a
// blank pair of lines after the block (gnuplot's `index`). Shared by the cases that plot ch. 7's
// profiles and hop statistics run by run.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "chapter7_tables.hpp"
#include "run/run_record.hpp"

namespace saltation::cases {

// The leading columns of a block, formatted as `out` formats numbers, each followed by a tab.
inline std::string leading_columns(const std::ostream& out, std::initializer_list<double> values) {
  std::ostringstream s;
  s.copyfmt(out);
  for (double v : values) s << v << '\t';
  return s.str();
}

// The slice profiles (core/wind/flux.hpp): y above h0, concentration (kg/m^3), mean v_x (m/s),
// flux density (kg/(m^2 s)).
inline void write_slice_profiles(std::ostream& out, const std::string& lead, const RunRecord& r) {
  const Table& t = r.table("profiles");
  const double h0 = r.scalar("bed_height_D");
  for (std::size_t k = 0; k < t.rows(); ++k)
    out << lead << t["y_D"][k] - h0 << '\t' << t["concentration_kg_m3"][k] << '\t' << t["mean_vx_m_s"][k] << '\t' << t["flux_kg_m2_s"][k]
        << '\n';
  out << "\n\n";
}

// T, T_x, T_y, sigma_alpha^2, a and E per slice (core/run/granular_profiles.hpp, eqs. 7.1, 7.3-7.5):
// y from the wall (the thesis' axis) and above h0, grains per sample, then the table's columns
// (its energy_flux: E per grain), then E per area (chapter7_tables.hpp; bed_area_D2 = L_x L_z).
inline void write_granular_profiles(std::ostream& out, const std::string& lead, const RunRecord& r, double bed_area_D2) {
  const Table& t = r.table("granular_profiles");
  const double h0 = r.scalar("bed_height_D");
  const std::vector<double> per_area = energy_flux_per_area(r, bed_area_D2);
  for (std::size_t k = 0; k < t.rows(); ++k) {
    out << lead << t["y_D"][k] << '\t' << t["y_D"][k] - h0;
    for (const char* name : {"grains_per_sample", "temperature", "temperature_x", "temperature_y", "alignment_rad2", "anisotropy", "energy_flux"})
      out << '\t' << t[name][k];
    out << '\t' << per_area[k] << '\n';
  }
  out << "\n\n";
}

// The hops' max-height pdf (chapter7_tables.hpp): height above h0, pdf per D, its error.
inline void write_height_pdf(std::ostream& out, const std::string& lead, const HeightPdf& pdf) {
  for (std::size_t k = 0; k < pdf.h.size(); ++k) out << lead << pdf.h[k] << '\t' << pdf.p[k] << '\t' << pdf.sigma[k] << '\n';
  out << "\n\n";
}

// The hops' mean flight time against their max height above h0 (core/run/hops.hpp), in the bins of
// at least 5 hops: max height, hops, mean (s) and its standard error (s).
inline void write_flight_times(std::ostream& out, const std::string& lead, const RunRecord& r) {
  const Table& t = r.table("hops");
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double n = t["hops"][k];
    if (n < 5) continue;
    const double mean = t["flight_time_sum_s"][k] / n, var = t["flight_time_sq_sum_s2"][k] / n - mean * mean;
    out << lead << t["max_height_D"][k] << '\t' << n << '\t' << mean << '\t' << std::sqrt(std::max(0.0, var) / n) << '\n';
  }
  out << "\n\n";
}

// Mid-air collisions per grain and second above h0 (core/run/midair_collisions.hpp): height above
// h0, grains per sample, rate per grain and second.
inline void write_midair_collisions(std::ostream& out, const std::string& lead, const RunRecord& r) {
  const Table& t = r.table("midair_collisions");
  const double h0 = r.scalar("bed_height_D"), samples = r.scalar("granular_profile_samples");
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["y_D"][k] > h0)
      out << lead << t["y_D"][k] - h0 << '\t' << (samples > 0 ? t["grains"][k] / samples : NAN) << '\t' << t["rate_per_grain_s"][k] << '\n';
  out << "\n\n";
}

// The hops launched by a mid-air collision per max-height bin (core/run/hops.hpp): max height,
// hops, launched mid-air, their share and its binomial error sqrt(p (1 - p) / n), launched by a
// partner in flight, that share and its error.
inline void write_hop_launches(std::ostream& out, const std::string& lead, const RunRecord& r) {
  const Table& t = r.table("hops");
  for (std::size_t b = 0; b < t.rows(); ++b) {
    const double hops = t["hops"][b], up = t["launched_midair"][b], flown = t["launched_from_flight"][b];
    if (hops < 1) continue;
    const double p = up / hops, q = flown / hops;
    out << lead << t["max_height_D"][b] << '\t' << hops << '\t' << up << '\t' << p << '\t' << std::sqrt(p * (1 - p) / hops) << '\t' << flown
        << '\t' << q << '\t' << std::sqrt(q * (1 - q) / hops) << '\n';
  }
  out << "\n\n";
}

}  // namespace saltation::cases
