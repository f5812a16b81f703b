#include "scene_size.hpp"

#include <unistd.h>

#include <sstream>
#include <stdexcept>

#include "scene.hpp"

namespace saltation {

double physical_memory_bytes() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
}

namespace {

[[noreturn]] void refuse(const Scene& s, const std::string& why) { throw std::invalid_argument(s.source_name + ": " + why); }

// Cells of the pair search if the grains filled the box up to its lid: one per (D_mean + skin)
// along each axis (neighbour_list.cpp, make_grid), an upper bound whenever the largest grain is at
// least D_mean, as in every bed cut at +3 sigma.
double cells(const Scene& s) {
  const Box& b = s.setup.box;
  const double reach = 1.0 + s.setup.neighbour_skin;
  return (b.length / reach) * (b.height / reach) * (b.dimension == 3 ? b.width / reach : 1.0);
}

// The wind's profile keeps some sixteen numbers per node (wind_profile.cpp, wind_field.cpp).
double wind_bytes(const Scene& s) { return s.wind_on ? 16.0 * 8.0 * s.setup.box.height / s.wind.grid_D : 0.0; }

void check_memory(const Scene& s, double grains, const std::string& what) {
  const double cell_bytes = 4.0 * cells(s);  // the cell starts of the counting sort
  const double need = grains * bytes_per_grain + cell_bytes + wind_bytes(s), have = physical_memory_bytes();
  if (need <= have) return;
  std::ostringstream msg;
  msg.precision(3);
  msg << what << " needs about " << need / 1073741824.0 << " GiB of memory (" << grains << " grains at ~1 kB each, "
      << cell_bytes / 1073741824.0 << " GiB for the cells of a box of [domain] length_D = " << s.setup.box.length
      << ", height_D = " << s.setup.box.height << ", width_D = " << s.setup.box.width << "), more than the "
      << have / 1073741824.0 << " GiB of this machine";
  refuse(s, msg.str());
}

}  // namespace

void check_scene_size(const Scene& s) {
  const auto& c = s.setup.contact;
  const double steps = s.duration_s / s.time_step_s();
  if (!(steps <= max_steps)) {
    std::ostringstream msg;
    msg << "[scene] duration_s = " << s.duration_s << " s at a time step of " << s.time_step_s()
        << " s ([contact] tau_c = " << c.contact_time << ", steps_per_contact = " << s.setup.steps_per_contact
        << ", in the time unit sqrt(D_mean/g) = " << s.material.time_scale() << " s) is "
        << steps << " steps, more than the limit of " << max_steps;
    refuse(s, msg.str());
  }
  if (s.bed_source == Scene::BedSource::generate) {
    const double settle_steps = s.bed_recipe().time_limit / s.setup.time_step();
    if (!(settle_steps <= max_steps)) {
      std::ostringstream msg;
      msg << "[bed] source = \"generate\": settling the bed may take up to " << s.bed_recipe().time_limit
          << " time units, " << settle_steps << " steps at [contact] tau_c = " << c.contact_time
          << ", steps_per_contact = " << s.setup.steps_per_contact << ", more than the limit of " << max_steps;
      refuse(s, msg.str());
    }
  }
  if (!(cells(s) <= max_cells)) {
    std::ostringstream msg;
    msg << "[domain] length_D = " << s.setup.box.length << ", height_D = " << s.setup.box.height << ", width_D = "
        << s.setup.box.width << ": the pair search would need up to " << cells(s) << " cells, more than its limit of "
        << max_cells << " (int indices)";
    refuse(s, msg.str());
  }
  if (s.bed_source == Scene::BedSource::generate)
    check_memory(s, static_cast<double>(s.bed_grains), "a bed of " + std::to_string(s.bed_grains) + " grains ([bed] grains or layers)");
  else
    check_memory(s, static_cast<double>(s.grains.size()), "the scene");
}

void check_grain_memory(const Scene& s, std::size_t grains, const std::string& what) {
  check_memory(s, static_cast<double>(grains), what);
}

}  // namespace saltation
