// A scene's simulation and its step: the core's velocity-Verlet step, then the bed height the
// wind's rule finds for the next step's contacts (the restitution classes, the trigger and the
// perturbation need it), then the perturbation when one is due. Every loop over a scene's steps
// (the scene runner, the cases, the saltation benchmark) goes through SceneSteps::step(), so
// none can forget a part of it; observers (observers.hpp) measure between steps.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "../io/scene.hpp"
#include "../random.hpp"
#include "../simulation.hpp"
#include "../turbulence/turbulence_field.hpp"
#include "../wind/wind_field.hpp"

namespace saltation {

class SceneSteps;

// Something measured between steps. `start` sees the state at t = 0 (or at a resume: it may be
// called again when a run continues in pieces, and must then change nothing it measured), and
// `after_step` the state after every step; `done` asks the loop to end early. `state` and
// `restore` carry what it has measured through a checkpoint, so that a resumed run measures what
// an uninterrupted one would.
class Observer {
 public:
  virtual ~Observer() = default;
  virtual void start(const SceneSteps&) {}
  virtual void after_step(const SceneSteps&) = 0;
  // Whether after_step, once `step` steps are done, reads the grains or the simulation's state
  // (anything but its step count, time and bed height), or may become done. A step after which
  // none does is fused with the next drift (Simulation::step); by default every one is read.
  virtual bool reads_after(std::uint64_t /*step*/) const { return true; }
  virtual bool done() const { return false; }
  virtual std::vector<double> state() const { return {}; }
  virtual void restore(const std::vector<double>&) {}
};

class SceneSteps {
 public:
  // Wraps the wind field before it joins the simulation (the benchmark times it); the wind
  // itself stays reachable through wind().
  using FieldWrapper = std::function<std::unique_ptr<ForceField>(std::unique_ptr<WindField>)>;

  // A fresh run drops the scene's trigger grains at t = 0; a run about to be restored from a
  // checkpoint (`fresh` = false) does not.
  SceneSteps(const Scene& scene, Grains grains, bool fresh = true, const FieldWrapper& wrap = {});

  // With `drift_next`, fused with the next step's drift (Simulation::step), unless a
  // perturbation is due after it: nothing may then read or change the grains until the next step.
  void step(bool drift_next = false);
  // Steps until `total` steps are done or an observer is done; start() first, after_step()
  // after each step, in the order given. Returns whether an observer ended the loop. A step that
  // no observer reads after (Observer::reads_after), but the last, is fused with the next drift.
  bool run(std::uint64_t total, const std::vector<Observer*>& observers);

  const Scene& scene() const { return scene_; }
  Simulation& sim() { return sim_; }
  const Simulation& sim() const { return sim_; }
  const WindField* wind() const { return wind_; }
  const TurbulenceField* turbulence() const { return turbulence_; }  // null without [turbulence]
  Random& random() { return random_; }
  const Random& random() const { return random_; }
  double time_s() const { return sim_.time() * scene_.material.time_scale(); }
  double dt_s() const { return scene_.time_step_s(); }
  // The whole number of steps nearest `seconds` (at least one).
  std::uint64_t steps_in(double seconds) const;
  std::uint64_t total_steps() const;  // of the scene's duration
  double bed_height() const { return wind_ ? wind_->bed_height() : 0.0; }

 private:
  const Scene& scene_;
  Simulation sim_;
  WindField* wind_ = nullptr;
  TurbulenceField* turbulence_ = nullptr;
  Random random_;
  std::uint64_t perturb_every_ = 0;  // 0: no perturbation
  std::uint64_t start_ends_at_ = 0;  // the step from which the wind is lowered after a stronger start; 0: none
  std::uint64_t ramp_steps_ = 0;     // the lowering's length in steps ([wind] start_ramp_s); 0: at once
};

}  // namespace saltation
