#include "scene_run.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "../io/atomic_file.hpp"
#include "../io/checkpoint.hpp"
#include "../io/grain_file.hpp"
#include "../io/snapshots.hpp"
#include "../io/table_file.hpp"
#include "../random.hpp"
#include "../wind/flux.hpp"
#include "observers.hpp"
#include "progress.hpp"
#include "scene_steps.hpp"
#include "steps.hpp"

namespace saltation {

namespace {

void check_file_box(const Scene& scene, const Box& file_box, const std::filesystem::path& file) {
  const Box& b = scene.setup.box;
  auto mismatch = [&](const char* key, double scene_value, double file_value) {
    std::ostringstream msg;
    msg << scene.source_name << ": [domain] " << key << " = " << scene_value << " does not match the grain file "
        << file.string() << " (" << file_value << ")";
    throw std::invalid_argument(msg.str());
  };
  if (file_box.dimension != b.dimension) mismatch("dimension", b.dimension, file_box.dimension);
  if (std::abs(file_box.length - b.length) > 1e-9 * b.length) mismatch("length_D", b.length, file_box.length);
  if (b.dimension == 3 && std::abs(file_box.width - b.width) > 1e-9 * b.width)
    mismatch("width_D", b.width, file_box.width);
}

void zero_velocities(Grains& g) {
  std::fill(g.vx.begin(), g.vx.end(), 0.0);
  std::fill(g.vy.begin(), g.vy.end(), 0.0);
  std::fill(g.vz.begin(), g.vz.end(), 0.0);
}

void write_header(std::ostream& log, const Scene& s, std::size_t grains, std::uint64_t total_steps) {
  const Material& m = s.material;
  const Box& b = s.setup.box;
  const ContactClasses& c = s.setup.contact;
  log << "saltation: " << s.source_name << "\n"
      << "  " << b.dimension << "D, " << grains << " grains, box " << b.length << " x " << b.height
      << (b.dimension == 3 ? " x " + std::to_string(b.width) : std::string()) << " D_mean"
      << " (D_mean = " << m.diameter_mean_m << " m, sigma = " << m.diameter_sigma_rel << " D_mean)\n"
      << "  units: length " << m.length_scale() << " m, time " << m.time_scale() << " s, velocity "
      << m.velocity_scale() << " m/s; gravity " << s.setup.gravity << " (reduced)\n"
      << "  contact: tau_c = " << c.contact_time << ", e = " << c.restitution_bed;
  if (!c.uniform())
    log << " (bed), " << (c.midair_collisions ? std::to_string(c.restitution_midair) : std::string("off"))
        << " (mid-air)";
  log << ", e_w = " << c.restitution_wall << "; dt = t_c/" << s.setup.steps_per_contact << " = "
      << s.setup.time_step() << " = " << s.time_step_s() << " s\n"
      << "  duration " << s.duration_s << " s = " << total_steps << " steps; seed " << s.seed << "; output "
      << s.output_directory.string() << "\n";
}

}  // namespace

Grains initial_grains(const Scene& scene, std::ostream& log) {
  using B = Scene::BedSource;
  Grains g;
  if (scene.bed_source == B::generate) {
    SettleReport report;
    const BedRecipe recipe = scene.bed_recipe();
    Progress progress("settling bed", recipe.time_limit, scene.progress);
    g = settled_bed(recipe, scene.bed_store, report, [&](double t, double ke) {
      progress.update(t, 0);
      (void)ke;
    });
    log << "  bed: " << g.size() << " grains " << (report.from_store ? "reused from " : "settled into ")
        << scene.bed_store.string() << (report.from_store ? "" : " in " + std::to_string(report.time) + " time units")
        << "\n";
  } else if (scene.bed_source == B::file) {
    GrainFile file = read_grain_file(scene.bed_file);
    check_file_box(scene, file.box, scene.bed_file);
    g = std::move(file.grains);
  } else {
    for (const ExplicitGrain& e : scene.grains) g.add(e.diameter, e.x, e.y, e.z, e.vx, e.vy, e.vz);
  }
  if (scene.bed_source != B::grains && scene.zero_velocities) zero_velocities(g);
  const Box& box = scene.setup.box;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const bool inside = g.x[i] >= 0 && g.x[i] < box.length && g.y[i] > 0 && g.y[i] < box.height &&
                        (box.dimension == 2 ? g.z[i] == 0.0 : g.z[i] >= 0 && g.z[i] < box.width);
    if (!inside) {
      std::ostringstream msg;
      msg << scene.source_name << ": grain " << g.id[i] << " at (" << g.x[i] << ", " << g.y[i] << ", " << g.z[i]
          << ") is outside the box [0, " << box.length << ") x (0, " << box.height << ")"
          << (box.dimension == 3 ? " x [0, " + std::to_string(box.width) + ")" : std::string(" with z = 0 in 2D"));
      throw std::invalid_argument(msg.str());
    }
  }
  return g;
}

namespace {
// The runner's outputs as one observer: a row of series.tsv, a snapshot, a checkpoint, the
// progress line, each when due.
class Outputs : public Observer {
 public:
  Outputs(const Scene& scene, AtomicTextFile& series, SnapshotWriter& snapshots, const std::filesystem::path& checkpoint,
          std::uint64_t total_steps)
      : scene_(scene), series_(series), snapshots_(snapshots), checkpoint_(checkpoint),
        progress_("run", static_cast<double>(total_steps), scene.progress) {}

  void start(const SceneSteps& s) override {
    series_every_ = s.steps_in(scene_.series_interval_s);
    snapshot_every_ = scene_.snapshot_interval_s > 0 ? s.steps_in(scene_.snapshot_interval_s) : 0;
    start_steps_ = s.sim().steps();
    grains_ = s.sim().grains().size();
    if (start_steps_ == 0) {
      write_row(s);
      if (snapshot_every_) snapshots_.write(s.sim().grains(), s.sim().box(), s.sim().time());
    }
  }
  void after_step(const SceneSteps& s) override {
    const std::uint64_t step = s.sim().steps();
    if (step % series_every_ == 0) write_row(s);
    if (snapshot_every_ && step % snapshot_every_ == 0) snapshots_.write(s.sim().grains(), s.sim().box(), s.sim().time());
    if (scene_.checkpoint_interval_steps && step % scene_.checkpoint_interval_steps == 0) write_checkpoint(s);
    if ((step & 1023) == 0) progress_.update(static_cast<double>(step), (step - start_steps_) * grains_);
  }
  void write_checkpoint(const SceneSteps& s) {
    series_.flush();
    Checkpoint c{.state = s.sim().state(),
                 .random_state = s.random().state(),
                 .series_bytes = static_cast<std::uint64_t>(std::filesystem::file_size(partial_path(series_.path()))),
                 .snapshots_written = snapshots_.written(),
                 .scene_fingerprint = scene_.fingerprint()};
    saltation::write_checkpoint(checkpoint_, c);
  }
  Progress& progress() { return progress_; }
  std::uint64_t start_steps() const { return start_steps_; }

 private:
  void write_row(const SceneSteps& s) {
    const Simulation& sim = s.sim();
    const double mean_mass = grain_mass(scene_.setup.grain_mass, 1.0);
    const double n = static_cast<double>(sim.grains().size());
    series_.stream() << sim.time() * scene_.material.time_scale() << '\t' << sim.steps() << '\t'
                     << sim.grains().kinetic_energy() / (mean_mass * n) << '\t' << sim.last_step().max_overlap << '\t'
                     << sim.last_step().contacts << '\t' << sim.lid_hits();
    if (s.wind()) {
      const double q = flux(sim.grains(), scene_.setup.box, scene_.material);
      series_.stream() << '\t' << q << '\t' << dimensionless_flux(q, scene_.material) << '\t' << s.wind()->bed_height();
    }
    series_.stream() << '\n';
  }
  const Scene& scene_;
  AtomicTextFile& series_;
  SnapshotWriter& snapshots_;
  std::filesystem::path checkpoint_;
  Progress progress_;
  std::uint64_t series_every_ = 1, snapshot_every_ = 0, start_steps_ = 0;
  std::size_t grains_ = 0;
};
}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  if (scene.output_directory.empty()) throw std::invalid_argument(scene.source_name + ": [output] directory is required");
  const std::filesystem::path dir = scene.output_directory;
  const std::filesystem::path checkpoint_file = dir / "checkpoint.h5";

  Checkpoint resumed;
  if (options.resume) {
    if (!std::filesystem::exists(checkpoint_file))
      throw std::invalid_argument("--resume: no checkpoint at " + checkpoint_file.string() +
                                  " (set [output] checkpoint_interval_steps and run without --resume first)");
    resumed = read_checkpoint(checkpoint_file);
    if (resumed.scene_fingerprint != scene.fingerprint())
      throw std::invalid_argument("--resume: " + checkpoint_file.string() + " belongs to a different scene than " +
                                  scene.source_name + " (the scene file changed since the checkpoint)");
  }

  // The grains of a resumed run come from the checkpoint; a bed is only built for a fresh run.
  SceneSteps steps(scene, options.resume ? resumed.state.grains : initial_grains(scene, log), !options.resume);
  Simulation& sim = steps.sim();
  const WindField* wind = steps.wind();
  const std::uint64_t total_steps = steps.total_steps();
  std::filesystem::create_directories(dir);
  write_header(log, scene, sim.grains().size(), total_steps);
  if (wind)
    log << "  wind: theta = " << wind->shields() << ", u* = " << wind->shear_velocity_m_s() << " m/s ("
        << wind->shear_velocity() << " reduced), feedback " << (scene.wind.feedback ? "on" : "off") << ", h0 = "
        << wind->bed_height() << " D\n";

  // series.tsv grows as <dir>/series.tsv.partial and is renamed when the run completes.
  const std::filesystem::path series_file = dir / "series.tsv";
  if (options.resume) {
    sim.restore(resumed.state);
    steps.random().restore(resumed.random_state);
    std::filesystem::resize_file(partial_path(series_file), resumed.series_bytes);
    log << "  resumed at step " << sim.steps() << " from " << checkpoint_file.string() << "\n";
  }
  AtomicTextFile series(series_file, /*append=*/options.resume);
  series.stream() << std::setprecision(10);
  if (!options.resume)
    series.stream() << "# t_s\tsteps\tkinetic_energy_per_grain\tmax_overlap_D\tcontacts\tlid_hits"
                    << (wind ? "\tflux_kg_m_s\tflux_dimensionless\tbed_height_D" : "") << "\n"
                    << "# kinetic energy in m_mean g D_mean; overlap in D_mean; contacts: grain-grain pairs"
                    << (wind ? "; flux q = sum m v_x / A with A = bed_area (MODEL.md §5)" : "") << "\n";
  SnapshotWriter snapshots(dir, scene.material.length_scale(), scene.material.time_scale(),
                           options.resume ? resumed.snapshots_written : 0);

  Outputs outputs(scene, series, snapshots, checkpoint_file, total_steps);
  std::vector<Observer*> observers = {&outputs};
  FluxSeries settled;  // the stop test, when the scene asks for it
  ProfileMean profiles;
  if (wind && scene.measure.stop_when_settled) observers.push_back(&settled);
  if (scene.measure.profiles_from_s >= 0) observers.push_back(&profiles);

  RunSummary summary;
  summary.grains = sim.grains().size();
  const std::uint64_t stop = options.stop_after_steps ? std::min(total_steps, options.stop_after_steps) : total_steps;
  const bool settled_early = steps.run(stop, observers);
  const std::uint64_t start_steps = outputs.start_steps();
  summary.steps = sim.steps();
  summary.completed = sim.steps() >= total_steps || settled_early;
  outputs.progress().finish((sim.steps() - start_steps) * summary.grains);
  summary.wall_seconds = outputs.progress().elapsed_s();

  if (!summary.completed) {
    outputs.write_checkpoint(steps);
    series.keep_partial();
    log << "  stopped at step " << sim.steps() << " of " << total_steps << "; continue with --resume\n";
    return summary;
  }
  if (settled_early) log << "  saltation stopped at t = " << steps.time_s() << " s ([measure] stop_when_settled)\n";
  if (scene.measure.profiles_from_s >= 0) {
    RunRecord record;
    profiles.record(record);
    write_table(dir / "profiles.tsv", record.table("profiles"),
                "# slice profiles averaged from [measure] profiles_from_s on; h0 = " +
                    std::to_string(record.scalar("bed_height_D")) + " D\n");
  }
  // final.h5: the last state in id order, for cases and tools to pick up.
  {
    auto f = h5::create_file(partial_path(dir / "final.h5"));
    write_grains(f.id(), sim.grains(), /*memory_order=*/false, &sim.box());
    h5::write_attribute(f.id(), "time_reduced", sim.time());
  }
  commit_partial(dir / "final.h5");
  series.commit();
  log << "  done: " << summary.steps << " steps in " << format_duration(summary.wall_seconds) << " ("
      << std::setprecision(3) << static_cast<double>((summary.steps - start_steps) * summary.grains) /
             std::max(summary.wall_seconds, 1e-9)
      << " particle-steps/s); outputs in " << dir.string() << "\n";
  return summary;
}

}  // namespace saltation
