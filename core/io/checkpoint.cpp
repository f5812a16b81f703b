#include "checkpoint.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "../fnv1a.hpp"
#include "atomic_file.hpp"

namespace saltation {

namespace {
// The models' columns (Grains::add_column) in a group `columns`, one dataset each under its own
// name, in the order of the grains' other datasets; the group's attributes hold the columns'
// order (their indices, which the models hold) and each one's initial value. No group without
// columns, so that files of a run without them are the files it wrote before columns existed.
template <class Gather>
void write_columns(hid_t group, const Grains& g, Gather gather) {
  if (g.columns().empty()) return;
  auto columns = h5::create_group(group, "columns");
  std::string names;
  for (const GrainColumn& c : g.columns()) {
    h5::write(columns.id(), c.name, gather(c.values));
    h5::write_attribute(columns.id(), "initial_" + c.name, c.initial);
    names += (names.empty() ? "" : " ") + c.name;
  }
  h5::write_attribute(columns.id(), "names", names);
}

void read_columns(hid_t group, Grains& g) {
  if (!h5::exists(group, "columns")) return;
  auto columns = h5::open_group(group, "columns");
  std::istringstream names(h5::read_attribute_string(columns.id(), "names"));
  for (std::string name; names >> name;) {
    const std::size_t k = g.add_column(name, h5::read_attribute_double(columns.id(), "initial_" + name));
    std::vector<double> values = h5::read_doubles(columns.id(), name);
    if (values.size() != g.size()) throw std::runtime_error("grain column " + name + " of another length than the grains");
    g.column(k) = std::move(values);
  }
}
}  // namespace

void write_grains(hid_t group, const Grains& g, bool memory_order, const Box* wrap_into) {
  std::vector<std::uint32_t> order(g.size());
  if (memory_order)
    for (std::size_t i = 0; i < g.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  else
    order = g.order_by_id();
  auto gather = [&](const std::vector<double>& a, double scale = 1.0) {
    std::vector<double> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = scale * a[order[k]];
    return out;
  };
  h5::write(group, "diameter", gather(g.radius, 2.0));
  // The masses as the run weighed them (grain_mass.hpp): a reader need not know the rule.
  h5::write(group, "mass", gather(g.mass));
  std::vector<double> x = gather(g.x), z = gather(g.z);
  if (wrap_into) {
    for (double& v : x) v = wrap_into_period(v, wrap_into->length);
    if (wrap_into->periodic_z())
      for (double& v : z) v = wrap_into_period(v, wrap_into->width);
  }
  h5::write(group, "x", x), h5::write(group, "y", gather(g.y)), h5::write(group, "z", z);
  h5::write(group, "vx", gather(g.vx)), h5::write(group, "vy", gather(g.vy)), h5::write(group, "vz", gather(g.vz));
  std::vector<std::uint32_t> ids(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) ids[k] = g.id[order[k]];
  h5::write(group, "id", ids);
  if (memory_order) {
    h5::write(group, "fx", g.fx), h5::write(group, "fy", g.fy), h5::write(group, "fz", g.fz);
  }
  write_columns(group, g, gather);
}

Grains read_grains(hid_t group) {
  const auto d = h5::read_doubles(group, "diameter");
  const auto x = h5::read_doubles(group, "x"), y = h5::read_doubles(group, "y"), z = h5::read_doubles(group, "z");
  const auto vx = h5::read_doubles(group, "vx"), vy = h5::read_doubles(group, "vy"), vz = h5::read_doubles(group, "vz");
  const auto id = h5::read_u32(group, "id");
  const std::size_t n = d.size();
  for (const auto* a : {&x, &y, &z, &vx, &vy, &vz})
    if (a->size() != n) throw std::runtime_error("grain datasets of different lengths");
  Grains g;
  g.reserve(n);
  for (std::size_t i = 0; i < n; ++i) g.add(d[i], x[i], y[i], z[i], vx[i], vy[i], vz[i]);
  g.id = id;
  // Files written before masses were stored hold spheres (Grains::add's weight).
  if (h5::exists(group, "mass")) {
    g.mass = h5::read_doubles(group, "mass");
    if (g.mass.size() != n) throw std::runtime_error("grain datasets of different lengths");
    for (std::size_t i = 0; i < n; ++i) g.inv_mass[i] = 1.0 / g.mass[i];
  }
  if (h5::exists(group, "fx")) g.fx = h5::read_doubles(group, "fx"), g.fy = h5::read_doubles(group, "fy"),
                               g.fz = h5::read_doubles(group, "fz");
  read_columns(group, g);
  return g;
}

std::uint64_t checksum(const Checkpoint& c) {
  Fnv1a h;
  const auto add = [&](const auto& v) {  // its length too, so that no two layouts hash alike
    const std::uint64_t n = v.size();
    h.add(&n, sizeof n);
    h.add(v.data(), v.size() * sizeof v[0]);
  };
  const Simulation::State& s = c.state;
  const Grains& g = s.grains;
  for (const auto* a : {&g.radius, &g.mass, &g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.fx, &g.fy, &g.fz}) add(*a);
  add(g.id);
  for (const GrainColumn& column : g.columns()) h.add(column.name), h.add(column.initial), add(column.values);
  add(s.x_ref), add(s.y_ref), add(s.z_ref);
  // A state with no settled bed hashes as before there was one.
  if (s.settled_grains > 0) add(std::vector<std::uint64_t>{s.settled_grains});
  add(std::vector<std::uint64_t>{s.steps, s.lid_hits, c.series_bytes, c.series_checksum, c.snapshots_written});
  add(std::vector<double>{s.time, s.bed_height, s.max_overlap_seen});
  add(c.random_state);
  for (const auto& f : s.field_states) add(f);
  for (const auto& o : c.observer_states) add(o);
  h.add(c.scene_fingerprint);
  return h.value();
}

namespace {
std::string hex(std::uint64_t v) {
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << v;
  return s.str();
}
}  // namespace

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& c, const Provenance* provenance) {
  {
    auto file = h5::create_file(partial_path(path));
    const hid_t f = file.id();
    const auto& s = c.state;
    auto grains = h5::create_group(f, "grains");
    write_grains(grains.id(), s.grains, /*memory_order=*/true);
    h5::write(f, "x_ref", s.x_ref), h5::write(f, "y_ref", s.y_ref), h5::write(f, "z_ref", s.z_ref);
    // The pair list's settled bed: its reference positions are of another build than the others'.
    h5::write(f, "settled_grains", std::vector<std::uint64_t>{s.settled_grains});
    h5::write(f, "counters",
              std::vector<std::uint64_t>{s.steps, s.lid_hits, c.series_bytes, c.snapshots_written, c.series_checksum});
    h5::write(f, "scalars", std::vector<double>{s.time, s.bed_height, s.max_overlap_seen});
    h5::write(f, "random_state", c.random_state);
    auto fields = h5::create_group(f, "fields");
    for (std::size_t k = 0; k < s.field_states.size(); ++k) h5::write(fields.id(), std::to_string(k), s.field_states[k]);
    auto observers = h5::create_group(f, "observers");
    for (std::size_t k = 0; k < c.observer_states.size(); ++k)
      h5::write(observers.id(), std::to_string(k), c.observer_states[k]);
    h5::write_attribute(f, "scene_fingerprint", c.scene_fingerprint);
    h5::write_attribute(f, "checksum", hex(checksum(c)));
    if (provenance) write_provenance(f, *provenance);
  }
  commit_partial(path);
}

namespace {
Checkpoint read_checkpoint_file(const std::filesystem::path& path) {
  auto file = h5::open_file(path);
  const hid_t f = file.id();
  Checkpoint c;
  auto& s = c.state;
  {
    auto grains = h5::open_group(f, "grains");
    s.grains = read_grains(grains.id());
  }
  s.x_ref = h5::read_doubles(f, "x_ref"), s.y_ref = h5::read_doubles(f, "y_ref"), s.z_ref = h5::read_doubles(f, "z_ref");
  if (h5::exists(f, "settled_grains")) {  // none in a checkpoint written before the settled bed
    const auto settled = h5::read_u64(f, "settled_grains");
    if (settled.size() != 1 || settled[0] > s.x_ref.size()) throw std::runtime_error("not a checkpoint of this version");
    s.settled_grains = settled[0];
  }
  const auto counters = h5::read_u64(f, "counters");
  const auto scalars = h5::read_doubles(f, "scalars");
  if (counters.size() != 5 || scalars.size() != 3) throw std::runtime_error("not a checkpoint of this version");
  s.steps = counters[0], s.lid_hits = counters[1], c.series_bytes = counters[2], c.snapshots_written = counters[3];
  c.series_checksum = counters[4];
  s.time = scalars[0], s.bed_height = scalars[1], s.max_overlap_seen = scalars[2];
  c.random_state = h5::read_bytes(f, "random_state");
  auto fields = h5::open_group(f, "fields");
  for (std::size_t k = 0; h5::exists(fields.id(), std::to_string(k)); ++k)
    s.field_states.push_back(h5::read_doubles(fields.id(), std::to_string(k)));
  if (h5::exists(f, "observers")) {
    auto observers = h5::open_group(f, "observers");
    for (std::size_t k = 0; h5::exists(observers.id(), std::to_string(k)); ++k)
      c.observer_states.push_back(h5::read_doubles(observers.id(), std::to_string(k)));
  }
  c.scene_fingerprint = h5::read_attribute_string(f, "scene_fingerprint");
  if (!h5::attribute_exists(f, "checksum")) throw std::runtime_error("it has no checksum (written by an older saltation)");
  const std::string stored = h5::read_attribute_string(f, "checksum"), computed = hex(checksum(c));
  if (stored != computed)
    throw std::runtime_error("its contents do not match its checksum (" + computed + ", written " + stored + ")");
  return c;
}
}  // namespace

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::runtime_error("no such file: " + path.string());
  try {
    const h5::QuietErrors quiet;  // a damaged file is reported once, below
    return read_checkpoint_file(path);
  } catch (const std::exception& e) {
    throw CorruptCheckpoint("checkpoint " + path.string() + " is corrupted or not a checkpoint of this saltation (" +
                            e.what() + "): it is not resumed");
  }
}

std::string read_checkpoint_fingerprint(const std::filesystem::path& path) {
  try {
    const h5::QuietErrors quiet;
    auto file = h5::open_file(path);
    return h5::read_attribute_string(file.id(), "scene_fingerprint");
  } catch (const std::exception& e) {
    throw CorruptCheckpoint("checkpoint " + path.string() + " is corrupted or not a checkpoint of this saltation (" +
                            e.what() + "): it is not resumed");
  }
}

}  // namespace saltation
