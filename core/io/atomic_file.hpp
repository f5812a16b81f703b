// Outputs are written to "<path>.partial" and renamed into place only when complete, so that an
// interrupted or failed run never leaves a half-written file under the final name.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace saltation {

std::filesystem::path partial_path(const std::filesystem::path& final_path);
// Renames <path>.partial to <path> (atomic on one file system).
void commit_partial(const std::filesystem::path& final_path);

// A text file that appears under its name only when `commit()` is called; destroyed without a
// commit, it removes its partial file.
class AtomicTextFile {
 public:
  explicit AtomicTextFile(std::filesystem::path final_path, bool append = false);
  ~AtomicTextFile();
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  std::ofstream& stream() { return out_; }
  const std::filesystem::path& path() const { return final_; }
  void flush() { out_.flush(); }
  void commit();
  // Leave the partial file in place (a run stopped for a later --resume).
  void keep_partial() { keep_ = true; }

 private:
  std::filesystem::path final_;
  std::ofstream out_;
  bool committed_ = false, keep_ = false;
};

}  // namespace saltation
