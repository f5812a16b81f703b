#include "case_runner.hpp"

#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>

#include "app/build_info.hpp"
#include "blow_up.hpp"
#include "checks.hpp"
#include "exit_codes.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/provenance.hpp"
#include "run/interrupt.hpp"
#include "run/laser_sheet.hpp"
#include "run/granular_profiles.hpp"
#include "run/hops.hpp"
#include "run/midair_collisions.hpp"
#include "run/observers.hpp"
#include "run/scene_run.hpp"
#include "run/scene_steps.hpp"
#include "run_store.hpp"
#include "thread_count.hpp"
#include "work_queue.hpp"

#ifndef SALTATION_SOURCE_DIR
#error "SALTATION_SOURCE_DIR (the project's root) must be defined by the build"
#endif

namespace saltation::cases {

namespace fs = std::filesystem;

double PlannedRun::tag(const std::string& name) const {
  const auto it = tags.find(name);
  if (it == tags.end()) throw std::out_of_range("run " + label + " has no tag '" + name + "'");
  return it->second;
}

double CaseContext::number(const std::string& key) const {
  const auto v = parameters[key].value<double>();
  if (!v) throw std::invalid_argument("preset " + preset + " of " + case_name + ": '" + key + "' must be a number");
  return *v;
}

std::vector<double> CaseContext::numbers(const std::string& key) const {
  std::vector<double> values;
  if (!parameters.contains(key)) return values;
  const auto* array = parameters[key].as_array();
  if (!array) throw std::invalid_argument("preset " + preset + " of " + case_name + ": '" + key + "' must be an array");
  for (const auto& v : *array) {
    const auto x = v.value<double>();
    if (!x) throw std::invalid_argument("preset " + preset + " of " + case_name + ": '" + key + "' must hold numbers");
    values.push_back(*x);
  }
  return values;
}

const CaseContext& CaseContext::of(const std::string& other_case) const {
  if (other_case == case_name) return *this;
  if (!other_cases) throw std::logic_error("CaseContext::of(" + other_case + "): not set up by the runner");
  return other_cases(other_case);
}

namespace {

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("cannot open " + file.string());
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The preset's settings and parameters from presets.toml.
void read_preset(const fs::path& file, const std::string& preset, std::vector<std::string>& settings, toml::table& parameters) {
  toml::table doc;
  try {
    doc = toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                                std::string(e.description()));
  }
  const auto* table = doc[preset].as_table();
  if (!table) {
    std::string known;
    for (auto&& [name, node] : doc) known += " " + std::string(name.str());
    throw std::invalid_argument("PRESET = " + preset + " is not a preset in " + file.string() + " (known:" + known + ")");
  }
  parameters = *table;
  if (const auto* set = parameters["set"].as_array())
    for (const auto& s : *set) {
      const auto text = s.value<std::string>();
      if (!text) throw std::invalid_argument(file.string() + ": [" + preset + "] set must hold strings \"section.key = value\"");
      settings.push_back(*text);
    }
  parameters.erase("set");
}

// A --param key=value over the preset's parameters (a TOML value).
void apply_parameter(toml::table& parameters, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw std::invalid_argument("--param " + assignment + ": expected key=value, e.g. sweep=[0.05,0.1]");
  const std::string key = assignment.substr(0, eq);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + assignment.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw std::invalid_argument("--param " + assignment + ": the value is not TOML (" + std::string(e.description()) + ")");
  }
  parameters.insert_or_assign(key, *parsed.get("v"));
}

// A case's context under a preset: its table of presets.toml with the --param's, and the scene
// its runs start from (its own scene.toml, or `scene_from`'s with that case's preset settings)
// with its preset's and the command line's settings.
CaseContext load_context(const fs::path& root, const std::string& name, const std::string& scene_from,
                         const std::string& preset, const std::vector<std::string>& settings_cli,
                         const std::vector<std::string>& parameters_cli) {
  CaseContext ctx;
  ctx.case_name = name, ctx.preset = preset;
  std::vector<std::string> settings;
  read_preset(root / "cases" / name / "presets.toml", preset, settings, ctx.parameters);
  for (const std::string& p : parameters_cli) apply_parameter(ctx.parameters, p);
  const std::string home = scene_from.empty() ? name : scene_from;
  const fs::path scene_file = root / "cases" / home / "scene.toml";
  std::string text = read_text(scene_file);
  if (!scene_from.empty()) {
    std::vector<std::string> home_settings;
    toml::table unused;
    read_preset(root / "cases" / home / "presets.toml", preset, home_settings, unused);
    text = with_settings(text, scene_file.string(), home_settings);
  }
  settings.insert(settings.end(), settings_cli.begin(), settings_cli.end());
  ctx.scene_text = with_settings(text, scene_file.string(), settings);
  ctx.scene = parse_scene(ctx.scene_text, scene_file.string() + " [" + preset + "]");
  return ctx;
}

// Not the case's name: a run is what its scene computes, whichever case asks for it.
std::string run_key(const Scene& scene) { return "build=" + physics_fingerprint() + "\n" + canonical_text(scene); }

// How a run is kept going across interruptions: a checkpoint (run_store.hpp's kept_run_file, with
// .checkpoint.h5) every `every_s` of wall time, and, for tests, a stop after `stop_after_steps`
// steps of this invocation (0: none). HDF5 is not thread-safe here: the workers take turns.
struct CheckpointPolicy {
  double every_s = 300.0;
  std::uint64_t stop_after_steps = 0;
};
std::mutex hdf5_turn;

// The laser sheet's camera on a run (core/run/laser_sheet.hpp), from its scene ([measure]
// laser_sheet_*: part of its key, the series kept in its record) or from the case's preset (its
// `laser_sheet` parameter, the same settings: not part of the run's key, so the kept run stays the
// run every case shares, and the series is kept beside it in `series`, under the key of the scene
// with the sheet). Its frames go to `frames` when asked for (--laser-sheet-frames), else none.
struct Filming {
  MeasureSetup::LaserSheet sheet;
  bool in_key = false;
  std::string key;   // the scene's key with the sheet (the series file's)
  fs::path series;   // <hash>.laser_sheet.tsv in the run store; empty when in_key
  fs::path frames;   // <hash>.frames/; empty: no frames
};

// The frames a directory holds (frame_NNNNNN.png), and whether they are a finished run's:
// sheet.tsv and one frame per sample of its series.
std::size_t frames_in(const fs::path& dir) {
  std::size_t n = 0;
  if (fs::is_directory(dir))
    for (const auto& f : fs::directory_iterator(dir))
      n += f.path().filename().string().rfind("frame_", 0) == 0 && f.path().extension() == ".png";
  return n;
}
bool frames_complete(const fs::path& dir, std::size_t samples) {
  return fs::exists(dir / "sheet.tsv") && frames_in(dir) == samples;
}

// The preset's camera settings (its `laser_sheet` array), each a [measure] laser_sheet_* setting:
// nothing else may be set outside a run's key.
std::vector<std::string> camera_settings(const CaseContext& ctx) {
  std::vector<std::string> settings;
  if (!ctx.parameters.contains("laser_sheet")) return settings;
  const std::string where = "preset " + ctx.preset + " of " + ctx.case_name + ": 'laser_sheet'";
  const auto* list = ctx.parameters["laser_sheet"].as_array();
  if (!list) throw std::invalid_argument(where + " must be an array of settings \"measure.laser_sheet_<key> = value\"");
  for (const auto& node : *list) {
    const auto text = node.value<std::string>();
    if (!text || text->find_first_not_of(' ') == std::string::npos ||
        text->compare(text->find_first_not_of(' '), 20, "measure.laser_sheet_") != 0)
      throw std::invalid_argument(where + ": '" + (text ? *text : std::string("(not a string)")) +
                                  "' is not a setting measure.laser_sheet_<key> = value (the camera may set nothing else, "
                                  "for it does not enter the run's key)");
    settings.push_back(*text);
  }
  return settings;
}

// Whether the checkpoint beside a run's file is this run's (the same key; with any_build, of the
// same scene by another build too: the user vouches that the physics did not change). Only whose
// it is is read: CorruptCheckpoint when even that cannot be.
bool is_this_runs_checkpoint(const fs::path& checkpoint, const std::string& key, bool any_build) {
  if (!fs::exists(checkpoint)) return false;
  const std::string owner = read_checkpoint_fingerprint(checkpoint);
  return any_build ? key_without_build(owner) == key_without_build(key) : owner == key;
}

// One run: the scene's steps with the flux and profile observers, then the core's tallies. It
// continues from its checkpoint when one of this run exists (is_this_runs_checkpoint), and
// refuses a corrupted one (CorruptCheckpoint); otherwise it starts from `bed()`, asked for only
// then. Nothing when it stopped with a checkpoint, at stop_after_steps or on SIGTERM or SIGINT
// (interrupt.hpp).
// With a camera (`film`), its series goes through the checkpoint last, with its sheet: a checkpoint
// without this sheet's series (or, with frames asked for, without the frames up to it) is started
// over rather than continued with a series that would lack its beginning.
std::optional<RunRecord> run_one(const Scene& scene, const std::function<const Grains&()>& bed, const fs::path& checkpoint,
                                 const std::string& key, const CheckpointPolicy& policy, bool any_build,
                                 const Provenance& provenance, const Filming* film) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  // Ch. 7's measurements, only when the scene asks for them (observers that do not exist cost nothing),
  // in a fixed order: their states follow the three of every run in a checkpoint.
  std::optional<GranularProfileMean> granular;
  std::optional<HopTracker> hops;
  std::optional<MidairCollisionCount> collisions;
  std::vector<Observer*> measured;
  if (scene.measure.granular_profiles) measured.push_back(&granular.emplace());
  if (scene.measure.hops_interval_s > 0.0) measured.push_back(&hops.emplace());
  if (scene.measure.midair_collision_counts) measured.push_back(&collisions.emplace());
  std::optional<LaserSheetCamera> camera;
  if (film) camera.emplace(film->sheet, film->frames);
  std::optional<Checkpoint> resumed;
  {
    std::lock_guard<std::mutex> hold(hdf5_turn);
    // Another run's checkpoint (another build's, say) is started over, as it always was, and only
    // this run's is read whole, so that a damaged one is refused rather than resumed.
    if (is_this_runs_checkpoint(checkpoint, key, any_build)) resumed = read_checkpoint(checkpoint);
    // 3 + measured states, and a camera's last (which a run without the camera passes over)
    const std::size_t n = 3 + measured.size();
    if (resumed && resumed->observer_states.size() != n && resumed->observer_states.size() != n + 1)
      resumed.reset();  // not the case runner's
    if (resumed && camera) {
      const auto& states = resumed->observer_states;
      const bool filmed = states.size() == n + 1 && camera->films(states.back());
      const std::size_t samples = filmed ? states.back().size() - (camera->state().size()) : 0;
      if (!filmed || (!film->frames.empty() && frames_in(film->frames) < samples)) {
        std::fprintf(stderr, "  %s: its checkpoint holds no %s of this laser sheet: started over\n", scene.source_name.c_str(),
                     filmed ? "frames" : "series");
        resumed.reset();
      }
    }
  }
  if (camera && !resumed && !film->frames.empty()) fs::remove_all(film->frames);  // an earlier attempt's
  SceneSteps steps(scene, resumed ? resumed->state.grains : bed(), !resumed);
  FluxSeries flux;
  ProfileMean profiles;
  double wall_before = 0.0;
  if (resumed) {
    steps.sim().restore(resumed->state);
    steps.random().restore(resumed->random_state);
    flux.restore(resumed->observer_states[0]), profiles.restore(resumed->observer_states[1]);
    wall_before = resumed->observer_states[2].at(0);
    for (std::size_t k = 0; k < measured.size(); ++k) measured[k]->restore(resumed->observer_states[3 + k]);
    if (camera) camera->restore(resumed->observer_states.back());
    std::fprintf(stderr, "  %s: continued from its checkpoint at %.2f of %.2f s\n", scene.source_name.c_str(),
                 steps.time_s(), scene.duration_s);
  }
  std::vector<Observer*> observers = {&flux, &profiles};
  observers.insert(observers.end(), measured.begin(), measured.end());
  if (camera) observers.push_back(&*camera);
  const std::uint64_t total = steps.total_steps(), first = steps.sim().steps(), chunk = 4096;
  auto last_checkpoint = clock::now();
  const auto save = [&] {
    require_finite_state(steps.sim());  // never a broken state over the last good checkpoint
    const double wall = wall_before + std::chrono::duration<double>(clock::now() - start).count();
    Checkpoint c{.state = steps.sim().state(),
                 .random_state = steps.random().state(),
                 .scene_fingerprint = key,
                 .observer_states = {flux.state(), profiles.state(), {wall}}};
    for (const Observer* o : measured) c.observer_states.push_back(o->state());
    if (camera) c.observer_states.push_back(camera->state());
    std::lock_guard<std::mutex> hold(hdf5_turn);
    write_checkpoint(checkpoint, c, &provenance);
    std::fprintf(stderr, "  %s: %.2f of %.2f s, checkpoint written\n", scene.source_name.c_str(), steps.time_s(), scene.duration_s);
  };
  StopOnSignal stop_on_signal;  // last: the measurements have seen the step it stops at
  observers.push_back(&stop_on_signal);
  try {
    while (steps.sim().steps() < total) {
      std::uint64_t next = std::min(total, steps.sim().steps() + chunk);
      if (policy.stop_after_steps) next = std::min(next, first + policy.stop_after_steps);
      steps.run(next, observers);
      if (flux.done()) break;  // saltation has stopped: the run is complete
      const bool stop_here = policy.stop_after_steps && steps.sim().steps() >= first + policy.stop_after_steps;
      if ((stop_here || stop_requested()) && steps.sim().steps() < total) {
        save();
        return std::nullopt;
      }
      if (std::chrono::duration<double>(clock::now() - last_checkpoint).count() >= policy.every_s)
        save(), last_checkpoint = clock::now();
    }
    require_finite_state(steps.sim());
  } catch (const NumericalFailure& e) {
    throw NumericalFailure(scene.source_name + ": " + e.what() + "\n  t = " + std::to_string(steps.time_s()) + " s" +
                           (fs::exists(checkpoint) ? "; the last good checkpoint is kept: " + checkpoint.string() : ""));
  }
  RunRecord r;
  flux.record(r);
  profiles.record(r);
  if (granular) granular->record(r);
  if (hops) hops->record(r);
  if (collisions) collisions->record(r);
  if (camera) camera->record(r);
  record_tallies(steps.sim(), r);
  r.scalars["wall_seconds"] = wall_before + std::chrono::duration<double>(clock::now() - start).count();
  return r;
}

// An exclusive lock on a file for as long as it lives (flock(2); released by the kernel when the
// process dies, so a killed task never leaves it held).
class FileLock {
 public:
  explicit FileLock(const fs::path& file) : fd_(::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw IoFailure("cannot open the lock file " + file.string());
    while (::flock(fd_, LOCK_EX) != 0)
      if (errno != EINTR) throw IoFailure("cannot lock " + file.string());
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

// The bed a scene starts from, settled (or read) once per recipe and store: a process is one
// build, and the store keeps each build's beds apart (bed.hpp, BedStore); with `any_build`, a bed
// of any build's (--reuse-beds-of-any-build). Under the bed store's lock: the tasks of a job
// array or the local processes that start together (--only-runs) would otherwise settle the same
// bed at once into one partial file; with the lock, the first settles and keeps it, the others
// read it. Not thread-safe: the main thread asks before the workers start, a worker under
// hdf5_turn.
class Beds {
 public:
  explicit Beds(bool any_build) : any_build_(any_build) {}
  const Grains& of(const Scene& scene) {
    const std::string key = scene.bed_source == Scene::BedSource::generate ? scene.bed_recipe().key() + scene.bed_store.string()
                                                                            : canonical_text(scene);
    auto it = beds_.find(key);
    if (it == beds_.end()) {
      std::ostringstream log;
      std::optional<FileLock> hold;
      if (scene.bed_source == Scene::BedSource::generate && !scene.bed_store.empty()) {
        fs::create_directories(scene.bed_store);
        hold.emplace(scene.bed_store / ".settling.lock");
      }
      it = beds_.emplace(key, initial_grains(scene, log, any_build_)).first;
      std::cerr << log.str();
    }
    return it->second;
  }

 private:
  bool any_build_;
  std::map<std::string, Grains> beds_;
};

void write_costs(const fs::path& file, const std::vector<PlannedRun>& runs, const std::vector<fs::path>& kept_as,
                 const std::string& provenance) {
  AtomicTextFile out(file);
  out.stream() << "# what each run cost: particle-steps and wall time on one thread; kept_as: its file in the run store\n"
               << provenance << "# label\tkind\tparticle_steps\twall_seconds\tstopped\tkept_as\n";
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const PlannedRun& r = runs[k];
    out.stream() << r.label << '\t' << r.kind << '\t' << r.record.scalar("particle_steps") << '\t'
                 << r.record.scalar("wall_seconds") << '\t' << r.record.scalar("stopped") << '\t' << kept_as[k].filename().string() << '\n';
  }
  out.commit();
}

// <preset>.tsv.received: the reference's rows with this run's values, for a person to look at and
// rename over the reference (never done automatically: a reference is a decision).
void write_received(const fs::path& reference, const std::vector<Reference>& rows, const std::map<std::string, double>& values,
                    const std::string& provenance) {
  AtomicTextFile out(fs::path(reference.string() + ".received"));
  out.stream() << "# Regression reference, received: " << provenance << "\n"
               << "# Values from this run, tolerances and reasons kept from " << reference.string()
               << " (review both, then rename over it).\n# quantity\tsource\tvalue\ttolerance\twhy\n";
  out.stream().precision(10);
  for (const Reference& r : rows) {
    const auto it = values.find(r.quantity);
    out.stream() << r.quantity << '\t' << r.source << '\t' << (it == values.end() ? NAN : it->second) << '\t'
                 << r.tolerance << '\t' << r.why << '\n';
  }
  out.commit();
}

}  // namespace

MeasureSetup::LaserSheet preset_laser_sheet(const CaseContext& c) {
  const std::vector<std::string> settings = camera_settings(c);
  if (settings.empty()) return {};
  const std::string source = "cases/" + c.case_name + "/scene.toml [" + c.preset + "] laser_sheet";
  return parse_scene(with_settings(c.scene_text, source, settings), source).measure.laser_sheet;
}

int run_case(const Case& c, int argc, char** argv) {
  const fs::path root = SALTATION_SOURCE_DIR;
  CLI::App app{c.name + ": " + c.summary};
  std::string preset = "ci", out_dir, reference_dir = (root / "reference" / c.name).string(), bed_store = "build/beds";
  std::string run_store = "build/runs";
  std::string results_dir;
  bool check_only = false, fresh = false, any_build = false, any_builds_bed = false, write_reference = false,
       no_figures = false;
  bool laser_sheet_frames = false;
  // One run per CPU this process may use (thread_count.hpp), not per CPU of the machine.
  auto workers = static_cast<unsigned>(default_thread_count());
  std::vector<std::string> settings_cli, parameters_cli;
  app.add_option("--preset", preset, "a preset of cases/" + c.name + "/presets.toml (ci, paper, thesis)");
  app.add_option("--out", out_dir, "output directory (default build/cases/" + c.name + "/<preset>)");
  app.add_option("--reference", reference_dir, "directory of targets.tsv and <preset>.tsv");
  app.add_option("--bed-store", bed_store, "where settled beds are kept, each under its recipe and the physics "
                 "fingerprint of the build that settled it; a build reuses its own, and settles its own beside another's");
  app.add_option("--run-store", run_store, "where runs are kept, shared by every case and preset (resume, reuse)");
  app.add_option("--workers", workers, "runs at a time (each on one thread)")->check(CLI::Range(1u, 1024u));
  app.add_option("--set", settings_cli,
                 "section.key=value over the case's scene, for every run (`saltation --help` lists the keys); "
                 "makes the run custom: no regression gate")
      ->take_all();
  app.add_option("--param", parameters_cli, "key=value over the preset's own parameters (presets.toml); custom too")
      ->take_all();
  CheckpointPolicy policy;
  double checkpoint_minutes = policy.every_s / 60.0;
  app.add_option("--checkpoint-minutes", checkpoint_minutes, "each run writes a checkpoint this often (wall time), and an "
                 "interrupted run continues from it when the case is started again")
      ->check(CLI::Range(0.01, 1e6));
  app.add_option("--stop-after-steps", policy.stop_after_steps,
                 "stop each run with a checkpoint after this many steps of this invocation, exit 3 (for tests of resuming)");
  app.add_flag("--fresh", fresh, "run every run again, ignoring the ones kept in the run store");
  app.add_flag("--reuse-runs-of-any-build", any_build,
               "reuse kept runs and continue checkpoints even if another build computed them, and start the runs "
               "not yet begun from any build's bed (--reuse-beds-of-any-build): for a changed analysis, or a change "
               "of the code that leaves the physics as it was (you vouch for it)");
  app.add_flag("--reuse-beds-of-any-build", any_builds_bed,
               "start the runs from the bed store's bed of their recipe even if another build settled it (the first "
               "settled, when several builds did), instead of settling this build's own: for runs on the same bed "
               "as another build's (you vouch that the settling did not change)");
  app.add_flag("--check-only", check_only, "re-check results.tsv in --results (default --out) without running");
  app.add_option("--results", results_dir, "with --check-only: the directory holding results.tsv");
  app.add_flag("--write-reference", write_reference,
               "also write <reference>/<preset>.tsv.received with this run's values, for a person to review and rename");
  app.add_flag("--no-figures", no_figures, "do not run gnuplot on plots/" + c.name + ".gp");
  app.add_flag("--laser-sheet-frames", laser_sheet_frames,
               "with a laser sheet (the preset's `laser_sheet`, or the scene's [measure] laser_sheet_*), also keep its "
               "PNG frames, <run-store>/<hash>.frames/ (a frame a sample: megabytes a run); without, its white-pixel "
               "series only");
  // The plan as a unit of work for other runners (cases/common/sweep.sh: local processes, a Slurm
  // job array): list it, run a part of it into the run store, analyse what the store holds.
  bool list_runs = false, gather = false;
  std::string only_runs_text;
  auto* list_flag = app.add_flag("--list-runs", list_runs,
                                 "print the plan's runs, one line each: stage, label, status (kept, checkpoint, missing) "
                                 "and file in the run store; the stages after the first incomplete one are not yet planned "
                                 "(they are placed by its results); runs nothing");
  auto* only_option = app.add_option("--only-runs", only_runs_text,
                                     "run only these runs of the plan (labels as --list-runs prints them, separated by "
                                     "commas) into the run store, and stop: no analysis");
  auto* gather_flag = app.add_flag("--gather", gather,
                                   "analyse, check and plot the runs the run store holds, running none: exit 3 with the "
                                   "list of the runs missing, if any");
  list_flag->excludes(only_option)->excludes(gather_flag);
  only_option->excludes(gather_flag);
  const BuildInfo build = this_build();
  app.set_version_flag("--version", version_line(c.name, build) + ", physics " + physics_fingerprint());
  app.footer(exit_codes_help(true) + "  (with --gather, 3 also means: runs of the plan are missing from the run store; the "
                                     "message lists them)\n");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_code::ok : exit_code::bad_input;  // --help and --version are ParseErrors too
  }
  stop_on_signals();
  policy.every_s = 60.0 * checkpoint_minutes;
  any_builds_bed = any_builds_bed || any_build;
  if (out_dir.empty()) out_dir = "build/cases/" + c.name + "/" + preset;
  const bool custom = !settings_cli.empty() || !parameters_cli.empty();
  // The provenance line of the case's tables (each kept run carries its own, with its scene).
  std::string provenance = "# provenance: " + version_line(c.name, build) + ", physics " + physics_fingerprint() + "; started " +
                           utc_now() + "; " + std::to_string(workers) + " workers of one thread; preset " + preset;
  for (const std::string& s : settings_cli) provenance += "; --set " + s;
  for (const std::string& p : parameters_cli) provenance += "; --param " + p;
  provenance += "\n";
  try {
    CaseContext ctx = load_context(root, c.name, c.scene_from, preset, settings_cli, parameters_cli);
    ctx.out = out_dir;
    std::map<std::string, CaseContext> others;
    ctx.other_cases = [&](const std::string& name) -> const CaseContext& {
      auto it = others.find(name);
      if (it == others.end()) it = others.emplace(name, load_context(root, name, "", preset, settings_cli, {})).first;
      return it->second;
    };
    fs::create_directories(ctx.out);
    fs::create_directories(run_store);  // the runs' checkpoints go there before any run is kept

    std::map<std::string, double> values;
    if (check_only) {
      values = read_values(fs::path(results_dir.empty() ? out_dir : results_dir) / "results.tsv");
    } else {
      std::set<std::string> only;  // --only-runs: the labels asked for, and those not met yet
      for (std::stringstream s(only_runs_text); s.good();) {
        std::string label;
        std::getline(s, label, ',');
        if (!label.empty()) only.insert(label);
      }
      if (!only_runs_text.empty() && only.empty())
        throw std::invalid_argument("--only-runs '" + only_runs_text + "': expected labels separated by commas");
      std::set<std::string> not_met = only;
      if (!list_runs)
        std::cerr << c.name << ", preset " << preset << (custom ? " (custom)" : "") << "; outputs in " << ctx.out.string() << "\n";
      Beds beds(any_builds_bed);
      std::vector<PlannedRun> runs;
      std::vector<fs::path> kept_as;
      for (int stage = 0;; ++stage) {
        std::vector<PlannedRun> batch = c.plan(ctx, runs, stage);
        if (batch.empty()) break;
        std::vector<Scene> scenes;
        std::vector<std::string> keys;
        std::vector<std::optional<Filming>> films;
        std::vector<std::size_t> pending;
        const std::vector<std::string> camera = camera_settings(ctx);
        for (std::size_t k = 0; k < batch.size(); ++k) {
          const CaseContext& base = batch[k].scene_from.empty() ? ctx : ctx.of(batch[k].scene_from);
          const std::string source = "cases/" + base.case_name + "/scene.toml [" + preset + "] run " + batch[k].label;
          const auto scene_of = [&](const std::vector<std::string>& settings) {
            Scene s = parse_scene(with_settings(base.scene_text, source, settings), source);
            s.bed_store = bed_store;
            s.progress = false;
            return s;
          };
          Scene s = scene_of(batch[k].settings);
          keys.push_back(run_key(s));
          kept_as.push_back(kept_run_file(run_store, keys.back()));
          std::optional<Filming>& film = films.emplace_back();
          if (s.measure.laser_sheet.on()) {  // the scene's own sheet: in the key, its series in the record
            if (!camera.empty())
              throw std::invalid_argument("run " + batch[k].label + ": its scene has a laser sheet ([measure] laser_sheet_*) "
                                          "and the preset one too ('laser_sheet'): give one of them");
            film = Filming{s.measure.laser_sheet, true, keys.back(), {}, {}};
            if (laser_sheet_frames) film->frames = fs::path(kept_as.back()).replace_extension(".frames");
          } else if (!camera.empty()) {  // the preset's: its series beside the kept run
            std::vector<std::string> settings = batch[k].settings;
            settings.insert(settings.end(), camera.begin(), camera.end());
            const Scene filmed = scene_of(settings);
            Scene unfilmed = filmed;  // the camera changes no other setting of the run
            unfilmed.measure.laser_sheet = {};
            if (canonical_text(unfilmed) != canonical_text(s))
              throw std::invalid_argument("preset " + preset + ": 'laser_sheet' changes more of run " + batch[k].label +
                                          " than its laser sheet");
            film = Filming{filmed.measure.laser_sheet, false, run_key(filmed), {}, {}};
            film->series = kept_run_file(run_store, film->key).replace_extension(".laser_sheet.tsv");
            if (laser_sheet_frames) film->frames = fs::path(film->series).replace_extension("").replace_extension(".frames");
          }
          auto kept = fresh ? std::nullopt : load_run(kept_as.back(), keys.back(), any_build);
          if (kept && film && !film->in_key) {  // the run is kept; the camera's series must be too
            const auto series = load_run(film->series, film->key, any_build);
            if (series && series->tables.count("laser_sheet")) kept->tables["laser_sheet"] = series->table("laser_sheet");
            else kept.reset();
          }
          if (kept && film && !film->frames.empty() &&
              !(kept->tables.count("laser_sheet") && frames_complete(film->frames, kept->table("laser_sheet").rows())))
            kept.reset();  // frames asked for and not (all) there: the run is filmed again
          if (kept) batch[k].record = *kept;
          else pending.push_back(k);
          scenes.push_back(std::move(s));
        }
        if (list_runs) {
          for (std::size_t k = 0; k < batch.size(); ++k) {
            const fs::path kept = kept_as[kept_as.size() - batch.size() + k];
            const bool missing = std::find(pending.begin(), pending.end(), k) != pending.end();
            const bool resumable = fs::exists(fs::path(kept).replace_extension(".checkpoint.h5"));
            std::cout << stage << '\t' << batch[k].label << '\t' << (!missing ? "kept" : resumable ? "checkpoint" : "missing")
                      << '\t' << kept.filename().string() << '\n';
          }
          if (!pending.empty()) {
            std::cout << "# stage " << stage << ": " << pending.size() << " of " << batch.size()
                      << " runs to run; the stages after it are planned from its results\n";
            return exit_code::ok;
          }
          for (PlannedRun& r : batch) runs.push_back(std::move(r));
          continue;
        }
        if (gather && !pending.empty()) {
          std::cerr << c.name << " --gather: " << pending.size() << " of the " << batch.size() << " runs of stage " << stage
                    << " are not in the run store " << run_store << " (the stages after it are planned from its results):\n";
          for (std::size_t k : pending) {
            const fs::path kept = kept_as[kept_as.size() - batch.size() + k];
            const bool resumable = fs::exists(fs::path(kept).replace_extension(".checkpoint.h5"));
            std::cerr << "  missing\t" << batch[k].label << '\t' << kept.filename().string()
                      << (resumable ? "\t(a checkpoint is kept: it continues from there)" : "\t(not started)") << '\n';
          }
          std::cerr << "run them (the same command without --gather, or --only-runs with their labels), then gather again\n";
          return exit_code::interrupted;
        }
        const std::size_t reused = batch.size() - pending.size();
        bool stage_left_to_others = false;  // --only-runs: runs of this stage not asked for are missing
        if (!only.empty()) {
          std::vector<std::size_t> asked;
          for (std::size_t k = 0; k < batch.size(); ++k)
            if (not_met.erase(batch[k].label) && std::find(pending.begin(), pending.end(), k) != pending.end())
              asked.push_back(k);
          stage_left_to_others = asked.size() < pending.size();
          pending = asked;
        }
        if (reused)
          std::cerr << "reusing " << reused << " of " << batch.size() << " runs kept in "
                    << run_store << " (--fresh to run them again)"
                    << (any_build ? "; --reuse-runs-of-any-build: they may come from another build" : "") << "\n";
        // The beds, settled or read here, in the main thread, for the runs that start afresh; a run
        // that continues from its checkpoint needs none, so a continued sweep settles nothing.
        // (A corrupted checkpoint is refused by its run; one that turns out not to be this
        // runner's asks for its bed from its worker, under hdf5_turn.)
        std::vector<const Grains*> bed(batch.size(), nullptr);
        for (std::size_t k : pending) {
          const fs::path checkpoint = fs::path(kept_as[kept_as.size() - batch.size() + k]).replace_extension(".checkpoint.h5");
          bool continues = false;
          try {
            continues = !fresh && is_this_runs_checkpoint(checkpoint, keys[k], any_build);
          } catch (const CorruptCheckpoint&) {
            continues = true;  // refused by run_one, with its message
          }
          if (!continues) bed[k] = &beds.of(scenes[k]);
        }
        std::atomic<std::size_t> interrupted{0}, not_started{0};
        run_all(pending.size(), workers, [&](std::size_t q) {
          if (stop_requested()) {  // SIGTERM or SIGINT: the runs in progress checkpoint, no new one starts
            ++not_started;
            return false;
          }
          const std::size_t k = pending[q];
          const fs::path kept = kept_as[kept_as.size() - batch.size() + k];
          const fs::path checkpoint = fs::path(kept).replace_extension(".checkpoint.h5");
          if (fresh) fs::remove(checkpoint);
          const Provenance run_provenance = provenance_of(scenes[k], c.name, build);  // on the worker's one thread
          const Filming* film = films[k] ? &*films[k] : nullptr;
          const auto bed_of_run = [&]() -> const Grains& {
            if (bed[k]) return *bed[k];
            std::lock_guard<std::mutex> hold(hdf5_turn);
            return beds.of(scenes[k]);
          };
          const auto record = run_one(scenes[k], bed_of_run, checkpoint, keys[k], policy, any_build, run_provenance, film);
          if (!record) {
            ++interrupted;
            return false;
          }
          batch[k].record = *record;
          const std::string comments = provenance_comments(run_provenance, /*with_scene=*/false);
          if (film && !film->in_key) {  // the series under the key with the sheet, the run as every case shares it
            RunRecord series, run = *record;
            series.tables["laser_sheet"] = record->table("laser_sheet");
            run.tables.erase("laser_sheet");
            save_run(film->series, film->key, series, comments);
            save_run(kept, keys[k], run, comments);
          } else {
            save_run(kept, keys[k], batch[k].record, comments);
          }
          fs::remove(checkpoint);
          return true;
        }, c.name + "/" + preset + " stage " + std::to_string(stage + 1));
        if (interrupted || not_started) {
          const int signal = stop_requested();
          std::cout << "interrupted" << (signal ? std::string(" by ") + signal_name(signal) : std::string()) << ": "
                    << interrupted << " run(s) stopped with a checkpoint in " << run_store << ", " << not_started
                    << " not started; run the same command again to continue them\n";
          return exit_code::interrupted;
        }
        if (!only.empty() && (stage_left_to_others || not_met.empty())) break;
        for (PlannedRun& r : batch) runs.push_back(std::move(r));
      }
      if (list_runs) {
        std::cout << "# every run of the plan is kept\n";
        return exit_code::ok;
      }
      if (!only.empty()) {
        if (!not_met.empty()) {
          std::string labels;
          for (const std::string& l : not_met) labels += " " + l;
          throw std::invalid_argument("--only-runs: no run of the plan is labelled" + labels +
                                      " (as far as it can be planned: --list-runs prints it)");
        }
        std::cerr << "the runs asked for are in the run store " << run_store << "\n";
        return exit_code::ok;
      }
      values = c.analyse(ctx, runs);
      double particle_steps = 0, wall = 0, overlap = 0, lid = 0;
      for (const PlannedRun& r : runs) {
        particle_steps += r.record.scalar("particle_steps"), wall += r.record.scalar("wall_seconds");
        overlap = std::max(overlap, r.record.scalar("max_overlap_D")), lid += r.record.scalar("lid_hits");
      }
      values["cost_particle_steps"] = particle_steps;
      values["cost_run_seconds"] = wall;
      values["max_overlap_D"] = overlap;
      values["lid_hits"] = lid;
      write_values(ctx.out / "results.tsv", values,
                   "# " + c.name + " results, preset " + preset + (custom ? " (custom)" : "") + " (key, value)\n" +
                       provenance);
      write_costs(ctx.out / "runs.tsv", runs, kept_as, provenance);
    }

    // Thesis targets: reported, loudly when missed. Regression reference: the gate.
    const auto targets = compare(read_references(fs::path(reference_dir) / "targets.tsv"), values);
    write_check_table(ctx.out / "check.tsv", targets);
    print_check_table(std::cout, c.name + " [" + preset + "] against the thesis (check.tsv)", targets);
    const fs::path regression = fs::path(reference_dir) / (preset + ".tsv");
    int status = 0;
    if (custom) {
      std::cout << "custom run (--set or --param): the regression reference of preset " << preset << " does not apply\n";
    } else if (!fs::exists(regression)) {
      std::cout << "FAIL: no regression reference " << regression.string() << " for preset " << preset
                << " (write one with --write-reference and review it)\n";
      status = exit_code::check_failed;
      if (write_reference) {  // every value, with no tolerance yet: a person sets them
        std::vector<Reference> rows;
        for (const auto& [quantity, value] : values)
          if (quantity.rfind("cost_", 0) != 0) rows.push_back({quantity, preset + " run", value, 0.0, "tolerance to be set"});
        write_received(regression, rows, values, "preset " + preset + ", physics " + physics_fingerprint());
      }
    } else {
      const auto rows = read_references(regression);
      const auto checks = compare(rows, values);
      write_check_table(ctx.out / "regression_check.tsv", checks);
      print_check_table(std::cout, c.name + " [" + preset + "] against its regression reference", checks);
      for (const Check& check : checks)
        if (!check.pass()) status = exit_code::check_failed;
      if (write_reference)
        write_received(regression, rows, values, "preset " + preset + ", physics " + physics_fingerprint());
    }
    const fs::path plot = root / "plots" / (c.name + ".gp");
    if (!check_only && !no_figures && fs::exists(plot)) {
      const std::string command = "gnuplot -e \"dir='" + ctx.out.string() + "'\" " + plot.string();
      if (std::system(command.c_str()) != 0) {
        std::cerr << c.name << ": error: the figures failed (" << command << ")\n";
        return exit_code::io_failure;  // the figures could not be written
      }
      std::cout << "figures (PNG, SVG): " << ctx.out.string() << "/*.png *.svg\n";
    }
    std::cout << "outputs in " << ctx.out.string() << "\n";
    return status;
  } catch (const CorruptCheckpoint& e) {
    std::cerr << c.name << ": error: " << e.what() << "; remove it to run that run again from its start, or pass --fresh\n";
    return exit_code::io_failure;
  } catch (const std::bad_alloc&) {
    std::cerr << c.name << ": error: out of memory\n";
    return exit_code::internal_error;
  } catch (const std::exception& e) {
    std::cerr << c.name << ": error: " << e.what() << "\n";
    return exit_code_for(e);
  }
}

}  // namespace saltation::cases
