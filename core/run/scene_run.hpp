// Running a scene: build its grains, advance them for the scene's duration, and write its
// outputs (series.tsv, snapshots, checkpoints, final.h5, provenance.txt) into the output
// directory (output_directory.hpp: whose outputs a directory holds).
#pragma once

#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>

#include "../io/provenance.hpp"
#include "../io/scene.hpp"

namespace saltation {

struct RunOptions {
  bool resume = false;               // continue from <output>/checkpoint.h5
  std::uint64_t stop_after_steps = 0;  // >0: stop (with a checkpoint) once this many steps are done
  std::ostream* log = nullptr;       // run header and notes; nullptr: std::cerr
  bool overwrite = false;            // a fresh run clears any run's outputs in the directory first
  std::string program = "saltation";  // for the outputs' provenance
  BuildInfo build = {};
};

struct RunSummary {
  std::uint64_t steps = 0;           // steps done in total (including before a resume)
  std::uint64_t grains = 0;
  double wall_seconds = 0.0;         // this invocation only
  bool completed = false;            // false: stopped early by stop_after_steps or a signal
  int signal = 0;                    // the signal that stopped it (interrupt.hpp), or 0
};

// The grains a scene starts from: a settled bed (generated, or reused from the bed store when this
// build settled it; with `any_builds_bed`, whichever build did: bed.hpp, BedStore), a grain file,
// or the explicit [[grain]] list. Throws std::invalid_argument on inconsistent input.
Grains initial_grains(const Scene& scene, std::ostream& log, bool any_builds_bed = false);

// Stops with a checkpoint at the end of the step during which SIGTERM or SIGINT arrived, when
// the program has called stop_on_signals() (interrupt.hpp).
RunSummary run_scene(const Scene& scene, const RunOptions& options = {});

}  // namespace saltation
