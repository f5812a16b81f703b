// Checks of a case's results against its references (STYLE.md "References and checks").
//
// Two kinds of reference, never mixed:
//  - thesis targets, reference/<case>/targets.tsv: quantity, source (chapter/figure), the thesis
//    value, an absolute tolerance, and why that tolerance. Edited by hand only.
//  - regression references, reference/<case>/<preset>.tsv: our own numbers for a preset, with the
//    provenance in its header and a tolerance per quantity justified by the statistics.
// A case writes check.tsv (quantity source thesis ours tolerance status) and prints a table in
// which a miss is loud, with both numbers.
#pragma once

#include <filesystem>
#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace saltation::cases {

struct Reference {
  std::string quantity, source;
  double value = 0.0, tolerance = 0.0;
  std::string why;
};

// Reads a reference table: '#' comment lines, then tab-separated rows
// `quantity source value tolerance why`. Throws std::runtime_error naming file and line.
std::vector<Reference> read_references(const std::filesystem::path& file);

struct Check {
  std::string quantity, source;
  double reference = 0.0, ours = 0.0, tolerance = 0.0;
  bool pass() const;
  double error() const { return ours - reference; }
};

// Compares our values (by quantity name) with each reference; a reference whose quantity we did
// not produce is a miss with `ours` = NaN.
std::vector<Check> compare(const std::vector<Reference>& references, const std::map<std::string, double>& ours);

// check.tsv, written atomically.
void write_check_table(const std::filesystem::path& file, const std::vector<Check>& checks);
// The pass/miss table for the terminal; misses are marked so they cannot be overlooked.
void print_check_table(std::ostream& out, const std::string& title, const std::vector<Check>& checks);

// Reads a results table of `key value` rows ('#' comments), as cases write them.
std::map<std::string, double> read_values(const std::filesystem::path& file);
void write_values(const std::filesystem::path& file, const std::map<std::string, double>& values,
                  const std::string& header);

}  // namespace saltation::cases
