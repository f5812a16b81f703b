// Bed preparation: pour grains into the box, let them settle under gravity, and keep settled
// beds on disk (HDF5) keyed by everything that shaped them, the recipe and the build that settled
// it, so that later runs of the same build reuse them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "physics_fingerprint.hpp"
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

// A directory of settled beds and which of them a build may reuse. A bed is keyed by its recipe
// and by the physics fingerprint of the build that settled it (physics_fingerprint.hpp): another
// build may settle the same recipe into another bed (a changed contact loop, another compiler),
// and a run must start from the bed that its own build settles, as it does in a fresh clone. So
// each build keeps its own bed of a recipe, beside the other builds' ones, in a file named by both:
// bed-<dim>d-<hash of the recipe>-<fingerprint>.h5 (a bed from before beds recorded their build
// is bed-<dim>d-<hash of the recipe>.h5, of no build: never this build's).
struct BedStore {
  std::filesystem::path directory;
  std::string build = physics_fingerprint();  // the physics a bed settled here records
  // Reuse a bed of this recipe whichever build settled it (the user vouches that the physics did
  // not change, as for kept runs): the one settled first, so that a sweep continued across builds
  // starts all its runs from one bed.
  bool any_build = false;
};

struct SettleReport {
  double time = 0.0;                    // reduced time the settling took
  double kinetic_energy_per_grain = 0;  // last window, in m_mean g D_mean
  bool from_store = false;
  std::filesystem::path file;           // the bed's file in the store
  std::string physics;                  // the fingerprint of the build that settled it; "" unrecorded
  std::vector<std::string> other_physics;  // the store's other beds of this recipe, by their builds
};

// Grains on a loose lattice above the floor, diameters drawn from the recipe's distribution.
Grains pour_bed(const BedRecipe& recipe);
// Pours and settles. `progress(time, kinetic_energy)` is called once per window.
Grains settle_bed(const BedRecipe& recipe, SettleReport& report,
                  const std::function<void(double, double)>& progress = {});
// The settled bed for this recipe: read from the store when a bed of this recipe settled by
// this build is there (by any build, with store.any_build), otherwise settled and written there
// (atomically) for next time, beside the other builds' beds of the recipe. Velocities are kept as
// they were at the end of settling. Throws std::invalid_argument for a store.build that is not a
// fingerprint (letters and digits, for the file name).
Grains settled_bed(const BedRecipe& recipe, const BedStore& store, SettleReport& report,
                   const std::function<void(double, double)>& progress = {});
// What settled_bed did, for a log: "reused from <file>", "settled into <file> in <t> time units",
// "settled afresh into <file> ... (the store's bed of this recipe is of physics X, this build is Y)",
// "reused from <file>, of physics X (this build is Y; any build's bed allowed)".
std::string describe(const SettleReport& report, const BedStore& store);

// Packing fraction of the grains whose centres lie in the horizontal slab [y_low, y_high):
// sphere volumes over slab volume in 3D, great-circle areas over slab area in 2D.
double packing_fraction(const Grains& g, const Box& box, double y_low, double y_high);

}  // namespace saltation
