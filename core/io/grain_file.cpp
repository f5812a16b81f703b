#include "grain_file.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "../exit_codes.hpp"
#include "atomic_file.hpp"

namespace saltation {

namespace {
// One number of the box header, finite, or an error naming the file, the line and the field.
double header_number(const std::string& text, const char* field, const std::filesystem::path& path, int line) {
  std::istringstream in(text);
  double v = 0.0;
  std::string rest;
  if (!(in >> v) || (in >> rest) || !std::isfinite(v))
    throw std::invalid_argument(path.string() + ":" + std::to_string(line) + ": the '# box:' header's " + field +
                                " is '" + text + "', not a finite number");
  return v;
}
}  // namespace

GrainFile read_grain_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument("grain file " + path.string() + ": no such file");
  if (std::filesystem::is_directory(path))
    throw std::invalid_argument("grain file " + path.string() + " is a directory, not a file");
  std::ifstream in(path);
  if (!in) throw IoFailure("cannot read grain file " + path.string());
  const std::regex box_line(
      R"(#\s*box:\s*(\S+)\s+(\S+)\s+xlo\s+xhi\s*;\s*(\S+)\s+(\S+)\s+ylo\s+yhi\s*;\s*(\S+)\s+(\S+)\s+zlo\s+zhi)");
  bool have_box = false;
  double xlo = 0, xhi = 0, ylo = 0, yhi = 0, zlo = 0, zhi = 0;
  struct Row { double d, x, y, z; };
  std::vector<Row> rows;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::smatch m;
    if (std::regex_search(line, m, box_line)) {
      double* field[] = {&xlo, &xhi, &ylo, &yhi, &zlo, &zhi};
      const char* names[] = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
      for (int k = 0; k < 6; ++k) *field[k] = header_number(m[k + 1], names[k], path, number);
      have_box = true;
      continue;
    }
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    Row r{};
    std::string extra;
    if (!(fields >> r.d >> r.x >> r.y >> r.z) || (fields >> extra) || !(r.d > 0))
      throw std::invalid_argument(path.string() + ":" + std::to_string(number) +
                               ": expected 'diameter x y z' with diameter > 0, got '" + line + "'");
    rows.push_back(r);
  }
  if (!have_box) throw std::invalid_argument(path.string() + ": no '# box: ...' header line");
  if (rows.empty()) throw std::invalid_argument(path.string() + ": no grains");
  if (ylo != 0.0) throw std::invalid_argument(path.string() + ": the bottom wall must be at ylo = 0");
  if (!(xhi > xlo) || !(yhi > 0))
    throw std::invalid_argument(path.string() + ": the '# box:' header needs xhi > xlo and yhi > 0");
  bool planar = true;
  for (const Row& r : rows) planar = planar && r.z == 0.0;
  GrainFile f;
  f.box.dimension = planar ? 2 : 3;
  f.box.length = xhi - xlo;
  f.box.height = yhi;
  f.box.width = planar ? 1.3 : zhi - zlo;  // 2D: the feedback slab W = 1.3 D_mean (L2103-2107)
  f.grains.reserve(rows.size());
  for (const Row& r : rows) f.grains.add(r.d, r.x - xlo, r.y, planar ? 0.0 : r.z - zlo);
  return f;
}

void write_grain_file(const std::filesystem::path& path, const Box& box, const Grains& grains) {
  AtomicTextFile file(path);
  auto& out = file.stream();
  out << "# grains: diameter x y z (reduced units, D_mean = 1, y vertical, gravity -y)\n";
  const double zlo = box.dimension == 3 ? 0.0 : -0.5, zhi = box.dimension == 3 ? box.width : 0.5;
  out << "# box: 0 " << box.length << " xlo xhi ; 0 " << box.height << " ylo yhi ; " << zlo << " " << zhi
      << " zlo zhi\n";
  for (std::uint32_t i : grains.order_by_id())
    out << 2.0 * grains.radius[i] << ' ' << grains.x[i] << ' ' << grains.y[i] << ' ' << grains.z[i] << '\n';
  file.commit();
}

}  // namespace saltation
