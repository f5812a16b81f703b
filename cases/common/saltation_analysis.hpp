// What several saltation cases do with their runs: name a theta, bracket the jump between runs
// that died and runs that lived, the saturated flux of a run, a run's q~(t) as a file.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "fit.hpp"
#include "io/atomic_file.hpp"
#include "wind/flux.hpp"

namespace saltation::cases {

// A number as a setting's value, to 17 digits: it reads back as the same double.
inline std::string exact(double v) {
  std::ostringstream s;
  s << std::setprecision(17) << v;
  return s.str();
}

// theta as written in labels and result keys: three decimals, four when it needs them.
inline std::string theta_tag(double theta) {
  const bool fine = std::abs(theta * 1000.0 - std::round(theta * 1000.0)) > 1e-9;
  std::ostringstream s;
  s << std::fixed << std::setprecision(fine ? 4 : 3) << theta;
  return s.str();
}

// A run at a Shields number: its label is <kind>_theta<theta>_seed<seed>, its tags theta and seed.
inline PlannedRun theta_run(const std::string& kind, double theta, long seed, std::vector<std::string> settings = {}) {
  settings.insert(settings.begin(), {"wind.shields = " + exact(theta), "scene.seed = " + std::to_string(seed)});
  const std::string label = kind + "_theta" + theta_tag(theta) + "_seed" + std::to_string(seed);
  return {label, kind, {{"theta", theta}, {"seed", double(seed)}}, settings, {}, {}};
}

// A run of a saturated-flux sweep, as every saltation case plans it (so that cases share them):
// slice profiles averaged after the transient; a run that may die (near or below the jump) ends
// once saltation has stopped.
inline PlannedRun sweep_run(double theta, long seed, double transient_s, bool may_die, const std::string& scene_from = "") {
  PlannedRun r = theta_run("sweep", theta, seed,
                           {std::string("measure.stop_when_settled = ") + (may_die ? "true" : "false"),
                            "measure.profiles_from_s = " + exact(transient_s)});
  r.scene_from = scene_from;
  return r;
}

// The jump as a flux sweep brackets it: the lowest theta where saltation was sustained and the
// highest where it died (0 when none died). Its centre is the model's theta_c, model-free.
struct JumpBracket {
  double lowest_sustained = INFINITY, highest_dead = 0.0;
  double centre() const { return 0.5 * (lowest_sustained + highest_dead); }
};

inline JumpBracket bracket_jump(const std::vector<PlannedRun>& runs, const std::string& kind = "sweep") {
  JumpBracket b;
  for (const PlannedRun& r : runs) {
    if (r.kind != kind) continue;
    if (r.stopped()) b.highest_dead = std::max(b.highest_dead, r.tag("theta"));
    else b.lowest_sustained = std::min(b.lowest_sustained, r.tag("theta"));
  }
  return b;
}

// A flux in kg/(m s) from the dimensionless q~ a run's series holds: the inverse of
// wind/flux.hpp's dimensionless_flux, q = q~ rho_p sqrt((rho_p/rho_f - 1) g D) D.
inline double kg_per_m_s(double q_dimensionless, const Material& m) {
  return q_dimensionless * m.grain_density * std::sqrt(m.shields_scale() * m.diameter_mean_m * m.diameter_mean_m);
}

// The saturated flux of a run (wind/flux.hpp: block means after the transient); zero for a run
// whose saltation stopped: it has no stationary state to average.
inline SaturatedFlux run_saturated_flux(const PlannedRun& r, double transient_s) {
  if (r.stopped()) return SaturatedFlux{};
  const Table& f = r.record.table("flux");
  return saturated_flux(f["t_s"], f["q"], transient_s);
}

// The saltation layer of a run, from its time-averaged slice profiles (profiles_from_s on): what
// lies more than `above_D` above the mean bed height h0 (default 1 D, as the stop test of
// owen_fit_3d: below it the bed's loose top creeps, and near the jump its slow grains would
// outweigh the few in flight). load: airborne mass per bed area (kg/m^2), the integral of the
// concentration; flux: its integral of the flux density (kg/(m s)); mean_vx = flux / load, the
// mass-weighted v_x of the airborne grains (m/s); flux_height: the flux-weighted mean height above
// h0 and top_height: the height above h0 below which 99% of the layer's flux passes (D_mean), the
// "maximum height reached by the particles" of fig. 4.13 without the noise of the single highest
// grain. NaN when the run has no profiles or no flux above h0.
struct SaltationLayer {
  double load = NAN, flux = NAN, mean_vx = NAN, flux_height = NAN, top_height = NAN;
};

inline SaltationLayer saltation_layer(const PlannedRun& r, double diameter_m, double above_D = 1.0) {
  SaltationLayer l;
  if (!r.record.has_table("profiles") || r.record.table("profiles").rows() < 2) return l;
  const Table& t = r.record.table("profiles");
  const auto &y = t["y_D"], &c = t["concentration_kg_m3"], &f = t["flux_kg_m2_s"];
  const double h0 = r.record.scalar("bed_height_D"), dy = y[1] - y[0], dy_m = dy * diameter_m;
  double load = 0, flux = 0, moment = 0;
  for (std::size_t k = 0; k < t.rows(); ++k)
    if (y[k] > h0 + above_D) load += c[k] * dy_m, flux += f[k] * dy_m, moment += f[k] * dy_m * (y[k] - h0);
  if (!(flux > 0.0)) return l;
  l.load = load, l.flux = flux, l.mean_vx = flux / load, l.flux_height = moment / flux;
  double below = 0;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    if (y[k] <= h0 + above_D) continue;
    const double next = below + f[k] * dy_m;
    if (next >= 0.99 * flux) {  // linear within the slice [y - dy/2, y + dy/2)
      l.top_height = y[k] - 0.5 * dy - h0 + dy * (0.99 * flux - below) / (next - below);
      break;
    }
    below = next;
  }
  return l;
}

// The mean of a sample, NaN when it is empty (a run with no burst has no mean size).
inline double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? NAN : sum / double(v.size());
}

// The array of numbers `key` of a table of presets.toml (a grid's axis, say); std::invalid_argument
// naming `where` and the key when it is absent or holds anything else.
inline std::vector<double> numbers_in(const toml::table& t, const std::string& key, const std::string& where) {
  std::vector<double> v;
  const auto* a = t[key].as_array();
  if (!a) throw std::invalid_argument(where + ": '" + key + "' must be an array of numbers");
  for (const auto& x : *a) {
    const auto d = x.value<double>();
    if (!d) throw std::invalid_argument(where + ": '" + key + "' must hold numbers");
    v.push_back(*d);
  }
  return v;
}

inline double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// "Grows with theta": the least-squares slope of y against theta is positive by more than twice its
// standard error (from the scatter about the line: the layer's summaries carry no error bars).
// Writes <key>_slope, <key>_slope_error and <key>_grows_with_theta (1 or 0); nothing below three points.
inline void report_growth(std::map<std::string, double>& values, const std::string& key, const std::vector<double>& theta,
                          const std::vector<double>& y) {
  if (theta.size() < 3) return;
  const LineFit line = fit_line(theta, y);
  values[key + "_slope"] = line.slope, values[key + "_slope_error"] = line.slope_error;
  values[key + "_grows_with_theta"] = line.slope > 2.0 * line.slope_error ? 1.0 : 0.0;
}

// "Falls with x" (sign -1) or "rises with x" (sign +1): the least-squares slope of y against x has
// that sign by more than twice its standard error (from the scatter about the line). Writes
// `slope_key` and `test_key` (1 or 0); nothing below three points.
inline void report_trend(std::map<std::string, double>& values, const std::string& slope_key, const std::string& test_key,
                         const std::vector<double>& x, const std::vector<double>& y, double sign) {
  if (x.size() < 3) return;
  const LineFit line = fit_line(x, y);
  values[slope_key] = line.slope;
  values[test_key] = sign * line.slope > 2.0 * line.slope_error;
}

// A power law y = c x^n over the points with y > 0 (fit.hpp, fit_power_law): writes
// <name>_exponent<at>, <name>_exponent<at>_error and <name>_prefactor<at>; nothing below three points.
inline void report_power_law(std::map<std::string, double>& values, const std::string& name, const std::string& at,
                             const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> xs, ys;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (y[k] > 0) xs.push_back(x[k]), ys.push_back(y[k]);
  if (xs.size() < 3) return;
  const PowerLawFit law = fit_power_law(xs, ys);
  values[name + "_exponent" + at] = law.exponent, values[name + "_exponent" + at + "_error"] = law.exponent_error;
  values[name + "_prefactor" + at] = law.prefactor;
}

// A run's q~(t) as a two-column file.
inline void write_flux_series(const std::filesystem::path& file, const PlannedRun& r) {
  AtomicTextFile out(file);
  out.stream() << "# q~(t), theta = " << r.tag("theta") << " (" << r.kind << ", seed " << r.tag("seed")
               << ")\n# t_s\tq_dimensionless\n";
  const Table& f = r.record.table("flux");
  for (std::size_t k = 0; k < f.rows(); ++k) out.stream() << f["t_s"][k] << '\t' << f["q"][k] << '\n';
  out.commit();
}

// Heights above h0 (cm) where consecutive wind profiles cross: the Bagnold focus. Near the bed the
// stronger wind is slowed more by its denser saltation layer, higher up it is faster: two profiles
// cross once; take the first sign change of the difference above h0 + 1 D.
inline std::vector<double> crossing_heights(const std::vector<const PlannedRun*>& runs, double diameter_m) {
  std::vector<double> heights;
  for (std::size_t a = 0; a + 1 < runs.size(); ++a) {
    const Table &p = runs[a]->record.table("profiles"), &q = runs[a + 1]->record.table("profiles");
    const double h0 = 0.5 * (runs[a]->record.scalar("bed_height_D") + runs[a + 1]->record.scalar("bed_height_D"));
    const auto &y = p["y_D"], &u = p["wind_m_s"], &v = q["wind_m_s"];
    for (std::size_t k = 1; k < std::min(p.rows(), q.rows()); ++k) {
      if (y[k - 1] < h0 + 1.0) continue;
      const double d0 = u[k - 1] - v[k - 1], d1 = u[k] - v[k];
      if (d0 * d1 < 0.0) {
        heights.push_back((y[k - 1] + (y[k] - y[k - 1]) * d0 / (d0 - d1) - h0) * diameter_m * 100.0);
        break;
      }
    }
  }
  return heights;
}

}  // namespace saltation::cases
