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
// The plan: the points of the preset's grids ([[<preset>.grid]] tables, cases/common/
// wind_turbulence_grid.hpp: u_star in m/s, or ratio to u*_t; dissipation <eps> in m^2/s^3, 0 for no
// tracer; restitution e; duration_s, the series' length; seeds, the tracers' seeds), each run once
// (a point in two grids is one run a seed, of the longer series). The analysis: every run's
// airborne flux series and its bursts, per point its runs of every seed pooled, its regime (none,
// intermittent, continuous), its saturated flux and the fits of its burst sizes and waiting times
// (cases/common/flux_bursts.hpp: the definition of a burst is the preset's burst_* keys); over the
// grids, whether the regimes and the flux rise with the wind and <eps>, and the window of <eps>
// with bursts (cases/common/regime_map.hpp). With the preset's laser sheet (laser_sheet,
// instrument_jumps_px), the wind tunnel's instrument on the same runs beside the detector
// (cases/common/instrument_bursts.hpp). `--help` lists the options (cases/common/case_runner.hpp).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "common/case_runner.hpp"
#include "common/flux_bursts.hpp"
#include "common/instrument_bursts.hpp"
#include "common/regime_map.hpp"
#include "common/saltation_analysis.hpp"
#include "common/wind_turbulence_grid.hpp"
#include "run/laser_sheet.hpp"

using namespace saltation;
using namespace saltation::cases;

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

std::map<std::string, double> analyse(const CaseContext& c, const std::vector<PlannedRun>& runs) {
  std::map<std::string, double> values;
  values["u_star_threshold_m_s"] = threshold_u_star(c);
  FluxBurstTables tables(c);
  // The tunnel's instrument on the runs the preset films (its laser_sheet, case_runner.hpp), in
  // blocks of 0.2 s for the correlation (docs/video_bursts.md: a few hops' time).
  std::optional<InstrumentComparison> instrument;
  if (const MeasureSetup::LaserSheet sheet = preset_laser_sheet(c); sheet.on())
    instrument.emplace(c.out, instrument_rules(c.numbers("instrument_jumps_px"), blank_frame(sheet).grey.size(), sheet.pixel_D),
                       c.number("transient_s"), std::max<std::size_t>(1, std::size_t(std::lround(0.2 / sheet.interval_s))),
                       tables.header());
  std::map<std::string, std::vector<std::string>> runs_of;  // a point's runs (seeds), by its tag
  std::vector<double> q;
  for (const PlannedRun& r : runs) {
    const FluxBursts& s = tables.add_run(r, q);
    const std::string point = r.label.substr(0, r.label.rfind("_seed"));  // the label is <tag>_seed<seed>
    runs_of[point].push_back(r.label);
    if (instrument) instrument->add(r.label, point, r.record, r.record.table("flux")["t_s"], q, s.bursts, values);
  }
  const std::vector<Grid> all = grids(c);
  std::map<std::string, const FluxBursts*> at;
  for (const Point& p : distinct_points(all)) at[p.tag()] = &tables.add_point(p.tag(), runs_of.at(p.tag()), values);
  regime_map(c, all, at, tables.header(), values);
  tables.commit();
  if (instrument) instrument->commit();
  return values;
}

}  // namespace

int main(int argc, char** argv) {
  return run_case({"intermittent_bursts", "saltation started by turbulent fluctuations alone: bursts (thesis ch. 6)", plan, analyse},
                  argc, argv);
}
