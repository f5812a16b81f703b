// Bed preparation: pour grains into the box, let them settle under gravity, and keep settled
// beds on disk (HDF5) keyed by everything that shaped them, so later runs reuse them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "simulation.hpp"

namespace saltation {

struct BedRecipe {
  SimulationSetup setup;          // box, contact law and time step used while settling
  std::size_t grains = 0;
  double diameter_sigma_rel = 0.15;
  std::uint64_t seed = 1;
  // "Settled": the kinetic energy per grain, averaged over a window of `window` time units
  // (sqrt(D_mean/g)), is below `kinetic_energy` (in m_mean g D_mean) and has stopped falling
  // (it fell by less than 20% since the previous window). A frictionless 3D bed never comes to
  // rest: it keeps creeping at ~1e-4 m g D per grain, which this rule accepts as settled.
  double kinetic_energy = 1e-3;
  double window = 2.0;
  double time_limit = 1000.0;     // give up (with an error) after this long

  // Number of grains of a bed `layers` grains thick: one grain per D_mean^2 of bed area and layer
  // in 3D (12 layers on 50 x 7.5 = 4,500 grains), one per D_mean of length in 2D. Throws
  // std::invalid_argument for more grains than 32-bit indices count.
  static std::size_t grains_for_layers(const Box& box, double layers);
  // A canonical text of every parameter that shapes the bed; its hash names the stored file.
  std::string key() const;
};

struct SettleReport {
  double time = 0.0;                    // reduced time the settling took
  double kinetic_energy_per_grain = 0;  // last window, in m_mean g D_mean
  bool from_store = false;
};

// Grains on a loose lattice above the floor, diameters drawn from the recipe's distribution.
Grains pour_bed(const BedRecipe& recipe);
// Pours and settles. `progress(time, kinetic_energy)` is called once per window.
Grains settle_bed(const BedRecipe& recipe, SettleReport& report,
                  const std::function<void(double, double)>& progress = {});
// The settled bed for this recipe: read from `store` when a bed with the same key is there,
// otherwise settled and written there (atomically) for next time. Velocities are kept as they
// were at the end of settling.
Grains settled_bed(const BedRecipe& recipe, const std::filesystem::path& store, SettleReport& report,
                   const std::function<void(double, double)>& progress = {});

// Packing fraction of the grains whose centres lie in the horizontal slab [y_low, y_high):
// sphere volumes over slab volume in 3D, great-circle areas over slab area in 2D.
double packing_fraction(const Grains& g, const Box& box, double y_low, double y_high);

}  // namespace saltation
