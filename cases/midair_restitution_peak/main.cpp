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
// 7.8), the ratio q(e = 0.7) / q(off), and the e of the maximum by a fit around it; per run the
// layer, T(y) and the other ch. 7 profiles, the hops and the mid-air collisions (cases/common).
// `--help` lists the options (cases/common/case_runner.hpp).
#include <map>

#include "common/case_runner.hpp"
#include "common/chapter7_tables.hpp"
#include "common/curve_maximum.hpp"
#include "common/flux_by_height.hpp"
#include "common/hop_height_fits.hpp"
#include "common/run_blocks.hpp"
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
// A run's leading columns in a file of blocks by run (run_blocks.hpp): theta, e.
std::string run_columns(const std::ostream& out, const PlannedRun& r) { return leading_columns(out, {r.tag("theta"), e_column(r.tag("e"))}); }
// A run's suffix of result keys: _e<e>_theta_<theta>.
std::string at_e_theta(const PlannedRun& r) { return "_e" + e_tag(r.tag("e")) + "_theta_" + theta_tag(r.tag("theta")); }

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
      r.settings.insert(r.settings.end(), {"measure.granular_profiles = true", "measure.hops_interval_s = 0.0002",
                                           "measure.hop_launches = true", "measure.midair_collision_counts = true"});
      if (std::isnan(e)) r.settings.push_back("contact.midair_collisions = false");
      else if (e != e_bed) r.settings.push_back("contact.restitution_midair = " + exact(e));
      if (!(e == e_bed)) r.kind = "midair", r.label = "midair_e" + e_tag(e) + "_" + r.label.substr(6);
      r.tags["e"] = e;
      runs.push_back(std::move(r));
    }
  return runs;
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
    values["q_dimensionless" + at_e_theta(r)] = s.mean, values["q_error_dimensionless" + at_e_theta(r)] = s.error;
  }
  table.commit();

  // 2. With collisions (e = e_bed) against without, at every theta (fig. 7.7): the ratio and its
  // error from both relative errors.
  int compared = 0, above = 0;
  for (const auto& [th, q_off] : off) {
    if (!by_theta[th].count(e_bed)) continue;
    const Flux& q = by_theta[th][e_bed];
    const double ratio = q.q / q_off.q;
    const std::string key = "q_ratio_e" + e_tag(e_bed) + "_over_off_theta_" + theta_tag(th);
    values[key] = ratio, values[key + "_error"] = ratio * std::hypot(q.error / q.q, q_off.error / q_off.q);
    ++compared, above += q.q > q_off.q;
  }
  if (compared) values["midair_above_off_all_theta"] = above == compared;

  // 3. The maximum of q(e) at each theta (fig. 7.8; curve_maximum.hpp) and how it grows with
  // theta: its height over the "off" flux.
  AtomicTextFile peaks(c.out / "flux_peak.tsv");
  peaks.stream() << "# the e of the flux maximum at each theta: q = q_max - k (e - e_max)^2 fitted to the largest q and its\n"
                 << "# two neighbours on each side (weights 1/error^2); q_over_off = q_max / q(off)\n"
                 << "# theta\te_max\te_max_error\tq_max\tq_over_off\n";
  std::vector<double> peak_theta, peak_height;
  for (auto& [th, curve] : by_theta) {
    std::vector<double> e, q, s;
    for (const auto& [ei, f] : curve) e.push_back(ei), q.push_back(f.q), s.push_back(f.error);
    const CurveMaximum p = curve_maximum(e, q, s);
    const double over_off = off.count(th) ? p.y / off[th].q : NAN;
    peaks.stream() << th << '\t' << p.x << '\t' << p.error << '\t' << p.y << '\t' << over_off << '\n';
    values["e_peak_found_theta_" + theta_tag(th)] = p.found;
    if (!p.found) continue;
    values["e_peak_theta_" + theta_tag(th)] = p.x, values["e_peak_theta_" + theta_tag(th) + "_error"] = p.error;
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
  AtomicTextFile prof(c.out / "profiles.tsv");
  prof.stream() << "# time-averaged slice profiles per run (e = -1: mid-air collisions off), blocks separated by blank lines\n"
                << "# theta\te\ty_above_bed_D\tconcentration_kg_m3\tmean_vx_m_s\tflux_kg_m2_s\n";
  AtomicTextFile layers(c.out / "layers.tsv");
  layers.stream() << "# the saltation layer, more than 1 D above h0 (saltation_analysis.hpp): airborne load, its mean v_x, heights\n"
                  << "# theta\te\tload_kg_m2\tmean_vx_m_s\tflux_height_D\ttop_height_D\n";
  std::map<double, std::map<double, SaltationLayer>> layer;  // theta -> e (with collisions) -> layer
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("profiles")) continue;
    const SaltationLayer l = saltation_layer(r, c.material().diameter_mean_m);
    if (!midair_off(r)) layer[r.tag("theta")][r.tag("e")] = l;
    layers.stream() << run_columns(layers.stream(), r) << l.load << '\t' << l.mean_vx << '\t' << l.flux_height << '\t' << l.top_height << '\n';
    write_slice_profiles(prof.stream(), run_columns(prof.stream(), r), r.record);
  }
  prof.commit(), layers.commit();
  for (const auto& [th, by_e] : layer) {
    std::vector<double> e, vx;
    for (const auto& [ei, l] : by_e)
      if (std::isfinite(l.mean_vx)) e.push_back(ei), vx.push_back(l.mean_vx);
    report_trend(values, "airborne_mean_vx_slope_e_theta_" + theta_tag(th), "airborne_mean_vx_falls_with_e_theta_" + theta_tag(th), e, vx, -1.0);
    if (by_e.count(0.5) && by_e.count(0.7) && by_e.count(1.0))
      values["top_height_rises_with_e_theta_" + theta_tag(th)] =
          by_e.at(0.5).top_height < by_e.at(0.7).top_height && by_e.at(0.7).top_height < by_e.at(1.0).top_height;
  }
}

// 5. T(y), sigma_alpha^2, a(y), E(y) per run (figs. 7.13-7.15, 7.21a; E per area, the thesis' words
// L4129, is the target's: README); T_max = c theta^n against theta (fig. 7.16, report_power_law).
void granular_statistics(const CaseContext& c, const std::vector<PlannedRun>& runs, Values& values) {
  const double bed_area = c.scene.setup.box.bed_area();  // L_x L_z, D^2
  AtomicTextFile gran(c.out / "granular_profiles.tsv");
  gran.stream() << "# granular_profiles per run (core/run/granular_profiles.hpp; T in rho_s D^3 g D; E (eq. 7.5) per grain in rho_s D^3\n"
                << "# (g D)^(3/2), per area in rho_s (g D)^(3/2): chapter7_tables.hpp); blocks by run; e = -1: off; y from the wall and above h0\n"
                << "# theta\te\ty_D\ty_above_bed_D\tgrains_per_sample\ttemperature\ttemperature_x\ttemperature_y\talignment_rad2\tanisotropy"
                   "\tenergy_flux_per_grain\tenergy_flux_per_area\n";
  std::map<double, std::map<double, TemperaturePeak>> peak_T;  // e (-1: off) -> theta -> T_max
  for (const PlannedRun& r : runs) {
    if (!r.record.has_table("granular_profiles")) continue;
    write_granular_profiles(gran.stream(), run_columns(gran.stream(), r), r.record, bed_area);
    const TemperaturePeak p = temperature_peak(r.record);
    const std::string at = at_e_theta(r);
    values["temperature_max" + at] = p.value, values["temperature_peak_y_D" + at] = p.y_D;
    values["energy_flux_near_bed" + at] = energy_flux_per_area_near_bed(r.record, bed_area);
    values["energy_flux_per_grain_near_bed" + at] = energy_flux_per_grain_near_bed(r.record);
    peak_T[e_column(r.tag("e"))][r.tag("theta")] = p;
  }
  gran.commit();
  write_temperature_peaks(c.out / "temperature_max.tsv", peak_T);
  for (const auto& [th, p1] : peak_T[1.0])
    if (peak_T[0.7].count(th)) values["temperature_e1.000_above_e0.700_theta_" + theta_tag(th)] = p1.value > peak_T[0.7][th].value;
  for (double e : {0.7, 1.0}) {
    std::vector<double> theta, T;
    for (const auto& [th, p] : peak_T[e]) theta.push_back(th), T.push_back(p.value);
    report_power_law(values, "temperature_max", "_e" + e_tag(e), theta, T);
  }
}

// 6. Hops (figs. 7.17, 7.18): the max-height pdf with one and two exponentials and the soft bed's
// top h* (hop_height_fits.hpp); flight time against height.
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
    write_height_pdf(pdfs.stream(), run_columns(pdfs.stream(), r), pdf);
    const HopHeightFits f = fit_hop_heights(pdf);
    write_hop_height_fits(fits.stream(), run_columns(fits.stream(), r), pdf.hops, f);
    if (midair_off(r)) {
      values["hop_decay_off_per_D" + at] = f.parameter(f.one, 1), values["hop_decay_off_per_D" + at + "_error"] = f.error(f.one, 1);
    } else if (e == e_bed) {
      values["hop_decay_leapers_per_D" + at] = f.l1, values["hop_decay_leapers_per_D" + at + "_error"] = f.l1_error;
      values["hop_decay_saltons_per_D" + at] = f.l2, values["hop_decay_saltons_per_D" + at + "_error"] = f.l2_error;
      values["soft_bed_top_D" + at] = soft_bed_top[th] = f.soft_bed_top;
    }
    write_flight_times(flight.stream(), run_columns(flight.stream(), r), r.record);
  }
  pdfs.commit(), fits.commit(), flight.commit();
  return soft_bed_top;
}

// 7. Sheet flow, leapers and saltons (fig. 7.19): the flux of the e = e_bed run below h0, from h0
// to the soft bed's top h*, and above it (flux_by_height.hpp).
void flux_shares(const CaseContext& c, const std::vector<PlannedRun>& runs, const std::map<double, double>& soft_bed_top, Values& values) {
  const double e_bed = c.scene.setup.contact.restitution_bed;
  AtomicTextFile shares(c.out / "flux_shares.tsv");
  shares.stream() << "# flux of the e = e_bed runs by layer: sheet flow (y < h0), leapers (h0 <= y < h0 + h*), saltons (above); kg/(m s)\n"
                  << "# theta\tsoft_bed_top_D\tsheet\tleapers\tsaltons\n";
  for (const PlannedRun& r : runs) {
    const double th = r.tag("theta"), top = soft_bed_top.count(th) ? soft_bed_top.at(th) : NAN;
    if (midair_off(r) || r.tag("e") != e_bed || !std::isfinite(top) || !r.record.has_table("profiles")) continue;
    const FluxByHeight f = flux_by_height(r.record, top, c.material().diameter_mean_m);
    shares.stream() << th << '\t' << top << '\t' << f.sheet << '\t' << f.leapers << '\t' << f.saltons << '\n';
    report_flux_by_height(values, "_theta_" + theta_tag(th), f);
  }
  shares.commit();
}

// 8. Mid-air collisions per grain and second against height and over the layer from h0 + 1 D up,
// and the hops they launch: of all, of the leapers (below the soft bed's top h* of the e = e_bed
// run at that theta) and of the saltons (chapter7_tables.hpp). None for the "off" runs, whose
// pairs pass through.
void midair_collisions(const CaseContext& c, const std::vector<PlannedRun>& runs, const std::map<double, double>& soft_bed_top, Values& values) {
  AtomicTextFile coll(c.out / "midair_collisions.tsv");
  coll.stream() << "# mid-air collisions per grain and second (contacts with both centres above h0 at the samples / grains / t_c);\n"
                << "# runs with mid-air collisions, blocks by run; near h0 lasting contacts of the bed's top grains count too\n"
                << "# theta\te\ty_above_bed_D\tgrains_per_sample\trate_per_grain_s\n";
  AtomicTextFile launch(c.out / "hop_launches.tsv");
  launch.stream() << "# hops launched by a mid-air collision (the grain's last contact before it rose: both centres above h0), blocks by run\n"
                  << "# the share from flight: the partner in flight (above the reference height), not a grain of the bed's top\n"
                  << "# theta\te\tmax_height_above_bed_D\thops\tlaunched_midair\tshare\tshare_error\tlaunched_from_flight\tshare_from_flight\tshare_from_flight_error\n";
  for (const PlannedRun& r : runs) {
    if (midair_off(r)) continue;
    const std::string at = at_e_theta(r);
    if (r.record.has_table("midair_collisions")) {
      write_midair_collisions(coll.stream(), run_columns(coll.stream(), r), r.record);
      values["midair_collision_rate_per_grain_s" + at] = midair_collision_rate(r.record);
      // The stiffest contacts of the thesis (pairs meeting at several m/s): their overlaps, sampled.
      values["midair_overlap_max_D"] = std::max(values["midair_overlap_max_D"], r.record.scalar("midair_overlap_max_D"));
      values["midair_overlap_mean_D" + at] = r.record.scalar("midair_overlap_mean_D");
    }
    if (!has_launches(r.record)) continue;
    write_hop_launches(launch.stream(), run_columns(launch.stream(), r), r.record);
    values["hops_launched_midair_share" + at] = r.record.scalar("hops_launched_midair") / r.record.scalar("hops_counted");
    values["hops_launched_from_flight_share" + at] = r.record.scalar("hops_launched_from_flight") / r.record.scalar("hops_counted");
    const double th = r.tag("theta");
    report_launch_shares(values, at, launch_shares(r.record, soft_bed_top.count(th) ? soft_bed_top.at(th) : NAN));
  }
  coll.commit(), launch.commit();
}

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  Values values;
  flux_against_e(c, runs, values);
  layer_against_e(c, runs, values);
  granular_statistics(c, runs, values);
  const std::map<double, double> soft_bed_top = hop_statistics(c, runs, values);
  flux_shares(c, runs, soft_bed_top, values);
  midair_collisions(c, runs, soft_bed_top, values);
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"midair_restitution_peak", "mid-air collisions and the restitution peak of the flux (thesis ch. 7)", plan,
                   analyse, owen},
                  argc, argv);
}
