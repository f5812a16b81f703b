// The flux of a run split by height, as the thesis splits it (fig. 7.19, L4068-4093): sheet flow
// in the bed (y < h0), leapers in the soft bed (h0 <= y < h0 + h*) and saltons above it, from the
// time-averaged flux profile (core/wind/flux.hpp), kg/(m s). The split is by height, not by grain.
#pragma once

#include <map>
#include <string>

#include "run/run_record.hpp"

namespace saltation::cases {

struct FluxByHeight {
  double sheet = 0, leapers = 0, saltons = 0;
  double total() const { return sheet + leapers + saltons; }
};

// soft_bed_top_D: h*, D above h0 (hop_height_fits.hpp); diameter_m: D_mean, the unit of y_D.
inline FluxByHeight flux_by_height(const RunRecord& r, double soft_bed_top_D, double diameter_m) {
  const Table& t = r.table("profiles");
  const double h0 = r.scalar("bed_height_D"), dy_m = (t["y_D"][1] - t["y_D"][0]) * diameter_m;
  FluxByHeight f;
  for (std::size_t k = 0; k < t.rows(); ++k) {
    const double height = t["y_D"][k] - h0, q = t["flux_kg_m2_s"][k] * dy_m;
    (height < 0 ? f.sheet : height < soft_bed_top_D ? f.leapers : f.saltons) += q;
  }
  return f;
}

// The shares of fig. 7.19 as results: sheet_flux_share<at>, leaper_flux_share<at>,
// salton_flux_share<at> and salton_flux_share_largest<at> (1: the saltons carry the most).
inline void report_flux_by_height(std::map<std::string, double>& values, const std::string& at, const FluxByHeight& f) {
  values["sheet_flux_share" + at] = f.sheet / f.total(), values["leaper_flux_share" + at] = f.leapers / f.total();
  values["salton_flux_share" + at] = f.saltons / f.total();
  values["salton_flux_share_largest" + at] = f.saltons > f.leapers && f.saltons > f.sheet;
}

}  // namespace saltation::cases
