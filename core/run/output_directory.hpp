// A run's [output] directory holds one run's outputs: series.tsv, profiles.tsv, final.h5,
// checkpoint.h5, snapshots.xdmf, snapshots/snap_NNNNNN.h5, laser_sheet/frame_NNNNNN.png and
// laser_sheet/sheet.tsv (each also as <name>.partial while it is written), and provenance.txt, which says whose they are (the scene, its fingerprint,
// the program, the date). Nothing else in the directory is ever touched, so that a directory
// shared with the scene file or a user's notes is safe.
#pragma once

#include <filesystem>
#include <vector>

#include "../io/checkpoint.hpp"
#include "../io/provenance.hpp"
#include "../io/scene.hpp"

namespace saltation {

// Before a fresh run: a directory holding another scene's outputs (or outputs of unknown
// origin), or an unfinished run of this scene (a checkpoint and no final.h5), is refused with
// std::invalid_argument naming it, unless `overwrite`. Changes nothing.
void check_output_directory(const Scene& scene, bool overwrite);

// The fresh run's claim, once its input has been accepted: checks again, removes the old outputs
// (this scene's after a completed run, or any with `overwrite`) and writes provenance.txt, so
// that the directory holds this run's outputs only. IoFailure when it cannot be created.
void claim_output_directory(const Scene& scene, const Provenance& provenance, bool overwrite);

// The checkpoint a --resume continues: refused (std::invalid_argument) when the run completed,
// when there is none, when it belongs to another scene, or when series.tsv.partial is not the
// series it was written with (shorter, or other bytes: a stale checkpoint of an earlier run);
// CorruptCheckpoint when it is damaged. The series is then cut back to the checkpoint, so that
// the resumed run appends to exactly the rows it had written.
Checkpoint prepare_resume(const Scene& scene);

// The run outputs present in `dir` (for tests and messages).
std::vector<std::filesystem::path> run_outputs(const std::filesystem::path& dir);

}  // namespace saltation
