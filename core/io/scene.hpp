// Scene files (TOML): what a run simulates and what it writes. Every key is declared once in a
// schema (scene.cpp) that drives parsing, range checks, the unknown-key error and `--help`.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../bed.hpp"
#include "../simulation.hpp"
#include "../units.hpp"
#include "../wind/wind_field.hpp"

namespace saltation {

struct ExplicitGrain {
  double diameter = 1.0, x = 0, y = 0, z = 0, vx = 0, vy = 0, vz = 0;  // D_mean, sqrt(g D_mean)
};

struct Scene {
  std::string source_name;  // file name, for messages
  std::string text;         // the scene as written: its fingerprint ties checkpoints to it
  Material material;
  SimulationSetup setup;
  std::uint64_t seed = 1;
  double duration_s = 1.0;
  bool gravity_on = true;

  enum class BedSource { generate, file, grains };
  BedSource bed_source = BedSource::generate;
  std::size_t bed_grains = 0;  // generate: from `grains` or `layers`
  std::filesystem::path bed_file;
  std::filesystem::path bed_store = "build/beds";
  double settle_kinetic_energy = 1e-3;
  bool zero_velocities = true;
  std::vector<ExplicitGrain> grains;

  bool wind_on = false;  // a [wind] section switches the wind on; without it the wind costs nothing
  WindSetup wind;

  std::filesystem::path output_directory;
  double series_interval_s = 0.01;
  double snapshot_interval_s = 0.0;          // 0: no snapshots
  std::uint64_t checkpoint_interval_steps = 0;  // 0: no checkpoints
  bool progress = true;

  double time_step_s() const { return setup.time_step() * material.time_scale(); }
  std::string fingerprint() const;
  BedRecipe bed_recipe() const;
};

// Parses and validates; throws std::invalid_argument with "<source>: [section] key = value: why"
// for an unknown key, a wrong type or a value out of range. Relative paths in the scene are taken
// relative to the current directory.
Scene parse_scene(const std::string& text, const std::string& source_name);
Scene read_scene_file(const std::filesystem::path& path);

// Every key with its type, default and meaning, for `saltation --help`.
std::string scene_reference();

}  // namespace saltation
