#include "checks.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace saltation::cases {

namespace {
std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string f;
  while (std::getline(in, f, '\t')) fields.push_back(f);
  return fields;
}
double parse_number(const std::string& text, const std::filesystem::path& file, int line) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size()) return v;
  } catch (const std::exception&) {
  }
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": '" + text + "' is not a number");
}
}  // namespace

std::vector<Reference> read_references(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read reference table " + file.string());
  std::vector<Reference> refs;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = split_tabs(line);
    if (f.size() < 4)
      throw std::runtime_error(file.string() + ":" + std::to_string(n) +
                               ": expected tab-separated 'quantity source value tolerance why'");
    refs.push_back({f[0], f[1], parse_number(f[2], file, n), parse_number(f[3], file, n), f.size() > 4 ? f[4] : ""});
  }
  return refs;
}

bool Check::pass() const { return std::isfinite(ours) && std::abs(ours - reference) <= tolerance; }

std::vector<Check> compare(const std::vector<Reference>& references, const std::map<std::string, double>& ours) {
  std::vector<Check> checks;
  for (const Reference& r : references) {
    const auto it = ours.find(r.quantity);
    checks.push_back({r.quantity, r.source, r.value, it == ours.end() ? NAN : it->second, r.tolerance});
  }
  return checks;
}

void write_check_table(const std::filesystem::path& file, const std::vector<Check>& checks) {
  AtomicTextFile out(file);
  out.stream() << "quantity\tsource\tthesis\tours\ttolerance\tstatus\n" << std::setprecision(6);
  for (const Check& c : checks)
    out.stream() << c.quantity << '\t' << c.source << '\t' << c.reference << '\t' << c.ours << '\t' << c.tolerance
                 << '\t' << (c.pass() ? "pass" : "miss") << '\n';
  out.commit();
}

void print_check_table(std::ostream& out, const std::string& title, const std::vector<Check>& checks) {
  std::size_t misses = 0;
  out << "\n" << title << "\n" << std::left << std::setw(34) << "quantity" << std::setw(26) << "source"
      << std::right << std::setw(12) << "reference" << std::setw(12) << "ours" << std::setw(12) << "tolerance"
      << "  status\n";
  for (const Check& c : checks) {
    const bool ok = c.pass();
    misses += !ok;
    out << std::left << std::setw(34) << c.quantity << std::setw(26) << c.source << std::right << std::setprecision(4)
        << std::setw(12) << c.reference << std::setw(12) << c.ours << std::setw(12) << c.tolerance << "  "
        << (ok ? "pass" : "MISS  <-- off by " + [&] {
             std::ostringstream s;
             s << std::setprecision(3) << c.error();
             return s.str();
           }())
        << "\n";
  }
  out << (misses ? std::to_string(misses) + " of " + std::to_string(checks.size()) + " MISSED\n"
                 : "all " + std::to_string(checks.size()) + " pass\n");
}

std::map<std::string, double> read_values(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read results " + file.string());
  std::map<std::string, double> values;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    const auto f = split_tabs(line);
    if (f.size() < 2) throw std::runtime_error(file.string() + ":" + std::to_string(n) + ": expected 'key<TAB>value'");
    values[f[0]] = parse_number(f[1], file, n);
  }
  return values;
}

void write_values(const std::filesystem::path& file, const std::map<std::string, double>& values,
                  const std::string& header) {
  AtomicTextFile out(file);
  out.stream() << header << std::setprecision(10);
  for (const auto& [k, v] : values) out.stream() << k << '\t' << v << '\n';
  out.commit();
}

}  // namespace saltation::cases
