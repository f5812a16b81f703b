// Scene files (TOML): what a run simulates and what it writes. Every key is declared once in a
// schema (scene.cpp) that drives parsing, range checks, the unknown-key error and `--help`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <limits>
#include <string>
#include <vector>

#include "../bed.hpp"
#include "../bed_excitation.hpp"
#include "../simulation.hpp"
#include "../units.hpp"
#include "../turbulence/tracer.hpp"
#include "../wind/wind_field.hpp"

namespace saltation {

struct ExplicitGrain {
  double diameter = 1.0, x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;  // D_mean, sqrt(g D_mean)
};

// What a run measures besides the core's own tallies (core/run/observers.hpp).
struct MeasureSetup {
  double flux_interval_s = 0.01;      // q~(t) sampling
  double profiles_from_s = -1.0;      // average slice profiles from this time on (< 0: none)
  double profiles_interval_s = 0.05;
  double slice_D = 1.0;
  double flux_area_D2 = 0.0;          // 0: the box's bed area
  bool stop_when_settled = false;     // end the run once saltation has stopped (settling times)
  // The stop test's flux counts only grains whose centre is this far above h0 (D_mean); < 0: every
  // grain, as q itself. Creep (surface grains rocking in the wind) then cannot pass for saltation.
  double stop_above_bed_D = -1.0;
  // A second flux series of only the grains whose centre is this far above h0 (D_mean; column
  // q_above of the table `flux`): the airborne flux, which the bed's shaking by the turbulent
  // tracers does not reach (intermittent_bursts). NaN: none (no cost).
  double flux_above_bed_D = std::numeric_limits<double>::quiet_NaN();
  // Ch. 7's measurements, each off unless asked for (no observer, no cost): T(y), sigma_alpha^2,
  // a(y), E(y) at the profile samples (run/granular_profiles.hpp); hops checked every
  // hops_interval_s (> 0), from h0 + hop_reference_D (run/hops.hpp); mid-air contacts counted at
  // the profile samples (run/midair_collisions.hpp).
  bool granular_profiles = false;
  double hops_interval_s = 0.0;
  double hop_reference_D = 1.0;
  bool hop_launches = false;  // each hop told by its grain's last contact: bed or mid-air (run/hops.hpp)
  bool midair_collision_counts = false;
  // The wind tunnel's instrument (MODEL.md §7, run/laser_sheet.hpp): a vertical laser sheet, the
  // x-y plane at z, rendered every interval_s (> 0; 0: no observer, no cost) as a grey PNG frame
  // of the window [x_from_D, x_to_D] x [h0 + y_from_D, h0 + y_to_D] with square pixels of
  // pixel_D. z_D < 0: the box's mid-width; x_to_D < 0: the box's length.
  struct LaserSheet {
    double interval_s = 0.0;
    double z_D = -1.0;
    double thickness_D = 1.0;
    double x_from_D = 0.0, x_to_D = -1.0;
    double y_from_D = 1.0, y_to_D = 21.0;
    double pixel_D = 0.2;
    bool on() const { return interval_s > 0.0; }
  } laser_sheet;
};

// The model a scene starts from: MODEL.md's Choices (revised), which every case follows. The bare
// core structs default to the plain normal contact (the minimal model the unit tests build on).
inline SimulationSetup model_choices() {
  SimulationSetup s;
  s.contact.tangential_dashpot = true;       // eq. 2.17 as written (MODEL.md §2)
  s.contact.wall_tangential_damping = true;  // the wall at rest damps sliding (MODEL.md §2)
  return s;
}

struct Scene {
  std::string source_name;  // file name, for messages
  std::string text;         // the scene as written: its fingerprint ties checkpoints to it
  Material material;
  SimulationSetup setup = model_choices();
  std::uint64_t seed = 1;
  double duration_s = 1.0;
  bool gravity_on = true;

  enum class BedSource { generate, file, grains };
  BedSource bed_source = BedSource::generate;
  std::size_t bed_grains = 0;  // generate: from `grains` or `layers`
  std::optional<std::uint64_t> bed_seed;  // generate: the poured bed's seed; default the scene's
  std::filesystem::path bed_file;
  std::filesystem::path bed_store = "build/beds";
  double settle_kinetic_energy = 1e-3;
  bool zero_velocities = true;
  std::vector<ExplicitGrain> grains;

  Trigger trigger{0};          // [trigger] grains = 0: none
  Perturbation perturbation{0.0};  // [perturbation] probability = 0: off
  MeasureSetup measure;

  bool wind_on = false;  // a [wind] section switches the wind on; without it the wind costs nothing
  WindSetup wind;

  bool turbulence_on = false;  // a [turbulence] section switches the tracer on (turbulence/tracer.hpp)
  TurbulenceSetup turbulence;

  std::filesystem::path output_directory;
  double series_interval_s = 0.01;
  double snapshot_interval_s = 0.0;          // 0: no snapshots
  std::uint64_t checkpoint_interval_steps = 0;  // 0: no checkpoints
  bool progress = true;

  double time_step_s() const { return setup.time_step() * material.time_scale(); }
  std::uint64_t bed_seed_or_scene() const { return bed_seed.value_or(seed); }
  std::string fingerprint() const;
  BedRecipe bed_recipe() const;
};

// Parses and validates; throws std::invalid_argument with "<source>: [section] key = value: why"
// for an unknown key, a wrong type or a value out of range. Relative paths in the scene are taken
// relative to the current directory.
Scene parse_scene(const std::string& text, const std::string& source_name);
Scene read_scene_file(const std::filesystem::path& path);

// Every value that sets what a run computes, one `section.key = value` line per key in schema
// order, every default filled in (17 digits): the key under which a case keeps a run. Where
// files go and whether progress is shown are left out; two scenes with the same canonical text
// compute the same run.
std::string canonical_text(const Scene& scene);

// The scene text with `section.key=value` settings applied over it (a command line's --set, a
// preset's overlay, a sweep's theta): TOML values (0.05, true, "log"), or a bare word taken as a
// string. The result is TOML text for parse_scene, which checks every key and value.
std::string with_settings(const std::string& scene_text, const std::string& source,
                          const std::vector<std::string>& settings);

// Every key with its type, default and meaning, for `saltation --help`.
std::string scene_reference();

}  // namespace saltation
