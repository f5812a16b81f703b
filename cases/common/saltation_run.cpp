#include "saltation_run.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "random.hpp"
#include "run/steps.hpp"

namespace saltation::cases {

namespace {
void accumulate(SliceProfiles& sum, const SliceProfiles& p) {
  if (sum.y_D.empty()) {
    sum = p;
    return;
  }
  const std::size_t n = std::min(sum.y_D.size(), p.y_D.size());
  for (std::size_t k = 0; k < n; ++k) {
    sum.packing_fraction[k] += p.packing_fraction[k], sum.mean_vx[k] += p.mean_vx[k];
    sum.flux[k] += p.flux[k], sum.momentum_transfer[k] += p.momentum_transfer[k], sum.wind[k] += p.wind[k];
  }
}

void scale(SliceProfiles& p, double f) {
  for (auto* v : {&p.packing_fraction, &p.mean_vx, &p.flux, &p.momentum_transfer, &p.wind})
    for (double& x : *v) x *= f;
}
}  // namespace

SaltationRunResult run_saltation(const SaltationRunSetup& s, const Grains& bed) {
  const auto start = std::chrono::steady_clock::now();
  const Material& m = s.material;
  Simulation sim(s.setup, bed);
  auto field = std::make_unique<WindField>(s.wind, m, s.setup.box);
  WindField* wind = field.get();
  sim.add_field(std::move(field));
  sim.set_bed_height(wind->bed_height());
  Random random(s.seed);
  if (s.trigger) drop_trigger_grains(sim.grains(), wind->bed_height(), *s.trigger, random);

  const double dt_s = s.setup.time_step() * m.time_scale();
  const std::uint64_t total = steps_in(s.duration_s, dt_s), sample_every = steps_in(s.sample_interval_s, dt_s);
  const std::uint64_t perturb_every = s.perturbation ? steps_in(s.perturbation->interval_s, dt_s) : 0;
  const std::uint64_t profile_every = steps_in(s.profile_interval_s, dt_s);
  const std::uint64_t profile_from = s.profile_from_s >= 0 ? steps_in(s.profile_from_s, dt_s) : total + 1;
  const double area = s.flux_area_D2 > 0 ? s.flux_area_D2 : s.setup.box.bed_area();

  SaltationRunResult r;
  SaltationStop stop;
  std::size_t profile_samples = 0;
  auto sample = [&] {
    const double t = sim.time() * m.time_scale(), q = dimensionless_flux(flux(sim.grains(), area, m), m);
    r.t_s.push_back(t), r.flux.push_back(q);
    return stop.feed(t, q);
  };
  sample();
  for (std::uint64_t step = 1; step <= total; ++step) {
    sim.step();
    sim.set_bed_height(wind->bed_height());
    if (step % sample_every == 0 && sample() && s.stop_when_settled) break;
    if (perturb_every && step % perturb_every == 0)
      perturb_surface(sim.grains(), wind->bed_height(), s.perturbation->probability, random);
    if (step >= profile_from && step % profile_every == 0) {
      accumulate(r.profiles, slice_profiles(sim.grains(), s.setup.box, m, s.slice_D, wind));
      r.bed_height_D += wind->bed_height();
      ++profile_samples;
    }
  }
  if (profile_samples) {
    scale(r.profiles, 1.0 / static_cast<double>(profile_samples));
    r.bed_height_D /= static_cast<double>(profile_samples);
  } else {
    r.bed_height_D = wind->bed_height();
  }
  r.stopped = stop.stopped();
  r.stopped_since_s = stop.stopped_since();
  r.max_overlap = sim.max_overlap_seen();
  r.lid_hits = sim.lid_hits();
  r.particle_steps = sim.steps() * sim.grains().size();
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace saltation::cases
