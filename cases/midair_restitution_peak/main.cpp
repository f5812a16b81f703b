// midair_restitution_peak: mid-air collisions enhance saltation, and the saturated flux peaks at a
// mid-air restitution near 0.7 (thesis ch. 7, figs. 7.5-7.8, 7.11-7.19; PRL 111 058001).
//
// owen_fit_3d's 3D setting (Case::scene_from: its scene.toml and preset settings; every run adds
// ch. 7's measurements, so that its runs are its own, owen_fit_3d's keeping their keys): spheres on a
// periodic (50 x 7.5) D^2 bed of 12 layers, 700 D tall, e_bed = 0.7, e_w = 0.5, ten trigger grains.
// Mid-air pairs (both centres above h0, L3673-3702) collide with restitution e, or pass through
// each other ("off": contact.midair_collisions = false; a pair with a centre at or below h0 still
// collides with e_bed). The plan: a saturated-flux run per (theta, e) and per theta with mid-air
// collisions off. The analysis: the flux against e at each theta with the "off" flux (figs. 7.7,
// 7.8), the ratio q(e = 0.7) / q(off), and the e of the maximum by a fit around it.
// `--help` lists the options (cases/common/case_runner.hpp).
#include <iostream>
#include <map>

#include "common/case_runner.hpp"
#include "common/chapter7_tables.hpp"
#include "common/fit.hpp"
#include "common/saltation_analysis.hpp"

using namespace saltation;
using namespace saltation::cases;

namespace {

const std::string owen = "owen_fit_3d";

// The transient: owen_fit_3d's, so that the e = e_bed runs compare with its runs, unless --param
// transient_s sets one (the trade table's runs).
double transient_s(const CaseContext& c) {
  return c.parameters.contains("transient_s") ? c.number("transient_s") : c.of(owen).number("transient_s");
}

// The mid-air class of a run: its e, or NaN when mid-air collisions are off.
bool midair_off(const PlannedRun& r) { return std::isnan(r.tag("e")); }

std::string e_tag(double e) { return std::isnan(e) ? "off" : theta_tag(e); }
// e in the tables: -1 for "off" (gnuplot reads no NaN as a value to select on).
double e_column(double e) { return std::isnan(e) ? -1.0 : e; }

std::vector<PlannedRun> plan(const CaseContext& c, const std::vector<PlannedRun>&, int stage) {
  std::vector<PlannedRun> runs;
  if (stage > 0) return runs;
  const double e_bed = c.scene.setup.contact.restitution_bed, transient = transient_s(c);
  std::vector<double> classes = c.numbers("midair_e");
  classes.push_back(NAN);  // off
  for (double th : c.numbers("sweep"))
    for (double e : classes) {
      // e = e_bed: the uniform law, owen_fit_3d's sweep run with ch. 7's measurements.
      PlannedRun r = sweep_run(th, c.scene.seed, transient, false);
      // T(y) and the other velocity statistics and the mid-air contact counts at the profile
      // samples, hops checked every 0.2 ms (about every 20-45 steps). They only read the grains
      // (the same trajectory bit for bit, README), but they are part of what a kept run holds, so
      // part of its key: owen_fit_3d's runs, without them, are not these.
      // Each hop is also told by its grain's last contact (bed or mid-air): how many grains leave
      // the bed through a mid-air collision.
      for (const char* m : {"measure.granular_profiles = true", "measure.hops_interval_s = 0.0002", "measure.hop_launches = true",
                            "measure.midair_collision_counts = true"})
        r.settings.push_back(m);
      if (std::isnan(e)) r.settings.push_back("contact.midair_collisions = false");
      else if (e != e_bed) r.settings.push_back("contact.restitution_midair = " + exact(e));
      if (!(e == e_bed)) r.kind = "midair", r.label = "midair_e" + e_tag(e) + "_" + r.label.substr(6);
      r.tags["e"] = e;
      runs.push_back(std::move(r));
    }
  return runs;
}

// The e of the flux maximum at one theta: q = q_max - k (e - e_max)^2 fitted (weighted by the flux
// errors) to the largest flux and its two neighbours on each side, so that the curvature is
// measured where it acts and the tails (e = 0.5, 1.0), which need not be parabolic, do not pull
// the peak. Needs an interior maximum and at least four points (one degree of freedom).
struct Peak {
  double e = NAN, error = NAN, q = NAN;
  bool found = false;
};

Peak flux_peak(const std::vector<double>& e, const std::vector<double>& q, const std::vector<double>& sigma) {
  Peak p;
  if (e.size() < 4) return p;
  const std::size_t top = std::size_t(std::max_element(q.begin(), q.end()) - q.begin());
  if (top == 0 || top + 1 == e.size()) return p;  // at the edge of the grid: no interior maximum
  const std::size_t from = top >= 2 ? top - 2 : 0, to = std::min(e.size(), top + 3);
  const std::vector<double> x(e.begin() + long(from), e.begin() + long(to)), y(q.begin() + long(from), q.begin() + long(to)),
      s(sigma.begin() + long(from), sigma.begin() + long(to));
  if (x.size() < 4) return p;
  const FitResult f = fit(x, y, s, [](double ei, const std::vector<double>& a) { return a[0] - a[1] * (ei - a[2]) * (ei - a[2]); },
                          {q[top], q[top], e[top]});
  if (!f.converged || !(f.parameters[1] > 0.0)) return p;  // no maximum (a minimum or a line)
  p.e = f.parameters[2], p.error = f.errors[2], p.q = f.parameters[0], p.found = true;
  return p;
}


using Values = std::map<std::string, double>;

// 1. Saturated flux per (theta, e) and off (figs. 7.7, 7.8); errors: block standard errors, at
// least 2% of q (the spread of seeds at one setting is larger than one run's block error: the
// owen_fit_3d ci seeds differ by ~2-3% at theta = 0.1-0.2).
void flux_against_e(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  const double transient = transient_s(c);
  const double e_bed = c.scene.setup.contact.restitution_bed;
  struct Flux { double q = NAN, error = NAN; };
  std::map<double, std::map<double, Flux>> by_theta;  // theta -> e -> flux (with e)
  std::map<double, Flux> off;
  AtomicTextFile table(c.out / "flux_vs_e.tsv");
  table.stream() << "# saturated flux q~ against the mid-air restitution e (e = -1: mid-air collisions off); mean of 10\n"
                 << "# block means after the transient, error = their standard error (owen_fit_3d's rule)\n"
                 << "# theta\te\tq_dimensionless\terror\tcorrelation_time_s\treliable\n";
  for (const PlannedRun& r : runs) {
    const double th = r.tag("theta"), e = r.tag("e");
    const SaturatedFlux s = run_saturated_flux(r, transient);
    table.stream() << th << '\t' << e_column(e) << '\t' << s.mean << '\t' << s.error << '\t' << s.correlation_time << '\t' << s.reliable << '\n';
    const Flux f{s.mean, std::max(s.error, 0.02 * s.mean)};
    (midair_off(r) ? off[th] : by_theta[th][e]) = f;
    values["q_dimensionless_e" + e_tag(e) + "_theta_" + theta_tag(th)] = s.mean;
    values["q_error_dimensionless_e" + e_tag(e) + "_theta_" + theta_tag(th)] = s.error;
  }
  table.commit();

  // 2. With collisions (e = e_bed) against without, at every theta (fig. 7.7): the ratio and its
  // error from both relative errors.
  int compared = 0, above = 0;
  for (const auto& [th, q_off] : off) {
    if (!by_theta[th].count(e_bed)) continue;
    const Flux& q = by_theta[th][e_bed];
    const double ratio = q.q / q_off.q;
    values["q_ratio_e" + e_tag(e_bed) + "_over_off_theta_" + theta_tag(th)] = ratio;
    values["q_ratio_e" + e_tag(e_bed) + "_over_off_theta_" + theta_tag(th) + "_error"] =
        ratio * std::hypot(q.error / q.q, q_off.error / q_off.q);
    ++compared, above += q.q > q_off.q;
  }
  if (compared) values["midair_above_off_all_theta"] = above == compared;

  // 3. The maximum of q(e) at each theta (fig. 7.8) and how it grows with theta: its height over
  // the "off" flux.
  AtomicTextFile peaks(c.out / "flux_peak.tsv");
  peaks.stream() << "# the e of the flux maximum at each theta: q = q_max - k (e - e_max)^2 fitted to the largest q and its\n"
                 << "# two neighbours on each side (weights 1/error^2); q_over_off = q_max / q(off)\n"
                 << "# theta\te_max\te_max_error\tq_max\tq_over_off\n";
  std::vector<double> peak_theta, peak_height;
  for (auto& [th, curve] : by_theta) {
    std::vector<double> e, q, s;
    for (const auto& [ei, f] : curve) e.push_back(ei), q.push_back(f.q), s.push_back(f.error);
    const Peak p = flux_peak(e, q, s);
    const double over_off = off.count(th) ? p.q / off[th].q : NAN;
    peaks.stream() << th << '\t' << p.e << '\t' << p.error << '\t' << p.q << '\t' << over_off << '\n';
    values["e_peak_found_theta_" + theta_tag(th)] = p.found;
    if (!p.found) continue;
    values["e_peak_theta_" + theta_tag(th)] = p.e, values["e_peak_theta_" + theta_tag(th) + "_error"] = p.error;
    values["q_peak_over_off_theta_" + theta_tag(th)] = over_off;
    if (std::isfinite(over_off)) peak_theta.push_back(th), peak_height.push_back(over_off);
  }
  peaks.commit();
  report_growth(values, "q_peak_over_off", peak_theta, peak_height);
  for (auto& [th, curve] : by_theta)
    if (curve.count(0.7) && curve.count(1.0)) values["q_e0.700_above_e1.000_theta_" + theta_tag(th)] = curve[0.7].q > curve[1.0].q;
}

// 4. The layer against e (figs. 7.5, 7.6, 7.11, 7.12): the profiles, the airborne mean v_x and
// the top height (saltation_analysis.hpp) per run.
void layer_against_e(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  const Material& m = c.material();
  AtomicTextFile prof(c.out / "profiles.tsv");
  prof.stream() << "# time-averaged slice profiles per run (e = -1: mid-air collisions off), blocks separated by blank lines\n"
                << "# theta\te\ty_above_bed_D\tconcentration_kg_m3\tmean_vx_m_s\tflux_kg_m2_s\n";
  AtomicTextFile layers(c.out / "layers.tsv");
  layers.stream() << "# the saltation layer, more than 1 D above h0 (saltation_analysis.hpp): airborne load, its mean v_x, heights\n"
                  << "# theta\te\tload_kg_m2\tmean_vx_m_s\tflux_height_D\ttop_height_D\n";
  std::map<double, std::map<double, SaltationLayer>> layer;  // theta -> e (with collisions) -> layer
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("profiles")) continue;
    const double th = r.tag("theta"), e = r.tag("e");
    const SaltationLayer l = saltation_layer(r, m.diameter_mean_m);
    if (!midair_off(r)) layer[th][e] = l;
    layers.stream() << th << '\t' << e_column(e) << '\t' << l.load << '\t' << l.mean_vx << '\t' << l.flux_height << '\t' << l.top_height << '\n';
    const Table& t = r.record.table("profiles");
    for (std::size_t k = 0; k < t.rows(); ++k)
      prof.stream() << th << '\t' << e_column(e) << '\t' << t["y_D"][k] - r.record.scalar("bed_height_D") << '\t' << t["concentration_kg_m3"][k]
                    << '\t' << t["mean_vx_m_s"][k] << '\t' << t["flux_kg_m2_s"][k] << '\n';
    prof.stream() << "\n\n";
  }
  prof.commit(), layers.commit();
  for (const auto& [th, by_e] : layer) {
    std::vector<double> e, vx;
    for (const auto& [ei, l] : by_e)
      if (std::isfinite(l.mean_vx)) e.push_back(ei), vx.push_back(l.mean_vx);
    if (e.size() >= 3) {  // "falls with e": the slope against e is negative by more than twice its error
      const LineFit line = fit_line(e, vx);
      values["airborne_mean_vx_slope_e_theta_" + theta_tag(th)] = line.slope;
      values["airborne_mean_vx_falls_with_e_theta_" + theta_tag(th)] = line.slope < -2.0 * line.slope_error;
    }
    if (by_e.count(0.5) && by_e.count(0.7) && by_e.count(1.0))
      values["top_height_rises_with_e_theta_" + theta_tag(th)] =
          by_e.at(0.5).top_height < by_e.at(0.7).top_height && by_e.at(0.7).top_height < by_e.at(1.0).top_height;
  }
}

// 5. T(y), sigma_alpha^2, a(y), E(y) per run (figs. 7.13-7.15, 7.21a); T_max against theta with
// power laws (fig. 7.16): T_max = c theta^n, n the slope of ln T_max against ln theta (error
// from the scatter of the points about the line).
void granular_statistics(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  AtomicTextFile gran(c.out / "granular_profiles.tsv");
  gran.stream() << "# granular_profiles per run (core/run/granular_profiles.hpp; T and E in rho_s D^3 g D, (g D)^(3/2) units);\n"
                << "# blocks separated by blank lines; e = -1: mid-air collisions off; y from the wall and above h0\n"
                << "# theta\te\ty_D\ty_above_bed_D\tgrains_per_sample\ttemperature\ttemperature_x\ttemperature_y\talignment_rad2\tanisotropy\tenergy_flux\n";
  std::map<double, std::map<double, TemperaturePeak>> peak_T;  // e (nan: off) -> theta -> T_max
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("granular_profiles")) continue;
    const double th = r.tag("theta"), e = r.tag("e"), h0 = r.record.scalar("bed_height_D");
    const Table& t = r.record.table("granular_profiles");
    for (std::size_t k = 0; k < t.rows(); ++k) {
      gran.stream() << th << '\t' << e_column(e) << '\t' << t["y_D"][k] << '\t' << t["y_D"][k] - h0;
      for (const char* name : {"grains_per_sample", "temperature", "temperature_x", "temperature_y", "alignment_rad2", "anisotropy", "energy_flux"})
        gran.stream() << '\t' << t[name][k];
      gran.stream() << '\n';
    }
    gran.stream() << "\n\n";
    const TemperaturePeak p = temperature_peak(r.record);
    const std::string at = "_e" + e_tag(e) + "_theta_" + theta_tag(th);
    values["temperature_max" + at] = p.value, values["temperature_peak_y_D" + at] = p.y_D;
    values["energy_flux_near_bed" + at] = energy_flux_near_bed(r.record);
    peak_T[std::isnan(e) ? -1.0 : e][th] = p;
  }
  gran.commit();
  AtomicTextFile tmax(c.out / "temperature_max.tsv");
  tmax.stream() << "# T_max: the largest T(y) above h0 among slices of >= 200 grain samples, and its height from the wall\n"
                << "# theta\te\ttemperature_max\ty_D\n";
  for (const auto& [e, by] : peak_T)
    for (const auto& [th, p] : by) tmax.stream() << th << '\t' << e << '\t' << p.value << '\t' << p.y_D << '\n';
  tmax.commit();
  for (const auto& [th, p1] : peak_T[1.0])
    if (peak_T[0.7].count(th)) values["temperature_e1.000_above_e0.700_theta_" + theta_tag(th)] = p1.value > peak_T[0.7][th].value;
  for (double e : {0.7, 1.0}) {
    std::vector<double> lt, lT;
    for (const auto& [th, p] : peak_T[e])
      if (p.value > 0) lt.push_back(std::log(th)), lT.push_back(std::log(p.value));
    if (lt.size() < 3) continue;
    const LineFit line = fit_line(lt, lT);
    values["temperature_max_exponent_e" + e_tag(e)] = line.slope;
    values["temperature_max_exponent_e" + e_tag(e) + "_error"] = line.slope_error;
    values["temperature_max_prefactor_e" + e_tag(e)] = std::exp(line.intercept);
  }
}

// 6. Hops (figs. 7.17, 7.18): the max-height pdf with one and two exponentials (weighted least
// squares, cases/common/fit.hpp, errors from the fit's covariance); the soft bed's top where the
// salton term overtakes the leaper term, h* = ln(a1/a2)/(l1 - l2); flight time against height.
std::map<double, double> hop_statistics(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  const double e_bed = c.scene.setup.contact.restitution_bed;
  AtomicTextFile pdfs(c.out / "hop_pdf.tsv");
  pdfs.stream() << "# max-height pdf of the hops per run (2 D bins from the reference height, bins of >= 5 hops), blocks by run\n"
                << "# theta\te\tmax_height_above_bed_D\tpdf_per_D\terror\n";
  AtomicTextFile fits(c.out / "hop_fits.tsv");
  fits.stream() << "# fits to the max-height pdf: one a e^(-l h); two a1 e^(-l1 h) + a2 e^(-l2 h), l1 > l2; h* = ln(a1/a2)/(l1 - l2)\n"
                << "# theta\te\thops\ta\tl\tl_error\tchi2_dof_1\ta1\tl1\tl1_error\ta2\tl2\tl2_error\tchi2_dof_2\tsoft_bed_top_D\n";
  AtomicTextFile flight(c.out / "flight_time.tsv");
  flight.stream() << "# mean flight time of the hops against their max height above h0 (0.5 D bins, >= 5 hops), blocks by run\n"
                  << "# theta\te\tmax_height_above_bed_D\thops\tflight_time_s\tflight_time_error_s\n";
  std::map<double, double> soft_bed_top;  // theta -> h* of the e = e_bed run
  for (const PlannedRun& r : runs) {
    const HeightPdf pdf = height_pdf(r.record);
    if (pdf.h.size() < 6) continue;
    const double th = r.tag("theta"), e = r.tag("e");
    const std::string at = "_theta_" + theta_tag(th);
    for (std::size_t k = 0; k < pdf.h.size(); ++k)
      pdfs.stream() << th << '\t' << e_column(e) << '\t' << pdf.h[k] << '\t' << pdf.p[k] << '\t' << pdf.sigma[k] << '\n';
    pdfs.stream() << "\n\n";
    const FitResult one = fit(pdf.h, pdf.p, pdf.sigma, [](double h, const std::vector<double>& a) { return a[0] * std::exp(-a[1] * h); },
                              {pdf.p.front() * std::exp(0.05 * pdf.h.front()), 0.05});
    const FitResult two = fit(pdf.h, pdf.p, pdf.sigma,
                              [](double h, const std::vector<double>& a) { return a[0] * std::exp(-a[1] * h) + a[2] * std::exp(-a[3] * h); },
                              {pdf.p.front(), 0.15, 0.05 * pdf.p.front(), 0.026});
    const auto get = [](const FitResult& f, std::size_t k, bool error = false) {
      return f.converged ? (error ? f.errors[k] : f.parameters[k]) : NAN;
    };
    // l1 the faster decay (leapers), whichever order the fit ended in
    const bool swap = two.converged && two.parameters[3] > two.parameters[1];
    const std::size_t i1 = swap ? 2 : 0, i2 = swap ? 0 : 2;
    const double l1 = get(two, i1 + 1), l2 = get(two, i2 + 1), a1 = get(two, i1), a2 = get(two, i2);
    const double top = (a1 > 0 && a2 > 0 && l1 > l2) ? std::log(a1 / a2) / (l1 - l2) : NAN;
    fits.stream() << th << '\t' << e_column(e) << '\t' << pdf.hops << '\t' << get(one, 0) << '\t' << get(one, 1) << '\t' << get(one, 1, true) << '\t'
                  << (one.dof ? one.chi2 / double(one.dof) : NAN) << '\t' << a1 << '\t' << l1 << '\t' << get(two, i1 + 1, true) << '\t'
                  << a2 << '\t' << l2 << '\t' << get(two, i2 + 1, true) << '\t' << (two.dof ? two.chi2 / double(two.dof) : NAN) << '\t'
                  << top << '\n';
    if (midair_off(r)) {
      values["hop_decay_off_per_D" + at] = get(one, 1), values["hop_decay_off_per_D" + at + "_error"] = get(one, 1, true);
    } else if (e == e_bed) {
      values["hop_decay_leapers_per_D" + at] = l1, values["hop_decay_leapers_per_D" + at + "_error"] = get(two, i1 + 1, true);
      values["hop_decay_saltons_per_D" + at] = l2, values["hop_decay_saltons_per_D" + at + "_error"] = get(two, i2 + 1, true);
      values["soft_bed_top_D" + at] = top;
      soft_bed_top[th] = top;
    }
    const Table& t = r.record.table("hops");
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const double n = t["hops"][k];
      if (n < 5) continue;
      const double mean = t["flight_time_sum_s"][k] / n, var = t["flight_time_sq_sum_s2"][k] / n - mean * mean;
      flight.stream() << th << '\t' << e_column(e) << '\t' << t["max_height_D"][k] << '\t' << n << '\t' << mean << '\t'
                      << std::sqrt(std::max(0.0, var) / n) << '\n';
    }
    flight.stream() << "\n\n";
  }
  pdfs.commit(), fits.commit(), flight.commit();
  return soft_bed_top;
}

// 7. Sheet flow, leapers and saltons (fig. 7.19): the flux profile of the e = e_bed run below h0,
// from h0 to the soft bed's top h*, and above it (the thesis' split by height, L4068-4093).
void flux_shares(const CaseContext& c, const std::vector<PlannedRun>& runs, const std::map<double, double>& soft_bed_top, Values& values) {
  const double e_bed = c.scene.setup.contact.restitution_bed;
  const Material& m = c.material();
  AtomicTextFile shares(c.out / "flux_shares.tsv");
  shares.stream() << "# flux of the e = e_bed runs by layer: sheet flow (y < h0), leapers (h0 <= y < h0 + h*), saltons (above); kg/(m s)\n"
                  << "# theta\tsoft_bed_top_D\tsheet\tleapers\tsaltons\n";
  for (const PlannedRun& r : runs) {
    const double th = r.tag("theta");
    if (midair_off(r) || r.tag("e") != e_bed || !soft_bed_top.count(th) || !std::isfinite(soft_bed_top.at(th)) ||
        !r.record.has_table("profiles"))
      continue;
    const Table& t = r.record.table("profiles");
    const double h0 = r.record.scalar("bed_height_D"), dy_m = (t["y_D"][1] - t["y_D"][0]) * m.diameter_mean_m;
    double sheet = 0, leapers = 0, saltons = 0;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const double height = t["y_D"][k] - h0, f = t["flux_kg_m2_s"][k] * dy_m;
      (height < 0 ? sheet : height < soft_bed_top.at(th) ? leapers : saltons) += f;
    }
    shares.stream() << th << '\t' << soft_bed_top.at(th) << '\t' << sheet << '\t' << leapers << '\t' << saltons << '\n';
    const double total = sheet + leapers + saltons;
    const std::string at = "_theta_" + theta_tag(th);
    values["sheet_flux_share" + at] = sheet / total, values["leaper_flux_share" + at] = leapers / total;
    values["salton_flux_share" + at] = saltons / total;
    values["salton_flux_share_largest" + at] = saltons > leapers && saltons > sheet;
  }
  shares.commit();
}

// 8. Mid-air collisions per grain and second against height (core/run/midair_collisions.hpp),
// and over the layer from h0 + 1 D up (below, the bed's top grains rest on each other in lasting
// contacts, which are no collisions); none for the "off" runs, whose pairs pass through.
void collision_rates(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  AtomicTextFile coll(c.out / "midair_collisions.tsv");
  coll.stream() << "# mid-air collisions per grain and second (contacts with both centres above h0 at the samples / grains / t_c);\n"
                << "# runs with mid-air collisions, blocks by run; near h0 lasting contacts of the bed's top grains count too\n"
                << "# theta\te\ty_above_bed_D\tgrains_per_sample\trate_per_grain_s\n";
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("midair_collisions") || midair_off(r)) continue;
    const Table& t = r.record.table("midair_collisions");
    const double th = r.tag("theta"), e = r.tag("e"), h0 = r.record.scalar("bed_height_D");
    const double samples = r.record.scalar("granular_profile_samples");
    double contacts = 0, grains = 0;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      if (t["y_D"][k] <= h0) continue;
      if (t["y_D"][k] > h0 + 1.0) contacts += t["contacts"][k], grains += t["grains"][k];
      coll.stream() << th << '\t' << e_column(e) << '\t' << t["y_D"][k] - h0 << '\t' << (samples > 0 ? t["grains"][k] / samples : NAN) << '\t'
                    << t["rate_per_grain_s"][k] << '\n';
    }
    coll.stream() << "\n\n";
    values["midair_collision_rate_per_grain_s_e" + e_tag(e) + "_theta_" + theta_tag(th)] =
        grains > 0 ? contacts / grains / r.record.scalar("contact_time_s") : NAN;
    // The stiffest contacts of the thesis (pairs meeting at several m/s): their overlaps, sampled.
    values["midair_overlap_max_D"] = std::max(values["midair_overlap_max_D"], r.record.scalar("midair_overlap_max_D"));
    values["midair_overlap_mean_D_e" + e_tag(e) + "_theta_" + theta_tag(th)] = r.record.scalar("midair_overlap_mean_D");
  }
  coll.commit();
}

// 9. How many grains leave the bed through a mid-air collision (core/run/hops.hpp, launches):
// the share of the hops whose grain's last contact before it rose above the reference height
// was a mid-air pair, and of those with a partner in flight (above the reference height), by
// maximum height, and for the leapers (below the soft bed's top h* of the e = e_bed run at that
// theta) and the saltons (above it). Binomial errors, sqrt(p (1 - p) / n).
void hop_launches(const CaseContext& c, const std::vector<PlannedRun>& runs, const std::map<double, double>& soft_bed_top, Values& values) {
  AtomicTextFile launch(c.out / "hop_launches.tsv");
  launch.stream() << "# hops launched by a mid-air collision (the grain's last contact before it rose: both centres above h0), blocks by run\n"
                  << "# the share from flight: the partner in flight (above the reference height), not a grain of the bed's top\n"
                  << "# theta\te\tmax_height_above_bed_D\thops\tlaunched_midair\tshare\tshare_error\tlaunched_from_flight\tshare_from_flight\tshare_from_flight_error\n";
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("hops") || midair_off(r)) continue;
    const Table& t = r.record.table("hops");
    if (!t.has("launched_midair") || !t.has("launched_from_flight")) continue;
    const double th = r.tag("theta"), e = r.tag("e");
    const double top = soft_bed_top.count(th) ? soft_bed_top.at(th) : NAN;
    double n[2] = {0, 0}, k[2] = {0, 0}, f[2] = {0, 0};  // leapers, saltons
    for (std::size_t b = 0; b < t.rows(); ++b) {
      const double hops = t["hops"][b], up = t["launched_midair"][b], flown = t["launched_from_flight"][b];
      if (hops < 1) continue;
      const double p = up / hops, q = flown / hops;
      launch.stream() << th << '\t' << e_column(e) << '\t' << t["max_height_D"][b] << '\t' << hops << '\t' << up << '\t' << p << '\t'
                      << std::sqrt(p * (1 - p) / hops) << '\t' << flown << '\t' << q << '\t' << std::sqrt(q * (1 - q) / hops) << '\n';
      const bool salton = t["max_height_D"][b] >= top;
      if (std::isfinite(top)) n[salton] += hops, k[salton] += up, f[salton] += flown;
    }
    launch.stream() << "\n\n";
    const std::string at = "_e" + e_tag(e) + "_theta_" + theta_tag(th);
    values["hops_launched_midair_share" + at] = r.record.scalar("hops_launched_midair") / r.record.scalar("hops_counted");
    values["hops_launched_from_flight_share" + at] = r.record.scalar("hops_launched_from_flight") / r.record.scalar("hops_counted");
    if (n[0] > 0) values["leapers_launched_midair_share" + at] = k[0] / n[0], values["leapers_launched_from_flight_share" + at] = f[0] / n[0];
    if (n[1] > 0) values["saltons_launched_midair_share" + at] = k[1] / n[1], values["saltons_launched_from_flight_share" + at] = f[1] / n[1];
  }
  launch.commit();
}

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  Values values;
  flux_against_e(c, runs, values);
  layer_against_e(c, runs, values);
  granular_statistics(c, runs, values);
  const std::map<double, double> soft_bed_top = hop_statistics(c, runs, values);
  flux_shares(c, runs, soft_bed_top, values);
  collision_rates(c, runs, values);
  hop_launches(c, runs, soft_bed_top, values);
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"midair_restitution_peak", "mid-air collisions and the restitution peak of the flux (thesis ch. 7)", plan,
                   analyse, owen},
                  argc, argv);
}
