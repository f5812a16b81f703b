// jump_metastability_2d: the jump at the onset of saltation in 2D (thesis ch. 4.1, figs. 4.2-4.7
// and 4.10; PRL 107, 098001).
//
// 500 disks (spheres moving in the plane) on a bed 75 D long in a domain 250 D tall, e = 0.7,
// e_w = 0.2, driven by a logarithmic wind with Ungar-Haff feedback; saltation is triggered by a
// few grains dropped at t = 0. The thesis finds that the saturated flux jumps from 0 to
// q~0 ~ 0.01 at theta_c ~ 0.048 and follows q~ = q~0 + A (theta - theta_c) theta^1/2 with
// A ~ 1.52 above; below theta_c saltation dies, unless perturbed (c = 0.2 per second), which keeps
// it alive down to theta_t ~ 0.038; the mean time it takes to die grows as
// t0 (theta/(theta_c - theta))^p with p ~ 1.5; and the modified wind profiles cross near a common
// height ~0.5 cm above the bed (the Bagnold focus).
//
// Usage: jump_metastability_2d --preset ci|paper|thesis --out DIR [--reference DIR] [--check-only]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <thread>

#include "bed.hpp"
#include "common/checks.hpp"
#include "common/fit.hpp"
#include "common/run_store.hpp"
#include "common/saltation_run.hpp"
#include "common/work_queue.hpp"
#include "io/atomic_file.hpp"
#include "presets.hpp"

using namespace saltation;
using namespace saltation::cases;
namespace fs = std::filesystem;

namespace {

constexpr double flux_floor = 1e-4;  // SaltationStop's default: "no saltation" below it

// How this case departs from MODEL.md's defaults, and the options that change the model for
// exploring it (README "Model choices of this case"). The defaults are the case's own choices.
struct Variant {
  // The wall damps the grains' velocity along it (walls.hpp): without it the frictionless bed
  // slides on the mirror wall at ~2.6 cm/s at every theta (README, "bed creep").
  bool wall_tangential_damping = true;
  // The thesis' h0 rule (wind first above 0.1 u*, L2133-2140) instead of MODEL.md's packing rule.
  // Off by default: as implemented it can only raise h0, and a perturbation drives h0 up to
  // 35-82 D, which kills saltation (README, "h0").
  bool thesis_bed_height = false;
  double tau_c = 0;               // > 0: instead of the preset's (applied to the preset)
  double steps_per_contact = 0;   // > 0: instead of the preset's (applied to the preset)
  double restitution = 0;         // > 0: e of every grain pair instead of 0.7
  std::size_t grains = 0;         // > 0: instead of the preset's (applied to the preset)
  std::uint64_t sweep_seed = 1;   // the flux runs' seed (trigger heights)
  std::uint64_t bed_seed = 1;     // the bed's seed (poured diameters and positions)
  bool drag_x_only = false, lift = false, no_trigger = false;
  // MODEL.md's revised Choices (§1-§3), each with its alternative: a grain weighs as a disk of
  // thickness D (--sphere-mass: a sphere), the wind between nodes is linear in ln(y - h0 + y0)
  // (--linear-interpolation: in y), the damping is calibrated to the time step so that every
  // contact leaves with its e (--continuous-damping: the continuous eta, e to O(1/n_c)).
  GrainMass grain_mass = GrainMass::disk;
  bool log_interpolation = true, calibrated_restitution = true;
  // The grain dashpot acts on the full relative velocity, as eq. 2.17 writes it, not on its normal
  // part only (MODEL.md §2 Choice): with the normal part only, this model's jump lies at
  // theta ~ 0.011, a quarter of the thesis' 0.048; with the full velocity at ~0.033 (README, "dashpot").
  bool tangential_dashpot = true;
  bool changed() const {
    return !wall_tangential_damping || thesis_bed_height || tau_c > 0 || steps_per_contact > 0 || restitution > 0 ||
           grains > 0 || sweep_seed != 1 || bed_seed != 1 || drag_x_only || lift || no_trigger || !tangential_dashpot ||
           grain_mass != GrainMass::disk || !log_interpolation || !calibrated_restitution;
  }
};

SimulationSetup setup_2d(const JumpPreset& p, const Material& m, const Variant& v = {}) {
  SimulationSetup s;
  s.contact.wall_tangential_damping = v.wall_tangential_damping;
  s.contact.tangential_dashpot = v.tangential_dashpot;
  s.contact.calibrated_restitution = v.calibrated_restitution;
  s.grain_mass = v.grain_mass;
  s.box = Box{2, 75.0, 250.0, 1.3};
  s.contact.contact_time = p.tau_c;
  s.contact.restitution_bed = s.contact.restitution_midair = 0.7;  // e not stated: the 2D baseline (MODEL.md §6)
  s.contact.restitution_wall = 0.2;                                 // L2729
  if (v.restitution > 0) s.contact.restitution_bed = s.contact.restitution_midair = v.restitution;
  s.steps_per_contact = p.steps_per_contact;
  s.gravity = m.reduced_gravity();
  // Speed only: saltating grains move up to 0.1 D per step, and with the bed's 0.1 D skin the pair
  // list was rebuilt every few steps (half the run time). 0.6 D: 1.7x faster at theta = 0.1 (a
  // 1.5 s run: 16.6 s with skin 0.1, 9.5 s with 0.6, same flux within its noise).
  s.neighbour_skin = 0.6;
  return s;
}

Grains bed_2d(const JumpPreset& p, const Material& m, const Variant& v, std::size_t grains, const fs::path& store) {
  BedRecipe r;
  r.setup = setup_2d(p, m, v);
  r.grains = grains;
  r.diameter_sigma_rel = m.diameter_sigma_rel;
  r.seed = v.bed_seed;
  SettleReport report;
  Grains g = settled_bed(r, store, report);
  std::cerr << "bed: " << g.size() << " grains " << (report.from_store ? "reused" : "settled") << "\n";
  for (auto* velocity : {&g.vx, &g.vy, &g.vz}) std::fill(velocity->begin(), velocity->end(), 0.0);  // "initially at rest"
  return g;
}

// The canonical text of everything that sets one run (the key of its stored result).
std::string run_key(const SaltationRunSetup& s, std::size_t grains) {
  const ContactClasses& c = s.setup.contact;
  const WindSetup& w = s.wind;
  std::ostringstream k;
  k.precision(17);
  k << "jump_metastability_2d run v1 build=" << executable_fingerprint() << " grains=" << grains << " theta=" << w.shields << " seed=" << s.seed
    << " duration=" << s.duration_s << " tau_c=" << c.contact_time << " n_c=" << s.setup.steps_per_contact
    << " e=" << c.restitution_bed << "/" << c.restitution_midair << " e_w=" << c.restitution_wall
    << " wall_damping=" << c.wall_tangential_damping << " skin=" << s.setup.neighbour_skin
    << " h0_rule=" << static_cast<int>(w.bed_height_rule) << " drag_x_only=" << w.drag_x_only << " lift=" << w.lift
    << " trigger=" << s.trigger.has_value() << " perturbation=" << s.perturbation.has_value()
    << " stop_when_settled=" << s.stop_when_settled << " profile_from=" << s.profile_from_s
    << " box=" << s.setup.box.length << "x" << s.setup.box.height;
  // Absent at their defaults, so that the keys of runs stored before these options stay valid.
  if (c.tangential_dashpot) k << " tangential_dashpot=1";
  k << " grain_mass=" << name(s.setup.grain_mass) << " log_interpolation=" << w.log_interpolation
    << " calibrated_restitution=" << c.calibrated_restitution;
  return k.str();
}

// One run of the case's plan.
struct Task {
  std::string kind;  // sweep, grains, perturbed, unperturbed, settling
  double theta = 0.0;
  std::uint64_t seed = 1;
  bool double_grains = false;
  SaltationRunResult result;
};

// theta as written in keys and file names: three decimals, four when a planned theta needs them.
std::string theta_tag(double theta) {
  const bool fine = std::abs(theta * 1000.0 - std::round(theta * 1000.0)) > 1e-9;
  std::ostringstream s;
  s << std::fixed << std::setprecision(fine ? 4 : 3) << theta;
  return s.str();
}

// The jump as the flux sweep brackets it: the lowest theta where saltation was sustained and the
// highest where it died (0 when none died). Its centre is this model's theta_c, model-free.
struct JumpBracket {
  double lowest_sustained = INFINITY, highest_dead = 0.0;
  double centre() const { return 0.5 * (lowest_sustained + highest_dead); }
};

JumpBracket bracket_jump(const std::vector<Task>& tasks) {
  JumpBracket b;
  for (const Task& t : tasks) {
    if (t.kind != "sweep") continue;
    if (t.result.stopped) b.highest_dead = std::max(b.highest_dead, t.theta);
    else b.lowest_sustained = std::min(b.lowest_sustained, t.theta);
  }
  return b;
}

// A theta at `fraction` of theta_c, rounded to 1e-4 so that it has a short name.
double below_jump(double fraction, double theta_c) { return std::round(1e4 * fraction * theta_c) * 1e-4; }

void write_series(const fs::path& file, const Task& t) {
  AtomicTextFile out(file);
  out.stream() << "# q~(t), theta = " << t.theta << " (" << t.kind << ", seed " << t.seed << ")\n# t_s\tq_dimensionless\n";
  for (std::size_t k = 0; k < t.result.t_s.size(); ++k) out.stream() << t.result.t_s[k] << '\t' << t.result.flux[k] << '\n';
  out.commit();
}

// Heights above h0 (cm) where consecutive wind profiles cross: the Bagnold focus.
std::vector<double> crossing_heights(const std::vector<const Task*>& runs, const Material& m) {
  std::vector<double> heights;
  for (std::size_t a = 0; a + 1 < runs.size(); ++a) {
    const SliceProfiles &p = runs[a]->result.profiles, &q = runs[a + 1]->result.profiles;
    const double h0 = 0.5 * (runs[a]->result.bed_height_D + runs[a + 1]->result.bed_height_D);
    // Near the bed the stronger wind is slowed more by its denser saltation layer, higher up it is
    // faster: the two profiles cross once; take the first sign change of the difference above h0 + 1 D.
    for (std::size_t k = 1; k < std::min(p.y_D.size(), q.y_D.size()); ++k) {
      if (p.y_D[k - 1] < h0 + 1.0) continue;
      const double d0 = p.wind[k - 1] - q.wind[k - 1], d1 = p.wind[k] - q.wind[k];
      if (d0 * d1 < 0.0) {
        const double y = p.y_D[k - 1] + (p.y_D[k] - p.y_D[k - 1]) * d0 / (d0 - d1);
        heights.push_back((y - h0) * m.diameter_mean_m * 100.0);
        break;
      }
    }
  }
  return heights;
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::map<std::string, double> analyse(const JumpPreset& p, const Material& m, std::vector<Task>& tasks,
                                      const fs::path& out) {
  std::map<std::string, double> values;
  fs::create_directories(out / "series");
  // 1. Saturated flux per theta (fig. 4.5); a run whose saltation stopped has q~ = 0.
  struct Point { double theta, q, error; bool sustained; };
  std::vector<Point> sweep;
  AtomicTextFile table(out / "saturated_flux.tsv");
  table.stream() << "# saturated flux: mean of 10 block means after the transient, error = their standard error\n"
                 << "# A = L_x W (Choice, MODEL.md §5); q_literal uses the thesis' eq. 4.1 area (50 x 7.5) D^2\n"
                 << "# theta\tq\terror\tq_literal\tsustained\tkind\tstopped_at_s\tcorrelation_time_s\treliable\n";
  const double literal = 75.0 * 1.3 / (50.0 * 7.5);
  for (const Task& t : tasks) {
    if (std::find(p.series.begin(), p.series.end(), t.theta) != p.series.end() && t.kind == "sweep")
      write_series(out / "series" / ("theta_" + theta_tag(t.theta) + ".tsv"), t);
    if (t.kind != "sweep" && t.kind != "grains" && t.kind != "h0_other") continue;
    const bool sustained = !t.result.stopped;
    // A run that stopped (and ended early) has no stationary state to average: its flux is 0.
    const SaturatedFlux s = sustained ? saturated_flux(t.result.t_s, t.result.flux, p.transient_s) : SaturatedFlux{};
    const double q = sustained ? s.mean : 0.0, e = sustained ? s.error : 0.0;
    table.stream() << t.theta << '\t' << q << '\t' << e << '\t' << q * literal << '\t' << sustained << '\t' << t.kind
                   << '\t' << (t.result.stopped ? t.result.stopped_since_s : NAN) << '\t' << s.correlation_time << '\t'
                   << s.reliable << '\n';
    if (t.kind == "sweep") {
      sweep.push_back({t.theta, q, e, sustained});
      values["q_theta_" + theta_tag(t.theta)] = q, values["q_error_theta_" + theta_tag(t.theta)] = e;
      values["q_literal_theta_" + theta_tag(t.theta)] = q * literal;
    }
    if (t.kind == "grains") values["flux_1000_over_500_theta_" + theta_tag(t.theta)] = q;
    if (t.kind == "h0_other") values["flux_other_h0_rule_over_this_rule_theta_" + theta_tag(t.theta)] = q;
  }
  table.commit();
  // Ratios to the sweep run at the same theta (fig. 4.3; the h0 rule, MODEL.md §3).
  for (const Point& pt : sweep)
    for (const char* key : {"flux_1000_over_500_theta_", "flux_other_h0_rule_over_this_rule_theta_"})
      if (values.count(key + theta_tag(pt.theta)) && pt.q > 0) values[key + theta_tag(pt.theta)] /= pt.q;

  // 2. Fit q~ = q~0 + A (theta - theta_c) theta^1/2 to the sustained points (GSL).
  std::vector<double> x, y, sigma;
  for (const Point& pt : sweep)
    if (pt.sustained) x.push_back(pt.theta), y.push_back(pt.q), sigma.push_back(std::max(pt.error, 0.05 * pt.q));
  const JumpBracket jump = bracket_jump(tasks);
  const double lowest_sustained = jump.lowest_sustained, highest_dead = jump.highest_dead;
  values["theta_lowest_sustained"] = lowest_sustained;
  values["theta_highest_dead"] = highest_dead;
  const double theta_c = jump.centre();
  if (x.size() >= 3) {
    const auto model = [](double th, const std::vector<double>& q) { return q[0] + q[1] * (th - q[2]) * std::sqrt(th); };
    const FitResult f = fit(x, y, sigma, model, {0.01, 1.5, theta_c});
    values["q0"] = f.parameters[0], values["q0_error"] = f.errors[0];
    values["q0_literal_area"] = f.parameters[0] * literal;
    values["A"] = f.parameters[1], values["A_error"] = f.errors[1];
    values["theta_c_fit"] = f.parameters[2], values["theta_c_fit_error"] = f.errors[2];
    values["fit_chi2_per_dof"] = f.dof ? f.chi2 / static_cast<double>(f.dof) : NAN;
  }
  // theta_c: where the flux jumps. The fit's theta_c is the zero of the linear part, which sits at
  // the jump only if the law holds down to it; the bracket from the runs is model-free.
  values["theta_c"] = theta_c;
  values["theta_c_bracket_halfwidth"] = 0.5 * (lowest_sustained - highest_dead);

  // 3. Metastability (fig. 4.6): lowest theta kept alive by perturbations.
  double lowest_alive = INFINITY, highest_died = 0.0;
  AtomicTextFile meta(out / "metastable.tsv");
  meta.stream() << "# theta\tperturbed\tsustained\tstopped_at_s\tmean_flux_last_half\n";
  for (const Task& t : tasks) {
    if (t.kind != "perturbed" && t.kind != "unperturbed") continue;
    const bool perturbed = t.kind == "perturbed";
    const std::size_t half = t.result.flux.size() / 2;
    double mean = 0;
    for (std::size_t k = half; k < t.result.flux.size(); ++k) mean += t.result.flux[k];
    mean /= static_cast<double>(std::max<std::size_t>(1, t.result.flux.size() - half));
    // With perturbations the flux never stays below the floor for good; "sustained" is then a
    // saltation layer that carries more than the perturbation alone: mean flux > 10 x the floor.
    const bool sustained = perturbed ? mean > 10 * flux_floor : !t.result.stopped;
    meta.stream() << t.theta << '\t' << perturbed << '\t' << sustained << '\t'
                  << (t.result.stopped ? t.result.stopped_since_s : NAN) << '\t' << mean << '\n';
    write_series(out / "series" / ("theta_" + theta_tag(t.theta) + "_" + t.kind + ".tsv"), t);
    if (perturbed) {
      if (sustained) lowest_alive = std::min(lowest_alive, t.theta);
      else highest_died = std::max(highest_died, t.theta);
    }
  }
  meta.commit();
  values["theta_t"] = std::isfinite(lowest_alive) ? 0.5 * (lowest_alive + highest_died) : NAN;

  // 4. Settling times (fig. 4.7): mean over seeds; runs that had not stopped count at the limit.
  std::map<double, std::vector<double>> times;
  std::map<double, int> censored;
  for (const Task& t : tasks)
    if (t.kind == "settling") {
      times[t.theta].push_back(t.result.stopped ? t.result.stopped_since_s : p.settling_limit_s);
      censored[t.theta] += !t.result.stopped;
    }
  AtomicTextFile settle(out / "settling.tsv");
  settle.stream() << "# mean settling time over seeds; censored runs (not stopped by the limit) count at the limit\n"
                  << "# theta\tmean_ts_s\terror_s\truns\tcensored\n";
  std::vector<double> lx, ly, ls;
  // theta_c of the settling law: the jump as the sweep brackets it, where the time to settle
  // diverges. (In the thesis the flux fit's theta_c lies at the jump too; here the fit's zero of
  // the linear part lies well above it, README.)
  const double tc = theta_c;
  values["settling_theta_c"] = tc;
  for (const auto& [theta, ts] : times) {
    double mean = 0, var = 0;
    for (double v : ts) mean += v;
    mean /= static_cast<double>(ts.size());
    for (double v : ts) var += (v - mean) * (v - mean);
    const double err = ts.size() > 1 ? std::sqrt(var / static_cast<double>(ts.size() - 1) / static_cast<double>(ts.size())) : mean;
    settle.stream() << theta << '\t' << mean << '\t' << err << '\t' << ts.size() << '\t' << censored[theta] << '\n';
    if (theta < tc && censored[theta] == 0) {
      lx.push_back(std::log(theta / (tc - theta))), ly.push_back(std::log(mean)), ls.push_back(std::max(err / mean, 0.05));
    }
  }
  settle.commit();
  if (lx.size() >= 2) {
    const FitResult f = fit(lx, ly, ls, [](double u, const std::vector<double>& q) { return q[0] + q[1] * u; }, {0.0, 1.5});
    values["p"] = f.parameters[1], values["p_error"] = f.errors[1];
    values["t0_s"] = std::exp(f.parameters[0]);
  }

  // 5. Wind and momentum-transfer profiles (figs. 2.13b, 4.10) of the sustained sweep runs.
  std::vector<const Task*> profiled;
  for (const Task& t : tasks)
    if (t.kind == "sweep" && !t.result.stopped && !t.result.profiles.y_D.empty()) profiled.push_back(&t);
  std::sort(profiled.begin(), profiled.end(), [](const Task* a, const Task* b) { return a->theta < b->theta; });
  AtomicTextFile prof(out / "profiles.tsv");
  prof.stream() << "# time-averaged slice profiles of the sustained sweep runs; blocks separated by blank lines\n"
                << "# theta\ty_D\ty_above_bed_D\twind_m_s\tmomentum_transfer_N_m3\tpacking_fraction\tflux_kg_m2_s\tmean_vx_m_s\n";
  // The peak "slightly above the particle bed" (L3057): the largest momentum transfer within
  // 10 D above h0, on the profile smoothed over three slices (one slice holds a few grains at a
  // time; the smoothing takes the slice-to-slice noise down by sqrt 3).
  constexpr double peak_window_D = 10.0;
  std::vector<double> peak_theta, peak_value;
  for (const Task* t : profiled) {
    const SliceProfiles& sp = t->result.profiles;
    double peak_y = NAN, peak = -INFINITY;
    const std::size_t n = sp.y_D.size();
    for (std::size_t k = 0; k < n; ++k) {
      const double above = sp.y_D[k] - t->result.bed_height_D;
      prof.stream() << t->theta << '\t' << sp.y_D[k] << '\t' << above << '\t' << sp.wind[k] << '\t'
                    << sp.momentum_transfer[k] << '\t' << sp.packing_fraction[k] << '\t' << sp.flux[k] << '\t'
                    << sp.mean_vx[k] << '\n';
      if (above <= 0.0 || above > peak_window_D || k == 0 || k + 1 >= n) continue;
      const double smooth = (sp.momentum_transfer[k - 1] + sp.momentum_transfer[k] + sp.momentum_transfer[k + 1]) / 3.0;
      if (smooth > peak) peak = smooth, peak_y = above;
    }
    prof.stream() << "\n\n";
    values["momentum_peak_height_D_theta_" + theta_tag(t->theta)] = peak_y;
    values["momentum_peak_N_m3_theta_" + theta_tag(t->theta)] = peak;
    if (std::isfinite(peak)) peak_theta.push_back(t->theta), peak_value.push_back(peak);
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
    values[slope_key + "_N_m3"] = line.slope;
    values[slope_key + "_error_N_m3"] = line.slope_error;
    values[grows_key] = line.slope > 2.0 * line.slope_error ? 1.0 : 0.0;
  };
  report_growth("momentum_peak_slope", "momentum_peak_grows_with_theta", -INFINITY);
  report_growth("momentum_peak_slope_above_2_theta_c", "momentum_peak_grows_above_2_theta_c", 2.0 * theta_c);
  const auto crossings = crossing_heights(profiled, m);
  values["bagnold_focus_cm"] = median(crossings);
  values["bagnold_crossings"] = static_cast<double>(crossings.size());
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"jump_metastability_2d: the jump at the onset of saltation in 2D (thesis ch. 4.1)"};
  std::string preset_name = "ci", out_dir, reference_dir = "reference/jump_metastability_2d", bed_store = "build/beds";
  std::string results_dir;
  bool check_only = false;
  unsigned workers = std::max(1u, std::thread::hardware_concurrency());
  app.add_option("--preset", preset_name, "ci, paper or thesis");
  app.add_option("--out", out_dir, "output directory")->required();
  app.add_option("--reference", reference_dir, "directory of targets.tsv and <preset>.tsv");
  app.add_option("--bed-store", bed_store, "where settled beds are kept");
  app.add_option("--workers", workers, "runs at a time (each on one thread)");
  bool fresh = false;
  app.add_flag("--fresh", fresh, "run every run again, ignoring the ones kept in <out>/runs/");
  bool any_build = false;
  app.add_flag("--reuse-runs-of-any-build", any_build,
               "reuse kept runs even if another build of this program computed them: for a changed analysis "
               "when the physics is unchanged (you vouch for it)");
  app.add_flag("--check-only", check_only, "re-check results.tsv in --results (default --out) without running");
  app.add_option("--results", results_dir, "with --check-only: the directory holding results.tsv");
  Variant variant;
  std::vector<double> only_theta;
  double duration_override = 0;
  bool mirror_wall = false;
  app.add_flag("--mirror-wall", mirror_wall, "the wall as the mirror image alone: no damping along it (MODEL.md §2)");
  app.add_flag("--thesis-bed-height", variant.thesis_bed_height,
               "h0 by the thesis' wind rule (first node above 0.1 u*) instead of MODEL.md's packing rule");
  app.add_option("--tau-c", variant.tau_c, "contact time t_c / sqrt(D/g), instead of the preset's")->check(CLI::Range(0.001, 1.0));
  app.add_option("--steps-per-contact", variant.steps_per_contact, "n_c = t_c / dt, instead of the preset's")
      ->check(CLI::Range(5.0, 10000.0));
  app.add_option("--grains", variant.grains, "grains in the bed, instead of the preset's")->check(CLI::Range(50, 100000));
  app.add_option("--seed", variant.sweep_seed, "seed of the flux runs (trigger heights), instead of 1");
  app.add_option("--bed-seed", variant.bed_seed, "seed of the settled bed (its grains' sizes and places), instead of 1");
  app.add_option("--restitution", variant.restitution, "e of every grain pair, instead of 0.7")->check(CLI::Range(0.01, 1.0));
  app.add_flag("--drag-x-only", variant.drag_x_only, "drag on the horizontal relative velocity only (thesis text)");
  bool sphere_mass = false, linear_interpolation = false, continuous_damping = false;
  app.add_flag("--sphere-mass", sphere_mass, "weigh each grain as a sphere, not a disk of thickness D (MODEL.md §1)");
  app.add_flag("--linear-interpolation", linear_interpolation,
               "the wind between grid nodes linear in y, not in ln(y - h0 + y0) (MODEL.md §3)");
  app.add_flag("--continuous-damping", continuous_damping,
               "the continuous dashpot eta, not calibrated to the time step (e then met to O(1/n_c), MODEL.md §2)");
  bool normal_dashpot = false;
  app.add_flag("--normal-dashpot", normal_dashpot,
               "grain dashpot on the normal relative velocity only (MODEL.md §2), not the full velocity of eq. 2.17");
  app.add_flag("--lift", variant.lift, "shear lift, C_l = 0.425 C_d (eq. 2.39)");
  app.add_flag("--no-trigger", variant.no_trigger, "no grains dropped at t = 0: does the wind alone start transport?");
  app.add_option("--theta", only_theta, "run only flux runs at these theta (no checks against the preset's reference)")
      ->delimiter(',');
  app.add_option("--duration", duration_override, "seconds per flux run, instead of the preset's")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  variant.wall_tangential_damping = !mirror_wall;
  variant.tangential_dashpot = !normal_dashpot;
  if (sphere_mass) variant.grain_mass = GrainMass::sphere;
  variant.log_interpolation = !linear_interpolation, variant.calibrated_restitution = !continuous_damping;
  try {
    JumpPreset p = jump_preset(preset_name);
    if (duration_override > 0) p.duration_s = duration_override, p.transient_s = std::min(p.transient_s, 0.4 * duration_override);
    // Overrides of the preset's sizes replace them in the preset itself, so that everything
    // downstream (setups, beds, run keys) reads one place.
    if (variant.grains > 0) p.grains = variant.grains;
    if (variant.tau_c > 0) p.tau_c = variant.tau_c;
    if (variant.steps_per_contact > 0) p.steps_per_contact = variant.steps_per_contact;
    if (!only_theta.empty()) {
      p.sweep = p.series = only_theta;
      p.grain_check.clear(), p.bed_height_check.clear(), p.perturbed_of_theta_c.clear(), p.settling_of_theta_c.clear();
    }
    const fs::path out = out_dir;
    fs::create_directories(out);
    std::map<std::string, double> values;
    if (check_only) {
      values = read_values(fs::path(results_dir.empty() ? out_dir : results_dir) / "results.tsv");
    } else {
      const Material m;
      std::cerr << "jump_metastability_2d, preset " << p.name << ": theta " << p.sweep.front() << " to "
                << p.sweep.back() << " (u* " << m.shear_velocity_from_shields(p.sweep.front()) << " to "
                << m.shear_velocity_from_shields(p.sweep.back()) << " m/s)\n"
                << "model: grain dashpot on the " << (variant.tangential_dashpot ? "full" : "normal") << " relative velocity, h0 by the "
                << (variant.thesis_bed_height ? "thesis' wind rule" : "packing rule") << ", wall "
                << (variant.wall_tangential_damping ? "damped" : "mirror only") << ", grains weighed as a "
                << name(variant.grain_mass) << ", wind " << (variant.log_interpolation ? "log" : "linear")
                << "-interpolated, damping " << (variant.calibrated_restitution ? "calibrated to dt" : "continuous") << "\n";
      const Grains bed = bed_2d(p, m, variant, p.grains, bed_store);
      const Grains bed_double = p.grain_check.empty() ? Grains{} : bed_2d(p, m, variant, 2 * p.grains, bed_store);
      std::vector<Task> tasks;
      for (double th : p.sweep) tasks.push_back({"sweep", th, variant.sweep_seed, false, {}});
      for (double th : p.grain_check) tasks.push_back({"grains", th, 1, true, {}});
      for (double th : p.bed_height_check) tasks.push_back({"h0_other", th, 1, false, {}});
      auto setup_of = [&](const Task& t) {
        SaltationRunSetup s;
        s.material = m;
        s.setup = setup_2d(p, m, variant);
        s.wind.shields = t.theta;
        s.wind.drag_x_only = variant.drag_x_only, s.wind.lift = variant.lift;
        s.wind.log_interpolation = variant.log_interpolation;
        const bool thesis_rule = t.kind == "h0_other" ? !variant.thesis_bed_height : variant.thesis_bed_height;
        if (thesis_rule) s.wind.bed_height_rule = BedHeightRule::wind_threshold;
        if (variant.no_trigger) s.trigger.reset();
        s.seed = t.seed;
        s.duration_s = t.kind == "settling" ? p.settling_limit_s
                       : (t.kind == "perturbed" || t.kind == "unperturbed") ? p.perturbed_duration_s : p.duration_s;
        if (t.kind == "perturbed") s.perturbation = Perturbation{};
        s.stop_when_settled = t.kind == "settling" || t.kind == "unperturbed" ||
                              (t.kind == "sweep" && t.theta < 0.06);
        if (t.kind == "sweep") s.profile_from_s = p.transient_s;
        return s;
      };
      // Each run is kept in <out>/runs/ under a key of everything that sets it: a preset that was
      // interrupted resumes where it stopped (--fresh runs everything again).
      auto stored = [&](const Task& t) {
        std::ostringstream name;
        name << t.kind << "_theta" << theta_tag(t.theta) << "_seed" << t.seed << (t.double_grains ? "_x2" : "") << ".tsv";
        return out / "runs" / name.str();
      };
      auto key_of = [&](const Task& t) { return run_key(setup_of(t), (t.double_grains ? bed_double : bed).size()); };
      // Runs tasks[from, end), reusing what is kept.
      auto run_tasks = [&](std::size_t from, const std::string& stage) {
        std::vector<std::size_t> pending;
        for (std::size_t k = from; k < tasks.size(); ++k) {
          const auto kept = fresh ? std::nullopt : load_run(stored(tasks[k]), key_of(tasks[k]), any_build);
          if (kept) tasks[k].result = *kept;
          else pending.push_back(k);
        }
        if (pending.size() < tasks.size() - from)
          std::cerr << "reusing " << tasks.size() - from - pending.size() << " of " << tasks.size() - from
                    << " runs kept in " << (out / "runs").string() << " (--fresh to run them again)"
                    << (any_build ? "; --reuse-runs-of-any-build: they may come from another build" : "") << "\n";
        run_all(pending.size(), workers, [&](std::size_t q) {
          Task& t = tasks[pending[q]];
          t.result = run_saltation(setup_of(t), t.double_grains ? bed_double : bed);
          save_run(stored(t), key_of(t), t.result);
        }, "jump_metastability_2d/" + p.name + " " + stage);
      };
      run_tasks(0, "flux runs");
      // The metastable runs, below the jump that the sweep has just bracketed.
      const std::size_t metastable_from = tasks.size();
      const JumpBracket jump = bracket_jump(tasks);
      if (!p.perturbed_of_theta_c.empty() || !p.settling_of_theta_c.empty()) {
        std::cerr << "jump bracketed by the sweep: saltation dies at theta <= " << jump.highest_dead
                  << ", lives at theta >= " << jump.lowest_sustained << "; theta_c ~ " << jump.centre()
                  << "; the perturbed and settling runs are placed below it\n";
        if (!std::isfinite(jump.centre()))
          throw std::runtime_error("saltation died at every theta of the sweep: no jump to place the metastable runs below");
      }
      for (double f : p.perturbed_of_theta_c) {
        const double th = below_jump(f, jump.centre());
        tasks.push_back({"perturbed", th, 2, false, {}}), tasks.push_back({"unperturbed", th, 2, false, {}});
      }
      for (double f : p.settling_of_theta_c)
        for (std::uint64_t s = 0; s < p.settling_seeds; ++s)
          tasks.push_back({"settling", below_jump(f, jump.centre()), 100 + s, false, {}});
      run_tasks(metastable_from, "metastable runs");
      double particle_steps = 0, wall = 0, overlap = 0, lid = 0;
      for (const Task& t : tasks) {
        particle_steps += static_cast<double>(t.result.particle_steps), wall += t.result.wall_seconds;
        overlap = std::max(overlap, t.result.max_overlap), lid += static_cast<double>(t.result.lid_hits);
      }
      values = analyse(p, m, tasks, out);
      values["cost_particle_steps"] = particle_steps;
      values["cost_run_seconds"] = wall;
      values["max_overlap_D"] = overlap;
      values["lid_hits"] = lid;
      write_values(out / "results.tsv", values,
                   "# jump_metastability_2d results, preset " + p.name + " (key, value); see saturated_flux.tsv etc.\n");
    }
    // Thesis targets: reported, loudly when missed. Regression reference: the gate.
    const auto targets = compare(read_references(fs::path(reference_dir) / "targets.tsv"), values);
    write_check_table(out / "check.tsv", targets);
    print_check_table(std::cout, "jump_metastability_2d [" + p.name + "] against the thesis (check.tsv)", targets);
    const fs::path regression = fs::path(reference_dir) / (p.name + ".tsv");
    int status = 0;
    const bool custom = !only_theta.empty() || duration_override > 0 || variant.changed();
    if (custom) {
      std::cout << "custom run (--theta, --duration or a model option): the regression reference of preset "
                << p.name << " does not apply\n";
    } else if (fs::exists(regression)) {
      const auto checks = compare(read_references(regression), values);
      write_check_table(out / "regression_check.tsv", checks);
      print_check_table(std::cout, "jump_metastability_2d [" + p.name + "] against its regression reference", checks);
      for (const Check& c : checks) status |= !c.pass();
    } else {
      std::cout << "no regression reference " << regression.string() << " yet\n";
    }
    std::cout << "outputs in " << out.string() << "\n";
    return status;
  } catch (const std::exception& e) {
    std::cerr << "jump_metastability_2d: error: " << e.what() << "\n";
    return 2;
  }
}
