// A run that goes wrong says so, and stops. The step itself notices (simulation.cpp): the drift
// pass counts the grains whose new position is not a finite number (a velocity or force that is
// not finite reaches the position in the same pass, x += dt (v + dt/2 F/m)), and the step's
// deepest overlap, tallied anyway for the outputs, is held against a bound. The step that goes
// wrong is the last one: Simulation::step() and run() throw NumericalFailure (exit_codes.hpp)
// with the diagnosis below, and the runners keep the last good checkpoint.
#pragma once

#include <string>

#include "grains.hpp"

namespace saltation {

class Simulation;

// The default bound on the overlap ([contact] max_overlap_D): the largest diameter among the
// grains. The spring-dashpot law (eq. 2.15, contact/spring_dashpot.hpp) pushes along the line of
// centres, n = d / |d|, by the overlap xi = R_i + R_j - |d|: at xi = R_i + R_j the centres meet and
// n is lost, and past it the spring pushes the two grains through each other; a grain meets its
// mirror image (the bottom wall) at 2 R when its centre reaches the wall. No contact that the law
// still describes is deeper than the largest diameter. The thesis' soft contacts come close
// (1.02 D in the 2D case's ci preset, 1.0 D at tau_c = 0.02 and theta = 0.32), inside the bound
// for a bed cut at +3 sigma (1.45 D); the grain shot into a soft bed of issue #17 reached 2,149 D.
double default_overlap_bound(const Grains& g);

// What went wrong at the simulation's last step: the step and time; each grain (up to five) whose
// position, velocity or force is not finite, with its velocity, force and listed neighbours; the
// deepest overlap (of a pair or with the wall), its grains and their neighbours, and the bound.
std::string blow_up_report(const Simulation& sim);

// Throws NumericalFailure with the report unless every grain's position, velocity and force is
// finite: called before a checkpoint or a final output is written, so that a checkpoint of a
// broken state never replaces the last good one (one pass over the grains per checkpoint).
void require_finite_state(const Simulation& sim);

}  // namespace saltation
