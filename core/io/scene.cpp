#include "scene.hpp"

#include <toml++/toml.h>

#include "../exit_codes.hpp"
#include "../fnv1a.hpp"
#include "scene_size.hpp"
#include "../optional_physics.hpp"

#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace saltation {

namespace {

// One row per key: where it lives, what it means, and how it is stored.
struct Key {
  std::string section, name, type, default_text, doc;
  std::function<void(Scene&, const toml::node&, const std::string& where)> apply;
  // The resolved value in TOML syntax, for the canonical text (scene.hpp); empty: this key is
  // another spelling of a value that a key of its own dumps (layers = grains, restitution =
  // restitution_bed), or it does not change what a run computes (where files go, progress).
  std::function<std::string(const Scene&)> dump;
};

[[noreturn]] void fail(const std::string& where, const std::string& why) {
  throw std::invalid_argument(where + ": " + why);
}

// TOML has nan and inf; no key takes them.
double number(const toml::node& n, const std::string& where) {
  const auto v = n.value<double>();
  if (!v) fail(where, "must be a number");
  if (!std::isfinite(*v)) fail(where, "value " + std::string(std::isnan(*v) ? "nan" : *v > 0 ? "inf" : "-inf") + " is not a finite number");
  return *v;
}
double number_in(const toml::node& n, const std::string& where, double lo, double hi, const std::string& range) {
  const double v = number(n, where);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream msg;
    msg << "value " << v << " is out of range: " << range;
    fail(where, msg.str());
  }
  return v;
}
double positive(const toml::node& n, const std::string& where) {
  const double v = number(n, where);
  if (!(v > 0)) {
    std::ostringstream msg;
    msg << "value " << v << " is out of range: must be > 0";
    fail(where, msg.str());
  }
  return v;
}
std::int64_t integer(const toml::node& n, const std::string& where, std::int64_t lo, std::int64_t hi) {
  auto v = n.value_exact<std::int64_t>();
  if (!v) fail(where, "must be an integer");
  if (*v < lo || *v > hi)
    fail(where, "value " + std::to_string(*v) + " is out of range: " + std::to_string(lo) + " to " + std::to_string(hi));
  return *v;
}
bool boolean(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<bool>()) return *v;
  fail(where, "must be true or false");
}
std::string text(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<std::string>()) return *v;
  fail(where, "must be a string");
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream o;
  o.precision(17);
  o << v;
  std::string t = o.str();
  // TOML tells floats from integers by a '.' or an exponent.
  if (t.find_first_of(".eE") == std::string::npos) t += ".0";
  return t;
}
std::string integer_text(std::uint64_t v) { return std::to_string(v); }
std::string flag(bool v) { return v ? "true" : "false"; }
std::string quoted(const std::string& v) { return "\"" + v + "\""; }
const auto none = [](const Scene&) { return std::string(); };

using N = const toml::node&;
using W = const std::string&;
const double big = 1e300;

const std::vector<Key>& schema() {
  using S = const Scene&;
  static const std::vector<Key> keys = {
      {"scene", "dimension", "integer", "3", "2 (grains in the x-y plane) or 3",
       [](Scene& s, N n, W w) { s.setup.box.dimension = static_cast<int>(integer(n, w, 2, 3)); },
       [](S s) { return integer_text(s.setup.box.dimension); }},
      {"scene", "seed", "integer", "1", "seed of the run's random numbers (bed, trigger, perturbations); same seed, same output",
       [](Scene& s, N n, W w) { s.seed = static_cast<std::uint64_t>(integer(n, w, 0, INT64_MAX)); },
       [](S s) { return integer_text(s.seed); }},
      {"scene", "duration_s", "number", "1.0", "simulated time, seconds",
       [](Scene& s, N n, W w) { s.duration_s = positive(n, w); }, [](S s) { return num(s.duration_s); }},
      {"domain", "length_D", "number", "50", "L_x in D_mean, periodic",
       [](Scene& s, N n, W w) { s.setup.box.length = positive(n, w); }, [](S s) { return num(s.setup.box.length); }},
      {"domain", "height_D", "number", "100", "L_y in D_mean: wall at 0, reflective lid at L_y",
       [](Scene& s, N n, W w) { s.setup.box.height = positive(n, w); }, [](S s) { return num(s.setup.box.height); }},
      {"domain", "width_D", "number", "7.5 (3D), 1.3 (2D)", "L_z in D_mean: periodic in 3D; slab thickness W in 2D",
       [](Scene& s, N n, W w) { s.setup.box.width = positive(n, w); }, [](S s) { return num(s.setup.box.width); }},
      {"material", "diameter_mean_m", "number", "2.0e-4", "D_mean, m",
       [](Scene& s, N n, W w) { s.material.diameter_mean_m = positive(n, w); },
       [](S s) { return num(s.material.diameter_mean_m); }},
      {"material", "diameter_sigma_rel", "number", "0.15", "standard deviation of diameters / D_mean (0 to 0.3)",
       [](Scene& s, N n, W w) { s.material.diameter_sigma_rel = number_in(n, w, 0.0, 0.3, "0 to 0.3"); },
       [](S s) { return num(s.material.diameter_sigma_rel); }},
      {"material", "grain_density", "number", "2650", "rho_s, kg/m^3",
       [](Scene& s, N n, W w) { s.material.grain_density = positive(n, w); },
       [](S s) { return num(s.material.grain_density); }},
      {"material", "air_density", "number", "1.174", "rho_a, kg/m^3",
       [](Scene& s, N n, W w) { s.material.air_density = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return num(s.material.air_density); }},
      {"material", "air_viscosity", "number", "1.8702e-5", "mu, kg/(m s)",
       [](Scene& s, N n, W w) { s.material.air_viscosity = positive(n, w); },
       [](S s) { return num(s.material.air_viscosity); }},
      {"material", "gravity", "number", "9.81", "g, m/s^2 (sets the time unit sqrt(D_mean/g))",
       [](Scene& s, N n, W w) { s.material.gravity = positive(n, w); }, [](S s) { return num(s.material.gravity); }},
      {"material", "grain_mass", "string", "\"disk\" (2D), \"sphere\" (3D)",
       "how a grain of diameter D_i weighs: \"sphere\" (pi D_i^3/6) or, in 2D, \"disk\" of thickness D_mean (pi D_i^2/4 D_mean)",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v != "sphere" && v != "disk") fail(w, "value \"" + v + "\" is not one of \"sphere\", \"disk\"");
         s.setup.grain_mass = grain_mass_named(v);
       },
       [](S s) { return quoted(name(s.setup.grain_mass)); }},
      {"material", "gravity_on", "bool", "true", "false: no gravity (tests of conservation)",
       [](Scene& s, N n, W w) { s.gravity_on = boolean(n, w); }, [](S s) { return flag(s.gravity_on); }},
      {"material", "buoyancy", "bool", "true", "gravity reduced by (1 - rho_a/rho_s)",
       [](Scene& s, N n, W w) { s.material.buoyancy = boolean(n, w); }, [](S s) { return flag(s.material.buoyancy); }},
      {"contact", "tau_c", "number", "0.05", "contact time t_c / sqrt(D_mean/g): the stiffness",
       [](Scene& s, N n, W w) { s.setup.contact.contact_time = positive(n, w); },
       [](S s) { return num(s.setup.contact.contact_time); }},
      // At most 1e5: velocity Verlet's error on a contact falls as 1/n_c^2 (below 1e-9 from n_c = 3e4
      // on, where its round-off takes over), and the restitution calibration integrates each
      // class's contact some 2,500 times (discrete_restitution.cpp): about a second at 1e5.
      {"contact", "steps_per_contact", "number", "50",
       "n_c = t_c / dt, at most 1e5; too small is refused (stability bound)",
       [](Scene& s, N n, W w) { s.setup.steps_per_contact = number_in(n, w, 1e-300, 1e5, "> 0, at most 1e5"); },
       [](S s) { return num(s.setup.steps_per_contact); }},
      {"contact", "restitution", "number", "0.7", "e of grain-grain pairs (e_bed when mid-air differs), 0 < e <= 1",
       [](Scene& s, N n, W w) {
         s.setup.contact.restitution_bed = s.setup.contact.restitution_midair = number_in(n, w, 1e-300, 1.0, "0 < e <= 1");
       },
       [](S s) { return num(s.setup.contact.restitution_bed); }},
      {"contact", "restitution_midair", "number", "= restitution", "e of pairs with both centres above h0 (ch. 7)",
       [](Scene& s, N n, W w) { s.setup.contact.restitution_midair = number_in(n, w, 1e-300, 1.0, "0 < e <= 1"); },
       [](S s) { return num(s.setup.contact.restitution_midair); }},
      {"contact", "midair_collisions", "bool", "true", "false: pairs above h0 pass through each other",
       [](Scene& s, N n, W w) { s.setup.contact.midair_collisions = boolean(n, w); },
       [](S s) { return flag(s.setup.contact.midair_collisions); }},
      {"contact", "restitution_wall", "number", "0.5", "e_w of the bottom wall (mirror image), 0 < e <= 1",
       [](Scene& s, N n, W w) { s.setup.contact.restitution_wall = number_in(n, w, 1e-300, 1.0, "0 < e <= 1"); },
       [](S s) { return num(s.setup.contact.restitution_wall); }},
      {"contact", "wall_tangential_damping", "bool", "true",
       "true: the wall's dashpot also damps the velocity along it, so a frictionless bed cannot slide (MODEL.md §2)",
       [](Scene& s, N n, W w) { s.setup.contact.wall_tangential_damping = boolean(n, w); },
       [](S s) { return flag(s.setup.contact.wall_tangential_damping); }},
      {"contact", "tangential_dashpot", "bool", "true",
       "true: the grain-grain dashpot acts on the full relative velocity (eq. 2.17, MODEL.md §2); false: its normal part",
       [](Scene& s, N n, W w) { s.setup.contact.tangential_dashpot = boolean(n, w); },
       [](S s) { return flag(s.setup.contact.tangential_dashpot); }},
      {"contact", "calibrated_restitution", "bool", "true",
       "true: each class's damping calibrated so that the integrated contact leaves with its e at any n_c; false: continuous eta",
       [](Scene& s, N n, W w) { s.setup.contact.calibrated_restitution = boolean(n, w); },
       [](S s) { return flag(s.setup.contact.calibrated_restitution); }},
      {"contact", "max_overlap_D", "number", "the largest grain's diameter",
       "a run whose overlap (of a pair, or of a grain with the wall's mirror image) passes this, D_mean, stops as "
       "failed (exit 5), as one with a grain whose position, velocity or force is not finite; the default is the "
       "deepest overlap the contact law can describe (core/blow_up.hpp)",
       [](Scene& s, N n, W w) { s.setup.max_overlap = positive(n, w); }, none},
      {"contact", "neighbour_skin_D", "number", "0.1", "Verlet-list skin in D_mean (speed only, never results)",
       [](Scene& s, N n, W w) { s.setup.neighbour_skin = number_in(n, w, 1e-3, 1.0, "0.001 to 1"); },
       [](S s) { return num(s.setup.neighbour_skin); }},
      {"bed", "source", "string", "\"generate\"", "\"generate\" (pour and settle), \"file\" (grain file), \"grains\" ([[grain]] list)",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v == "generate") s.bed_source = Scene::BedSource::generate;
         else if (v == "file") s.bed_source = Scene::BedSource::file;
         else if (v == "grains") s.bed_source = Scene::BedSource::grains;
         else fail(w, "value \"" + v + "\" is not one of \"generate\", \"file\", \"grains\"");
       },
       [](S s) {
         using B = Scene::BedSource;
         return quoted(s.bed_source == B::generate ? "generate" : s.bed_source == B::file ? "file" : "grains");
       }},
      {"bed", "layers", "number", "", "generate: bed thickness in grain layers (N = layers x L_x L_z, or x L_x in 2D)",
       [](Scene& s, N n, W w) {
         const double layers = number_in(n, w, 0.01, 1e4, "0.01 to 10000");
         try {
           s.bed_grains = BedRecipe::grains_for_layers(s.setup.box, layers);
         } catch (const std::invalid_argument& e) {
           fail(w, e.what());
         }
       },
       none},
      {"bed", "grains", "integer", "", "generate: number of grains (instead of layers)",
       [](Scene& s, N n, W w) { s.bed_grains = static_cast<std::size_t>(integer(n, w, 1, 100000000)); },
       [](S s) { return integer_text(s.bed_grains); }},
      {"bed", "seed", "integer", "= [scene] seed", "generate: seed of the poured bed (its diameters and places)",
       [](Scene& s, N n, W w) { s.bed_seed = static_cast<std::uint64_t>(integer(n, w, 0, INT64_MAX)); },
       [](S s) { return integer_text(s.bed_seed_or_scene()); }},
      {"bed", "file", "string", "", "file: grain file (diameter x y z per line, '# box:' header)",
       [](Scene& s, N n, W w) { s.bed_file = text(n, w); }, [](S s) { return quoted(s.bed_file.string()); }},
      {"bed", "store", "string", "\"build/beds\"", "generate: where settled beds are kept, by recipe and build, and reused by the build that settled them",
       [](Scene& s, N n, W w) { s.bed_store = text(n, w); }, none},
      {"bed", "settle_kinetic_energy", "number", "1e-3", "generate: settled below this kinetic energy per grain, m g D",
       [](Scene& s, N n, W w) { s.settle_kinetic_energy = number_in(n, w, 1e-12, 1.0, "1e-12 to 1"); },
       [](S s) { return num(s.settle_kinetic_energy); }},
      {"bed", "zero_velocities", "bool", "true", "generate/file: start the run with the bed at rest",
       [](Scene& s, N n, W w) { s.zero_velocities = boolean(n, w); }, [](S s) { return flag(s.zero_velocities); }},
      {"trigger", "grains", "integer", "0 (none)",
       "at t = 0 this many of the highest bed grains are dropped from random heights above h0 (L2717, bed_excitation.hpp)",
       [](Scene& s, N n, W w) { s.trigger.count = static_cast<std::size_t>(integer(n, w, 0, 100000)); },
       [](S s) { return integer_text(s.trigger.count); }},
      {"trigger", "low_D", "number", "5", "lowest drop height above h0, D_mean",
       [](Scene& s, N n, W w) { s.trigger.low_D = number_in(n, w, 0.0, big, ">= 0"); }, [](S s) { return num(s.trigger.low_D); }},
      {"trigger", "high_D", "number", "20", "highest drop height above h0, D_mean",
       [](Scene& s, N n, W w) { s.trigger.high_D = number_in(n, w, 0.0, big, ">= 0"); }, [](S s) { return num(s.trigger.high_D); }},
      {"perturbation", "probability", "number", "0 (off)",
       "c: every interval each surface grain is lifted by D_mean with this probability (L2262-2266; 0.2 in the thesis)",
       [](Scene& s, N n, W w) { s.perturbation.probability = number_in(n, w, 0.0, 1.0, "0 to 1"); },
       [](S s) { return num(s.perturbation.probability); }},
      {"perturbation", "interval_s", "number", "1.0", "time between perturbations, seconds",
       [](Scene& s, N n, W w) { s.perturbation.interval_s = positive(n, w); },
       [](S s) { return num(s.perturbation.interval_s); }},
      {"wind", "shields", "number", "", "theta = u*^2/((s-1) g D_mean) (eq. 2.33); or set shear_velocity_m_s",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.shields = number_in(n, w, 1e-4, 10.0, "1e-4 to 10"); },
       [](S s) { return s.wind_on ? num(s.wind.shields) : std::string(); }},
      {"wind", "shear_velocity_m_s", "number", "", "u*, m/s (instead of shields)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.shear_velocity_m_s = number_in(n, w, 1e-3, 20.0, "0.001 to 20"); },
       [](S s) { return s.wind_on ? num(s.wind.shear_velocity_m_s) : std::string(); }},
      {"wind", "start_shields", "number", "", "a stronger wind first: theta until start_s, then shields (a layer in flight, not a bed at rest, meets the wind of shields)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.start_shields = number_in(n, w, 1e-4, 10.0, "1e-4 to 10"); },
       [](S s) { return s.wind_on && s.wind.starts_stronger() ? num(s.wind.start_shields) : std::string(); }},
      {"wind", "start_s", "number", "", "how long the wind of start_shields blows, seconds",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.start_s = positive(n, w); },
       [](S s) { return s.wind_on && !std::isnan(s.wind.start_s) ? num(s.wind.start_s) : std::string(); }},
      {"wind", "start_ramp_s", "number", "0", "from start_s, theta lowered linearly to shields over this long, seconds (0: at once)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.start_ramp_s = number_in(n, w, 0.0, 1e6, "0 to 1e6"); },
       // Written only when set, so that the runs without a ramp keep their canonical text (their key).
       [](S s) { return s.wind_on && s.wind.start_ramp_s != 0.0 ? num(s.wind.start_ramp_s) : std::string(); }},
      {"wind", "feedback", "bool", "true", "the grains' drag slows the wind (Ungar & Haff)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.feedback = boolean(n, w); },
       [](S s) { return s.wind_on ? flag(s.wind.feedback) : std::string(); }},
      {"wind", "sweeps_per_step", "integer", "4", "relaxation sweeps of the wind profile per step (L2208)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.sweeps_per_step = static_cast<int>(integer(n, w, 1, 1000)); },
       [](S s) { return s.wind_on ? integer_text(s.wind.sweeps_per_step) : std::string(); }},
      {"wind", "relaxation", "number", "0.01", "weight w of the new profile per sweep (eq. 2.35)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.relaxation = number_in(n, w, 1e-9, 1.0, "0 < w <= 1"); },
       [](S s) { return s.wind_on ? num(s.wind.relaxation) : std::string(); }},
      {"wind", "initial_sweeps", "integer", "100000", "cap on the sweeps of the initial profile (L2207)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.initial_sweeps = static_cast<int>(integer(n, w, 0, 100000000)); },
       [](S s) { return s.wind_on ? integer_text(s.wind.initial_sweeps) : std::string(); }},
      {"wind", "roughness_D", "number", "1/30", "y0 / D_mean (L4501)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.roughness_D = positive(n, w); },
       [](S s) { return s.wind_on ? num(s.wind.roughness_D) : std::string(); }},
      {"wind", "bed_height_rule", "string", "\"packing\"", "\"packing\" (half the bulk packing) or \"wind_threshold\" (0.1 u*, the thesis)",
       [](Scene& s, N n, W w) {
         s.wind_on = true;
         const std::string v = text(n, w);
         if (v == "packing") s.wind.bed_height_rule = BedHeightRule::packing;
         else if (v == "wind_threshold") s.wind.bed_height_rule = BedHeightRule::wind_threshold;
         else fail(w, "value \"" + v + "\" is not one of \"packing\", \"wind_threshold\"");
       },
       [](S s) {
         if (!s.wind_on) return std::string();
         return quoted(s.wind.bed_height_rule == BedHeightRule::packing ? "packing" : "wind_threshold");
       }},
      {"wind", "bed_packing_ratio", "number", "0.5", "packing rule: the fraction of the bulk packing that marks h0",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.bed_packing_ratio = number_in(n, w, 1e-9, 1.0 - 1e-9, "0 < ratio < 1"); },
       [](S s) { return s.wind_on ? num(s.wind.bed_packing_ratio) : std::string(); }},
      {"wind", "wind_threshold", "number", "0.1", "thesis rule: the u / u* that marks h0",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.wind_threshold = number_in(n, w, 1e-9, 1.0 - 1e-9, "0 < threshold < 1"); },
       [](S s) { return s.wind_on ? num(s.wind.wind_threshold) : std::string(); }},
      {"wind", "interpolation", "string", "\"log\"",
       "the wind between grid nodes: \"log\" (linear in ln(y - h0 + y0), exact for the log law) or \"linear\" in y",
       [](Scene& s, N n, W w) {
         s.wind_on = true;
         const std::string v = text(n, w);
         if (v == "log") s.wind.log_interpolation = true;
         else if (v == "linear") s.wind.log_interpolation = false;
         else fail(w, "value \"" + v + "\" is not one of \"log\", \"linear\"");
       },
       [](S s) { return s.wind_on ? quoted(s.wind.log_interpolation ? "log" : "linear") : std::string(); }},
      {"wind", "grid_D", "number", "1.0",
       "spacing of the wind profile's nodes, D_mean (0.05 to 5; the thesis' 1): the slices of the grain stress and of "
       "the packing rule (a slab one D_mean thick at any spacing below 1)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.grid_D = number_in(n, w, 0.05, 5.0, "0.05 to 5"); },
       [](S s) { return s.wind_on ? num(s.wind.grid_D) : std::string(); }},
      {"wind", "lift", "bool", "false", "shear lift, C_l = lift_ratio C_d (eq. 2.39)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.lift = boolean(n, w); },
       [](S s) { return s.wind_on ? flag(s.wind.lift) : std::string(); }},
      {"wind", "lift_ratio", "number", "0.425", "C_l / C_d (L2866)",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.lift_ratio = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return s.wind_on ? num(s.wind.lift_ratio) : std::string(); }},
      {"wind", "drag_x_only", "bool", "false", "drag along x only (the text's reading) instead of the full vector",
       [](Scene& s, N n, W w) { s.wind_on = true, s.wind.drag_x_only = boolean(n, w); },
       [](S s) { return s.wind_on ? flag(s.wind.drag_x_only) : std::string(); }},
      // [turbulence]: the tracer of ch. 2.3 (turbulence/tracer.hpp, which gives each choice's reason).
      // Setting `dissipation` (or any key of the section) switches it on; without the section the
      // scene has no tracer and it costs nothing.
      {"turbulence", "dissipation", "number", "(required)",
       "<eps>, the mean dissipation rate the tracers see, in dissipation_units (1e-8 to 100; the thesis uses 0.001 to 0.05)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.dissipation = number_in(n, w, 1e-8, 100.0, "1e-8 to 100"); },
       [](S s) { return s.turbulence_on ? num(s.turbulence.dissipation) : std::string(); }},
      {"turbulence", "dissipation_units", "string", "\"SI\"",
       "\"SI\": <eps> in m^2/s^3 (MODEL.md §4's presumption); \"reduced\": in g^{3/2} D_mean^{1/2}",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v == "SI") s.turbulence.dissipation_units = DissipationUnits::si;
         else if (v == "reduced") s.turbulence.dissipation_units = DissipationUnits::reduced;
         else fail(w, "value \"" + v + "\" is not one of \"SI\", \"reduced\"");
         s.turbulence_on = true;
       },
       [](S s) { return s.turbulence_on ? quoted(s.turbulence.dissipation_units == DissipationUnits::si ? "SI" : "reduced") : std::string(); }},
      {"turbulence", "sigma_u_ustar", "number", "1.0", "sigma_u / u*, the tracers' r.m.s. velocity per component in units of the wind's u*",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.sigma_u_ustar = number_in(n, w, 1e-300, 10.0, "0 < sigma_u / u* <= 10"); },
       [](S s) { return s.turbulence_on ? num(s.turbulence.sigma_u_ustar) : std::string(); }},
      {"turbulence", "sigma_u_m_s", "number", "(from sigma_u_ustar)", "sigma_u in m/s, instead of sigma_u_ustar (needed without a wind)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.sigma_u_m_s = number_in(n, w, 1e-300, 100.0, "0 < sigma_u <= 100 m/s"); },
       [](S s) { return s.turbulence_on && !std::isnan(s.turbulence.sigma_u_m_s) ? num(s.turbulence.sigma_u_m_s) : std::string(); }},
      {"turbulence", "r_lambda", "number", "sqrt(15 Re), Re = sigma_u^4/(<eps> nu)",
       "the Taylor-scale Reynolds number of sigma_chi^2 = -0.354 + 0.289 log R_lambda, set directly (1 to 1e6)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.r_lambda = number_in(n, w, 1.0, 1e6, "1 to 1e6"); },
       [](S s) { return s.turbulence_on && !std::isnan(s.turbulence.r_lambda) ? num(s.turbulence.r_lambda) : std::string(); }},
      {"turbulence", "log", "string", "\"natural\"", "the log of sigma_chi^2 = -0.354 + 0.289 log R_lambda: \"natural\" or \"base10\"",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v == "natural") s.turbulence.log = TurbulenceLog::natural;
         else if (v == "base10") s.turbulence.log = TurbulenceLog::base10;
         else fail(w, "value \"" + v + "\" is not one of \"natural\", \"base10\"");
         s.turbulence_on = true;
       },
       [](S s) { return s.turbulence_on ? quoted(s.turbulence.log == TurbulenceLog::natural ? "natural" : "base10") : std::string(); }},
      {"turbulence", "sigma_a_step", "string", "\"exact\"",
       "the d sigma_{a|eps}/dt term per step: \"exact\" (a scaled by sigma_{a|eps}(chi')/sigma_{a|eps}(chi)) or \"euler\" (by 1 + 3/4 dchi)",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v == "exact") s.turbulence.sigma_a_step = SigmaAStep::exact;
         else if (v == "euler") s.turbulence.sigma_a_step = SigmaAStep::euler;
         else fail(w, "value \"" + v + "\" is not one of \"exact\", \"euler\"");
         s.turbulence_on = true;
       },
       [](S s) { return s.turbulence_on ? quoted(s.turbulence.sigma_a_step == SigmaAStep::exact ? "exact" : "euler") : std::string(); }},
      {"turbulence", "coupling", "string", "\"force\"",
       "how a tracer acts on its grain: \"force\" (F = m a_t, L2412) or \"drag\" (u_t added to the air's velocity in the drag, eq. 2.40; needs [wind])",
       [](Scene& s, N n, W w) {
         const std::string v = text(n, w);
         if (v == "force") s.turbulence.coupling = TurbulenceCoupling::force;
         else if (v == "drag") s.turbulence.coupling = TurbulenceCoupling::drag;
         else fail(w, "value \"" + v + "\" is not one of \"force\", \"drag\"");
         s.turbulence_on = true;
       },
       [](S s) { return s.turbulence_on ? quoted(s.turbulence.coupling == TurbulenceCoupling::force ? "force" : "drag") : std::string(); }},
      {"turbulence", "update_t_eta", "number", "0.01",
       "the tracers' step / t_eta at <eps>, rounded down to whole DEM steps (at least one); 0: every DEM step (0 to 1)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.update_t_eta = number_in(n, w, 0.0, 1.0, "0 to 1"); },
       [](S s) { return s.turbulence_on ? num(s.turbulence.update_t_eta) : std::string(); }},
      {"turbulence", "a0", "number", "3.3", "Lagrangian acceleration constant a0 (L2391)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.a0 = number_in(n, w, 1e-300, 100.0, "0 < a0 <= 100"); },
       [](S s) { return s.turbulence_on ? num(s.turbulence.a0) : std::string(); }},
      {"turbulence", "c0", "number", "7.0", "Lagrangian structure-function constant C0 (L2391)",
       [](Scene& s, N n, W w) { s.turbulence_on = true, s.turbulence.c0 = number_in(n, w, 1e-300, 100.0, "0 < C0 <= 100"); },
       [](S s) { return s.turbulence_on ? num(s.turbulence.c0) : std::string(); }},
      {"measure", "flux_interval_s", "number", "0.01", "time between samples of the flux q~(t) (series `flux`)",
       [](Scene& s, N n, W w) { s.measure.flux_interval_s = positive(n, w); },
       [](S s) { return num(s.measure.flux_interval_s); }},
      {"measure", "profiles_from_s", "number", "-1 (none)", "average slice profiles from this time on (series `profiles`)",
       [](Scene& s, N n, W w) { s.measure.profiles_from_s = number(n, w); },
       [](S s) { return num(s.measure.profiles_from_s); }},
      {"measure", "profiles_interval_s", "number", "0.05", "time between profile samples, seconds",
       [](Scene& s, N n, W w) { s.measure.profiles_interval_s = positive(n, w); },
       [](S s) { return num(s.measure.profiles_interval_s); }},
      {"measure", "slice_D", "number", "1.0", "thickness of the profiles' horizontal slices, D_mean (3D: 2.5 in L3706)",
       [](Scene& s, N n, W w) { s.measure.slice_D = positive(n, w); }, [](S s) { return num(s.measure.slice_D); }},
      {"measure", "flux_area_D2", "number", "0 (the bed area)", "the area A of q = sum m v_x / A, D_mean^2 (MODEL.md §5)",
       [](Scene& s, N n, W w) { s.measure.flux_area_D2 = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return num(s.measure.flux_area_D2); }},
      {"measure", "stop_when_settled", "bool", "false",
       "end the run once saltation has stopped: q~ below 1e-4 for 0.5 s (wind/flux.hpp, SaltationStop)",
       [](Scene& s, N n, W w) { s.measure.stop_when_settled = boolean(n, w); },
       [](S s) { return flag(s.measure.stop_when_settled); }},
      {"measure", "stop_above_bed_D", "number", "-1 (every grain)",
       "the stop test's flux counts only grains whose centre is this far above h0, D_mean: creeping surface "
       "grains then do not keep a run 'alive' (< 0: every grain, as q itself)",
       [](Scene& s, N n, W w) { s.measure.stop_above_bed_D = number(n, w); },
       [](S s) { return num(s.measure.stop_above_bed_D); }},
      // Written only when set, so that the runs without it keep their canonical text (their key).
      {"measure", "flux_above_bed_D", "number", "(none)",
       "also record q~ of the grains whose centre is this far above h0, D_mean (column q_above of the flux series): "
       "the airborne flux, without the bed's own motion",
       [](Scene& s, N n, W w) { s.measure.flux_above_bed_D = number_in(n, w, 0.0, 1e4, "0 to 1e4"); },
       [](S s) { return std::isnan(s.measure.flux_above_bed_D) ? std::string() : num(s.measure.flux_above_bed_D); }},
      {"measure", "granular_profiles", "bool", "false",
       "granular temperature T(y), alignment sigma_alpha^2, anisotropy T_y/T_x and energy flux E(y) (eqs. 7.1, 7.3-7.5) "
       "in the profiles' slices and samples (table `granular_profiles`)",
       [](Scene& s, N n, W w) { s.measure.granular_profiles = boolean(n, w); },
       // Each of ch. 7's measurements is written into the canonical text only when asked for, so
       // that the runs of scenes without them keep their canonical text and their run key.
       [](S s) { return s.measure.granular_profiles ? flag(true) : std::string(); }},
      {"measure", "hops_interval_s", "number", "0 (none)",
       "check every grain for hops at this interval from profiles_from_s on: maximum height and flight time (table `hops`)",
       [](Scene& s, N n, W w) { s.measure.hops_interval_s = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return s.measure.hops_interval_s > 0.0 ? num(s.measure.hops_interval_s) : std::string(); }},
      {"measure", "hop_reference_D", "number", "1.0", "a hop starts and ends where a centre crosses h0 + this, D_mean",
       [](Scene& s, N n, W w) { s.measure.hop_reference_D = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return s.measure.hops_interval_s > 0.0 ? num(s.measure.hop_reference_D) : std::string(); }},
      {"measure", "hop_launches", "bool", "false",
       "tell each hop by its grain's last contact before it rose: with the bed or mid-air (both centres above h0); "
       "needs hops_interval_s (column launched_midair of table `hops`)",
       [](Scene& s, N n, W w) { s.measure.hop_launches = boolean(n, w); },
       [](S s) { return s.measure.hop_launches ? flag(true) : std::string(); }},
      {"measure", "midair_collision_counts", "bool", "false",
       "count the pairs in contact with both centres above h0 at the profile samples: mid-air collisions per grain and "
       "second against height (table `midair_collisions`)",
       [](Scene& s, N n, W w) { s.measure.midair_collision_counts = boolean(n, w); },
       [](S s) { return s.measure.midair_collision_counts ? flag(true) : std::string(); }},
      // The laser sheet's keys, like ch. 7's measurements, enter the canonical text only with the sheet
      // on, so that the runs of scenes without it keep their run key.
      {"measure", "laser_sheet_interval_s", "number", "0 (none)",
       "time between laser-sheet frames, s (the tunnel's sample: 0.04, every second frame of its 50 fps video, "
       "L2565, L2594); frames go to <output>/laser_sheet/frame_NNNNNN.png (run/laser_sheet.hpp)",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.interval_s = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.interval_s) : std::string(); }},
      {"measure", "laser_sheet_z_D", "number", "-1 (the box's mid-width)", "the sheet's plane z, D_mean (3D; [0, width_D))",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.z_D = number(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.z_D) : std::string(); }},
      {"measure", "laser_sheet_thickness_D", "number", "1.0", "the sheet's thickness, D_mean (a grain is lit where it lies in it)",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.thickness_D = number_in(n, w, 0.0, big, ">= 0"); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.thickness_D) : std::string(); }},
      {"measure", "laser_sheet_x_from_D", "number", "0", "the frame's upwind edge, D_mean ([0, length_D))",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.x_from_D = number(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.x_from_D) : std::string(); }},
      {"measure", "laser_sheet_x_to_D", "number", "-1 (length_D)", "the frame's downwind edge, D_mean (x_from_D, length_D]",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.x_to_D = number(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.x_to_D) : std::string(); }},
      {"measure", "laser_sheet_y_from_D", "number", "1.0",
       "the frame's lower edge above h0, D_mean (the bed cropped out, as the tunnel's frames of fig. 3.8)",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.y_from_D = number(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.y_from_D) : std::string(); }},
      {"measure", "laser_sheet_y_to_D", "number", "21.0", "the frame's upper edge above h0, D_mean (> y_from_D)",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.y_to_D = number(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.y_to_D) : std::string(); }},
      {"measure", "laser_sheet_pixel_D", "number", "0.2", "the frame's pixel size, D_mean (square pixels)",
       [](Scene& s, N n, W w) { s.measure.laser_sheet.pixel_D = positive(n, w); },
       [](S s) { return s.measure.laser_sheet.on() ? num(s.measure.laser_sheet.pixel_D) : std::string(); }},
      {"output", "directory", "string", "(required for the saltation runner)", "where the run writes; created if missing",
       [](Scene& s, N n, W w) { s.output_directory = text(n, w); }, none},
      {"output", "series_interval_s", "number", "0.01", "time between rows of series.tsv, seconds",
       [](Scene& s, N n, W w) { s.series_interval_s = positive(n, w); }, none},
      {"output", "snapshot_interval_s", "number", "0 (none)", "time between HDF5 snapshots, seconds",
       [](Scene& s, N n, W w) { s.snapshot_interval_s = number_in(n, w, 0.0, big, ">= 0"); }, none},
      {"output", "checkpoint_interval_steps", "integer", "0 (none)", "steps between checkpoints (for --resume)",
       [](Scene& s, N n, W w) { s.checkpoint_interval_steps = static_cast<std::uint64_t>(integer(n, w, 0, INT64_MAX)); },
       none},
      {"output", "progress", "bool", "true", "progress with ETA on stderr",
       [](Scene& s, N n, W w) { s.progress = boolean(n, w); }, none},
  };
  return keys;
}

// The sections in the order they are applied ([bed] layers needs the box: [domain] first).
const std::vector<std::string>& sections() {
  static const std::vector<std::string> s = {"scene", "domain", "material", "contact", "bed", "trigger",
                                             "perturbation", "wind", "turbulence", "measure", "output"};
  return s;
}

// The TOML document, or an error naming the source and the line.
toml::table parse_toml(const std::string& text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source << ":" << e.source().begin.line << ": " << e.description();
    throw std::invalid_argument(msg.str());
  }
}

const std::vector<std::string> grain_keys = {"d", "x", "y", "z", "vx", "vy", "vz"};

void read_grain_list(Scene& s, const toml::node& node, const std::string& source) {
  const auto* list = node.as_array();
  if (!list) fail(source + ": grain", "must be an array of tables, written [[grain]]");
  for (std::size_t k = 0; k < list->size(); ++k) {
    const std::string where = source + ": [[grain]] #" + std::to_string(k + 1);
    const auto* t = (*list)[k].as_table();
    if (!t) fail(where, "must be a table");
    ExplicitGrain g;
    double* slot[] = {&g.diameter, &g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz};
    for (auto&& [name, value] : *t) {
      const auto it = std::find(grain_keys.begin(), grain_keys.end(), std::string(name.str()));
      if (it == grain_keys.end())
        fail(where, "unknown key '" + std::string(name.str()) + "' (known: d x y z vx vy vz)");
      *slot[it - grain_keys.begin()] = number(value, where + " " + std::string(name.str()));
    }
    if (!(g.diameter > 0)) fail(where + " d", "value " + std::to_string(g.diameter) + " is out of range: must be > 0");
    s.grains.push_back(g);
  }
}

// The laser sheet's window inside the box and its frame of a size a PNG can hold; the defaults
// (z_D < 0, x_to_D < 0) resolved to the box's mid-width and length.
void check_laser_sheet(Scene& s, const std::string& source) {
  MeasureSetup::LaserSheet& l = s.measure.laser_sheet;
  const Box& b = s.setup.box;
  auto out_of_range = [&](const char* key, double v, const std::string& range) {
    std::ostringstream msg;
    msg << "value " << v << " is out of range: " << range;
    fail(source + ": [measure] " + key, msg.str());
  };
  auto text_of = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (l.z_D < 0.0) l.z_D = b.dimension == 3 ? 0.5 * b.width : 0.0;
  if (b.dimension == 3 && !(l.z_D < b.width)) out_of_range("laser_sheet_z_D", l.z_D, "[0, width_D = " + text_of(b.width) + ")");
  if (l.x_to_D < 0.0) l.x_to_D = b.length;
  if (!(l.x_from_D >= 0.0 && l.x_from_D < b.length))
    out_of_range("laser_sheet_x_from_D", l.x_from_D, "[0, length_D = " + text_of(b.length) + ")");
  if (!(l.x_to_D > l.x_from_D && l.x_to_D <= b.length))
    out_of_range("laser_sheet_x_to_D", l.x_to_D,
                 "(laser_sheet_x_from_D = " + text_of(l.x_from_D) + ", length_D = " + text_of(b.length) + "]");
  if (!(l.y_to_D > l.y_from_D))
    out_of_range("laser_sheet_y_to_D", l.y_to_D, "must exceed laser_sheet_y_from_D = " + text_of(l.y_from_D));
  // PNG rows are 32-bit; far below that, a frame of 2^26 pixels (64 MB) is more than any sheet needs.
  const double columns = std::ceil((l.x_to_D - l.x_from_D) / l.pixel_D), rows = std::ceil((l.y_to_D - l.y_from_D) / l.pixel_D);
  if (columns * rows > double(1 << 26))
    out_of_range("laser_sheet_pixel_D", l.pixel_D,
                 "the frame would be " + text_of(columns) + " x " + text_of(rows) + " pixels, more than 2^26: use larger pixels");
  if (l.interval_s < s.time_step_s())
    out_of_range("laser_sheet_interval_s", l.interval_s, "at least one time step (" + text_of(s.time_step_s()) + " s)");
}

}  // namespace

std::string Scene::fingerprint() const {
  Fnv1a h;  // of the scene text
  h.add(text);
  return std::to_string(h.value());
}

BedRecipe Scene::bed_recipe() const {
  BedRecipe r;
  r.setup = setup;
  r.grains = bed_grains;
  r.diameter_sigma_rel = material.diameter_sigma_rel;
  r.seed = bed_seed_or_scene();
  r.kinetic_energy = settle_kinetic_energy;
  return r;
}

Scene parse_scene(const std::string& scene_text, const std::string& source) {
  toml::table doc = parse_toml(scene_text, source);
  Scene s;
  s.source_name = source;
  s.text = scene_text;
  // The 2D default slab width must be known before any key is applied; the dimension key can
  // only be in [scene], so read it first.
  if (const auto* dim = doc["scene"]["dimension"].node()) {
    s.setup.box.dimension = static_cast<int>(integer(*dim, source + ": [scene] dimension", 2, 3));
    if (s.setup.box.dimension == 2) s.setup.box.width = 1.3, s.setup.grain_mass = GrainMass::disk;
  }
  // [bed] layers needs the box: apply [domain] before [bed].
  const std::vector<std::string>& order = sections();
  for (auto&& [section_name, section_node] : doc) {
    const std::string section(section_name.str());
    if (section == "grain") continue;
    if (std::find(order.begin(), order.end(), section) == order.end())
    {
      std::string known;
      for (const std::string& k : order) known += " [" + k + "]";
      fail(source, "unknown section [" + section + "] (known:" + known + " [[grain]])");
    }
    if (!section_node.is_table()) fail(source, "'" + section + "' must be a section, written [" + section + "]");
  }
  for (const std::string& section : order) {
    const auto* table = doc[section].as_table();
    if (!table) continue;
    for (auto&& [key_name, value] : *table) {
      const std::string key(key_name.str());
      const std::string where = source + ": [" + section + "] " + key;
      const auto& keys = schema();
      const auto it = std::find_if(keys.begin(), keys.end(),
                                   [&](const Key& k) { return k.section == section && k.name == key; });
      if (it == keys.end()) {
        std::string known;
        for (const Key& k : keys)
          if (k.section == section) known += " " + k.name;
        fail(where, "unknown key (known in [" + section + "]:" + known + ")");
      }
      it->apply(s, value, where);
    }
  }
  if (const auto* g = doc.get("grain")) read_grain_list(s, *g, source);
  if (doc["wind"].as_table()) s.wind_on = true;  // a [wind] section, even an empty one, asks for wind
  if (doc["turbulence"].as_table()) s.turbulence_on = true;  // as [wind]: the section asks for the tracer

  // Cross-key rules.
  if (s.setup.box.dimension == 2 && s.setup.box.periodic_z()) fail(source, "internal: 2D box with periodic z");
  // Sand is denser than air: buoyancy (1 - rho_a/rho_s) and the Shields scale (s - 1) g D
  // (units.hpp) turn negative otherwise, and the message would name gravity instead.
  if (!(s.material.grain_density > s.material.air_density)) {
    std::ostringstream msg;
    msg << "value " << s.material.grain_density << " is out of range: must exceed [material] air_density = "
        << s.material.air_density << " (grains denser than the air)";
    fail(source + ": [material] grain_density", msg.str());
  }
  s.setup.gravity = s.gravity_on ? s.material.reduced_gravity() : 0.0;
  using B = Scene::BedSource;
  if (s.bed_source == B::generate && s.bed_grains == 0)
    fail(source + ": [bed]", "source = \"generate\" needs 'layers' or 'grains'");
  if (s.bed_source == B::file && s.bed_file.empty()) fail(source + ": [bed]", "source = \"file\" needs 'file'");
  if (s.bed_source == B::grains && s.grains.empty())
    fail(source + ": [bed]", "source = \"grains\" needs at least one [[grain]] table");
  if (s.bed_source != B::grains && !s.grains.empty())
    fail(source + ": [[grain]]", "explicit grains need [bed] source = \"grains\"");
  try {
    s.setup.validate();
    if (s.wind_on) s.wind.validate();
    if (s.turbulence_on) {
      if (std::isnan(s.turbulence.dissipation)) throw std::invalid_argument("[turbulence] needs 'dissipation' (<eps>)");
      s.turbulence.validate();
      if (s.turbulence.coupling == TurbulenceCoupling::drag && !s.wind_on)
        throw std::invalid_argument("[turbulence] coupling = \"drag\" needs a [wind] section (u_t enters the wind's drag)");
      if (s.turbulence.coupling == TurbulenceCoupling::drag && !optional_physics_built)
        throw std::invalid_argument("[turbulence] coupling = \"drag\", but this build has no optional physics (SALTATION_OPTIONAL_PHYSICS=0)");
      if (!s.wind_on && std::isnan(s.turbulence.sigma_u_m_s))
        throw std::invalid_argument("[turbulence] without a [wind] there is no u* for sigma_u_ustar: set sigma_u_m_s");
    }
  } catch (const std::invalid_argument& e) {
    fail(source, e.what());
  }
  if (s.measure.hop_launches && !(s.measure.hops_interval_s > 0.0))
    fail(source + ": [measure] hop_launches", "true needs [measure] hops_interval_s > 0 (the hops whose launches it tells)");
  if (s.measure.laser_sheet.on()) check_laser_sheet(s, source);
  check_scene_size(s);  // steps and memory, before a series interval is divided by the time step
  if (s.wind_on && s.wind.starts_stronger() && !(s.wind.start_s < s.duration_s)) {
    std::ostringstream msg;
    msg << "value " << s.wind.start_s << " s is not below [scene] duration_s = " << s.duration_s
        << " s: the wind of shields would never blow";
    fail(source + ": [wind] start_s", msg.str());
  }
  const double steps_per_series = s.series_interval_s / s.time_step_s();
  if (steps_per_series < 1.0) {
    std::ostringstream msg;
    msg << "value " << s.series_interval_s << " is shorter than one time step (" << s.time_step_s() << " s)";
    fail(source + ": [output] series_interval_s", msg.str());
  }
  return s;
}

std::string canonical_text(const Scene& s) {
  std::ostringstream out;
  for (const Key& k : schema()) {
    const std::string value = k.dump(s);
    if (!value.empty()) out << k.section << "." << k.name << " = " << value << "\n";
  }
  if (!s.wind_on) out << "wind = off\n";
  for (const ExplicitGrain& g : s.grains)
    out << "grain = [" << num(g.diameter) << ", " << num(g.x) << ", " << num(g.y) << ", " << num(g.z) << ", " << num(g.vx)
        << ", " << num(g.vy) << ", " << num(g.vz) << "]\n";
  return out.str();
}

namespace {
std::string trimmed(const std::string& t) {
  const auto a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
  return a == std::string::npos ? std::string() : t.substr(a, b - a + 1);
}

// A setting's value as TOML, `v = <value>` (0.05, true, "log"); a bare word that is no TOML value
// is taken as a string, so that --set wind.interpolation=linear needs no shell-escaped quotes. A
// value that is neither (a lone quote, a control character) is refused as bad input, naming the
// setting, not let out as the TOML library's own error.
toml::table setting_value(const std::string& setting, const std::string& value) {
  try {
    return toml::parse("v = " + value);
  } catch (const toml::parse_error&) {
  }
  try {
    return toml::parse("v = \"" + value + "\"");
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("--set " + setting + ": the value is neither a TOML value nor a plain word (" +
                                std::string(e.description()) + ")");
  }
}
}  // namespace

std::string with_settings(const std::string& scene_text, const std::string& source,
                          const std::vector<std::string>& settings) {
  if (settings.empty()) return scene_text;
  toml::table doc = parse_toml(scene_text, source);
  for (const std::string& setting : settings) {
    const auto eq = setting.find('=');
    const std::string path = trimmed(setting.substr(0, eq));
    const auto dot = path.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == path.size())
      throw std::invalid_argument("--set " + setting + ": expected section.key=value, e.g. wind.shields=0.05");
    const std::string section = path.substr(0, dot), key = path.substr(dot + 1), value = trimmed(setting.substr(eq + 1));
    if (std::find(sections().begin(), sections().end(), section) == sections().end())
      throw std::invalid_argument("--set " + setting + ": unknown section [" + section + "]");
    const toml::table parsed = setting_value(setting, value);
    if (!doc.contains(section)) doc.insert(section, toml::table{});
    toml::table* table = doc[section].as_table();
    if (!table) throw std::invalid_argument("--set " + setting + ": '" + section + "' is not a section in " + source);
    table->insert_or_assign(key, *parsed.get("v"));
  }
  std::ostringstream out;
  out << doc;
  return out.str();
}

Scene read_scene_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw std::invalid_argument("scene file " + path.string() + ": no such file");
  if (std::filesystem::is_directory(path))
    throw std::invalid_argument("scene file " + path.string() + " is a directory, not a scene file");
  std::ifstream in(path);
  if (!in) throw IoFailure("cannot read scene file " + path.string());
  std::stringstream buf;
  buf << in.rdbuf();
  return parse_scene(buf.str(), path.string());
}

std::string scene_reference() {
  std::ostringstream out;
  std::string section;
  for (const Key& k : schema()) {
    if (k.section != section) out << "\n[" << (section = k.section) << "]\n";
    out << "  " << k.name << " (" << k.type << (k.default_text.empty() ? "" : ", default " + k.default_text) << ")\n      "
        << k.doc << "\n";
  }
  out << "\n[[grain]]  (one table per grain, with [bed] source = \"grains\")\n"
         "  d, x, y, z (D_mean), vx, vy, vz (sqrt(g D_mean)); d defaults to 1, the rest to 0\n";
  return out.str();
}

}  // namespace saltation
