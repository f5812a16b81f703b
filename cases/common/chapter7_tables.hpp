// What ch. 7's observers' tables say of one run (core/run/granular_profiles.hpp, hops.hpp,
// midair_collisions.hpp): the granular temperature's peak, the energy flux near the bed, the hops'
// max-height pdf, the mid-air collision rate, the hops launched by mid-air collisions. Any case
// that asks for those measurements reads them here.
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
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

// T_max per class and theta (class -1: mid-air collisions off) as a table: theta, class,
// T_max, the height y of its slice from the wall.
inline void write_temperature_peaks(const std::filesystem::path& file, const std::map<double, std::map<double, TemperaturePeak>>& peaks) {
  AtomicTextFile out(file);
  out.stream() << "# T_max: the largest T(y) above h0 among slices of >= 200 grain samples, and its height from the wall\n"
               << "# theta\te\ttemperature_max\ty_D\n";
  for (const auto& [e, by] : peaks)
    for (const auto& [th, p] : by) out.stream() << th << '\t' << e << '\t' << p.value << '\t' << p.y_D << '\n';
  out.commit();
}

// E(y), eq. 7.5, in two readings (the case's README: "E near the bed"). As printed,
// sum m v_y v^2 / (rho_s (g D)^{3/2} N(y)) with N(y) the slice's grains (L3720-3733) has the unit
// of a volume; the observer's `energy_flux` makes it a number with the D_mean^3 of the reduced
// mass unit: the per-grain mean of (m / rho_s D^3) v_y v^2 / (g D)^{3/2}. The thesis calls E "the
// energy that is transferred per area to the particle bed" (L4129-4130, fig. 7.21a L4199), and
// rho_s (g D)^{3/2} is the unit of an energy flux per area: per area, E(y) = sum m v_y v^2 /
// (rho_s (g D)^{3/2} V(y)) per sample, V(y) = slice_D x L_x L_z the slice's volume, which is the
// per-grain mean times the grains per sample over V(y) in D^3, and needs no D^3 of ours
// (m / rho_s is the grain's volume). A slice without grains carries no flux (0, not NaN).
inline std::vector<double> energy_flux_per_area(const RunRecord& record, double bed_area_D2) {
  std::vector<double> e;
  if (!record.has_table("granular_profiles")) return e;
  const Table& t = record.table("granular_profiles");
  const double slice_D = t.rows() > 1 ? t["y_D"][1] - t["y_D"][0] : 2.0 * t["y_D"][0];
  for (std::size_t k = 0; k < t.rows(); ++k)
    e.push_back(t["grains_per_sample"][k] > 0 ? t["energy_flux"][k] * t["grains_per_sample"][k] / (slice_D * bed_area_D2) : 0.0);
  return e;
}

// E near the bed (fig. 7.21a spans the bed's surface region), over the slices within 10 D above h0:
// per grain, the grain-weighted mean of `energy_flux` (a mean over the grains there); per area, the
// mean over the slices (a flux density: each slice weighs by its height).
inline double energy_flux_per_grain_near_bed(const RunRecord& record) {
  if (!record.has_table("granular_profiles")) return NAN;
  const Table& t = record.table("granular_profiles");
  const double h0 = record.scalar("bed_height_D");
  double sum = 0, weight = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["y_D"][k] > h0 && t["y_D"][k] <= h0 + 10.0 && std::isfinite(t["energy_flux"][k]))
      sum += t["energy_flux"][k] * t["grains_per_sample"][k], weight += t["grains_per_sample"][k];
  return weight > 0 ? sum / weight : NAN;
}

inline double energy_flux_per_area_near_bed(const RunRecord& record, double bed_area_D2) {
  if (!record.has_table("granular_profiles")) return NAN;
  const Table& t = record.table("granular_profiles");
  const std::vector<double> e = energy_flux_per_area(record, bed_area_D2);
  const double h0 = record.scalar("bed_height_D");
  double sum = 0, slices = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["y_D"][k] > h0 && t["y_D"][k] <= h0 + 10.0) sum += e[k], ++slices;
  return slices > 0 ? sum / slices : NAN;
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

// Mid-air collisions per grain and second over the layer from h0 + 1 D up (core/run/
// midair_collisions.hpp): a collision lasts t_c, so a grain is in one with probability rate t_c;
// below h0 + 1 D the bed's top grains rest on each other in lasting contacts, which are no
// collisions. NaN without the table or without grains there.
inline double midair_collision_rate(const RunRecord& record) {
  if (!record.has_table("midair_collisions")) return NAN;
  const Table& t = record.table("midair_collisions");
  const double h0 = record.scalar("bed_height_D");
  double contacts = 0, grains = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (t["y_D"][k] > h0 + 1.0) contacts += t["contacts"][k], grains += t["grains"][k];
  return grains > 0 ? contacts / grains / record.scalar("contact_time_s") : NAN;
}

// The hops launched by a mid-air collision (core/run/hops.hpp, launches: the grain's last contact
// before it rose above the reference height was a pair with both centres above h0) and of those
// with the partner in flight, summed over the max-height bins of the leapers (below the soft bed's
// top h*, D above h0) and of the saltons (at or above it). All zero when h* is not finite.
struct LaunchCounts {
  double hops = 0, midair = 0, from_flight = 0;
};
struct LaunchShares {
  LaunchCounts leapers, saltons;
};

// Whether the run's hops were told by their launch ([measure] hop_launches = true).
inline bool has_launches(const RunRecord& record) {
  return record.has_table("hops") && record.table("hops").has("launched_midair") && record.table("hops").has("launched_from_flight");
}

inline LaunchShares launch_shares(const RunRecord& record, double soft_bed_top_D) {
  LaunchShares s;
  if (!has_launches(record) || !std::isfinite(soft_bed_top_D)) return s;
  const Table& t = record.table("hops");
  for (std::size_t b = 0; b < t.rows(); ++b) {
    if (t["hops"][b] < 1) continue;
    LaunchCounts& c = t["max_height_D"][b] >= soft_bed_top_D ? s.saltons : s.leapers;
    c.hops += t["hops"][b], c.midair += t["launched_midair"][b], c.from_flight += t["launched_from_flight"][b];
  }
  return s;
}

// The shares as results: leapers_launched_midair_share<at>, leapers_launched_from_flight_share<at>,
// and the saltons' (none for a class without hops).
inline void report_launch_shares(std::map<std::string, double>& values, const std::string& at, const LaunchShares& s) {
  for (const auto& [name, n] : {std::pair{"leapers", s.leapers}, std::pair{"saltons", s.saltons}}) {
    if (!(n.hops > 0)) continue;
    values[std::string(name) + "_launched_midair_share" + at] = n.midair / n.hops;
    values[std::string(name) + "_launched_from_flight_share" + at] = n.from_flight / n.hops;
  }
}

}  // namespace saltation::cases
