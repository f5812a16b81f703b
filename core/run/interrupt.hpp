// SIGTERM (a cluster's time limit, `kill`) and SIGINT (Ctrl-C) as a request to stop: the handler
// only sets a flag, and the step loops look at it between steps, so that a run stops at a step's
// end with a checkpoint and its outputs whole, and the program exits with exit_code::interrupted.
// A second signal while the first is being honoured ends the program at once (the default
// action), for a user who does not want to wait for the checkpoint.
#pragma once

#include "scene_steps.hpp"

namespace saltation {

// Installs the handlers for SIGTERM and SIGINT (for a program's main; idempotent).
void stop_on_signals();

// The signal that asked the run to stop (SIGTERM, SIGINT), or 0. One relaxed atomic load: cheap
// enough for every step.
int stop_requested();

// For tests: as if that signal had arrived (0 clears the request).
void request_stop(int signal);

// "SIGTERM", "SIGINT" or "signal N", for messages.
const char* signal_name(int signal);

// Ends a run's loop (SceneSteps::run) once a stop was requested. It goes last among the
// observers, so that every other one has seen the step the run stops at, and a checkpoint then
// taken continues exactly where they are.
class StopOnSignal : public Observer {
 public:
  void after_step(const SceneSteps&) override {}
  bool done() const override { return stop_requested() != 0; }
  // Unforeseeable: a stop that comes after a step fused with the next drift ends the loop one
  // step later (SceneSteps::run).
  bool reads_after(std::uint64_t) const override { return stop_requested() != 0; }
};

}  // namespace saltation
