#include "bed.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "fnv1a.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5.hpp"
#include "random.hpp"
#include "units.hpp"

namespace saltation {

std::size_t BedRecipe::grains_for_layers(const Box& box, double layers) {
  const double per_layer = box.dimension == 3 ? box.length * box.width : box.length;
  const double grains = layers * per_layer;
  // Checked before the conversion, which would overflow: grain indices are 32 bits (neighbour_list.hpp).
  if (!(grains <= 4294967295.0)) {
    std::ostringstream msg;
    msg << "value " << layers << " on a bed of " << per_layer << " D_mean^" << (box.dimension == 3 ? 2 : 1) << " is "
        << grains << " grains, more than the 4294967295 that 32-bit grain indices can count";
    throw std::invalid_argument(msg.str());
  }
  return static_cast<std::size_t>(std::llround(grains));
}

std::string BedRecipe::key() const {
  const Box& b = setup.box;
  const ContactClasses& c = setup.contact;
  std::ostringstream k;
  k.precision(17);
  k << "bed v1 dim=" << b.dimension << " L=" << b.length << " H=" << b.height << " W=" << b.width
    << " N=" << grains << " sigma=" << diameter_sigma_rel << " seed=" << seed << " tau_c=" << c.contact_time
    << " e=" << c.restitution_bed << " e_w=" << c.restitution_wall << " n_c=" << setup.steps_per_contact
    << " g=" << setup.gravity << " skin=" << setup.neighbour_skin << " ke=" << kinetic_energy << " window=" << window;
  // Added with the option; absent when off, so the beds stored before it keep their names.
  if (c.wall_tangential_damping) k << " wall_tangential_damping=1";
  if (c.tangential_dashpot) k << " tangential_dashpot=1";
  if (setup.grain_mass != GrainMass::sphere) k << " grain_mass=" << name(setup.grain_mass);
  if (c.calibrated_restitution) k << " calibrated_restitution=1";
  return k.str();
}

Grains pour_bed(const BedRecipe& r) {
  const Box& box = r.setup.box;
  Random random(r.seed);
  const double d_max = 1.0 + 3.0 * r.diameter_sigma_rel;  // diameters are cut at +-3 sigma
  const double a = 1.05 * d_max;                           // lattice spacing: no initial overlap
  const int nx = std::max(1, static_cast<int>(box.length / a));
  const int nz = box.dimension == 3 ? std::max(1, static_cast<int>(box.width / a)) : 1;
  const double ax = box.length / nx, az = box.dimension == 3 ? box.width / nz : 0.0;
  const std::size_t per_layer = static_cast<std::size_t>(nx) * nz;
  const std::size_t layers = (r.grains + per_layer - 1) / per_layer;
  if ((static_cast<double>(layers) + 0.5) * a > box.height) {
    std::ostringstream msg;
    msg << "height_D = " << box.height << " is too low to pour " << r.grains << " grains: the loose lattice needs "
        << (static_cast<double>(layers) + 0.5) * a << " D_mean";
    throw std::invalid_argument(msg.str());
  }
  Grains g;
  g.reserve(r.grains);
  for (std::size_t k = 0; k < r.grains; ++k) {
    const std::size_t layer = k / per_layer, in_layer = k % per_layer;
    const double d = random.diameter(1.0, r.diameter_sigma_rel);
    // A small random offset and velocity break the lattice's symmetry, so the bed packs randomly.
    const double jitter = 0.5 * (a - d_max);
    const double x = (static_cast<double>(in_layer % nx) + 0.5) * ax + random.uniform(-jitter, jitter);
    const double z = box.dimension == 3
                         ? (static_cast<double>(in_layer / nx) + 0.5) * az + random.uniform(-jitter, jitter)
                         : 0.0;
    const double y = (static_cast<double>(layer) + 0.5) * a;
    const double vx = random.gaussian(0.1), vz = box.dimension == 3 ? random.gaussian(0.1) : 0.0;
    g.add(d, x, y, z, vx, random.gaussian(0.1), vz);
  }
  return g;
}

Grains settle_bed(const BedRecipe& r, SettleReport& report, const std::function<void(double, double)>& progress) {
  Simulation sim(r.setup, pour_bed(r));
  const auto window_steps = static_cast<std::uint64_t>(std::ceil(r.window / sim.dt()));
  const std::uint64_t samples = 20;
  const double mean_mass = grain_mass(r.setup.grain_mass, 1.0);
  const double n = static_cast<double>(sim.grains().size());
  double previous = INFINITY;
  for (;;) {
    double ke = 0.0;
    for (std::uint64_t s = 0; s < samples; ++s) {
      sim.run(window_steps / samples);
      ke += sim.grains().kinetic_energy() / (n * mean_mass * r.setup.gravity);
    }
    ke /= static_cast<double>(samples);
    if (progress) progress(sim.time(), ke);
    const bool quiet = ke < r.kinetic_energy, stopped_falling = ke > 0.8 * previous;
    if (quiet && (stopped_falling || ke < 1e-3 * r.kinetic_energy)) {
      report.time = sim.time();
      report.kinetic_energy_per_grain = ke;
      // The pair search wraps periodic coordinates only when it rebuilds, so a grain may have
      // crossed x = L (or z = W) since; hand the bed back inside the box, where a scene expects it.
      // (x = -1e-17 wraps to L by rounding: that is 0.)
      auto wrap = [](double v, double period) {
        v -= period * std::floor(v / period);
        return v < period ? v : 0.0;
      };
      Grains g = sim.grains();
      const Box& box = r.setup.box;
      for (std::size_t i = 0; i < g.size(); ++i) {
        g.x[i] = wrap(g.x[i], box.length);
        if (box.periodic_z()) g.z[i] = wrap(g.z[i], box.width);
      }
      return g;
    }
    if (sim.time() > r.time_limit) {
      std::ostringstream msg;
      msg << "the bed did not settle within " << r.time_limit << " time units: kinetic energy per grain " << ke
          << " m g D, settled below " << r.kinetic_energy;
      throw std::runtime_error(msg.str());
    }
    previous = ke;
  }
}

namespace {
namespace fs = std::filesystem;

// bed-<dim>d-<16 hex digits of the recipe's hash>: the start of the name of every bed of a recipe,
// whichever build settled it.
std::string recipe_stem(const std::string& key, int dimension) {
  Fnv1a h;
  h.add(key);
  char buf[64];
  std::snprintf(buf, sizeof buf, "bed-%dd-%016llx", dimension, static_cast<unsigned long long>(h.value()));
  return buf;
}

struct StoredBed {
  fs::path file;
  std::string physics;  // "": a bed from before beds recorded their build
  fs::file_time_type settled;
};

// The store's beds of this recipe (the recipe they record checked, not only its hash), the one
// settled first first. A bed file is written once and renamed into place (commit_partial), so
// its modification time is when it was settled; the name breaks ties, so the order is a rule.
std::vector<StoredBed> beds_of_recipe(const fs::path& directory, const std::string& stem, const std::string& key) {
  std::vector<StoredBed> found;
  if (!fs::is_directory(directory)) return found;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    const std::string name = entry.path().filename().string();
    // <stem>.h5 (no build recorded) or <stem>-<fingerprint>.h5; not a .partial being written.
    if (!name.starts_with(stem) || !name.ends_with(".h5")) continue;
    const std::string build = name.substr(stem.size(), name.size() - stem.size() - 3);
    if (!build.empty() && build[0] != '-') continue;
    auto f = h5::open_file(entry.path());
    if (h5::read_attribute_string(f.id(), "recipe") != key) continue;  // another recipe of the same hash
    found.push_back({entry.path(),
                     h5::attribute_exists(f.id(), "physics") ? h5::read_attribute_string(f.id(), "physics") : "",
                     entry.last_write_time()});
  }
  std::sort(found.begin(), found.end(), [](const StoredBed& a, const StoredBed& b) {
    return a.settled != b.settled ? a.settled < b.settled : a.file < b.file;
  });
  return found;
}

std::string of_physics(const std::string& physics) {
  return physics.empty() ? "of a physics not recorded (settled before beds recorded their build)" : "of physics " + physics;
}
}  // namespace

Grains settled_bed(const BedRecipe& r, const BedStore& store, SettleReport& report,
                   const std::function<void(double, double)>& progress) {
  if (store.build.empty() || store.build.find_first_not_of("0123456789abcdefghijklmnopqrstuvwxyz") != std::string::npos)
    throw std::invalid_argument("bed store " + store.directory.string() + ": the physics fingerprint \"" + store.build +
                                "\" is not one: expected lower-case letters and digits (physics_fingerprint.hpp)");
  const std::string key = r.key();
  const std::string stem = recipe_stem(key, r.setup.box.dimension);
  const std::vector<StoredBed> found = beds_of_recipe(store.directory, stem, key);
  const StoredBed* reuse = nullptr;
  for (const StoredBed& b : found)
    if (b.physics == store.build && !reuse) reuse = &b;
  if (store.any_build && !found.empty()) reuse = &found.front();
  report = SettleReport{};
  if (reuse) {
    report.from_store = true;
    report.file = reuse->file;
    report.physics = reuse->physics;
    auto f = h5::open_file(reuse->file);
    report.time = h5::read_attribute_double(f.id(), "settle_time");
    report.kinetic_energy_per_grain = h5::read_attribute_double(f.id(), "kinetic_energy_per_grain");
    for (const StoredBed& b : found)
      if (&b != reuse) report.other_physics.push_back(b.physics);
    return read_grains(f.id());
  }
  const fs::path path = store.directory / (stem + "-" + store.build + ".h5");
  for (const StoredBed& b : found)
    if (b.file != path) report.other_physics.push_back(b.physics);  // kept beside this build's bed
  Grains g = settle_bed(r, report, progress);
  report.file = path;
  report.physics = store.build;
  fs::create_directories(store.directory);
  {
    auto f = h5::create_file(partial_path(path));
    write_grains(f.id(), g, /*memory_order=*/false);
    h5::write_attribute(f.id(), "recipe", key);
    h5::write_attribute(f.id(), "physics", store.build);
    h5::write_attribute(f.id(), "settle_time", report.time);
    h5::write_attribute(f.id(), "kinetic_energy_per_grain", report.kinetic_energy_per_grain);
  }
  commit_partial(path);
  // Hand back the bed exactly as a later run reads it from the store (id order), so the first
  // run and every later one start from the same state.
  auto f = h5::open_file(path);
  return read_grains(f.id());
}

std::string describe(const SettleReport& report, const BedStore& store) {
  std::ostringstream s;
  if (report.from_store) {
    s << "reused from " << report.file.string();
    if (report.physics != store.build)
      s << ", " << of_physics(report.physics) << " (this build is " << store.build << "; any build's bed allowed)";
    return s.str();
  }
  s << "settled " << (report.other_physics.empty() ? "" : "afresh ") << "into " << report.file.string() << " in "
    << report.time << " time units";
  if (!report.other_physics.empty()) {
    s << " (the store's " << (report.other_physics.size() == 1 ? "bed of this recipe is " : "beds of this recipe are ");
    for (std::size_t k = 0; k < report.other_physics.size(); ++k) s << (k ? ", " : "") << of_physics(report.other_physics[k]);
    s << (report.other_physics.size() == 1 ? ", " : "; ") << "this build is " << store.build << ")";
  }
  return s.str();
}

double packing_fraction(const Grains& g, const Box& box, double y_low, double y_high) {
  double filled = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (g.y[i] < y_low || g.y[i] >= y_high) continue;
    const double r = g.radius[i];
    filled += box.dimension == 3 ? 4.0 / 3.0 * M_PI * r * r * r : M_PI * r * r;
  }
  const double slab = (y_high - y_low) * box.length * (box.dimension == 3 ? box.width : 1.0);
  return filled / slab;
}

}  // namespace saltation
