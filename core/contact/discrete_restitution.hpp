// The restitution the integrator actually delivers, and the damping that makes it the target.
//
// The spring-dashpot (spring_dashpot.hpp) leaves with e = exp(-pi eta / omega) in continuous time.
// Velocity Verlet, with the dashpot seeing the half-step velocity (simulation.cpp), meets that
// only to first order in 1/n_c: e_w = 0.2 came out 0.194 at n_c = 50 and 0.163 at n_c = 8,
// e = 0.01 came out 0.004 (MODEL.md §2, revised: calibrate). The overlap of a pair obeys one
// linear oscillator whatever its masses (reduced mass) and the wall's mirror pair the same one, so
// the discrete map of that oscillator gives the restitution of every contact of a class.
//
// The outgoing speed depends on where within a step the contact begins (the phase): a contact
// may span one step more or less. In a run the phases are uniform, so the calibration meets e
// on the average over `phases` evenly spaced phases; the spread about it remains (first order in
// 1/n_c, tests/unit/contact_test.cpp). The map is linear in the approach speed, and gravity is
// left out (it is 1e-4 of the contact force of a saltation impact).
#pragma once

namespace saltation {

inline constexpr int restitution_phases = 64;

// The restitution, averaged over the phases, of velocity Verlet with step dt on the overlap
// oscillator xi'' = -(omega^2 + eta^2) xi - 2 eta xi', omega = pi / contact_time.
double discrete_restitution(double contact_time, double eta, double dt);

// The eta for which discrete_restitution(contact_time, eta, contact_time / steps_per_contact)
// is `restitution` (to 1e-12 relative in eta, by bisection: the mean restitution falls as eta
// grows). restitution = 1 gives 0.
double calibrated_eta(double contact_time, double restitution, double steps_per_contact);

}  // namespace saltation
