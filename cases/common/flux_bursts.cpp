#include "flux_bursts.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "heavy_tail_fits.hpp"
#include "saltation_analysis.hpp"
#include "wind_turbulence_grid.hpp"

namespace saltation::cases {
namespace fs = std::filesystem;

FluxBurstTables::FluxBurstTables(const CaseContext& c)
    : c_(c),
      definition_{c.number("burst_level"), c.number("burst_min_duration_s"), c.number("burst_min_gap_s")},
      bounds_{c.number("regime_none_below"), c.number("regime_continuous_from")},
      transient_s_(c.number("transient_s")),
      fit_min_samples_(static_cast<std::size_t>(c.number("fit_min_samples"))),
      table_(c.out / "bursts.tsv"),
      events_(c.out / "burst_events.tsv"),
      fits_(c.out / "fits.tsv") {
  std::ostringstream how;
  how << "# a burst: q~ > " << definition_.level << " (q = " << kg_per_m_s(definition_.level, c.material())
      << " kg/(m s)) for at least " << definition_.min_duration_s << " s, dips shorter than " << definition_.min_gap_s
      << " s inside it; from t = " << transient_s_ << " s on; regime: none below " << bounds_.none_below
      << " of the time in bursts, continuous from " << bounds_.continuous_from << "; u*_t = " << threshold_u_star(c)
      << " m/s (theta_c = " << c.number("threshold_shields") << ", owen_fit_3d)\n";
  how_ = how.str();
  fs::create_directories(c.out / "series");
  table_.stream() << how_
                  << "# label\tu_star_m_s\tratio\tdissipation\trestitution\tq_kg_m_s\tactive_fraction\tregime\tbursts\t"
                     "mean_size_kg_m\tmean_duration_s\tmean_waiting_s\tobserved_s\n";
  events_.stream() << how_ << "# label\tstart_s\tend_s\tsize_kg_m\tpeak_kg_m_s\tcensored\n";
  fits_.stream() << "# maximum-likelihood fits on x >= xmin (xmin by the power law's KS rule, Clauset et al. 2009); "
                    "Vuong's z > 0 favours the power law; favoured at 5%\n"
                 << "# label\tquantity\tsamples\txmin\ttail_n\talpha\talpha_error\tks_power\tlambda\tlambda_error\tks_exp\t"
                    "log_ratio\tvuong_z\tp_value\tfavoured\n";
}

const FluxBursts& FluxBurstTables::add_run(const PlannedRun& r, std::vector<double>& q) {
  // The airborne flux: the bursts, the regime and the mean flux; the flux of all grains, which the
  // shaken bed swings about, only in the series file.
  const Material& m = c_.material();
  const Table& f = r.record.table("flux");
  if (std::find(f.names.begin(), f.names.end(), "q_above") == f.names.end())
    throw std::invalid_argument("run " + r.label + " has no airborne flux series: [measure] flux_above_bed_D must be set");
  const std::vector<double>& airborne = f["q_above"];
  q.resize(airborne.size());
  for (std::size_t k = 0; k < q.size(); ++k) q[k] = kg_per_m_s(airborne[k], m);
  BurstDefinition in_si = definition_;
  in_si.level = kg_per_m_s(definition_.level, m);
  FluxBursts s{find_bursts(f["t_s"], q, in_si, transient_s_, bounds_), 0.0, 0.0};
  s.q = s.bursts.mean_flux;
  // its standard error from block means (wind/flux.hpp), as the other cases' saturated flux
  s.q_error = kg_per_m_s(saturated_flux(f["t_s"], airborne, transient_s_).error, m);
  {
    AtomicTextFile series(c_.out / "series" / (r.label + ".tsv"));
    series.stream() << "# flux q(t) over A = L_x L_z of the grains more than " << c_.scene.measure.flux_above_bed_D
                    << " D above h0 (airborne) and of all grains, u* = " << r.tag("u_star") << " m/s (u*/u*_t = "
                    << r.tag("ratio") << "), <eps> = " << r.tag("dissipation") << " m^2/s^3, e = " << r.tag("restitution")
                    << ", seed " << r.tag("seed") << "; sampled every " << c_.scene.measure.flux_interval_s << " s\n"
                    << "# t_s\tq_airborne_kg_m_s\tq_all_kg_m_s\tq_airborne_dimensionless\n";
    for (std::size_t k = 0; k < q.size(); ++k)
      series.stream() << f["t_s"][k] << '\t' << q[k] << '\t' << kg_per_m_s(f["q"][k], m) << '\t' << airborne[k] << '\n';
    series.commit();
  }
  const BurstStatistics& b = s.bursts;
  table_.stream() << r.label << '\t' << r.tag("u_star") << '\t' << r.tag("ratio") << '\t' << r.tag("dissipation") << '\t'
                  << r.tag("restitution") << '\t' << s.q << '\t' << b.active_fraction << '\t' << regime_name(b.regime) << '\t'
                  << b.bursts.size() << '\t' << mean_of(b.sizes) << '\t' << mean_of(b.durations) << '\t'
                  << mean_of(b.waiting_times) << '\t' << b.observed_s << '\n';
  for (const Burst& e : b.bursts)
    events_.stream() << r.label << '\t' << e.start_s << '\t' << e.end_s << '\t' << e.size << '\t' << e.peak << '\t'
                     << e.censored << '\n';
  return runs_[r.label] = s;
}

const FluxBursts& FluxBurstTables::add_point(const std::string& tag, const std::vector<std::string>& labels,
                                             std::map<std::string, double>& values) {
  if (labels.empty()) throw std::invalid_argument("point " + tag + " has no runs");
  FluxBursts p = runs_.at(labels.front());
  if (labels.size() > 1) {
    // the flux the span-weighted mean of the runs' means, its error theirs combined as independent
    std::vector<const BurstStatistics*> series;
    for (const std::string& l : labels) series.push_back(&runs_.at(l).bursts);
    p = FluxBursts{pool_bursts(series, bounds_), 0.0, 0.0, int(labels.size())};
    p.q = p.bursts.mean_flux;
    double variance = 0.0;
    for (const std::string& l : labels) {
      const FluxBursts& m = runs_.at(l);
      variance += std::pow(m.bursts.observed_s / p.bursts.observed_s * m.q_error, 2);
    }
    p.q_error = std::sqrt(variance);
  }
  values["regime_" + tag] = double(p.bursts.regime);
  values["active_fraction_" + tag] = p.bursts.active_fraction;
  values["q_kg_m_s_" + tag] = p.q;
  values["q_error_kg_m_s_" + tag] = p.q_error;
  values["bursts_" + tag] = double(p.bursts.bursts.size());
  values["seeds_" + tag] = p.runs;
  fit_tails("size", tag, p.bursts.sizes, fit_min_samples_, fits_, values);
  fit_tails("waiting", tag, p.bursts.waiting_times, fit_min_samples_, fits_, values);
  return points_[tag] = p;
}

void FluxBurstTables::commit() { table_.commit(), events_.commit(), fits_.commit(); }

}  // namespace saltation::cases
