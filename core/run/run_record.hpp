// What one run measured, by name: scalars (stopped, bed_height_D, particle_steps, ...) and
// tables of named columns (the flux series, the slice profiles, ...). Observers write into it
// (observers.hpp) and a case's run store keeps it (cases/common/run_store.hpp), so that a new
// measurement is a new name, not a new format.
#pragma once

#include <algorithm>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace saltation {

struct Table {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[k] holds the values of names[k]

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // A new column (valid until the next add).
  std::vector<double>& add(const std::string& name) {
    names.push_back(name);
    columns.emplace_back();
    return columns.back();
  }
  bool has(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }
  const std::vector<double>& operator[](const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == name) return columns[k];
    throw std::out_of_range("no column '" + name + "' in the table");
  }
};

// A profile or histogram by height as a table: the bins up to the last one that holds anything
// (the empty sky above is no table), with their centres (k + 1/2) width.
inline std::size_t filled_bins(const std::vector<double>& counts) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] > 0) n = k + 1;
  return n;
}
inline std::vector<double> bin_centres(std::size_t n, double width) {
  std::vector<double> c(n);
  for (std::size_t k = 0; k < n; ++k) c[k] = (double(k) + 0.5) * width;
  return c;
}

struct RunRecord {
  std::map<std::string, double> scalars;
  std::map<std::string, Table> tables;

  double scalar(const std::string& name) const {
    const auto it = scalars.find(name);
    if (it == scalars.end()) throw std::out_of_range("the run has no scalar '" + name + "'");
    return it->second;
  }
  const Table& table(const std::string& name) const {
    const auto it = tables.find(name);
    if (it == tables.end()) throw std::out_of_range("the run has no table '" + name + "'");
    return it->second;
  }
  bool has_table(const std::string& name) const { return tables.count(name) && tables.at(name).rows() > 0; }
};

}  // namespace saltation
