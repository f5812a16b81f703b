// What ch. 7's observers' tables say of one run (core/run/granular_profiles.hpp, hops.hpp): the
// granular temperature's peak, the energy flux near the bed, the hops' max-height pdf. Any case
// that asks for those measurements reads them here.
#pragma once

#include <cmath>
#include <map>
#include <vector>

#include "run/run_record.hpp"

namespace saltation::cases {

// The pooled grain count below which a slice's T, sigma_alpha^2, a or E is not used: 200 grain
// samples give T to ~10% (its relative error is ~sqrt(2/N) for a Gaussian spread).
inline constexpr double enough_grains = 200.0;

// T_max of a run above h0 (fig. 7.16) and the height y of that slice from the wall (fig. 7.15's axis).
struct TemperaturePeak { double value = NAN, y_D = NAN; };

inline TemperaturePeak temperature_peak(const RunRecord& record) {
  TemperaturePeak p;
  if (!record.has_table("granular_profiles")) return p;
  const Table& t = record.table("granular_profiles");
  const double h0 = record.scalar("bed_height_D");
  const auto &y = t["y_D"], &T = t["temperature"], &n = t["grains_per_sample"];
  const double per_sample_to_total = record.scalar("granular_profile_samples");
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (y[k] > h0 && n[k] * per_sample_to_total >= enough_grains && std::isfinite(T[k]) && !(T[k] <= p.value))
      p.value = T[k], p.y_D = y[k];
  return p;
}

// E(y) (eq. 7.5) near the bed: the grain-weighted mean over the slices within 10 D above h0
// (fig. 7.21a spans the bed's surface region).
inline double energy_flux_near_bed(const RunRecord& record) {
  if (!record.has_table("granular_profiles")) return NAN;
  const Table& t = record.table("granular_profiles");
  const double h0 = record.scalar("bed_height_D");
  double sum = 0, weight = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["y_D"][k] > h0 && t["y_D"][k] <= h0 + 10.0 && std::isfinite(t["energy_flux"][k]))
      sum += t["energy_flux"][k] * t["grains_per_sample"][k], weight += t["grains_per_sample"][k];
  return weight > 0 ? sum / weight : NAN;
}

// The max-height pdf of a run's hops (fig. 7.17) in bins of `width` D from the reference height
// up, while a bin holds at least 5 hops (Poisson errors then near Gaussian); sigma = sqrt(n)/(N w).
struct HeightPdf { std::vector<double> h, p, sigma; double hops = 0; };

inline HeightPdf height_pdf(const RunRecord& record, double width = 2.0) {
  HeightPdf pdf;
  if (!record.has_table("hops")) return pdf;
  const Table& t = record.table("hops");
  const double from = record.scalar("hop_reference_D");
  std::map<long, double> bins;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    pdf.hops += t["hops"][k];
    if (t["max_height_D"][k] >= from) bins[long((t["max_height_D"][k] - from) / width)] += t["hops"][k];
  }
  for (const auto& [b, n] : bins) {
    if (n < 5) break;
    pdf.h.push_back(from + (double(b) + 0.5) * width), pdf.p.push_back(n / (pdf.hops * width));
    pdf.sigma.push_back(std::sqrt(n) / (pdf.hops * width));
  }
  return pdf;
}

}  // namespace saltation::cases
