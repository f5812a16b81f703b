// Reading what a run wrote: whole files as bytes, and the grains of an HDF5 output.
#pragma once

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <iterator>
#include <stdexcept>
#include <string>

#include "grains.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"

namespace saltation::test {

inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The grains of final.h5 or a snapshot (stored at the file's root, in id order).
inline Grains read_grains_file(const std::filesystem::path& path) {
  auto f = h5::open_file(path);
  return read_grains(f.id());
}

// A text output without its provenance lines (`# provenance: ...`, `# scene: ...`: the date and
// the program differ from run to run), for comparing two runs' series row for row.
inline std::string without_provenance(const std::string& text) {
  std::string kept;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find('\n', at), text.size() - 1) + 1;
    const std::string line = text.substr(at, end - at);
    if (line.rfind("# provenance: ", 0) != 0 && line.rfind("# scene: ", 0) != 0) kept += line;
    at = end;
  }
  return kept;
}

inline bool empty_or_absent(const std::filesystem::path& dir) {
  return !std::filesystem::exists(dir) || std::filesystem::is_empty(dir);
}

}  // namespace saltation::test
