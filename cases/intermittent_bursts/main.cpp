// intermittent_bursts: saltation started by the turbulent fluctuations alone, from a bed at rest
// with no trigger grains (thesis ch. 6, figs. 6.1-6.6; the bursts paper, Sci. Rep. 5, 11109).
//
// The 3D box of owen_fit_3d with e = 0.65, e_w = 0.5 and a tracer on every grain (scene.toml,
// docs/turbulence.md). The thesis: without fluctuations no transport below u* ~ 0.20 m/s; at
// <eps> = 0.03 a tiny flux at u* = 0.15, bursts at 0.16-0.18, a nearly continuous flux at 0.19
// (figs. 6.1-6.3) and at u* = 0.17 with <eps> = 0.05 (fig. 6.5); the flux grows with u*, <eps>
// (fig. 6.4) and e (fig. 6.6). This model's threshold lies higher (owen_fit_3d: theta_c ~ 0.0175,
// u*_t ~ 0.28 m/s against the thesis' 0.20), so every grid of the plan is run twice in the
// presets: at the thesis' u* and at the same ratios u*/u*_t to this model's threshold.
//
// The plan: the points of the preset's grids ([[<preset>.grid]] tables, grids.hpp: u_star in m/s, or ratio
// to u*_t; dissipation <eps> in m^2/s^3, 0 for no tracer; restitution e; duration_s, the series'
// length; seeds, the tracers' seeds), each run once (a point in two grids is one run a seed of
// either, of the longer series). The analysis: every run's flux series (series/<label>.tsv), its
// bursts (cases/common/bursts.hpp: the definition is the preset's burst_* keys); per point, its
// runs of every seed pooled (pool_bursts: independent series of one setting as one sample), the
// regime it is in (none, intermittent, continuous), the saturated flux, and for a point with enough
// bursts the exponential and power-law fits of its burst sizes and waiting times with Vuong's test
// (cases/common/heavy_tail_fits.hpp). Per grid: whether the regimes and the flux rise along each
// of its axes. With the preset's laser sheet (laser_sheet, instrument_jumps_px), the wind tunnel's
// instrument on the same runs beside the detector (cases/common/instrument_bursts.hpp). `--help`
// lists the options (cases/common/case_runner.hpp).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "common/bursts.hpp"
#include "common/case_runner.hpp"
#include "common/heavy_tail_fits.hpp"
#include "common/instrument_bursts.hpp"
#include "common/saltation_analysis.hpp"
#include "grids.hpp"
#include "run/laser_sheet.hpp"

using namespace saltation;
using namespace saltation::cases;
using namespace saltation::cases::intermittent_bursts;
namespace fs = std::filesystem;

namespace {

std::vector<PlannedRun> plan(const CaseContext& c, const std::vector<PlannedRun>&, int stage) {
  std::vector<PlannedRun> runs;
  if (stage > 0) return runs;
  // A point in several grids is one run a seed, as long as the longest of their series: a grid of
  // long series or of more seeds for the burst statistics lengthens or repeats the same point of a
  // map instead of adding one beside it.
  const std::vector<Grid> all = grids(c);
  std::map<std::string, double> series_s;
  for (const Grid& g : all)
    for (const Point& p : g.points()) {
      double& s = series_s[p.tag()];
      s = std::max(s, g.duration_s > 0.0 ? g.duration_s : c.scene.duration_s);
    }
  std::set<std::string> seen;
  for (const Grid& g : all)
    for (const Point& p : g.points())
      for (const std::uint64_t seed : g.seeds) {
        const std::string label = p.tag() + "_seed" + std::to_string(seed);
        if (!seen.insert(label).second) continue;
        const double u = u_star_of(c, p);
        PlannedRun r{label, "flux", {{"u_star", u}, {"dissipation", p.dissipation}, {"restitution", p.restitution},
                                     {"ratio", u / threshold_u_star(c)}, {"seed", double(seed)}}, {}, {}, {}};
        r.settings = {"wind.shear_velocity_m_s = " + exact(u), "scene.seed = " + std::to_string(seed)};
        if (p.dissipation > 0.0) r.settings.push_back("turbulence.dissipation = " + exact(p.dissipation));
        if (p.restitution != c.scene.setup.contact.restitution_bed) r.settings.push_back("contact.restitution = " + exact(p.restitution));
        if (const double s = series_s.at(p.tag()); s != c.scene.duration_s) r.settings.push_back("scene.duration_s = " + exact(s));
        runs.push_back(r);
      }
  return runs;
}

double kg_per_m_s(double q_dimensionless, const Material& m) {
  return q_dimensionless * m.grain_density * std::sqrt(m.shields_scale() * m.diameter_mean_m * m.diameter_mean_m);
}

struct Measured {
  BurstStatistics bursts;
  double q = 0.0, q_error = 0.0;  // time mean after the transient and its block standard error, kg/(m s)
  int runs = 1;                   // the seeds pooled
};

// The runs of one point (its seeds) as one sample: the bursts pooled (pool_bursts), the flux the
// span-weighted mean of the runs' means, its error theirs combined as independent.
Measured pooled(const std::vector<const Measured*>& of_point, const RegimeBounds& bounds) {
  if (of_point.size() == 1) return *of_point.front();
  std::vector<const BurstStatistics*> series;
  for (const Measured* m : of_point) series.push_back(&m->bursts);
  Measured p{pool_bursts(series, bounds), 0.0, 0.0, int(of_point.size())};
  p.q = p.bursts.mean_flux;
  double variance = 0.0;
  for (const Measured* m : of_point) variance += std::pow(m->bursts.observed_s / p.bursts.observed_s * m->q_error, 2);
  p.q_error = std::sqrt(variance);
  return p;
}

// A point's tag from a run's label (<tag>_seed<seed>).
std::string point_of(const std::string& label) { return label.substr(0, label.rfind("_seed")); }

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  std::map<std::string, double> values;
  const Material& m = c.material();
  const double transient = c.number("transient_s");
  BurstDefinition def{c.number("burst_level"), c.number("burst_min_duration_s"), c.number("burst_min_gap_s")};
  const RegimeBounds bounds{c.number("regime_none_below"), c.number("regime_continuous_from")};
  const auto min_fit = static_cast<std::size_t>(c.number("fit_min_samples"));
  values["u_star_threshold_m_s"] = threshold_u_star(c);

  std::map<std::string, Measured> by_label;
  fs::create_directories(c.out / "series");
  AtomicTextFile table(c.out / "bursts.tsv"), events(c.out / "burst_events.tsv"), fits(c.out / "fits.tsv");
  std::ostringstream how;
  how << "# a burst: q~ > " << def.level << " (q = " << kg_per_m_s(def.level, m) << " kg/(m s)) for at least "
      << def.min_duration_s << " s, dips shorter than " << def.min_gap_s << " s inside it; from t = " << transient
      << " s on; regime: none below " << bounds.none_below << " of the time in bursts, continuous from "
      << bounds.continuous_from << "; u*_t = " << threshold_u_star(c) << " m/s (theta_c = " << c.number("threshold_shields")
      << ", owen_fit_3d)\n";
  table.stream() << how.str()
                 << "# label\tu_star_m_s\tratio\tdissipation\trestitution\tq_kg_m_s\tactive_fraction\tregime\tbursts\t"
                    "mean_size_kg_m\tmean_duration_s\tmean_waiting_s\tobserved_s\n";
  events.stream() << how.str() << "# label\tstart_s\tend_s\tsize_kg_m\tpeak_kg_m_s\tcensored\n";
  fits.stream() << "# maximum-likelihood fits on x >= xmin (xmin by the power law's KS rule, Clauset et al. 2009); "
                   "Vuong's z > 0 favours the power law; favoured at 5%\n"
                << "# label\tquantity\tsamples\txmin\ttail_n\talpha\talpha_error\tks_power\tlambda\tlambda_error\tks_exp\t"
                   "log_ratio\tvuong_z\tp_value\tfavoured\n";
  // The tunnel's instrument on the runs the preset films (its laser_sheet, case_runner.hpp), in
  // blocks of 0.2 s for the correlation (docs/video_bursts.md: a few hops' time).
  std::optional<InstrumentComparison> instrument;
  if (const MeasureSetup::LaserSheet sheet = preset_laser_sheet(c); sheet.on())
    instrument.emplace(c.out, instrument_rules(c.numbers("instrument_jumps_px"), blank_frame(sheet).grey.size(), sheet.pixel_D),
                       transient, std::max<std::size_t>(1, std::size_t(std::lround(0.2 / sheet.interval_s))), how.str());
  for (const PlannedRun& r : runs) {
    // The airborne flux (more than flux_above_bed_D above h0, scene.toml): the bursts, the regime and
    // the mean flux; the flux of all grains, which the shaken bed swings about, only in the series file.
    const Table& f = r.record.table("flux");
    if (std::find(f.names.begin(), f.names.end(), "q_above") == f.names.end())
      throw std::invalid_argument("run " + r.label + " has no airborne flux series: [measure] flux_above_bed_D must be set");
    const std::vector<double>& airborne = f["q_above"];
    std::vector<double> q(airborne.size());
    for (std::size_t k = 0; k < q.size(); ++k) q[k] = kg_per_m_s(airborne[k], m);
    BurstDefinition in_si = def;
    in_si.level = kg_per_m_s(def.level, m);
    Measured s{find_bursts(f["t_s"], q, in_si, transient, bounds), 0.0, 0.0};
    s.q = s.bursts.mean_flux;
    // its standard error from block means (wind/flux.hpp), as the other cases' saturated flux
    s.q_error = kg_per_m_s(saturated_flux(f["t_s"], airborne, transient).error, m);
    {
      AtomicTextFile series(c.out / "series" / (r.label + ".tsv"));
      series.stream() << "# flux q(t) over A = L_x L_z of the grains more than " << c.scene.measure.flux_above_bed_D
                      << " D above h0 (airborne) and of all grains, u* = " << r.tag("u_star") << " m/s (u*/u*_t = "
                      << r.tag("ratio") << "), <eps> = " << r.tag("dissipation") << " m^2/s^3, e = " << r.tag("restitution")
                      << ", seed " << r.tag("seed") << "; sampled every " << c.scene.measure.flux_interval_s << " s\n"
                      << "# t_s\tq_airborne_kg_m_s\tq_all_kg_m_s\tq_airborne_dimensionless\n";
      for (std::size_t k = 0; k < q.size(); ++k)
        series.stream() << f["t_s"][k] << '\t' << q[k] << '\t' << kg_per_m_s(f["q"][k], m) << '\t' << airborne[k] << '\n';
      series.commit();
    }
    const BurstStatistics& b = s.bursts;
    table.stream() << r.label << '\t' << r.tag("u_star") << '\t' << r.tag("ratio") << '\t' << r.tag("dissipation") << '\t'
                   << r.tag("restitution") << '\t' << s.q << '\t' << b.active_fraction << '\t' << regime_name(b.regime) << '\t'
                   << b.bursts.size() << '\t' << mean_of(b.sizes) << '\t' << mean_of(b.durations) << '\t' << mean_of(b.waiting_times)
                   << '\t' << b.observed_s << '\n';
    for (const Burst& e : b.bursts)
      events.stream() << r.label << '\t' << e.start_s << '\t' << e.end_s << '\t' << e.size << '\t' << e.peak << '\t'
                      << e.censored << '\n';
    by_label[r.label] = s;
    if (instrument) instrument->add(r.label, point_of(r.label), r.record, f["t_s"], q, b, values);
  }
  // Every point's runs (seeds) pooled, and the point's settings (its first run's tags).
  std::map<std::string, Measured> by_point;
  std::map<std::string, const PlannedRun*> setting_of;
  {
    std::map<std::string, std::vector<const Measured*>> of_point;
    for (const PlannedRun& r : runs) {
      of_point[point_of(r.label)].push_back(&by_label.at(r.label));
      setting_of.emplace(point_of(r.label), &r);
    }
    for (const auto& [tag, measured] : of_point) by_point[tag] = pooled(measured, bounds);
  }

  // The order over every pair of points of one e: a point with no less wind and no less <eps> (no
  // tracer counting as 0) than another is in no lower a regime (regime_monotone = 1), over
  // regime_pairs_compared such pairs. It holds for grids and for points of different grids alike.
  {
    int pairs = 0, ordered = 0;
    for (const auto& [tag_a, a] : setting_of)
      for (const auto& [tag_b, b] : setting_of) {
        if (tag_a == tag_b || a->tag("restitution") != b->tag("restitution")) continue;
        if (!(a->tag("u_star") <= b->tag("u_star") && a->tag("dissipation") <= b->tag("dissipation"))) continue;
        ++pairs, ordered += by_point.at(tag_a).bursts.regime <= by_point.at(tag_b).bursts.regime;
      }
    values["regime_pairs_compared"] = pairs, values["regime_monotone"] = pairs > 0 && ordered == pairs;
  }

  // Per grid point: its values under the grid's own naming; per grid: the order along its axes.
  std::set<std::string> reported;
  AtomicTextFile map(c.out / "regime_map.tsv");
  map.stream() << how.str() << "# grid\tu_star_m_s\tratio\tdissipation\trestitution\tq_kg_m_s\tactive_fraction\tregime\n";
  for (const Grid& g : grids(c)) {
    const std::vector<Point> points = g.points();
    std::map<std::string, const Measured*> at;
    for (const Point& p : points) {
      const std::string tag = p.tag();
      const Measured& s = by_point.at(tag);
      at[tag] = &s;
      const double u = u_star_of(c, p);
      map.stream() << g.name << '\t' << u << '\t' << u / threshold_u_star(c) << '\t' << p.dissipation << '\t' << p.restitution
                   << '\t' << s.q << '\t' << s.bursts.active_fraction << '\t' << regime_name(s.bursts.regime) << '\n';
      if (!reported.insert(tag).second) continue;
      values["regime_" + tag] = double(s.bursts.regime);
      values["active_fraction_" + tag] = s.bursts.active_fraction;
      values["q_kg_m_s_" + tag] = s.q;
      values["q_error_kg_m_s_" + tag] = s.q_error;
      values["bursts_" + tag] = double(s.bursts.bursts.size());
      values["seeds_" + tag] = s.runs;
      fit_tails("size", tag, s.bursts.sizes, min_fit, fits, values);
      fit_tails("waiting", tag, s.bursts.waiting_times, min_fit, fits, values);
    }
    map.stream() << "\n\n";
    // Along each axis with more than one value, at every value of the others: the regime never falls
    // (regime_order_<axis>_<grid> = 1) and the flux at the last value is above the flux at the first
    // (flux_grows_with_<axis>_<grid> = 1).
    const auto along = [&](const std::string& axis, auto vary) {
      const std::size_t n = axis == "wind" ? g.wind.size() : axis == "dissipation" ? g.dissipation.size() : g.restitution.size();
      if (n < 2) return;
      bool ordered = true, grows = true;
      for (const Point& base : points) {
        if (vary(base, 0).tag() != base.tag()) continue;  // each line once, from its first value
        for (std::size_t k = 1; k < n; ++k)
          ordered = ordered && at[vary(base, k).tag()]->bursts.regime >= at[vary(base, k - 1).tag()]->bursts.regime;
        grows = grows && at[vary(base, n - 1).tag()]->q > at[base.tag()]->q;
      }
      const std::string name = (axis == "wind" ? std::string(g.by_ratio ? "ratio" : "u_star") : axis) + "_" + g.name;
      values["regime_order_" + name] = ordered, values["flux_grows_with_" + name] = grows;
    };
    along("wind", [&](Point p, std::size_t k) { p.wind = g.wind[k]; return p; });
    along("dissipation", [&](Point p, std::size_t k) { p.dissipation = g.dissipation[k]; return p; });
    along("restitution", [&](Point p, std::size_t k) { p.restitution = g.restitution[k]; return p; });
    // The window of <eps> with bursts at each wind of the grid: its lowest and highest intermittent <eps>.
    if (g.dissipation.size() > 1)
      for (double w : g.wind) {
        double low = NAN, high = NAN;
        for (double eps : g.dissipation) {
          const Point p{g.by_ratio, w, eps, g.restitution.front()};
          if (at[p.tag()]->bursts.regime != Regime::intermittent) continue;
          if (std::isnan(low)) low = eps;
          high = eps;
        }
        const std::string tag = (g.by_ratio ? "r" : "u") + fixed(w, 3) + "_" + g.name;
        values["burst_window_low_eps_" + tag] = low, values["burst_window_high_eps_" + tag] = high;
      }
  }
  table.commit(), events.commit(), fits.commit(), map.commit();
  if (instrument) instrument->commit();
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"intermittent_bursts", "saltation started by turbulent fluctuations alone: bursts (thesis ch. 6)", plan, analyse},
                  argc, argv);
}
