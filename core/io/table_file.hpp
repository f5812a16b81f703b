// A table of named columns (run/run_record.hpp) as a tab-separated text file: a '#' header of
// the caller's, a '#' line of the column names, one row per line, 17 digits; written atomically.
#pragma once

#include <filesystem>
#include <iomanip>
#include <string>

#include "../run/run_record.hpp"
#include "atomic_file.hpp"

namespace saltation {

inline void write_table(const std::filesystem::path& file, const Table& t, const std::string& header) {
  AtomicTextFile out(file);
  std::ostream& o = out.stream();
  o << header << "#";
  for (std::size_t k = 0; k < t.names.size(); ++k) o << (k ? "\t" : " ") << t.names[k];
  o << "\n" << std::setprecision(17);
  for (std::size_t r = 0; r < t.rows(); ++r) {
    for (std::size_t k = 0; k < t.columns.size(); ++k) o << (k ? "\t" : "") << t.columns[k][r];
    o << "\n";
  }
  out.commit();
}

}  // namespace saltation
