#include "atomic_file.hpp"

#include "../exit_codes.hpp"

namespace saltation {

std::filesystem::path partial_path(const std::filesystem::path& final_path) {
  return final_path.string() + ".partial";
}

void commit_partial(const std::filesystem::path& final_path) {
  std::filesystem::rename(partial_path(final_path), final_path);
}

AtomicTextFile::AtomicTextFile(std::filesystem::path final_path, bool append)
    : final_(std::move(final_path)),
      out_(partial_path(final_), append ? std::ios::app : std::ios::trunc) {
  if (!out_) throw IoFailure("cannot write " + partial_path(final_).string());
  out_.precision(17);
}

AtomicTextFile::~AtomicTextFile() {
  if (committed_) return;
  out_.close();
  if (!keep_) {
    std::error_code ignored;
    std::filesystem::remove(partial_path(final_), ignored);
  }
}

void AtomicTextFile::commit() {
  out_.close();
  if (!out_) throw IoFailure("failed writing " + partial_path(final_).string());
  commit_partial(final_);
  committed_ = true;
}

}  // namespace saltation
