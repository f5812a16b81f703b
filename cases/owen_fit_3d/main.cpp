// owen_fit_3d: saturated flux against the shear velocity in 3D, Owen's law and the jump (thesis
// ch. 4.2, figs. 4.11-4.14).
//
// Spheres on a periodic (50 x 7.5) D^2 bed of 12 layers in a domain 700 D tall, e = 0.7,
// e_w = 0.5, a few grains dropped at t = 0, the wind with feedback over A = L_x L_z (scene.toml).
// The thesis fits Owen's q = A0 (rho_a u*^3 / g)(1 - u_tau/u*) with A0 = 1.18, u_tau = 0.18 m/s,
// and the same law in Shields form with A = 1.07 at theta_t = 0.0073; the flux jumps there, at
// u* = 0.18 m/s (fig. 4.12); the concentration, <v_x> and the maximum height grow with theta, and
// against 2D the grains fly lower and faster (figs. 4.13-4.14). The plan: a flux sweep over theta,
// dense near the jump, and the 2D case's own sweep runs at the theta compared (shared runs);
// and runs below the jump whose layer was started by a stronger wind (`kept_alive`): whether the
// wind that keeps saltation (an impact threshold) lies below the one that starts it from ten
// trigger grains on a bed at rest.
// `--help` lists the options (cases/common/case_runner.hpp).
#include <iostream>
#include <map>
#include <sstream>

#include "common/case_runner.hpp"
#include "common/fit.hpp"
#include "common/saltation_analysis.hpp"

using namespace saltation;
using namespace saltation::cases;
namespace fs = std::filesystem;

namespace {

const std::string two_d = "jump_metastability_2d";

std::vector<PlannedRun> plan(const CaseContext& c, const std::vector<PlannedRun>&, int stage) {
  std::vector<PlannedRun> runs;
  if (stage > 0) return runs;
  for (double th : c.numbers("sweep"))
    runs.push_back(sweep_run(th, c.scene.seed, c.number("transient_s"), th < c.number("may_die_below")));
  const CaseContext& flat = c.of(two_d);  // the 2D case's runs, as that case plans them
  for (double th : c.numbers("compare_2d")) {
    runs.push_back(sweep_run(th, flat.scene.seed, flat.number("transient_s"), th < flat.number("may_die_below"), two_d));
    runs.back().kind = "sweep_2d", runs.back().label = "2d_" + runs.back().label;
  }
  // Started at theta = kept_alive_from for kept_alive_start_s, then lowered to theta; they end
  // once saltation has stopped, like the sweep's runs near the jump.
  for (double th : c.numbers("kept_alive"))
    runs.push_back(theta_run("kept_alive", th, c.scene.seed,
                             {"wind.start_shields = " + exact(c.number("kept_alive_from")),
                              "wind.start_s = " + exact(c.number("kept_alive_start_s")),
                              "scene.duration_s = " + exact(c.number("kept_alive_duration_s")),
                              "measure.stop_when_settled = true"}));
  // The same, with the wind lowered over kept_alive_ramp_s instead of at once.
  for (double th : c.numbers("kept_alive_ramped"))
    runs.push_back(theta_run("kept_alive_ramped", th, c.scene.seed,
                             {"wind.start_shields = " + exact(c.number("kept_alive_from")),
                              "wind.start_s = " + exact(c.number("kept_alive_start_s")),
                              "wind.start_ramp_s = " + exact(c.number("kept_alive_ramp_s")),
                              "scene.duration_s = " + exact(c.number("kept_alive_duration_s")),
                              "measure.stop_when_settled = true"}));
  return runs;
}

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  std::map<std::string, double> values;
  const Material& m = c.material();
  const double g = m.gravity, rho_a = m.air_density;
  // 1. Saturated flux per theta (figs. 4.11, 4.12); a run whose saltation stopped has q = 0.
  struct Point { double theta, u_star, q, error; bool sustained; };
  std::vector<Point> sweep;
  AtomicTextFile table(c.out / "saturated_flux.tsv");
  table.stream() << "# saturated flux: mean of 10 block means after the transient, error = their standard error; A = L_x L_z\n"
                 << "# theta\tu_star_m_s\tq_kg_m_s\terror_kg_m_s\tq_dimensionless\tsustained\tstopped_at_s\tcorrelation_time_s\treliable\n";
  for (const PlannedRun& r : runs) {
    if (r.kind != "sweep") continue;
    const double th = r.tag("theta"), u = m.shear_velocity_from_shields(th);
    const SaturatedFlux s = run_saturated_flux(r, c.number("transient_s"));
    const double q = kg_per_m_s(s.mean, m), e = kg_per_m_s(s.error, m);
    table.stream() << th << '\t' << u << '\t' << q << '\t' << e << '\t' << s.mean << '\t' << !r.stopped() << '\t'
                   << (r.stopped() ? r.record.scalar("stopped_since_s") : NAN) << '\t' << s.correlation_time << '\t'
                   << s.reliable << '\n';
    sweep.push_back({th, u, q, e, !r.stopped()});
    values["q_kg_m_s_theta_" + theta_tag(th)] = q, values["q_error_kg_m_s_theta_" + theta_tag(th)] = e;
    values["q_dimensionless_theta_" + theta_tag(th)] = s.mean;
  }
  table.commit();
  const JumpBracket jump = bracket_jump(runs);
  values["theta_lowest_sustained"] = jump.lowest_sustained, values["theta_highest_dead"] = jump.highest_dead;
  values["theta_c"] = jump.centre(), values["theta_c_bracket_halfwidth"] = 0.5 * (jump.lowest_sustained - jump.highest_dead);
  values["u_star_c_m_s"] = m.shear_velocity_from_shields(jump.centre());
  // The layer started by a stronger wind: where it dies once the wind is lowered (at once, or
  // over kept_alive_ramp_s), and its flux from 1 s after the lowering's end on.
  if (!c.numbers("kept_alive").empty()) {
    AtomicTextFile kept(c.out / "kept_alive.tsv");
    std::ostringstream how;  // the header in six digits, the table in full
    how << "# runs started at theta = " << c.number("kept_alive_from") << " for " << c.number("kept_alive_start_s")
        << " s, then lowered to theta over ramp_s; q from 1 s after the lowering on (10 block means), 0 once stopped\n";
    kept.stream() << how.str()
                  << "# theta\tu_star_m_s\tsustained\tstopped_at_s\tq_kg_m_s\terror_kg_m_s\tramp_s\n";
    for (const std::string kind : {"kept_alive", "kept_alive_ramped"}) {
      const double ramp = kind == "kept_alive" ? 0.0 : c.number("kept_alive_ramp_s");
      for (const PlannedRun& r : runs) {
        if (r.kind != kind) continue;
        const double th = r.tag("theta");
        const SaturatedFlux s = run_saturated_flux(r, c.number("kept_alive_start_s") + ramp + 1.0);
        kept.stream() << th << '\t' << m.shear_velocity_from_shields(th) << '\t' << !r.stopped() << '\t'
                      << (r.stopped() ? r.record.scalar("stopped_since_s") : NAN) << '\t' << kg_per_m_s(s.mean, m)
                      << '\t' << kg_per_m_s(s.error, m) << '\t' << ramp << '\n';
        values[kind + "_q_kg_m_s_theta_" + theta_tag(th)] = kg_per_m_s(s.mean, m);
      }
      if (c.numbers(kind).empty()) continue;
      const JumpBracket held = bracket_jump(runs, kind);
      values[kind + "_theta_lowest_sustained"] = held.lowest_sustained;
      values[kind + "_theta_highest_dead"] = held.highest_dead;
    }
    kept.commit();
  }

  // 2. The fits, weighted by the flux errors (at least 5% of q: the spread between presets, README).
  // Owen's law with A0 and u_tau free; the Shields form is the same law with u_tau fixed by
  // theta_t = 0.0073, so it fits A alone (README: why the thesis' 1.18 and 1.07 cannot both hold).
  std::vector<double> u, q, sigma;
  for (const Point& p : sweep)
    if (p.sustained) u.push_back(p.u_star), q.push_back(p.q), sigma.push_back(std::max(p.error, 0.05 * p.q));
  const auto owen = [&](double us, double a0, double u_tau) { return a0 * rho_a * us * us * us / g * (1.0 - u_tau / us); };
  const double u_t_thesis = m.shear_velocity_from_shields(0.0073);
  if (u.size() >= 3) {
    const FitResult f = fit(u, q, sigma, [&](double us, const std::vector<double>& p) { return owen(us, p[0], p[1]); },
                            {1.2, std::min(0.18, 0.9 * u.front())});
    values["owen_A0"] = f.parameters[0], values["owen_A0_error"] = f.errors[0];
    values["owen_u_tau_m_s"] = f.parameters[1], values["owen_u_tau_error_m_s"] = f.errors[1];
    values["owen_chi2_per_dof"] = f.dof ? f.chi2 / double(f.dof) : NAN, values["owen_fit_converged"] = f.converged;
    const FitResult s = fit(u, q, sigma, [&](double us, const std::vector<double>& p) { return owen(us, p[0], u_t_thesis); }, {1.0});
    values["shields_A"] = s.parameters[0], values["shields_A_error"] = s.errors[0];
    values["shields_chi2_per_dof"] = s.dof ? s.chi2 / double(s.dof) : NAN, values["shields_fit_converged"] = s.converged;
    if (!f.converged || !s.converged) std::cerr << "WARNING: a flux fit did not converge: its parameters are not estimates\n";
  }

  // 3. The saltation layer against theta (figs. 4.13, 4.14), 3D and 2D; profiles.tsv for the figures.
  AtomicTextFile prof(c.out / "profiles.tsv");
  prof.stream() << "# time-averaged slice profiles of the sustained sweep runs (3D, and the 2D case's at the theta compared);\n"
                << "# blocks separated by blank lines; concentration: grain mass over A x slice (2D: the feedback's slab)\n"
                << "# dimension\ttheta\ty_above_bed_D\tconcentration_kg_m3\tmean_vx_m_s\tflux_kg_m2_s\n";
  AtomicTextFile layers(c.out / "layers.tsv");
  layers.stream() << "# the saltation layer, more than 1 D above h0 (saltation_analysis.hpp): airborne load, its mean v_x, heights\n"
                  << "# dimension\ttheta\tload_kg_m2\tmean_vx_m_s\tflux_height_D\ttop_height_D\n";
  std::map<int, std::map<double, SaltationLayer>> layer;  // dimension -> theta -> layer
  for (const PlannedRun& r : runs) {
    if ((r.kind != "sweep" && r.kind != "sweep_2d") || r.stopped() || !r.record.has_table("profiles")) continue;
    const int dim = r.kind == "sweep_2d" ? 2 : 3;
    const double th = r.tag("theta");
    const SaltationLayer l = saltation_layer(r, m.diameter_mean_m);
    layer[dim][th] = l;
    layers.stream() << dim << '\t' << th << '\t' << l.load << '\t' << l.mean_vx << '\t' << l.flux_height << '\t' << l.top_height << '\n';
    const Table& t = r.record.table("profiles");
    for (std::size_t k = 0; k < t.rows(); ++k)
      prof.stream() << dim << '\t' << th << '\t' << t["y_D"][k] - r.record.scalar("bed_height_D") << '\t'
                    << t["concentration_kg_m3"][k] << '\t' << t["mean_vx_m_s"][k] << '\t' << t["flux_kg_m2_s"][k] << '\n';
    prof.stream() << "\n\n";
  }
  prof.commit(), layers.commit();
  std::vector<double> th, load, vx, top;
  for (const auto& [theta, l] : layer[3])
    if (std::isfinite(l.top_height)) th.push_back(theta), load.push_back(l.load), vx.push_back(l.mean_vx), top.push_back(l.top_height);
  report_growth(values, "airborne_load", th, load);
  report_growth(values, "airborne_mean_vx", th, vx);
  report_growth(values, "top_height", th, top);
  // "Lower heights, faster grains in 3D": at every theta run in both dimensions.
  int compared = 0, lower = 0, faster = 0;
  for (const auto& [theta, flat] : layer[2]) {
    if (!layer[3].count(theta)) continue;
    const SaltationLayer& deep = layer[3][theta];
    values["top_height_3d_over_2d_theta_" + theta_tag(theta)] = deep.top_height / flat.top_height;
    values["mean_vx_3d_over_2d_theta_" + theta_tag(theta)] = deep.mean_vx / flat.mean_vx;
    ++compared, lower += deep.top_height < flat.top_height, faster += deep.mean_vx > flat.mean_vx;
  }
  if (compared) values["lower_in_3d"] = lower == compared, values["faster_in_3d"] = faster == compared;
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"owen_fit_3d", "saturated flux in 3D, Owen's law and the jump (thesis ch. 4.2)", plan, analyse}, argc, argv);
}
