// A case's runs, kept one file each, so that a long preset resumes: a run whose file exists with
// the same key is read back instead of run again. The key is the canonical text of the run's
// whole resolved scene (io/scene.hpp, canonical_text) and the program's fingerprint; the file
// holds the run's RunRecord (run/run_record.hpp: named scalars and tables) to 17 digits, so a
// resumed case analyses exactly the numbers a fresh one would, and a new measurement is a new
// name in the same format.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "run/run_record.hpp"

namespace saltation::cases {

// A fingerprint of the running program (FNV-1a of its executable): part of every key, so that a
// run kept by another build of the code, which may compute differently, is never reused.
std::string executable_fingerprint();

// Writes the record (to a partial file, then renamed: an interrupted write leaves nothing).
// The key may span several lines.
void save_run(const std::filesystem::path& file, const std::string& key, const RunRecord& r);
// The stored record, or nothing when the file is absent or was written under another key.
// A file that exists but cannot be read is an error naming the file and the line.
// `any_build`: keys are compared without their build=<fingerprint> token, so that runs kept by
// another build are reused: for an analysis that changed while the physics did not (the user
// says so).
std::optional<RunRecord> load_run(const std::filesystem::path& file, const std::string& key, bool any_build = false);

// The key with its "build=<fingerprint>" token taken out.
std::string key_without_build(const std::string& key);

}  // namespace saltation::cases
