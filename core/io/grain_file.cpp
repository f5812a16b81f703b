#include "grain_file.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "atomic_file.hpp"

namespace saltation {

GrainFile read_grain_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open grain file " + path.string());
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
      xlo = std::stod(m[1]), xhi = std::stod(m[2]), ylo = std::stod(m[3]);
      yhi = std::stod(m[4]), zlo = std::stod(m[5]), zhi = std::stod(m[6]);
      have_box = true;
      continue;
    }
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    Row r{};
    std::string extra;
    if (!(fields >> r.d >> r.x >> r.y >> r.z) || (fields >> extra) || !(r.d > 0))
      throw std::runtime_error(path.string() + ":" + std::to_string(number) +
                               ": expected 'diameter x y z' with diameter > 0, got '" + line + "'");
    rows.push_back(r);
  }
  if (!have_box) throw std::runtime_error(path.string() + ": no '# box: ...' header line");
  if (rows.empty()) throw std::runtime_error(path.string() + ": no grains");
  if (ylo != 0.0) throw std::runtime_error(path.string() + ": the bottom wall must be at ylo = 0");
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
