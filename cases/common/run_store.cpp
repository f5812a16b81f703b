#include "run_store.hpp"

#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>
#include <cstdlib>

#include "fnv1a.hpp"
#include "io/atomic_file.hpp"

namespace saltation::cases {

namespace {
constexpr const char* format_line = "# saltation run v2";

[[noreturn]] void bad(const std::filesystem::path& file, int line, const std::string& what) {
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + what);
}
}  // namespace

std::filesystem::path kept_run_file(const std::filesystem::path& store, const std::string& key) {
  const std::string scene = key_without_build(key);
  Fnv1a h;
  h.add(scene.data(), scene.size());
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h.value() << ".tsv";
  return store / s.str();
}

void save_run(const std::filesystem::path& file, const std::string& key, const RunRecord& r, const std::string& comments) {
  std::filesystem::create_directories(file.parent_path());
  AtomicTextFile out(file);
  std::ostream& o = out.stream();
  o << std::setprecision(17) << format_line << "\n" << comments;
  std::istringstream lines(key);
  for (std::string line; std::getline(lines, line);) o << "key\t" << line << "\n";
  for (const auto& [name, value] : r.scalars) o << "scalar\t" << name << '\t' << value << '\n';
  for (const auto& [name, t] : r.tables) {
    o << "table\t" << name << '\t' << t.rows();
    for (const std::string& column : t.names) o << '\t' << column;
    o << '\n';
    for (std::size_t row = 0; row < t.rows(); ++row) {
      for (std::size_t k = 0; k < t.columns.size(); ++k) o << (k ? "\t" : "") << t.columns[k][row];
      o << '\n';
    }
  }
  o << "end\n";
  out.commit();
}

std::string key_without_build(const std::string& key) {
  const auto at = key.find("build=");
  if (at == std::string::npos) return key;
  const auto end = key.find_first_of(" \n", at);
  return key.substr(0, at) + (end == std::string::npos ? "" : key.substr(end + 1));
}

std::optional<RunRecord> load_run(const std::filesystem::path& file, const std::string& key, bool any_build) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string line;
  int n = 0;
  // One line, split at tabs (numbers by strtod, so that nan and inf read back as written).
  std::vector<std::string> fields;
  auto next = [&](const char* what) {
    if (!std::getline(in, line)) bad(file, n + 1, std::string("ends before ") + what);
    ++n;
    fields.clear();
    std::istringstream s(line);
    for (std::string f; std::getline(s, f, '\t');) fields.push_back(f);
  };
  auto number = [&](std::size_t k) {
    char* end = nullptr;
    const double v = k < fields.size() ? std::strtod(fields[k].c_str(), &end) : 0.0;
    if (k >= fields.size() || end == fields[k].c_str() || *end != '\0')
      bad(file, n, "field " + std::to_string(k + 1) + " is not a number: '" + line + "'");
    return v;
  };
  next("the format line");
  if (line != format_line) {
    if (line.rfind("# saltation run", 0) == 0) return std::nullopt;  // another format version: run again
    bad(file, n, "not a saltation run file (first line '" + line + "')");
  }
  std::string stored_key;
  next("the key");
  while (!line.empty() && line[0] == '#') next("the key");  // the run's provenance
  for (; !fields.empty() && fields[0] == "key"; next("the record"))
    stored_key += line.substr(4) + "\n";
  const std::string wanted = key.empty() || key.back() != '\n' ? key + "\n" : key;  // as save_run wrote it
  const bool same_key = any_build ? key_without_build(stored_key) == key_without_build(wanted) : stored_key == wanted;
  if (!same_key) return std::nullopt;  // written by another setting: run again
  RunRecord r;
  for (;; next("'end'")) {
    if (fields.empty()) bad(file, n, "empty line");
    if (fields[0] == "end") return r;
    if (fields[0] == "scalar") {
      if (fields.size() != 3) bad(file, n, "expected 'scalar', a name and a value");
      r.scalars[fields[1]] = number(2);
    } else if (fields[0] == "table") {
      if (fields.size() < 3) bad(file, n, "expected 'table', a name, a row count and the column names");
      Table& t = r.tables[fields[1]];
      const auto rows = static_cast<std::size_t>(number(2));
      for (std::size_t k = 3; k < fields.size(); ++k) t.add(fields[k]);
      for (std::size_t row = 0; row < rows; ++row) {
        next("the end of the table");
        if (fields.size() != t.names.size()) bad(file, n, "expected " + std::to_string(t.names.size()) + " values");
        for (std::size_t k = 0; k < t.names.size(); ++k) t.columns[k].push_back(number(k));
      }
    } else {
      bad(file, n, "unknown line '" + fields[0] + "' (scalar, table or end)");
    }
  }
}

}  // namespace saltation::cases
