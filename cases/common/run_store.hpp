// Runs kept one file each, so that a long preset resumes and cases share their runs: a run whose
// file exists with the same key is read back instead of run again. The key is the canonical text
// of the run's whole resolved scene (io/scene.hpp, canonical_text) and the build's physics
// fingerprint; the store is one directory for every case and preset (build/runs), a run's file
// named by the hash of its scene (kept_run_file), so a run that two cases or two presets ask
// for is computed once. The file
// holds the run's RunRecord (run/run_record.hpp: named scalars and tables) to 17 digits, so a
// resumed case analyses exactly the numbers a fresh one would, and a new measurement is a new
// name in the same format.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "physics_fingerprint.hpp"
#include "run/run_record.hpp"

namespace saltation::cases {

// The build's physics fingerprint (core/physics_fingerprint.hpp) is part of every key, so that a
// run kept by a build that may compute differently is never reused; it is the same in every case
// program of one build, so that the cases share runs.
using saltation::physics_fingerprint;

// The file of a run in the store: the hash of its key without the build token, so that a run of
// another build is found (and replaced, or reused with any_build).
std::filesystem::path kept_run_file(const std::filesystem::path& store, const std::string& key);

// Writes the record (to a partial file, then renamed: an interrupted write leaves nothing).
// The key may span several lines; `comments` (`#` lines: the run's provenance) follow the format
// line, and load_run skips them.
void save_run(const std::filesystem::path& file, const std::string& key, const RunRecord& r,
              const std::string& comments = "");
// The stored record, or nothing when the file is absent or was written under another key.
// A file that exists but cannot be read is an error naming the file and the line.
// `any_build`: keys are compared without their build=<fingerprint> token, so that runs kept by
// another build are reused: for an analysis that changed while the physics did not (the user
// says so).
std::optional<RunRecord> load_run(const std::filesystem::path& file, const std::string& key, bool any_build = false);

// The key with its "build=<fingerprint>" token taken out.
std::string key_without_build(const std::string& key);

}  // namespace saltation::cases
