// rescaling_2d_3d: the factors that map 2D saltation onto 3D (thesis figs. 4.15-4.17).
//
// The thesis finds that at theta = 0.44 (e = 0.7) the 2D concentration profile times 0.62 and the
// 2D <v_x> profile over 0.79 fall on the 3D ones (fig. 4.15), and that the saturated flux curves
// of 2D and 3D collapse after a rescaling by 0.82, for e = 0.6, 0.7 and 0.8 (figs. 4.16, 4.17).
// Its text says the 2D flux is scaled, its caption that theta is scaled by 1/0.82: both readings
// are fitted here and compared. The runs are the two other cases' own (owen_fit_3d for 3D,
// jump_metastability_2d for 2D, each under the same preset), so that they are shared; the 2D ones
// are also run with the sphere mass (MODEL.md §1), and every factor is given under both masses.
// `--help` lists the options (cases/common/case_runner.hpp).
#include <iostream>
#include <map>
#include <sstream>

#include "common/case_runner.hpp"
#include "common/fit.hpp"
#include "common/saltation_analysis.hpp"

using namespace saltation;
using namespace saltation::cases;

namespace {

const std::string deep = "owen_fit_3d", flat = "jump_metastability_2d";
const std::vector<std::string> masses = {"disk", "sphere"};

// e as written in labels and result keys: 0.7, 0.75.
std::string e_tag(double e) {
  std::ostringstream s;
  s << e;
  return s.str();
}

// A sweep run of case `of` at theta with restitution e (and, in 2D, a grain mass), as that case
// plans its own sweep, so that the one at the case's own e and mass is the very run it keeps.
PlannedRun run(const CaseContext& c, const std::string& of, double theta, double e, const std::string& mass) {
  const CaseContext& home = c.of(of);
  PlannedRun r = sweep_run(theta, home.scene.seed, home.number("transient_s"), theta < home.number("may_die_below"), of);
  r.settings.push_back("contact.restitution = " + exact(e));
  if (of == flat) r.settings.push_back("material.grain_mass = \"" + mass + "\"");
  r.kind = of == deep ? "3d" : "2d_" + mass;
  r.label = r.kind + "_e" + e_tag(e) + "_" + r.label;
  r.tags["e"] = e;
  return r;
}

std::vector<PlannedRun> plan(const CaseContext& c, const std::vector<PlannedRun>&, int stage) {
  std::vector<PlannedRun> runs;
  if (stage > 0) return runs;
  // The 2D curve spans the 3D one and more: the caption's reading compares q~_3D(theta) with
  // q~_2D(k theta), so the 2D curve must reach k theta for every 3D theta.
  const auto with = [](std::vector<double> v, double x) {
    if (std::find(v.begin(), v.end(), x) == v.end()) v.push_back(x);
    return v;
  };
  const std::vector<double> deep_theta = with(c.numbers("flux_theta"), c.number("profile_theta"));
  std::vector<double> flat_theta = deep_theta;
  for (double th : c.numbers("flux_theta_2d")) flat_theta = with(flat_theta, th);
  for (double e : c.numbers("restitution")) {
    for (double th : deep_theta) runs.push_back(run(c, deep, th, e, ""));
    for (double th : flat_theta)
      for (const std::string& mass : masses)
        if (mass == "disk" || e == c.number("profile_restitution")) runs.push_back(run(c, flat, th, e, mass));
  }
  return runs;
}

// The factor k that best maps `from` onto `to` in log space: ln k = mean of ln(to/from) over the
// points where both are positive; its error from their scatter (neighbouring slices are
// correlated, so this is a lower bound). The profiles span decades: a fit in log space weighs
// every height alike, as the thesis' log plots do.
struct Factor { double value = NAN, error = NAN; std::size_t points = 0; };
Factor log_ratio(const std::vector<double>& from, const std::vector<double>& to) {
  std::vector<double> r;
  for (std::size_t k = 0; k < from.size(); ++k)
    if (from[k] > 0 && to[k] > 0) r.push_back(std::log(to[k] / from[k]));
  if (r.size() < 3) return {};
  double mean = 0, var = 0;
  for (double v : r) mean += v;
  mean /= double(r.size());
  for (double v : r) var += (v - mean) * (v - mean);
  const double error = std::sqrt(var / double(r.size() - 1) / double(r.size()));
  return {std::exp(mean), std::exp(mean) * error, r.size()};
}

// A profile column as a function of the height above h0, on the run's slices.
std::vector<double> column(const PlannedRun& r, const std::string& name, std::vector<double>* above = nullptr) {
  const Table& t = r.record.table("profiles");
  if (above) {
    above->clear();
    for (double y : t["y_D"]) above->push_back(y - r.record.scalar("bed_height_D"));
  }
  return t[name];
}

// q~ of the 2D curve at theta, linear in log q~ against log theta between its points (NaN outside).
double interpolate(const std::map<double, double>& curve, double theta) {
  auto hi = curve.lower_bound(theta);
  if (hi == curve.end() || (hi == curve.begin() && hi->first != theta)) return NAN;
  if (hi->first == theta) return hi->second;
  auto lo = std::prev(hi);
  const double w = std::log(theta / lo->first) / std::log(hi->first / lo->first);
  return std::exp((1 - w) * std::log(lo->second) + w * std::log(hi->second));
}

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  std::map<std::string, double> values;
  const double profile_theta = c.number("profile_theta"), e_profile = c.number("profile_restitution");
  const double from_theta = c.number("collapse_from_theta");
  // Saturated fluxes: kind -> e -> theta -> (q~, error); only sustained runs.
  std::map<std::string, std::map<double, std::map<double, std::pair<double, double>>>> curves;
  AtomicTextFile table(c.out / "saturated_flux.tsv");
  table.stream() << "# saturated flux q~ of every run (2D: A = L_x W, MODEL.md §5)\n# kind\te\ttheta\tq\terror\tsustained\n";
  const PlannedRun *profile_3d = nullptr;
  std::map<std::string, const PlannedRun*> profile_2d;
  for (const PlannedRun& r : runs) {
    const std::string transient_of = r.kind == "3d" ? deep : flat;
    const SaturatedFlux s = run_saturated_flux(r, c.of(transient_of).number("transient_s"));
    const double e = r.tag("e"), th = r.tag("theta");
    table.stream() << r.kind << '\t' << e << '\t' << th << '\t' << s.mean << '\t' << s.error << '\t' << !r.stopped() << '\n';
    if (!r.stopped()) curves[r.kind][e][th] = {s.mean, s.error};
    if (th == profile_theta && e == e_profile && !r.stopped()) (r.kind == "3d" ? profile_3d : profile_2d[r.kind.substr(3)]) = &r;
  }
  table.commit();

  for (const std::string& mass : masses) {
    const std::string suffix = mass == "disk" ? "" : "_sphere_mass";
    // 1. Profiles at theta = profile_theta (fig. 4.15), from 5 D above h0 (above the bed's dense
    // top, where the concentration is not the saltation layer's) to the 2D layer's top height.
    if (profile_3d && profile_2d.count(mass)) {
      const PlannedRun& r2 = *profile_2d[mass];
      std::vector<double> y3, y2;
      const auto c3 = column(*profile_3d, "concentration_kg_m3", &y3), c2 = column(r2, "concentration_kg_m3", &y2);
      const auto v3 = column(*profile_3d, "mean_vx_m_s"), v2 = column(r2, "mean_vx_m_s");
      const double top = saltation_layer(r2, c.material().diameter_mean_m).top_height;
      // Both on the same slices above h0: the 3D slice nearest to each 2D height.
      std::vector<double> cf, ct, vf, vt;
      for (std::size_t k = 0; k < y2.size(); ++k) {
        if (y2[k] < 5.0 || y2[k] > top) continue;
        const auto j = static_cast<std::size_t>(std::lower_bound(y3.begin(), y3.end(), y2[k]) - y3.begin());
        if (j >= y3.size()) break;
        cf.push_back(c2[k]), ct.push_back(c3[j]), vf.push_back(v2[k]), vt.push_back(v3[j]);
      }
      const Factor fc = log_ratio(cf, ct), fv = log_ratio(vt, vf);  // c3 = k c2; v3 = v2 / k
      values["concentration_factor" + suffix] = fc.value, values["concentration_factor_error" + suffix] = fc.error;
      values["mean_vx_factor" + suffix] = fv.value, values["mean_vx_factor_error" + suffix] = fv.error;
      values["profile_fit_top_D" + suffix] = top, values["profile_fit_points" + suffix] = double(fc.points);
    }
    // 2. The flux curves (figs. 4.16, 4.17) for each e, from collapse_from_theta on. Reading (a),
    // the text: q3(theta) = k q2(theta), k by weighted least squares at the theta run in both.
    // Reading (b), the caption: q3(theta) = q2(k theta), with q2 interpolated, k by a scan.
    for (const auto& [e, q3] : curves["3d"]) {
      const auto& q2 = curves["2d_" + mass][e];
      if (q2.empty()) continue;
      const std::string at = "_e" + e_tag(e) + suffix;
      std::vector<double> index, ratio_y, ratio_sigma;
      for (const auto& [th, p] : q3)
        if (th >= from_theta && q2.count(th)) {
          const auto [f, fe] = q2.at(th);
          index.push_back(double(index.size())), ratio_y.push_back(p.first / f);
          ratio_sigma.push_back(std::hypot(std::max(p.second, 0.05 * p.first) / f, p.first * std::max(fe, 0.05 * f) / (f * f)));
        }
      if (index.size() >= 2) {
        const FitResult a = fit(index, ratio_y, ratio_sigma, [](double, const std::vector<double>& k) { return k[0]; }, {1.0});
        values["flux_factor" + at] = a.parameters[0], values["flux_factor_error" + at] = a.errors[0];
        values["flux_factor_chi2_per_dof" + at] = a.dof ? a.chi2 / double(a.dof) : NAN;
      }
      std::map<double, double> curve;
      for (const auto& [th, p] : q2) curve[th] = p.first;
      // chi2 of every 3D point from collapse_from_theta on; infinite where the 2D curve does not
      // reach k theta for all of them (the same points for every k, so that chi2 compares).
      std::size_t points = 0;
      auto chi2_at = [&](double k) {
        double chi2 = 0;
        points = 0;
        for (const auto& [th, p] : q3) {
          if (th < from_theta) continue;
          const double model = interpolate(curve, k * th), sigma = std::max(p.second, 0.05 * p.first);
          if (!std::isfinite(model)) return double(INFINITY);
          chi2 += (p.first - model) * (p.first - model) / (sigma * sigma), ++points;
        }
        return points >= 2 ? chi2 : double(INFINITY);
      };
      double best_k = NAN, best = INFINITY;
      const double step = 0.001;  // fine against the error found below
      for (double k = 0.3; k <= 2.0; k += step)
        if (const double chi2 = chi2_at(k); chi2 < best) best = chi2, best_k = k;
      if (std::isfinite(best_k)) {
        double lo = best_k, hi = best_k;  // Delta chi2 = 1 (INFINITY beyond the reach of the 2D curve)
        while (chi2_at(lo - step) - best < 1.0) lo -= step;
        while (chi2_at(hi + step) - best < 1.0) hi += step;
        chi2_at(best_k);
        values["theta_factor" + at] = best_k, values["theta_factor_error" + at] = 0.5 * (hi - lo);
        values["theta_factor_chi2_per_dof" + at] = best / double(points - 1);
        values["theta_factor_points" + at] = double(points);
        // The best k at the end of the 2D curve's reach is a bound, not a minimum.
        values["theta_factor_at_reach" + at] = !std::isfinite(chi2_at(best_k - step)) || !std::isfinite(chi2_at(best_k + step));
      }
      if (values.count("flux_factor_chi2_per_dof" + at) && values.count("theta_factor_chi2_per_dof" + at))
        values["theta_reading_collapses_better" + at] =
            values["theta_factor_chi2_per_dof" + at] < values["flux_factor_chi2_per_dof" + at];
    }
  }
  // Profiles for the figure: theta, e = profile values; 3D and each 2D mass, one block each.
  AtomicTextFile prof(c.out / "profiles.tsv");
  prof.stream() << "# profiles at theta = " << profile_theta << ", e = " << e_profile
                << "; concentration: grain mass over A x slice (2D: the feedback's slab)\n# kind\ty_above_bed_D\tconcentration_kg_m3\tmean_vx_m_s\n";
  std::vector<std::pair<std::string, const PlannedRun*>> blocks = {{"3d", profile_3d}};
  for (const auto& [mass, r] : profile_2d) blocks.push_back({"2d_" + mass, r});
  for (const auto& [kind, r] : blocks) {
    if (!r) continue;
    std::vector<double> y;
    const auto conc = column(*r, "concentration_kg_m3", &y), vx = column(*r, "mean_vx_m_s");
    for (std::size_t k = 0; k < y.size(); ++k) prof.stream() << kind << '\t' << y[k] << '\t' << conc[k] << '\t' << vx[k] << '\n';
    prof.stream() << "\n\n";
  }
  prof.commit();
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  Case c{"rescaling_2d_3d", "the factors that map 2D saltation onto 3D (thesis figs. 4.15-4.17)", plan, analyse};
  c.scene_from = deep;
  return run_case(c, argc, argv);
}
