#include "regime_map.hpp"

#include <cmath>

#include "io/atomic_file.hpp"

namespace saltation::cases {

namespace {

// The order over every pair of points of one e; it holds for grids and for points of different
// grids alike.
void pairwise_order(const CaseContext& c, const std::vector<Grid>& grids, const std::map<std::string, const FluxBursts*>& at,
                    std::map<std::string, double>& values) {
  const std::vector<Point> points = distinct_points(grids);
  int pairs = 0, ordered = 0;
  for (const Point& a : points)
    for (const Point& b : points) {
      if (a.tag() == b.tag() || a.restitution != b.restitution) continue;
      if (!(u_star_of(c, a) <= u_star_of(c, b) && a.dissipation <= b.dissipation)) continue;
      ++pairs, ordered += at.at(a.tag())->bursts.regime <= at.at(b.tag())->bursts.regime;
    }
  values["regime_pairs_compared"] = pairs, values["regime_monotone"] = pairs > 0 && ordered == pairs;
}

// Along each axis of a grid with more than one value, at every value of the others.
void along_axes(const Grid& g, const std::map<std::string, const FluxBursts*>& at, std::map<std::string, double>& values) {
  const std::vector<Point> points = g.points();
  const auto along = [&](const std::string& axis, std::size_t n, auto vary) {
    if (n < 2) return;
    bool ordered = true, grows = true;
    for (const Point& base : points) {
      if (vary(base, 0).tag() != base.tag()) continue;  // each line once, from its first value
      for (std::size_t k = 1; k < n; ++k)
        ordered = ordered && at.at(vary(base, k).tag())->bursts.regime >= at.at(vary(base, k - 1).tag())->bursts.regime;
      grows = grows && at.at(vary(base, n - 1).tag())->q > at.at(base.tag())->q;
    }
    const std::string name = (axis == "wind" ? std::string(g.by_ratio ? "ratio" : "u_star") : axis) + "_" + g.name;
    values["regime_order_" + name] = ordered, values["flux_grows_with_" + name] = grows;
  };
  along("wind", g.wind.size(), [&](Point p, std::size_t k) { p.wind = g.wind[k]; return p; });
  along("dissipation", g.dissipation.size(), [&](Point p, std::size_t k) { p.dissipation = g.dissipation[k]; return p; });
  along("restitution", g.restitution.size(), [&](Point p, std::size_t k) { p.restitution = g.restitution[k]; return p; });
}

// The window of <eps> with bursts at each wind of the grid.
void burst_windows(const Grid& g, const std::map<std::string, const FluxBursts*>& at, std::map<std::string, double>& values) {
  if (g.dissipation.size() < 2) return;
  for (double w : g.wind) {
    double low = NAN, high = NAN;
    for (double eps : g.dissipation) {
      const Point p{g.by_ratio, w, eps, g.restitution.front()};
      if (at.at(p.tag())->bursts.regime != Regime::intermittent) continue;
      if (std::isnan(low)) low = eps;
      high = eps;
    }
    const std::string tag = (g.by_ratio ? "r" : "u") + fixed(w, 3) + "_" + g.name;
    values["burst_window_low_eps_" + tag] = low, values["burst_window_high_eps_" + tag] = high;
  }
}

}  // namespace

void regime_map(const CaseContext& c, const std::vector<Grid>& grids, const std::map<std::string, const FluxBursts*>& at,
                const std::string& how, std::map<std::string, double>& values) {
  pairwise_order(c, grids, at, values);
  AtomicTextFile map(c.out / "regime_map.tsv");
  map.stream() << how << "# grid\tu_star_m_s\tratio\tdissipation\trestitution\tq_kg_m_s\tactive_fraction\tregime\n";
  for (const Grid& g : grids) {
    for (const Point& p : g.points()) {
      const FluxBursts& s = *at.at(p.tag());
      const double u = u_star_of(c, p);
      map.stream() << g.name << '\t' << u << '\t' << u / threshold_u_star(c) << '\t' << p.dissipation << '\t' << p.restitution
                   << '\t' << s.q << '\t' << s.bursts.active_fraction << '\t' << regime_name(s.bursts.regime) << '\n';
    }
    map.stream() << "\n\n";
    along_axes(g, at, values);
    burst_windows(g, at, values);
  }
  map.commit();
}

}  // namespace saltation::cases
