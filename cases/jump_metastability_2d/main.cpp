// jump_metastability_2d: the jump at the onset of saltation in 2D (thesis ch. 4.1, figs. 4.2-4.7
// and 4.10; PRL 107, 098001).
//
// 500 grains on a bed 75 D long in a domain 250 D tall, e = 0.7, e_w = 0.2, driven by a
// logarithmic wind with Ungar-Haff feedback; saltation is triggered by a few grains dropped at
// t = 0 (scene.toml). The thesis finds that the saturated flux jumps from 0 to q~0 ~ 0.01 at
// theta_c ~ 0.048 and follows q~ = q~0 + A (theta - theta_c) theta^1/2 with A ~ 1.52 above; below
// theta_c saltation dies, unless perturbed (c = 0.2 per second), which keeps it alive down to
// theta_t ~ 0.038; the mean time it takes to die grows as t0 (theta/(theta_c - theta))^p with
// p ~ 1.5, t0 = 0.524 s; and the modified wind profiles cross near a common height ~0.5 cm above
// the bed (the Bagnold focus). The plan: a flux sweep over theta (with runs of twice the grains
// and of the other h0 rule), then, below the jump the sweep brackets, perturbed runs and
// settling-time ensembles. `--help` lists the options (cases/common/case_runner.hpp).
#include <iostream>
#include <map>

#include "common/case_runner.hpp"
#include "common/checks.hpp"
#include "common/fit.hpp"
#include "common/saltation_analysis.hpp"

using namespace saltation;
using namespace saltation::cases;
namespace fs = std::filesystem;

namespace {

constexpr double flux_floor = 1e-4;  // SaltationStop's: "no saltation" below it


// A theta at `fraction` of theta_c, rounded to 1e-4 so that it has a short name.
double below_jump(double fraction, double theta_c) { return std::round(1e4 * fraction * theta_c) * 1e-4; }

std::vector<PlannedRun> plan(const CaseContext& c, const std::vector<PlannedRun>& done, int stage) {
  std::vector<PlannedRun> runs;
  auto seconds = [&](const char* key) { return "scene.duration_s = " + exact(c.number(key)); };
  if (stage == 0) {
    for (double th : c.numbers("sweep"))  // dying runs end early; the profiles start after the transient
      runs.push_back(sweep_run(th, c.scene.seed, c.number("transient_s"), th < c.number("may_die_below")));
    for (double th : c.numbers("grain_check")) {
      runs.push_back(theta_run("grains", th, 1, {"bed.grains = " + std::to_string(2 * c.scene.bed_grains)}));
      runs.back().label += "_x2";
    }
    const bool packing = c.scene.wind.bed_height_rule == BedHeightRule::packing;
    for (double th : c.numbers("bed_height_check"))
      runs.push_back(theta_run("h0_other", th, 1, {std::string("wind.bed_height_rule = ") + (packing ? "\"wind_threshold\"" : "\"packing\"")}));
  } else if (stage == 1 && !(c.numbers("perturbed_of_theta_c").empty() && c.numbers("settling_of_theta_c").empty())) {
    const JumpBracket jump = bracket_jump(done);
    std::cerr << "jump bracketed by the sweep: saltation dies at theta <= " << jump.highest_dead << ", lives at theta >= "
              << jump.lowest_sustained << "; the perturbed and settling runs are placed below theta_c ~ " << jump.centre() << "\n";
    if (!std::isfinite(jump.centre()))
      throw std::runtime_error("saltation died at every theta of the sweep: no jump to place the metastable runs below");
    for (double f : c.numbers("perturbed_of_theta_c")) {
      const double th = below_jump(f, jump.centre());
      runs.push_back(theta_run("perturbed", th, 2, {seconds("perturbed_duration_s"), "perturbation.probability = 0.2"}));
      runs.push_back(theta_run("unperturbed", th, 2, {seconds("perturbed_duration_s"), "measure.stop_when_settled = true"}));
    }
    for (double f : c.numbers("settling_of_theta_c"))
      for (int s = 0; s < int(c.number("settling_seeds")); ++s)
        runs.push_back(theta_run("settling", below_jump(f, jump.centre()), 100 + s, {seconds("settling_limit_s"), "measure.stop_when_settled = true"}));
  }
  return runs;
}

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  std::map<std::string, double> values;
  const fs::path out = c.out;
  fs::create_directories(out / "series");
  const std::vector<double> series = c.numbers("series");
  // 1. Saturated flux per theta (fig. 4.5); a run whose saltation stopped has q~ = 0.
  struct Point { double theta, q, error; bool sustained; };
  std::vector<Point> sweep;
  AtomicTextFile table(out / "saturated_flux.tsv");
  table.stream() << "# saturated flux: mean of 10 block means after the transient, error = their standard error\n"
                 << "# A = L_x W (Choice, MODEL.md §5); q_literal uses the thesis' eq. 4.1 area (50 x 7.5) D^2\n"
                 << "# theta\tq\terror\tq_literal\tsustained\tkind\tstopped_at_s\tcorrelation_time_s\treliable\n";
  const double literal = c.scene.setup.box.bed_area() / (50.0 * 7.5);
  for (const PlannedRun& r : runs) {
    const double th = r.tag("theta");
    if (r.kind == "sweep" && std::find(series.begin(), series.end(), th) != series.end())
      write_flux_series(out / "series" / ("theta_" + theta_tag(th) + ".tsv"), r);
    if (r.kind != "sweep" && r.kind != "grains" && r.kind != "h0_other") continue;
    const SaturatedFlux s = run_saturated_flux(r, c.number("transient_s"));
    const double q = s.mean, e = s.error;
    table.stream() << th << '\t' << q << '\t' << e << '\t' << q * literal << '\t' << !r.stopped() << '\t' << r.kind << '\t'
                   << (r.stopped() ? r.record.scalar("stopped_since_s") : NAN) << '\t' << s.correlation_time << '\t'
                   << s.reliable << '\n';
    if (r.kind == "sweep") {
      sweep.push_back({th, q, e, !r.stopped()});
      values["q_theta_" + theta_tag(th)] = q, values["q_error_theta_" + theta_tag(th)] = e;
      values["q_literal_theta_" + theta_tag(th)] = q * literal;
    }
    if (r.kind == "grains") values["flux_1000_over_500_theta_" + theta_tag(th)] = q;
    if (r.kind == "h0_other") values["flux_other_h0_rule_over_this_rule_theta_" + theta_tag(th)] = q;
  }
  table.commit();
  // Ratios to the sweep run at the same theta (fig. 4.3; the h0 rule, MODEL.md §3).
  for (const Point& pt : sweep)
    for (const char* key : {"flux_1000_over_500_theta_", "flux_other_h0_rule_over_this_rule_theta_"})
      if (values.count(key + theta_tag(pt.theta)) && pt.q > 0) values[key + theta_tag(pt.theta)] /= pt.q;

  // 2. Fit q~ = q~0 + A (theta - theta_c) theta^1/2 to the sustained points. theta_c itself: where
  // the flux jumps, as the runs bracket it (model-free); the fit's theta_c is the zero of the
  // linear part, which sits at the jump only if the law holds down to it.
  std::vector<double> x, y, sigma;
  for (const Point& pt : sweep)
    if (pt.sustained) x.push_back(pt.theta), y.push_back(pt.q), sigma.push_back(std::max(pt.error, 0.05 * pt.q));
  const JumpBracket jump = bracket_jump(runs);
  const double theta_c = jump.centre();
  values["theta_lowest_sustained"] = jump.lowest_sustained, values["theta_highest_dead"] = jump.highest_dead;
  values["theta_c"] = theta_c, values["theta_c_bracket_halfwidth"] = 0.5 * (jump.lowest_sustained - jump.highest_dead);
  if (x.size() >= 3) {
    const auto law = [](double th, const std::vector<double>& q) { return q[0] + q[1] * (th - q[2]) * std::sqrt(th); };
    const FitResult f = fit(x, y, sigma, law, {0.01, 1.5, theta_c});
    values["q0"] = f.parameters[0], values["q0_error"] = f.errors[0], values["q0_literal_area"] = f.parameters[0] * literal;
    values["A"] = f.parameters[1], values["A_error"] = f.errors[1];
    values["theta_c_fit"] = f.parameters[2], values["theta_c_fit_error"] = f.errors[2];
    values["fit_chi2_per_dof"] = f.dof ? f.chi2 / static_cast<double>(f.dof) : NAN;
    values["fit_converged"] = f.converged;
    if (!f.converged) std::cerr << "WARNING: the flux-law fit did not converge: q0, A and theta_c_fit are not estimates\n";
  }

  // 3. Metastability (fig. 4.6): the lowest theta kept alive by perturbations. With perturbations
  // the flux never stays below the floor for good; "sustained" is then a saltation layer that
  // carries more than the perturbation alone: mean flux over the run's second half > 10 x the floor.
  double lowest_alive = INFINITY, highest_died = 0.0;
  AtomicTextFile meta(out / "metastable.tsv");
  meta.stream() << "# theta\tperturbed\tsustained\tstopped_at_s\tmean_flux_last_half\n";
  for (const PlannedRun& r : runs) {
    if (r.kind != "perturbed" && r.kind != "unperturbed") continue;
    const auto& q = r.record.table("flux")["q"];
    double mean = 0;
    for (std::size_t k = q.size() / 2; k < q.size(); ++k) mean += q[k];
    mean /= static_cast<double>(std::max<std::size_t>(1, q.size() - q.size() / 2));
    const bool perturbed = r.kind == "perturbed", sustained = perturbed ? mean > 10 * flux_floor : !r.stopped();
    meta.stream() << r.tag("theta") << '\t' << perturbed << '\t' << sustained << '\t'
                  << (r.stopped() ? r.record.scalar("stopped_since_s") : NAN) << '\t' << mean << '\n';
    write_flux_series(out / "series" / ("theta_" + theta_tag(r.tag("theta")) + "_" + r.kind + ".tsv"), r);
    if (perturbed && sustained) lowest_alive = std::min(lowest_alive, r.tag("theta"));
    if (perturbed && !sustained) highest_died = std::max(highest_died, r.tag("theta"));
  }
  meta.commit();
  values["theta_t"] = std::isfinite(lowest_alive) ? 0.5 * (lowest_alive + highest_died) : NAN;

  // 4. Settling times (fig. 4.7): mean over seeds; runs that had not stopped count at the limit.
  // The law's theta_c is the jump as the sweep brackets it, where the time to settle diverges.
  std::map<double, std::vector<double>> times;
  std::map<double, int> censored;
  for (const PlannedRun& r : runs)
    if (r.kind == "settling") {
      times[r.tag("theta")].push_back(r.stopped() ? r.record.scalar("stopped_since_s") : c.number("settling_limit_s"));
      censored[r.tag("theta")] += !r.stopped();
    }
  AtomicTextFile settle(out / "settling.tsv");
  settle.stream() << "# mean settling time over seeds; censored runs (not stopped by the limit) count at the limit\n"
                  << "# theta\tmean_ts_s\terror_s\truns\tcensored\n";
  std::vector<double> lx, ly, ls;
  values["settling_theta_c"] = theta_c;
  for (const auto& [theta, ts] : times) {
    double mean = 0, var = 0;
    for (double v : ts) mean += v;
    mean /= static_cast<double>(ts.size());
    for (double v : ts) var += (v - mean) * (v - mean);
    const double n = static_cast<double>(ts.size()), err = ts.size() > 1 ? std::sqrt(var / (n - 1) / n) : mean;
    settle.stream() << theta << '\t' << mean << '\t' << err << '\t' << ts.size() << '\t' << censored[theta] << '\n';
    if (theta < theta_c && censored[theta] == 0)
      lx.push_back(std::log(theta / (theta_c - theta))), ly.push_back(std::log(mean)), ls.push_back(std::max(err / mean, 0.05));
  }
  settle.commit();
  if (lx.size() >= 2) {
    const FitResult f = fit(lx, ly, ls, [](double u, const std::vector<double>& q) { return q[0] + q[1] * u; }, {0.0, 1.5});
    values["p"] = f.parameters[1], values["p_error"] = f.errors[1], values["t0_s"] = std::exp(f.parameters[0]);
  }

  // 5. Wind and momentum-transfer profiles (figs. 2.13b, 4.10) of the sustained sweep runs. The
  // peak "slightly above the particle bed" (L3057): the largest momentum transfer within 10 D above
  // h0, on the profile smoothed over three slices (one slice holds a few grains at a time).
  std::vector<const PlannedRun*> profiled;
  for (const PlannedRun& r : runs)
    if (r.kind == "sweep" && !r.stopped() && r.record.has_table("profiles")) profiled.push_back(&r);
  std::sort(profiled.begin(), profiled.end(), [](const PlannedRun* a, const PlannedRun* b) { return a->tag("theta") < b->tag("theta"); });
  AtomicTextFile prof(out / "profiles.tsv");
  prof.stream() << "# time-averaged slice profiles of the sustained sweep runs; blocks separated by blank lines\n"
                << "# theta\ty_D\ty_above_bed_D\twind_m_s\tmomentum_transfer_N_m3\tpacking_fraction\tflux_kg_m2_s\tmean_vx_m_s\n";
  std::vector<double> peak_theta, peak_value;
  for (const PlannedRun* r : profiled) {
    const Table& t = r->record.table("profiles");
    const auto &height = t["y_D"], &m = t["momentum_transfer_N_m3"];
    double peak_y = NAN, peak = -INFINITY;
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const double above = height[k] - r->record.scalar("bed_height_D");
      prof.stream() << r->tag("theta") << '\t' << height[k] << '\t' << above << '\t' << t["wind_m_s"][k] << '\t' << m[k] << '\t'
                    << t["packing_fraction"][k] << '\t' << t["flux_kg_m2_s"][k] << '\t' << t["mean_vx_m_s"][k] << '\n';
      if (above <= 0.0 || above > 10.0 || k == 0 || k + 1 >= t.rows()) continue;
      const double smooth = (m[k - 1] + m[k] + m[k + 1]) / 3.0;
      if (smooth > peak) peak = smooth, peak_y = above;
    }
    prof.stream() << "\n\n";
    values["momentum_peak_height_D_theta_" + theta_tag(r->tag("theta"))] = peak_y;
    values["momentum_peak_N_m3_theta_" + theta_tag(r->tag("theta"))] = peak;
    if (std::isfinite(peak)) peak_theta.push_back(r->tag("theta")), peak_value.push_back(peak);
  }
  prof.commit();
  // "Grows with theta": the least-squares slope of the peak against theta is positive by more than
  // twice its standard error (from the scatter about the line: the profiles carry no error bars).
  // Over all sustained theta (the check), and away from the jump (theta >= 2 theta_c), where
  // saltation is fully developed: near the jump the layer is thin and its peak sits lower (README).
  const auto report_growth = [&](const std::string& slope_key, const std::string& grows_key, double from_theta) {
    std::vector<double> th, peak;
    for (std::size_t k = 0; k < peak_theta.size(); ++k)
      if (peak_theta[k] >= from_theta) th.push_back(peak_theta[k]), peak.push_back(peak_value[k]);
    if (th.size() < 3) return;
    const LineFit line = fit_line(th, peak);
    values[slope_key + "_N_m3"] = line.slope, values[slope_key + "_error_N_m3"] = line.slope_error;
    values[grows_key] = line.slope > 2.0 * line.slope_error ? 1.0 : 0.0;
  };
  report_growth("momentum_peak_slope", "momentum_peak_grows_with_theta", -INFINITY);
  report_growth("momentum_peak_slope_above_2_theta_c", "momentum_peak_grows_above_2_theta_c", 2.0 * theta_c);
  const auto crossings = crossing_heights(profiled, c.material().diameter_mean_m);
  values["bagnold_focus_cm"] = median(crossings);
  values["bagnold_crossings"] = static_cast<double>(crossings.size());
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"jump_metastability_2d", "the jump at the onset of saltation in 2D (thesis ch. 4.1)", plan, analyse}, argc, argv);
}
