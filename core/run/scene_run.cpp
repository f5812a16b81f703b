#include "scene_run.hpp"

#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "../blow_up.hpp"
#include "../exit_codes.hpp"
#include "../fnv1a.hpp"
#include "../io/atomic_file.hpp"
#include "../io/checkpoint.hpp"
#include "../io/grain_file.hpp"
#include "../io/scene_size.hpp"
#include "../io/snapshots.hpp"
#include "../io/table_file.hpp"
#include "../random.hpp"
#include "../wind/flux.hpp"
#include "interrupt.hpp"
#include "laser_sheet.hpp"
#include "observers.hpp"
#include "output_directory.hpp"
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

Grains initial_grains(const Scene& scene, std::ostream& log, bool any_builds_bed) {
  using B = Scene::BedSource;
  Grains g;
  if (scene.bed_source == B::generate) {
    SettleReport report;
    const BedRecipe recipe = scene.bed_recipe();
    const BedStore store{.directory = scene.bed_store, .any_build = any_builds_bed};
    Progress progress("settling bed", recipe.time_limit, scene.progress);
    g = settled_bed(recipe, store, report, [&](double t, double ke) {
      progress.update(t, 0);
      (void)ke;
    });
    log << "  bed: " << g.size() << " grains " << describe(report, store) << "\n";
  } else if (scene.bed_source == B::file) {
    GrainFile file;
    try {
      file = read_grain_file(scene.bed_file);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(scene.source_name + ": [bed] file: " + e.what());
    }
    check_grain_memory(scene, file.grains.size(), "[bed] file " + scene.bed_file.string() + " with " +
                                                      std::to_string(file.grains.size()) + " grains");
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
// series.tsv as it grows (series.tsv.partial until the run completes), with the FNV-1a checksum
// of the bytes it holds: a checkpoint records both, so that a resume can tell the series it
// continues from another run's (output_directory.hpp, prepare_resume).
class Series {
 public:
  Series(const std::filesystem::path& file, bool resume, std::uint64_t checksum)
      : file_(file, /*append=*/resume), checksum_(checksum) {
    row_.precision(10);
  }
  void put(const std::string& text) {
    checksum_.add(text);
    file_.stream() << text;
  }
  std::ostringstream& row() { return row_.str(""), row_; }  // formatted as the rows always were
  void put_row() { put(row_.str()); }
  std::uint64_t bytes() {
    file_.flush();
    return std::filesystem::file_size(partial_path(file_.path()));
  }
  std::uint64_t checksum() const { return checksum_.value(); }
  AtomicTextFile& file() { return file_; }

 private:
  AtomicTextFile file_;
  Fnv1a checksum_;
  std::ostringstream row_;
};

std::string series_header(bool wind, const Provenance& provenance) {
  return std::string("# t_s\tsteps\tkinetic_energy_per_grain\tmax_overlap_D\tcontacts\tlid_hits") +
         (wind ? "\tflux_kg_m_s\tflux_dimensionless\tbed_height_D" : "") + "\n" +
         "# kinetic energy in m_mean g D_mean; overlap in D_mean; contacts: grain-grain pairs" +
         (wind ? "; flux q = sum m v_x / A with A = bed_area (MODEL.md §5)" : "") + "\n" +
         provenance_comments(provenance);
}

// The runner's outputs as one observer: a row of series.tsv, a snapshot, a checkpoint, the
// progress line, each when due.
class Outputs : public Observer {
 public:
  using Measurements = std::function<std::vector<std::vector<double>>()>;
  Outputs(const Scene& scene, Series& series, SnapshotWriter& snapshots, const std::filesystem::path& checkpoint,
          std::uint64_t total_steps, const Provenance& provenance, Measurements measurements)
      : scene_(scene), series_(series), snapshots_(snapshots), checkpoint_(checkpoint), provenance_(provenance),
        measurements_(std::move(measurements)), progress_("run", static_cast<double>(total_steps), scene.progress) {}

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
    if ((step & 1023) == 0) progress_.update(static_cast<double>(step), (step - start_steps_) * grains_);
  }
  bool reads_after(std::uint64_t step) const override {
    return step % series_every_ == 0 || (snapshot_every_ && step % snapshot_every_ == 0);
  }
  // Once every observer has seen the step (CheckpointsWhenDue), so that a resume starts each
  // at the next one.
  void write_checkpoint(const SceneSteps& s) {
    require_finite_state(s.sim());  // never a broken state over the last good checkpoint
    if (s.sim().steps() == checkpointed_at_) return;  // this step's is written
    Checkpoint c{.state = s.sim().state(),
                 .random_state = s.random().state(),
                 .series_bytes = series_.bytes(),
                 .series_checksum = series_.checksum(),
                 .snapshots_written = snapshots_.written(),
                 .scene_fingerprint = scene_.fingerprint(),
                 .observer_states = measurements_()};
    saltation::write_checkpoint(checkpoint_, c, &provenance_);
    checkpointed_at_ = s.sim().steps();
  }
  Progress& progress() { return progress_; }
  std::uint64_t start_steps() const { return start_steps_; }

 private:
  void write_row(const SceneSteps& s) {
    const Simulation& sim = s.sim();
    const double mean_mass = grain_mass(scene_.setup.grain_mass, 1.0);
    const double n = static_cast<double>(sim.grains().size());
    std::ostringstream& row = series_.row();
    row << sim.time() * scene_.material.time_scale() << '\t' << sim.steps() << '\t'
        << sim.grains().kinetic_energy() / (mean_mass * n) << '\t' << sim.last_step().max_overlap << '\t'
        << sim.last_step().contacts << '\t' << sim.lid_hits();
    if (s.wind()) {
      const double q = flux(sim.grains(), scene_.setup.box, scene_.material);
      row << '\t' << q << '\t' << dimensionless_flux(q, scene_.material) << '\t' << s.wind()->bed_height();
    }
    row << '\n';
    series_.put_row();
  }
  const Scene& scene_;
  Series& series_;
  SnapshotWriter& snapshots_;
  std::filesystem::path checkpoint_;
  const Provenance& provenance_;
  Measurements measurements_;
  Progress progress_;
  std::uint64_t series_every_ = 1, snapshot_every_ = 0, start_steps_ = 0, checkpointed_at_ = UINT64_MAX;
  std::size_t grains_ = 0;
};

// The periodic checkpoints ([output] checkpoint_interval_steps), after the measurements among
// the observers: the runner's Outputs go first, so that the step an observer ends the run at
// still has its row, and a checkpoint then holds the measurements of its step too.
class CheckpointsWhenDue : public Observer {
 public:
  CheckpointsWhenDue(Outputs& outputs, std::uint64_t every) : outputs_(outputs), every_(every) {}
  void after_step(const SceneSteps& s) override {
    if (every_ && s.sim().steps() % every_ == 0) outputs_.write_checkpoint(s);
  }
  bool reads_after(std::uint64_t step) const override { return every_ && step % every_ == 0; }

 private:
  Outputs& outputs_;
  std::uint64_t every_;
};

// final.h5: the last state in id order, with what a reader needs to use it on its own: the box,
// the units and the provenance.
void write_final(const std::filesystem::path& file, const Scene& scene, const Simulation& sim, const Provenance& p) {
  {
    auto f = h5::create_file(partial_path(file));
    write_grains(f.id(), sim.grains(), /*memory_order=*/false, &sim.box());
    const Box& b = sim.box();
    const Material& m = scene.material;
    h5::write_attribute(f.id(), "time_reduced", sim.time());
    h5::write_attribute(f.id(), "time_s", sim.time() * m.time_scale());
    h5::write_attribute(f.id(), "grains", static_cast<double>(sim.grains().size()));
    h5::write_attribute(f.id(), "dimension", static_cast<double>(b.dimension));
    h5::write_attribute(f.id(), "box_length_D", b.length);
    h5::write_attribute(f.id(), "box_height_D", b.height);
    h5::write_attribute(f.id(), "box_width_D", b.width);
    h5::write_attribute(f.id(), "length_unit_m", m.length_scale());
    h5::write_attribute(f.id(), "time_unit_s", m.time_scale());
    h5::write_attribute(f.id(), "velocity_unit_m_s", m.velocity_scale());
    h5::write_attribute(f.id(), "units",
                        "lengths in D_mean, velocities in sqrt(g D_mean), times in sqrt(D_mean/g), masses in the "
                        "reduced units of the scene (grain_mass); x periodic in [0, box_length_D)" +
                            std::string(b.dimension == 3 ? ", z periodic in [0, box_width_D)" : ", z = 0 (2D)"));
    write_provenance(f.id(), p);
  }
  commit_partial(file);
}
}  // namespace

RunSummary run_scene(const Scene& scene, const RunOptions& options) {
  std::ostream& log = options.log ? *options.log : std::cerr;
  if (scene.output_directory.empty()) throw std::invalid_argument(scene.source_name + ": [output] directory is required");
  if (options.resume && options.overwrite)
    throw std::invalid_argument("--resume continues the outputs that --overwrite would remove: give one of them");
  const std::filesystem::path dir = scene.output_directory;
  const std::filesystem::path checkpoint_file = dir / "checkpoint.h5";
  const Provenance provenance = provenance_of(scene, options.program, options.build);

  // Refused before anything is built or written: a directory of another run, a resume of
  // nothing, of another scene's or a corrupted checkpoint, or of a series that is not its own.
  if (!options.resume) check_output_directory(scene, options.overwrite);
  const Checkpoint resumed = options.resume ? prepare_resume(scene) : Checkpoint{};

  // The grains of a resumed run come from the checkpoint; a bed is only built for a fresh run.
  SceneSteps steps(scene, options.resume ? resumed.state.grains : initial_grains(scene, log), !options.resume);
  Simulation& sim = steps.sim();
  const WindField* wind = steps.wind();
  const std::uint64_t total_steps = steps.total_steps();
  if (!options.resume) claim_output_directory(scene, provenance, options.overwrite);
  write_header(log, scene, sim.grains().size(), total_steps);
  log << "  " << provenance.program << ", commit " << provenance.commit << ", " << provenance.threads
      << (provenance.threads == 1 ? " thread" : " threads") << "\n";
  if (wind)
    log << "  wind: theta = " << wind->shields() << ", u* = " << wind->shear_velocity_m_s() << " m/s ("
        << wind->shear_velocity() << " reduced), feedback " << (scene.wind.feedback ? "on" : "off") << ", h0 = "
        << wind->bed_height() << " D\n";
  if (const TurbulenceField* t = steps.turbulence())
    log << "  turbulence: " << t->parameters().describe(scene.material) << "; coupling "
        << (scene.turbulence.coupling == TurbulenceCoupling::force ? "force" : "drag") << ", a tracer step every "
        << t->steps_per_update() << " steps\n";

  FluxSeries settled;  // the stop test, when the scene asks for it
  ProfileMean profiles;
  if (options.resume) {
    sim.restore(resumed.state);
    steps.random().restore(resumed.random_state);
    if (resumed.observer_states.size() != 2)
      throw CorruptCheckpoint(checkpoint_file.string() + ": not a checkpoint of the scene runner (" +
                              std::to_string(resumed.observer_states.size()) + " measurements' states, not 2)");
    settled.restore(resumed.observer_states[0]), profiles.restore(resumed.observer_states[1]);
    log << "  resumed at step " << sim.steps() << " from " << checkpoint_file.string() << "\n";
  }
  // series.tsv grows as <dir>/series.tsv.partial and is renamed when the run completes.
  const std::filesystem::path series_file = dir / "series.tsv";
  Series series(series_file, options.resume, options.resume ? resumed.series_checksum : Fnv1a().value());
  if (!options.resume) series.put(series_header(wind, provenance));
  SnapshotWriter snapshots(dir, scene.material.length_scale(), scene.material.time_scale(), provenance,
                           options.resume ? resumed.snapshots_written : 0);

  Outputs outputs(scene, series, snapshots, checkpoint_file, total_steps, provenance,
                  [&] { return std::vector<std::vector<double>>{settled.state(), profiles.state()}; });
  CheckpointsWhenDue checkpoints(outputs, scene.checkpoint_interval_steps);
  StopOnSignal stop_on_signal;
  std::vector<Observer*> observers = {&outputs};
  if (wind && scene.measure.stop_when_settled) observers.push_back(&settled);
  if (scene.measure.profiles_from_s >= 0) observers.push_back(&profiles);
  // The laser sheet's frames, when asked for: numbered by step, so it needs no state in the checkpoint.
  const std::unique_ptr<LaserSheetCamera> camera = laser_sheet_camera(scene, dir);
  if (camera) observers.push_back(camera.get());
  observers.push_back(&checkpoints);
  observers.push_back(&stop_on_signal);  // last: every other observer has seen the step it stops at

  RunSummary summary;
  summary.grains = sim.grains().size();
  const std::uint64_t stop = options.stop_after_steps ? std::min(total_steps, options.stop_after_steps) : total_steps;
  try {
    steps.run(stop, observers);
    require_finite_state(sim);  // the last step's velocities and forces, before any output is written
  } catch (const NumericalFailure& e) {
    // The series up to the failure stays beside the last good checkpoint (which a failed step
    // never replaces), both under their partial names; nothing is committed.
    series.file().keep_partial();
    std::ostringstream msg;
    msg << scene.source_name << ": " << e.what() << "\n  t = " << steps.time_s() << " s; ";
    if (std::filesystem::exists(checkpoint_file))
      msg << "the last good checkpoint is " << checkpoint_file.string() << " (step " << read_checkpoint(checkpoint_file).state.steps
          << "); the series so far is " << partial_path(series_file).string();
    else
      msg << "no checkpoint was written; the series so far is " << partial_path(series_file).string();
    throw NumericalFailure(msg.str());
  }
  const bool settled_early = settled.done();
  const std::uint64_t start_steps = outputs.start_steps();
  summary.steps = sim.steps();
  summary.completed = sim.steps() >= total_steps || settled_early;
  outputs.progress().finish((sim.steps() - start_steps) * summary.grains);
  summary.wall_seconds = outputs.progress().elapsed_s();

  if (!summary.completed) {
    outputs.write_checkpoint(steps);
    series.file().keep_partial();
    summary.signal = stop_requested();
    log << "  " << (summary.signal ? std::string("interrupted by ") + signal_name(summary.signal) + ": " : std::string())
        << "stopped at step " << sim.steps() << " of " << total_steps << " with a checkpoint; continue with --resume\n";
    return summary;
  }
  if (settled_early) log << "  saltation stopped at t = " << steps.time_s() << " s ([measure] stop_when_settled)\n";
  if (scene.measure.profiles_from_s >= 0) {
    RunRecord record;
    profiles.record(record);
    write_table(dir / "profiles.tsv", record.table("profiles"),
                "# slice profiles averaged from [measure] profiles_from_s on; h0 = " +
                    std::to_string(record.scalar("bed_height_D")) + " D\n" + provenance_comments(provenance));
  }
  series.file().commit();
  // final.h5 last: its presence says that the run completed (prepare_resume); the checkpoint
  // would only be a stale one now.
  write_final(dir / "final.h5", scene, sim, provenance);
  std::filesystem::remove(checkpoint_file);
  log << "  done: " << summary.steps << " steps in " << format_duration(summary.wall_seconds) << " ("
      << std::setprecision(3) << static_cast<double>((summary.steps - start_steps) * summary.grains) /
             std::max(summary.wall_seconds, 1e-9)
      << " particle-steps/s); outputs in " << dir.string() << "\n";
  return summary;
}

}  // namespace saltation
