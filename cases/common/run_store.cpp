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
constexpr const char* format_line = "# saltation run v1";

[[noreturn]] void bad(const std::filesystem::path& file, int line, const std::string& what) {
  throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + what);
}
}  // namespace

std::string executable_fingerprint() {
  static const std::string fingerprint = [] {
    std::ifstream exe("/proc/self/exe", std::ios::binary);
    Fnv1a h;
    char buffer[1 << 16];
    while (exe.read(buffer, sizeof buffer) || exe.gcount() > 0) h.add(buffer, static_cast<std::size_t>(exe.gcount()));
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << h.value();
    return s.str();
  }();
  return fingerprint;
}

void save_run(const std::filesystem::path& file, const std::string& key, const SaltationRunResult& r) {
  std::filesystem::create_directories(file.parent_path());
  AtomicTextFile out(file);
  std::ostream& o = out.stream();
  o << std::setprecision(17) << format_line << "\nkey\t" << key << "\n";
  o << "scalars\t" << r.stopped << '\t' << r.stopped_since_s << '\t' << r.bed_height_D << '\t' << r.max_overlap << '\t'
    << r.lid_hits << '\t' << r.particle_steps << '\t' << r.wall_seconds << '\t' << r.profiles.slice_D << '\n';
  o << "series\t" << r.t_s.size() << '\n';
  for (std::size_t k = 0; k < r.t_s.size(); ++k) o << r.t_s[k] << '\t' << r.flux[k] << '\n';
  const SliceProfiles& p = r.profiles;
  o << "profiles\t" << p.y_D.size() << '\n';
  for (std::size_t k = 0; k < p.y_D.size(); ++k)
    o << p.y_D[k] << '\t' << p.packing_fraction[k] << '\t' << p.mean_vx[k] << '\t' << p.flux[k] << '\t'
      << p.momentum_transfer[k] << '\t' << p.wind[k] << '\n';
  out.commit();
}

std::string key_without_build(const std::string& key) {
  const auto at = key.find("build=");
  if (at == std::string::npos) return key;
  const auto end = key.find(' ', at);
  return key.substr(0, at) + (end == std::string::npos ? "" : key.substr(end + 1));
}

std::optional<SaltationRunResult> load_run(const std::filesystem::path& file, const std::string& key, bool any_build) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  std::string line;
  int n = 0;
  // One line, split at tabs into numbers (strtod, so that nan and inf read back as written).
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
  auto tagged = [&](const char* tag, std::size_t values) {
    if (fields.empty() || fields[0] != tag || fields.size() != values + 1)
      bad(file, n, std::string("expected '") + tag + "' and " + std::to_string(values) + " values");
  };
  next("the format line");
  if (line != format_line) bad(file, n, "not a saltation run file (first line '" + line + "')");
  next("the key");
  const bool same_key = any_build ? line.rfind("key\t", 0) == 0 && key_without_build(line.substr(4)) == key_without_build(key)
                                  : line == "key\t" + key;
  if (!same_key) return std::nullopt;  // written by another setting: run again
  SaltationRunResult r;
  next("the scalars");
  tagged("scalars", 8);
  r.stopped = number(1) != 0.0, r.stopped_since_s = number(2), r.bed_height_D = number(3), r.max_overlap = number(4);
  r.lid_hits = static_cast<std::uint64_t>(number(5)), r.particle_steps = static_cast<std::uint64_t>(number(6));
  r.wall_seconds = number(7), r.profiles.slice_D = number(8);
  next("the series");
  tagged("series", 1);
  const auto samples = static_cast<std::size_t>(number(1));
  for (std::size_t k = 0; k < samples; ++k) {
    next("the end of the series");
    r.t_s.push_back(number(0)), r.flux.push_back(number(1));
  }
  next("the profiles");
  tagged("profiles", 1);
  const auto slices = static_cast<std::size_t>(number(1));
  SliceProfiles& p = r.profiles;
  for (std::size_t k = 0; k < slices; ++k) {
    next("the end of the profiles");
    p.y_D.push_back(number(0)), p.packing_fraction.push_back(number(1)), p.mean_vx.push_back(number(2));
    p.flux.push_back(number(3)), p.momentum_transfer.push_back(number(4)), p.wind.push_back(number(5));
  }
  return r;
}

}  // namespace saltation::cases
