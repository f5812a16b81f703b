#include "scene_steps.hpp"

#include <algorithm>
#include <cmath>

#include "../bed_excitation.hpp"
#include "../optional_physics.hpp"
#include "steps.hpp"

namespace saltation {

SceneSteps::SceneSteps(const Scene& scene, Grains grains, bool fresh, const FieldWrapper& wrap)
    : scene_(scene), sim_(scene.setup, std::move(grains)), random_(scene.seed) {
  std::unique_ptr<WindField> wind;
  if (scene.wind_on) {
    wind = std::make_unique<WindField>(scene.wind, scene.material, scene.setup.box);
    wind_ = wind.get();
    // The initial profile, and with it h0, before the field joins: adding it computes the forces
    // of t = 0, whose pair laws (bed or mid-air) need h0.
    wind_->initialise(sim_.grains());
    sim_.set_bed_height(wind_->bed_height());
  }
  // The tracer joins before the wind: each step it moves first, so that with the drag coupling
  // the drag sees this step's u_t, and the wind computes its forces of t = 0 once, as without it.
  if (scene.turbulence_on) {
    const double u_star = scene.wind_on ? scene.wind.shear_velocity(scene.material) : 0.0;
    auto field = std::make_unique<TurbulenceField>(scene.turbulence,
                                                   TracerParameters::from(scene.turbulence, scene.material, u_star),
                                                   sim_.dt(), scene.setup.box.dimension, scene.seed);
    turbulence_ = field.get();
    sim_.add_field(std::move(field));
    if (scene.turbulence.coupling == TurbulenceCoupling::drag) wind_->add_fluctuation(turbulence_->velocity_columns());
  }
  if (wind) sim_.add_field(wrap ? wrap(std::move(wind)) : std::move(wind));
  if (fresh && scene.trigger.count > 0) drop_trigger_grains(sim_.grains(), bed_height(), scene.trigger, random_);
  if (scene.perturbation.probability > 0) perturb_every_ = steps_in(scene.perturbation.interval_s);
  if (wind_ && scene.wind.starts_stronger())
    start_ends_at_ = steps_in(scene.wind.start_s), ramp_steps_ = scene.wind.start_ramp_s > 0 ? steps_in(scene.wind.start_ramp_s) : 0;
}

std::uint64_t SceneSteps::steps_in(double seconds) const { return saltation::steps_in(seconds, dt_s()); }

std::uint64_t SceneSteps::total_steps() const {
  return static_cast<std::uint64_t>(std::llround(scene_.duration_s / dt_s()));
}

void SceneSteps::step(bool drift_next) {
  // Before the step, by the step count alone: a run restored from a checkpoint past the start (or
  // within the ramp) sets the wind the uninterrupted run had at that step.
  if (start_ends_at_ && sim_.steps() >= start_ends_at_) {
    const std::uint64_t into = sim_.steps() - start_ends_at_;
    if (into >= ramp_steps_) {
      wind_->end_start(), start_ends_at_ = 0;
    } else {  // theta linear in time from start_shields (into = 0) towards shields (into = ramp)
      const double f = static_cast<double>(into) / static_cast<double>(ramp_steps_);
      wind_->set_shields(scene_.wind.start_shields + f * (scene_.wind.shields - scene_.wind.start_shields));
    }
  }
  const bool perturbation_due = optional_physics_built && perturb_every_ && (sim_.steps() + 1) % perturb_every_ == 0;
  sim_.step(drift_next && !perturbation_due);
  if (wind_) sim_.set_bed_height(wind_->bed_height());  // h0 of this step for the next step's contacts
  if constexpr (optional_physics_built)
    if (perturb_every_ && sim_.steps() % perturb_every_ == 0)
      perturb_surface(sim_.grains(), bed_height(), scene_.perturbation.probability, random_);
}

bool SceneSteps::run(std::uint64_t total, const std::vector<Observer*>& observers) {
  for (Observer* o : observers) o->start(*this);
  while (sim_.steps() < total) {
    const std::uint64_t next = sim_.steps() + 1;
    step(next < total && std::none_of(observers.begin(), observers.end(), [&](const Observer* o) { return o->reads_after(next); }));
    // An observer that is done ends the step at once: the ones after it do not see it.
    for (Observer* o : observers) {
      o->after_step(*this);
      if (!o->done()) continue;
      if (!sim_.drift_pending()) return true;
      // Done after a step it said it would not read (a signal: StopOnSignal): the next step,
      // begun by the fused drift, is completed and seen by all, and the loop ends there.
      step();
      for (Observer* p : observers) p->after_step(*this);
      return true;
    }
  }
  return false;
}

}  // namespace saltation
