// bench_bed: speed of the standard bed scene (issue #2/#4), in particle-steps per second.
//
// Standard scene: 3D, D_mean = 1, sigma_D = 0.15, box 50 x 7.5 (periodic x, z), 12 layers
// (~4,500 grains) settled under gravity, e = 0.7, tau_c = 0.05, dt = t_c/50, no wind, every
// contact computed every step. `--grains FILE` runs a given bed instead (the very bed a peer
// engine ran, ../shared/bench/bed3d_4500.txt); `--replicate K` tiles it K times along x.
//
// The last line is always `particle-steps/s: <number> threads: <n>`.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>

#include "bed.hpp"
#include "io/grain_file.hpp"
#include "simulation.hpp"

using namespace saltation;

namespace {

double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

SimulationSetup standard_setup(const Box& box, double skin = 0.1) {
  SimulationSetup s;
  s.box = box;
  s.contact.contact_time = 0.05;
  s.contact.restitution_bed = s.contact.restitution_midair = 0.7;
  s.contact.restitution_wall = 0.7;
  s.steps_per_contact = 50;
  s.gravity = 1.0;
  s.neighbour_skin = skin;
  return s;
}

Grains replicate_along_x(const Grains& g, Box& box, int copies) {
  Grains out;
  out.reserve(g.size() * copies);
  for (int c = 0; c < copies; ++c)
    for (std::size_t i = 0; i < g.size(); ++i)
      out.add(2.0 * g.radius[i], g.x[i] + c * box.length, g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i]);
  box.length *= copies;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_bed: particle-steps per second of the standard bed scene"};
  int threads = 1, replicate = 1;
  std::string grain_file, bed_store = "build/beds";
  double seconds = 10.0, skin = 0.1;
  std::uint64_t warmup = 200, fixed_steps = 0;
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::Range(1, 256));
  app.add_option("--grains", grain_file, "grain file (diameter x y z per line, '# box:' header)");
  app.add_option("--replicate", replicate, "tile the bed this many times along x")->check(CLI::Range(1, 64));
  app.add_option("--seconds", seconds, "wall time to measure for (after warm-up)")->check(CLI::PositiveNumber);
  app.add_option("--warmup", warmup, "steps run before timing");
  app.add_option("--steps", fixed_steps, "run exactly this many timed steps (then print a state checksum)");
  app.add_option("--skin", skin, "Verlet-list skin in D_mean (speed only: the same contacts are found)")
      ->check(CLI::Range(0.01, 2.0));
  app.add_option("--bed-store", bed_store, "where the generated standard bed is kept");
  CLI11_PARSE(app, argc, argv);
  omp_set_num_threads(threads);

  Box box{3, 50.0, 100.0, 7.5};
  Grains grains;
  try {
    if (!grain_file.empty()) {
      GrainFile f = read_grain_file(grain_file);
      box = f.box;
      grains = std::move(f.grains);
    } else {
      BedRecipe recipe;
      recipe.setup = standard_setup(box);
      recipe.grains = BedRecipe::grains_for_layers(box, 12);
      recipe.seed = 1;
      SettleReport report;
      const BedStore store{.directory = bed_store};
      grains = settled_bed(recipe, store, report);
      std::cerr << "standard bed: " << grains.size() << " grains " << describe(report, store) << "\n";
    }
    if (replicate > 1) grains = replicate_along_x(grains, box, replicate);
  } catch (const std::exception& e) {
    std::cerr << "bench_bed: error: " << e.what() << "\n";
    return 2;
  }

  Simulation sim(standard_setup(box, skin), std::move(grains));
  sim.run(warmup);
  const auto builds_before = sim.neighbours().builds();
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  const double cpu_start = process_cpu_seconds();
  std::uint64_t steps = 0;
  double elapsed = 0.0;
  // Time in chunks so that the clock is read rarely.
  while (fixed_steps ? steps < fixed_steps : elapsed < seconds) {
    const std::uint64_t chunk = fixed_steps ? std::min<std::uint64_t>(500, fixed_steps - steps) : 500;
    sim.run(chunk);
    steps += chunk;
    elapsed = std::chrono::duration<double>(clock::now() - start).count();
  }
  const double cpu = process_cpu_seconds() - cpu_start;
  const double n = static_cast<double>(sim.grains().size());
  const double rate = n * static_cast<double>(steps) / elapsed;
  std::printf("grains: %zu  box: %g x %g x %g  dimension: %d\n", sim.grains().size(), box.length, box.height,
              box.width, box.dimension);
  std::printf("listed pairs: %zu  contacts: %zu (%.2f per grain)  list builds: %llu in %llu steps\n",
              sim.neighbours().pair_count(), sim.last_step().contacts, 2.0 * static_cast<double>(sim.last_step().contacts) / n,
              static_cast<unsigned long long>(sim.neighbours().builds() - builds_before),
              static_cast<unsigned long long>(steps));
  // CPU time per particle-step (summed over threads): tells a busy machine from a slow step.
  if (fixed_steps) {
    std::printf("state checksum after %llu steps: %016llx\n", static_cast<unsigned long long>(steps),
                static_cast<unsigned long long>(sim.grains().state_checksum()));
  }
  if (threads > 1)  // the team falls back to one thread while one is faster (team_size.hpp)
    std::printf("team: %llu windows of ~20 ms on %d threads, %llu on one\n",
                static_cast<unsigned long long>(sim.team_size().windows_on_team()), threads,
                static_cast<unsigned long long>(sim.team_size().windows_on_one()));
  std::printf("ns per particle-step: %.3f wall, %.3f cpu (cpu/wall = %.2f)\n", 1e9 / rate,
              1e9 * cpu / (n * static_cast<double>(steps)), cpu / elapsed);
  std::printf("particle-steps/s: %.4g threads: %d\n", rate, threads);
  return 0;
}
