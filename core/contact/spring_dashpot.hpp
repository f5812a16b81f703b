// The normal contact between two grains: a linear spring-dashpot with the pair's reduced mass.
// This file is the one fully documented model of the core; the others follow its shape.
//
// ## Physics (thesis §2.1.3, eqs. 2.15-2.18; MODEL.md §2)
// Two grains i, j of radii R_i, R_j overlap by xi = R_i + R_j - |r_ij| when xi > 0 (eq. 2.15).
// With n = r_ij / |r_ij| (pointing from j to i) and the normal relative velocity
// v_n = (v_i - v_j) . n  (negative while they approach, so d(xi)/dt = -v_n), grain i feels
//
//     F_i = m_ij [ (omega^2 + eta^2) xi  -  2 eta v_n ] n ,     F_j = -F_i ,
//
// with the reduced mass m_ij = m_i m_j / (m_i + m_j). The overlap then obeys the damped oscillator
//     xi'' + 2 eta xi' + (omega^2 + eta^2) xi = 0,   xi(t) = (v0/omega) e^{-eta t} sin(omega t),
// so every pair, whatever its masses, is in contact for exactly t_c = pi/omega and leaves with
//     e = exp(-pi eta / omega)           (restitution, eq. 2.18),
// and Newton's third law holds to round-off (F_j = -F_i by construction).
//
// ## Choices where the thesis is silent or contradicts itself
// - Reduced mass instead of the thesis' k m_i xi (eq. 2.16, "k = 0.5", units unknown, L1667):
//   the thesis form breaks Newton's third law for unequal grains and gives no definite t_c.
// - The dashpot acts on the normal relative velocity only (L1651), not on the full v_ij of
//   eq. 2.17: there is no friction in this model, so a tangential dashpot would be a friction.
//   Eq. 2.17 read literally is an option (ContactClasses::tangential_dashpot): the pair then also
//   feels -m_ij 2 eta v_t, with v_t = v_ij - v_n n its sliding velocity, which decays (for a lone
//   pair, with no rotation) as exp(-2 eta t): by e^2 over one contact. The normal motion, t_c and
//   e are unchanged. Absent when off: the pair kernel is compiled without it (pair_forces.hpp).
// - The attractive part is NOT clipped. Near the end of a contact the dashpot term exceeds the
//   spring term and the force pulls the grains together for a moment. Clipping it would make the
//   restitution differ from exp(-pi eta/omega) by an amount that depends on e, and t_c would no
//   longer be pi/omega; without clipping both are exact and the tests check them to the time
//   step's accuracy. The pull is small: at most 2 eta m_ij |v_n| at separation, where xi = 0.
// - The stiffness is given as the dimensionless contact time tau_c = t_c / sqrt(D_mean/g); the
//   thesis' beds were soft (L4119-4127), so tau_c is the main speed/accuracy knob.
// - The integrated contact leaves with e exactly only after calibration: velocity Verlet meets
//   exp(-pi eta/omega) to first order in 1/n_c, so the scenes' laws take eta from
//   for_time_step (discrete_restitution.hpp), the mean over a step's phases equal to e at any n_c.
//   `[contact] calibrated_restitution = false` keeps the continuous eta.
//
// ## Units
// Reduced (units.hpp): omega and eta in 1/sqrt(D_mean/g), forces in rho_s D_mean^3 g.
#pragma once

#include <cmath>

#include "discrete_restitution.hpp"

namespace saltation {

// The law (eq. 2.16 with the reduced mass): the normal force along n, positive = repulsive,
//     F = m_ij (stiffness xi - damping v_n),
// for a pair in contact. The one place it is written: a class's law (SpringDashpot::force), the
// bed-or-mid-air rule with its coefficients selected lane by lane (restitution_classes.hpp) and
// the bottom wall (walls.hpp) all call it. Templated so that it runs on one pair (double) or a
// pack of SIMD lanes, with the coefficients of one class (double) or of each lane (a pack).
template <class T, class Coefficient>
T spring_dashpot_force(T reduced_mass, Coefficient stiffness, Coefficient damping, T overlap, T normal_velocity) {
  return reduced_mass * (stiffness * overlap - damping * normal_velocity);
}

// Coefficients of one restitution class, common to every pair of that class (the force on a pair
// is spring_dashpot_force with them). Zero coefficients switch the contact off (a pair that
// passes through, as mid-air pairs do when mid-air collisions are off).
struct SpringDashpot {
  double stiffness = 0.0;  // omega^2 + eta^2, per unit reduced mass
  double damping = 0.0;    // 2 eta, per unit reduced mass

  // The class that makes every contact last t_c and leave with restitution e in (0, 1].
  static SpringDashpot from_contact_time(double contact_time, double restitution) {
    const double omega = M_PI / contact_time;
    const double eta = -omega * std::log(restitution) / M_PI;
    return {omega * omega + eta * eta, 2.0 * eta};
  }
  // The same for velocity Verlet at dt = contact_time / steps_per_contact: eta calibrated so that
  // the discrete contact leaves with e on average over where in a step it begins
  // (discrete_restitution.hpp; MODEL.md §2). The continuous law meets e only to O(1/n_c).
  static SpringDashpot for_time_step(double contact_time, double restitution, double steps_per_contact) {
    const double omega = M_PI / contact_time;
    const double eta = calibrated_eta(contact_time, restitution, steps_per_contact);
    return {omega * omega + eta * eta, 2.0 * eta};
  }
  static SpringDashpot pass_through() { return {0.0, 0.0}; }

  // Magnitude of the normal force along n (positive = repulsive), for a pair in contact.
  // Templated so that it runs on one pair (double) or a pack of SIMD lanes.
  template <class T>
  T force(T reduced_mass, T overlap, T normal_velocity) const {
    return spring_dashpot_force(reduced_mass, stiffness, damping, overlap, normal_velocity);
  }
};

}  // namespace saltation

namespace saltation {

// Largest overlap of a head-on contact that starts at approach speed v0 (the peak of
// xi(t) = (v0/omega) e^{-eta t} sin(omega t), at tan(omega t) = omega/eta).
inline double peak_overlap(const SpringDashpot& law, double approach_speed) {
  const double eta = 0.5 * law.damping;
  const double omega = std::sqrt(law.stiffness - eta * eta);
  const double t_peak = std::atan2(omega, eta) / omega;
  return approach_speed / omega * std::exp(-eta * t_peak) * std::sin(omega * t_peak);
}

}  // namespace saltation
