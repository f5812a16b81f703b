// bench_saltation: speed of a saltating scene (issues #4 and "3D saltation"), in particle-steps
// per second, and where a step's time goes: the wind (feedback and drag), the pair list's
// rebuilds, the pair forces, the integration (Simulation::time_stages), with the rebuild interval
// and the airborne fraction that explain them.
//
// The scene is a scene file (default scenes/saltation_2d.toml: the thesis' 2D setting of ch. 4.1
// with the choices of jump_metastability_2d, at theta = 0.1; scenes/saltation_3d.toml is the 3D
// one of ch. 4.2), plus the case's trigger of five dropped grains. It first runs `--develop`
// seconds so that saltation is under way, then is timed. A developed 3D layer takes seconds of
// simulated time, minutes of computing: `--developed FILE` keeps the developed state in a
// checkpoint and starts from it when it belongs to the same scene, settings and develop time.
// `--height` raises the domain after the bed is made: the same scene 250 D and 1000 D tall shows
// what the empty air costs.
//
// The step is every scene's (run/scene_steps.hpp): the core's step, h0, and the test for a
// perturbation. `--perturbation C` switches it on (probability C per surface grain per second),
// `--lift` the shear lift. Built as bench_saltation_bare (optional_physics.hpp) it has neither,
// and bench/off_costs_nothing.sh compares the two with both switched off.
//
// The last line is always `particle-steps/s: <number> threads: <n>`.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "bed_excitation.hpp"
#include "fnv1a.hpp"
#include "io/checkpoint.hpp"
#include "optional_physics.hpp"
#include "io/scene.hpp"
#include "random.hpp"
#include "run/granular_profiles.hpp"
#include "run/hops.hpp"
#include "run/midair_collisions.hpp"
#include "run/scene_run.hpp"
#include "run/scene_steps.hpp"
#include "simulation.hpp"
#include "units.hpp"
#include "wind/wind_field.hpp"

using namespace saltation;

namespace {

using clock_type = std::chrono::steady_clock;

// Runs the wind and adds up the wall time it takes: the wind's share of a step.
class TimedField : public ForceField {
 public:
  explicit TimedField(std::unique_ptr<WindField> wind) : wind_(std::move(wind)) {}
  std::string name() const override { return wind_->name(); }
  void add_forces(Grains& g, const Box& box, double time) override {
    const auto start = clock_type::now();
    wind_->add_forces(g, box, time);
    seconds += std::chrono::duration<double>(clock_type::now() - start).count();
  }
  bool reads_forces() const override { return wind_->reads_forces(); }
  std::vector<double> state() const override { return wind_->state(); }
  void restore(const std::vector<double>& s) override { wind_->restore(s); }
  const WindField& wind() const { return *wind_; }
  double seconds = 0.0;

 private:
  std::unique_ptr<WindField> wind_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_saltation: particle-steps per second of a saltating scene, and the shares of its step"};
  int threads = 1;
  std::string scene_file = "scenes/saltation_2d.toml";
  double theta = NAN, height = NAN, skin = NAN, develop_s = 1.0, seconds = 10.0;
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 256));
  app.add_option("--scene", scene_file, "the scene (a [wind] section is required)");
  app.add_option("--theta,--shields", theta, "Shields number of the wind, instead of the scene's")->check(CLI::Range(0.005, 1.0));
  app.add_option("--height", height, "domain height in D_mean, instead of the scene's")->check(CLI::Range(30.0, 100000.0));
  app.add_option("--skin", skin, "Verlet-list skin in D_mean, instead of the scene's")->check(CLI::Range(0.01, 1.0));
  app.add_option("--develop", develop_s, "seconds run before timing, for saltation to develop")->check(CLI::NonNegativeNumber);
  app.add_option("--seconds", seconds, "wall time to measure for")->check(CLI::PositiveNumber);
  std::string developed_file;
  app.add_option("--developed", developed_file,
                 "checkpoint of the developed state: read if it matches the scene, settings and --develop, else written");
  std::uint64_t fixed_steps = 0;
  double perturbation = 0.0;
  bool lift = false;
  app.add_option("--perturbation", perturbation, "perturb the bed: probability per surface grain per second (0: off)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--lift", lift, "shear lift on (C_l = 0.425 C_d)");
  bool chapter7 = false;
  app.add_flag("--chapter7", chapter7,
               "time ch. 7's observers too (granular profiles and mid-air contacts every 0.05 s, hops every 0.2 ms, "
               "as midair_restitution_peak runs them): their share of the step is printed");
  double turbulence = 0.0;
  std::string coupling = "force";
  app.add_option("--turbulence", turbulence, "turbulence tracer on with this <eps>, m^2/s^3 (0: off, the scene's [turbulence] kept)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--coupling", coupling, "the tracer's coupling with --turbulence: force or drag")
      ->check(CLI::IsMember({"force", "drag"}));
  double update_t_eta = NAN;
  app.add_option("--update-t-eta", update_t_eta, "with --turbulence: the tracers' step / t_eta (0: every step; default 0.01)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--steps", fixed_steps, "run exactly this many timed steps (a multiple of 500), then print a state checksum")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  omp_set_num_threads(threads);

  Scene scene;
  Grains bed;
  try {
    scene = read_scene_file(scene_file);
    if (!scene.wind_on) throw std::invalid_argument(scene_file + " has no [wind] section: nothing saltates");
    scene.progress = false;
    bed = initial_grains(scene, std::cerr);  // settled (or reused) for the scene as written
  } catch (const std::exception& e) {
    std::cerr << "bench_saltation: error: " << e.what() << "\n";
    return 2;
  }
  // The bed does not depend on the air above it or on the skin: those change only the run.
  if (!std::isnan(height)) scene.setup.box.height = height;
  if (!std::isnan(skin)) scene.setup.neighbour_skin = skin;
  if (!std::isnan(theta)) scene.wind.shields = theta, scene.wind.shear_velocity_m_s = NAN;
  if (lift) scene.wind.lift = true;
  if (turbulence > 0) {
    scene.turbulence_on = true, scene.turbulence.dissipation = turbulence;
    scene.turbulence.coupling = coupling == "drag" ? TurbulenceCoupling::drag : TurbulenceCoupling::force;
    if (!std::isnan(update_t_eta)) scene.turbulence.update_t_eta = update_t_eta;
  }
  if (!optional_physics_built && perturbation > 0) {
    std::cerr << "bench_saltation: error: --perturbation " << perturbation
              << ", but this build has no optional physics (SALTATION_OPTIONAL_PHYSICS=0)\n";
    return 2;
  }
  scene.trigger = Trigger{};  // the case's five trigger grains
  scene.perturbation.probability = perturbation, scene.perturbation.interval_s = 1.0;
  const SimulationSetup& s = scene.setup;

  // The scene's step (run/scene_steps.hpp: the core's step, h0, the perturbation), with the wind
  // wrapped in a timer.
  TimedField* field = nullptr;
  std::unique_ptr<SceneSteps> scene_steps;
  try {
    scene_steps = std::make_unique<SceneSteps>(scene, std::move(bed), true, [&](std::unique_ptr<WindField> wind) {
      auto timed = std::make_unique<TimedField>(std::move(wind));
      field = timed.get();
      return std::unique_ptr<ForceField>(std::move(timed));
    });
  } catch (const std::exception& e) {
    std::cerr << "bench_saltation: error: " << e.what() << "\n";
    return 2;
  }
  Simulation& sim = scene_steps->sim();
  const double dt_s = scene_steps->dt_s();
  const bool perturbed = perturbation > 0;
  auto step = [&] { scene_steps->step(); };
  const auto develop_steps = static_cast<std::uint64_t>(develop_s / dt_s);
  // The developed state's key: the scene as it runs (after the overrides above) and the develop
  // time; the state is the same whatever the thread count. It holds the skin too: a restored
  // pair list is listed from the stored order, which is sorted by the cells of its own skin.
  Fnv1a key;
  key.add(canonical_text(scene));
  key.add(std::to_string(perturbation) + (lift ? " lift" : "") + " develop " + std::to_string(develop_steps));
  const std::string fingerprint = "bench_saltation " + std::to_string(key.value());
  bool restored = false;
  if (!developed_file.empty() && std::filesystem::exists(developed_file)) {
    try {
      Checkpoint c = read_checkpoint(developed_file);
      if (c.scene_fingerprint == fingerprint) {
        sim.restore(c.state), scene_steps->random().restore(c.random_state), restored = true;
      }
    } catch (const std::exception& e) {
      std::cerr << "bench_saltation: " << developed_file << " not used: " << e.what() << "\n";
    }
  }
  if (!restored) {
    for (std::uint64_t k = 0; k < develop_steps; ++k) step();
    if (!developed_file.empty()) {
      Checkpoint c;
      c.state = sim.state(), c.random_state = scene_steps->random().state(), c.scene_fingerprint = fingerprint;
      std::filesystem::create_directories(std::filesystem::absolute(developed_file).parent_path());
      write_checkpoint(developed_file, c);
    }
  }

  // Ch. 7's observers (core/run/granular_profiles.hpp, hops.hpp, midair_collisions.hpp) after
  // every timed step, timed apart; the scene's [measure] is changed only now, so that the
  // developed state's key stays that of the scene without them.
  GranularProfileMean granular;
  HopTracker hops;
  MidairCollisionCount collisions;
  std::vector<Observer*> observers;
  double observer_s = 0.0;
  if (chapter7) {
    scene.measure.profiles_from_s = 0.0, scene.measure.profiles_interval_s = 0.05;
    scene.measure.granular_profiles = true, scene.measure.hops_interval_s = 2e-4, scene.measure.hop_launches = true;
    scene.measure.midair_collision_counts = true;
    observers = {&granular, &hops, &collisions};
    for (Observer* o : observers) o->start(*scene_steps);
  }
  // Without observers, every step but the last of each 500 (whose state is sampled below) is
  // fused with the next drift, as SceneSteps::run does where no observer looks.
  auto observed_step = [&](bool last) {
    scene_steps->step(observers.empty() && !last);
    if (observers.empty()) return;
    const auto t0 = clock_type::now();
    for (Observer* o : observers) o->after_step(*scene_steps);
    observer_s += std::chrono::duration<double>(clock_type::now() - t0).count();
  };
  field->seconds = 0.0;
  sim.time_stages(true), sim.reset_stage_seconds();
  const auto builds_before = sim.neighbours().builds(), whole_before = sim.neighbours().whole_builds();
  const auto start = clock_type::now();
  const std::clock_t cpu_start = std::clock();  // the process' CPU time
  std::uint64_t steps = 0;
  double elapsed = 0.0, airborne = 0.0, flying = 0.0, top = 0.0;
  std::uint64_t samples = 0;
  while (fixed_steps ? steps < fixed_steps : elapsed < seconds) {
    for (int k = 0; k < 500; ++k) observed_step(k == 499);
    steps += 500;
    // Airborne: centre more than 1 D, and more than 5 D, above h0 (sampled every 500 steps,
    // outside the timing's bulk). Above h0 + 1 D are the hopping surface grains too; above
    // h0 + 5 D only grains in flight, far from the bed, which set the rebuilds and the air's share.
    const Grains& g = sim.grains();
    const double h0 = field->wind().bed_height();
    std::size_t up = 0, high = 0;
    for (std::size_t i = 0; i < g.size(); ++i)
      up += g.y[i] > h0 + 1.0, high += g.y[i] > h0 + 5.0, top = std::max(top, g.y[i]);
    airborne += static_cast<double>(up) / static_cast<double>(g.size()), ++samples;
    flying += static_cast<double>(high) / static_cast<double>(g.size());
    elapsed = std::chrono::duration<double>(clock_type::now() - start).count();
  }
  const double n = static_cast<double>(sim.grains().size());
  std::printf("scene: %s, %dD, %zu grains, %g x %g D, theta %.3g (u* %.3f m/s), five trigger grains\n",
              scene_file.c_str(), s.box.dimension, sim.grains().size(), s.box.length, s.box.height,
              field->wind().shields(), field->wind().shear_velocity_m_s());
  std::printf("build: %s; lift %s, perturbation %s\n",
              optional_physics_built ? "with the optional physics" : "without the optional physics (bare)",
              scene.wind.lift ? "on" : "off", perturbed ? "on" : "off");
  if (const TurbulenceField* t = scene_steps->turbulence())
    std::printf("turbulence: on, coupling %s, a tracer step every %llu steps; %s\n",
                t->setup().coupling == TurbulenceCoupling::force ? "force" : "drag",
                static_cast<unsigned long long>(t->steps_per_update()), t->parameters().describe(scene.material).c_str());
  else
    std::printf("turbulence: off\n");
  std::printf("developed: %g s of simulated time (%s)\n", develop_s,
              restored ? ("restored from " + developed_file).c_str() : "run here");
  std::printf("airborne: %.1f%% of the grains with their centre > h0 + 1 D, %.2f%% > h0 + 5 D (averages); "
              "highest grain %.0f D; h0 %.2f D\n",
              100.0 * airborne / static_cast<double>(samples), 100.0 * flying / static_cast<double>(samples), top,
              field->wind().bed_height());
  const auto builds = sim.neighbours().builds() - builds_before;
  std::printf("list builds: %llu in %llu steps, one every %.1f steps (skin %g D); %zu listed pairs\n",
              static_cast<unsigned long long>(builds), static_cast<unsigned long long>(steps),
              builds ? static_cast<double>(steps) / static_cast<double>(builds) : INFINITY, s.neighbour_skin,
              sim.neighbours().pair_count());
  std::printf("settled bed: %zu grains at the end; chosen afresh at %llu of the builds\n", sim.neighbours().settled(),
              static_cast<unsigned long long>(sim.neighbours().whole_builds() - whole_before));
  // The shares as the team's first thread sees them (StageSeconds, simulation.hpp); "other" is
  // the rest of the wall time: the parallel regions' start and end, h0, the loop.
  const StageSeconds& st = sim.stage_seconds();
  const double wind_s = field->seconds, other = elapsed - st.rebuild - st.pairs - st.integration - st.fields;
  const auto share = [&](double x) { return 100.0 * x / elapsed; };
  std::printf("shares of the step: rebuild %.1f%%, pair forces %.1f%%, integration %.1f%%, wind %.1f%%, other %.1f%%\n",
              share(st.rebuild), share(st.pairs), share(st.integration), share(wind_s), share(other));
  std::printf("wind (feedback + drag): %.1f%% of the step\n", share(wind_s));
  if (chapter7)
    std::printf("ch. 7's observers: %.3f%% of the step (their calls at every step, timed apart)\n", share(observer_s));
  // The force fields' stage less the wind's time: the tracer's (it runs first, turbulence_field.hpp).
  if (scene_steps->turbulence()) std::printf("turbulence tracer: %.1f%% of the step\n", share(st.fields - wind_s));
  if (fixed_steps)
    std::printf("state checksum after %llu steps: %016llx\n", static_cast<unsigned long long>(steps),
                static_cast<unsigned long long>(sim.grains().state_checksum()));
  if (threads > 1)  // the team falls back to one thread while one is faster (team_size.hpp)
    std::printf("team: %llu windows of ~20 ms on %d threads, %llu on one\n",
                static_cast<unsigned long long>(sim.team_size().windows_on_team()), threads,
                static_cast<unsigned long long>(sim.team_size().windows_on_one()));
  std::printf("ns per particle-step: %.3f\n", 1e9 * elapsed / (n * static_cast<double>(steps)));
  // Per second of the process' CPU time (all its threads'): on a machine loaded by other work the
  // wall time holds the waits for a vCPU, which this does not.
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  std::printf("particle-steps per CPU second: %.4g\n", n * static_cast<double>(steps) / cpu_s);
  std::printf("particle-steps/s: %.4g threads: %d\n", n * static_cast<double>(steps) / elapsed, threads);
  return 0;
}
