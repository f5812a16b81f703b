// A plan's grids over the wind, the turbulence and the restitution ([[<preset>.grid]] tables of a
// case's presets.toml): each a set of points (the wind as u* or as u*/u*_t, <eps>, e) with the
// series' length and the tracers' seeds of its runs; parsed once, with every bad value refused by
// name and range. u*/u*_t is to this model's threshold, the preset's threshold_shields.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "saltation_analysis.hpp"

namespace saltation::cases {

inline std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

// One point of a grid: the wind as u* (m/s) or as u*/u*_t, <eps> (0: no tracer), e.
struct Point {
  bool by_ratio = false;
  double wind = 0.0;  // u* in m/s, or the ratio
  double dissipation = 0.0, restitution = 0.0;
  // the name of the point in labels and result keys: u0.170_eps0.030_e0.65 or r0.85_eps0.030_e0.65
  std::string tag() const {
    return (by_ratio ? "r" + fixed(wind, 3) : "u" + fixed(wind, 3)) + "_eps" + fixed(dissipation, 4) + "_e" +
           fixed(restitution, 2);
  }
};

struct Grid {
  std::string name;
  bool by_ratio = false;
  std::vector<double> wind, dissipation, restitution;
  double duration_s = 0.0;  // the grid's series length; 0: the scene's
  std::vector<std::uint64_t> seeds;  // the tracers' seeds of every point (default: the scene's)
  std::vector<Point> points() const {
    std::vector<Point> p;
    for (double e : restitution)
      for (double eps : dissipation)
        for (double w : wind) p.push_back({by_ratio, w, eps, e});
    return p;
  }
};

inline std::vector<Grid> grids(const CaseContext& c) {
  std::vector<Grid> out;
  const auto* list = c.parameters["grid"].as_array();
  if (!list) throw std::invalid_argument("preset " + c.preset + " of " + c.case_name + ": needs [[" + c.preset + ".grid]] tables");
  for (const auto& node : *list) {
    const auto* t = node.as_table();
    const std::string where = "preset " + c.preset + " of " + c.case_name + ", a grid";
    if (!t) throw std::invalid_argument(where + ": must be a table");
    Grid g;
    g.name = (*t)["name"].value_or(std::string());
    if (g.name.empty()) throw std::invalid_argument(where + ": needs a name");
    g.by_ratio = t->contains("ratio");
    if (g.by_ratio == t->contains("u_star"))
      throw std::invalid_argument(where + " " + g.name + ": give either u_star (m/s) or ratio (u*/u*_t)");
    g.wind = numbers_in(*t, g.by_ratio ? "ratio" : "u_star", where + " " + g.name);
    g.dissipation = numbers_in(*t, "dissipation", where + " " + g.name);
    g.restitution = t->contains("restitution") ? numbers_in(*t, "restitution", where + " " + g.name)
                                               : std::vector<double>{c.scene.setup.contact.restitution_bed};
    if (t->contains("duration_s")) {
      g.duration_s = (*t)["duration_s"].value_or(-1.0);
      const double transient = c.number("transient_s");
      if (!(g.duration_s > transient && g.duration_s <= 1e4))
        throw std::invalid_argument(where + " " + g.name + ": duration_s " + exact(g.duration_s) + " outside (transient_s = " +
                                    exact(transient) + ", 1e4] s");
    }
    g.seeds = {c.scene.seed};
    if (t->contains("seeds")) {
      g.seeds.clear();
      for (double v : numbers_in(*t, "seeds", where + " " + g.name)) {
        if (!(v >= 0.0 && v <= 2147483647.0 && v == std::floor(v)))
          throw std::invalid_argument(where + " " + g.name + ": seed " + exact(v) + " is not an integer in 0 to 2147483647");
        g.seeds.push_back(static_cast<std::uint64_t>(v));
      }
    }
    for (double w : g.wind)
      if (!(w > 0.0 && w < 10.0)) throw std::invalid_argument(where + " " + g.name + ": wind " + exact(w) + " outside (0, 10)");
    for (double eps : g.dissipation)
      if (!(eps == 0.0 || (eps >= 1e-8 && eps <= 100.0)))
        throw std::invalid_argument(where + " " + g.name + ": dissipation " + exact(eps) + " is neither 0 (off) nor in 1e-8 to 100");
    out.push_back(g);
  }
  return out;
}

// The points of all grids, each once, in the order the grids first name them.
inline std::vector<Point> distinct_points(const std::vector<Grid>& all) {
  std::vector<Point> out;
  std::vector<std::string> tags;
  for (const Grid& g : all)
    for (const Point& p : g.points())
      if (std::find(tags.begin(), tags.end(), p.tag()) == tags.end()) tags.push_back(p.tag()), out.push_back(p);
  return out;
}

// u*_t of this model: owen_fit_3d's theta_c (its committed paper results, the centre of the bracket
// between the highest theta that died and the lowest that lived), as a shear velocity.
inline double threshold_u_star(const CaseContext& c) { return c.material().shear_velocity_from_shields(c.number("threshold_shields")); }
inline double u_star_of(const CaseContext& c, const Point& p) { return p.by_ratio ? p.wind * threshold_u_star(c) : p.wind; }

}  // namespace saltation::cases
