#include "provenance.hpp"

#include <omp.h>

#include <ctime>
#include <sstream>

#include "hdf5.hpp"
#include "scene.hpp"

namespace saltation {

Provenance provenance_of(const Scene& scene, const std::string& program, const BuildInfo& build) {
  Provenance p;
  p.program = program + " " + build.version;
  p.commit = build.commit;
  p.date = utc_now();
  p.threads = static_cast<unsigned>(omp_get_max_threads());
  p.seed = scene.seed;
  p.scene_file = scene.source_name;
  p.scene = canonical_text(scene);
  return p;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

void write_provenance(hid_t object, const Provenance& p) {
  h5::write_attribute(object, "program", p.program);
  h5::write_attribute(object, "commit", p.commit);
  h5::write_attribute(object, "date", p.date);
  h5::write_attribute(object, "threads", std::uint64_t{p.threads});
  h5::write_attribute(object, "seed", p.seed);
  h5::write_attribute(object, "scene_file", p.scene_file);
  h5::write_attribute(object, "scene", p.scene);
}

std::string provenance_comments(const Provenance& p, bool with_scene) {
  std::ostringstream out;
  out << "# provenance: " << p.program << ", commit " << p.commit << "; started " << p.date << " on " << p.threads
      << (p.threads == 1 ? " thread" : " threads") << "; seed " << p.seed << "; scene " << p.scene_file << "\n";
  if (with_scene) {
    std::istringstream lines(p.scene);
    for (std::string line; std::getline(lines, line);) out << "# scene: " << line << "\n";
  }
  return out.str();
}

}  // namespace saltation
