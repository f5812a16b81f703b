// A case's runs, kept one file each, so that a long preset resumes: a run whose file exists with
// the same key is read back instead of run again. The key is the canonical text of everything
// that sets the run (the case writes it); the file stores the result to 17 digits, so a resumed
// case analyses exactly the numbers a fresh one would.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "saltation_run.hpp"

namespace saltation::cases {

// A fingerprint of the running program (FNV-1a of its executable): part of every key, so that a
// run kept by another build of the code, which may compute differently, is never reused.
std::string executable_fingerprint();

// Writes the result (to a partial file, then renamed: an interrupted write leaves nothing).
void save_run(const std::filesystem::path& file, const std::string& key, const SaltationRunResult& r);
// The stored result, or nothing when the file is absent or was written under another key.
// A file that exists but cannot be read is an error naming the file and the line.
// `any_build`: keys are compared without their build= fingerprint, so that runs kept by another
// build are reused: for an analysis that changed while the physics did not (the user says so).
std::optional<SaltationRunResult> load_run(const std::filesystem::path& file, const std::string& key,
                                           bool any_build = false);

// The key with its "build=<fingerprint> " token taken out.
std::string key_without_build(const std::string& key);

}  // namespace saltation::cases
