// Checkpoints (the full state of a run, enough to continue it bit for bit) and the grain arrays
// that beds and snapshots share, all in HDF5.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../exit_codes.hpp"
#include "../simulation.hpp"
#include "hdf5.hpp"
#include "provenance.hpp"

namespace saltation {

// Grains as datasets in `group`: diameter, mass, x, y, z, vx, vy, vz, id, and the models' columns
// (Grains::add_column) in a group `columns`. A checkpoint stores them in
// memory order with the forces of the last step (`memory_order`), so that a restored run is the
// same run; beds and snapshots store them in id order, without forces, for any tool to read.
// With `wrap_into`, x (and z in 3D) are written inside that box's periodic period [0, L): the
// core wraps positions only when it rebuilds its pair list, and in between a grain may have
// crossed a periodic edge (a grain in flight by up to half its gap to the nearest grain).
void write_grains(hid_t group, const Grains& g, bool memory_order, const Box* wrap_into = nullptr);
Grains read_grains(hid_t group);

struct Checkpoint {
  Simulation::State state;
  std::vector<unsigned char> random_state;
  std::uint64_t series_bytes = 0;       // length of the time-series file at the checkpoint
  std::uint64_t series_checksum = 0;    // FNV-1a of those bytes: the series this run continues
  std::uint64_t snapshots_written = 0;
  std::string scene_fingerprint;        // the scene this run belongs to
  // The measurements' states (Observer::state, scene_steps.hpp), in the order of the observers.
  std::vector<std::vector<double>> observer_states;
};

// A checkpoint that cannot be read, or whose contents do not match its checksum: resuming it
// would continue another state than the one written (a NaN, a torn block), so it is refused.
class CorruptCheckpoint : public IoFailure {
 public:
  using IoFailure::IoFailure;
};

// FNV-1a of everything a checkpoint restores, bit for bit (not its provenance): written with it,
// compared when it is read.
std::uint64_t checksum(const Checkpoint& c);

// Written to <path>.partial and renamed, so a crash mid-write keeps the previous checkpoint;
// `provenance` (provenance.hpp), when given, goes into its attributes.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c, const Provenance* provenance = nullptr);
// Throws CorruptCheckpoint for a file that is not a readable checkpoint or fails its checksum.
Checkpoint read_checkpoint(const std::filesystem::path& path);
// Only whose it is (its scene_fingerprint), for a caller that ignores another run's checkpoint
// rather than refuse it; CorruptCheckpoint when even that cannot be read.
std::string read_checkpoint_fingerprint(const std::filesystem::path& path);

}  // namespace saltation
