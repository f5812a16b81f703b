// One wind-driven run as the thesis cases need it: a bed, a wind of given theta, optional trigger,
// perturbation and lift, the flux sampled in time, profiles averaged over the stationary part,
// and, if asked, a stop as soon as saltation has died.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "bed_excitation.hpp"
#include "simulation.hpp"
#include "units.hpp"
#include "wind/flux.hpp"
#include "wind/wind_field.hpp"

namespace saltation::cases {

struct SaltationRunSetup {
  Material material;
  SimulationSetup setup;
  WindSetup wind;
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double sample_interval_s = 0.01;       // q(t) sampling
  std::optional<Trigger> trigger = Trigger{};
  std::optional<Perturbation> perturbation;
  bool stop_when_settled = false;        // end the run once saltation has stopped (settling times)
  double profile_from_s = -1.0;          // average profiles from this time on (< 0: no profiles)
  double profile_interval_s = 0.05;
  double slice_D = 1.0;
  double flux_area_D2 = 0.0;             // 0: the box's bed area
};

struct SaltationRunResult {
  std::vector<double> t_s, flux;         // dimensionless flux q~(t)
  bool stopped = false;
  double stopped_since_s = 0.0;          // when the flux fell below the floor for good
  SliceProfiles profiles;                // averaged (empty without profile_from_s)
  double bed_height_D = 0.0;             // h0, averaged with the profiles (else the last value)
  double max_overlap = 0.0;              // D_mean
  std::uint64_t lid_hits = 0, particle_steps = 0;
  double wall_seconds = 0.0;
};

SaltationRunResult run_saltation(const SaltationRunSetup& s, const Grains& bed);

}  // namespace saltation::cases
