// Whether transport rises with the wind and the turbulence over a plan's grids (thesis ch. 6: no
// transport, then bursts, then a nearly continuous flux as u* or <eps> grows, figs. 6.1-6.6), and
// the map of the regimes (regime_map.tsv: per grid, its points' wind, <eps>, e, flux, time in
// bursts and regime, one block per grid). The values:
//   regime_monotone = 1 when, over every pair of points of one e (of any grids), the point with no
//     less wind and no less <eps> (no tracer counting as 0) is in no lower a regime;
//     regime_pairs_compared such pairs;
//   per grid and axis with more than one value (wind as ratio_ or u_star_, dissipation_,
//     restitution_; then the grid's name), at every value of the other axes:
//     regime_order_<axis>_<grid> = 1 when the regime never falls along it, flux_grows_with_<axis>_<grid>
//     = 1 when the flux at its last value is above the flux at its first;
//   per grid with more than one <eps>, at each of its winds (r<ratio> or u<u*>, then the grid):
//     burst_window_low_eps_ and burst_window_high_eps_, its lowest and highest intermittent <eps>.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "case_runner.hpp"
#include "flux_bursts.hpp"
#include "wind_turbulence_grid.hpp"

namespace saltation::cases {

// `at`: every point of the grids by its tag; `how` heads the map.
void regime_map(const CaseContext& c, const std::vector<Grid>& grids, const std::map<std::string, const FluxBursts*>& at,
                const std::string& how, std::map<std::string, double>& values);

}  // namespace saltation::cases
