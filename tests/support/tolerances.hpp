// Named tolerance tiers (STYLE.md): round-off, integrator order, statistics. Every tolerance a
// test uses is one of these, with the reason it has the size it has.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>

namespace saltation::test::tolerance {

// --- Round-off ----------------------------------------------------------------------------------
inline constexpr double eps = std::numeric_limits<double>::epsilon();  // 2.2e-16

// --- Integrator order: one spring-dashpot contact under velocity Verlet ------------------------
// The core's VV evaluates the dashpot with the half-step velocity v_{n+1/2} = v_n - (dt/2) a_n
// (time_step.cpp). For one contact xi'' + 2 eta xi' + (omega^2 + eta^2) xi = 0 this is, to first
// order, the oscillator with its inertia scaled by (1 - eta dt): the modified equation has
//     eta' = eta (1 + eta dt),   omega' = omega (1 + eta dt / 2 - eta^3 dt / (2 omega^2)),
// so that, with eta dt = |ln e| / n_c and eta / omega = |ln e| / pi,
//     ln e' = ln e (1 + (eta dt / 2)(1 + eta^2/omega^2)),
//     t_c'  = t_c (1 - (eta dt / 2)(1 - eta^2/omega^2)).
// On top of that the dashpot force jumps at contact start (to 2 eta m v0) and at the end (to
// 2 eta m e v0) at a time that falls anywhere within a step; VV misplaces at most half a step of
// each jump's impulse, and the start error leaves the contact multiplied by e, so together they
// move e by at most 2 e eta dt. For e = 1 there is no dashpot and no jump: the only error is the
// phase error of VV on the spring, whose modified energy differs from the true one by a relative
// (omega dt)^2 / 4, i.e. at most (omega dt)^2 / 8 = (pi / n_c)^2 / 8 in the exit speed.
//
// Bound on |e_measured - e| at n_c steps per contact (the leading terms, first order in 1/n_c):
inline double restitution(double e, double n_c) {
  const double L = -std::log(e);  // |ln e| = eta t_c
  const double jumps = 2.0 * e * L / n_c;
  const double modified = e * L * L * (1.0 + L * L / (M_PI * M_PI)) / (2.0 * n_c);
  const double spring_phase = M_PI * M_PI / (8.0 * n_c * n_c);
  return jumps + modified + spring_phase;
}

// Bound on |t_c,measured - t_c| in time steps: the first-order shift of t_c' above,
// (|ln e| / 2) |1 - ln^2 e / pi^2| dt (at most 0.6 dt for e >= e^-pi = 0.043), plus 0.1 dt for
// the linear interpolation of the two zero crossings of the overlap and the O(dt^2) terms.
inline double contact_time_in_steps(double e) {
  const double L = -std::log(e);
  return 0.5 * L * std::abs(1.0 - L * L / (M_PI * M_PI)) + 0.1;
}

// Relative energy error of one elastic (e = 1) collision at n_c steps per contact: VV's modified
// energy differs from the energy by at most (omega dt)^2 / 4 of the contact's energy, and a
// contact entered and left at arbitrary phases within a step can be left with at most twice that.
inline double elastic_collision_energy(double n_c) { return 0.5 * (M_PI / n_c) * (M_PI / n_c); }

// Momentum: each of the ~6 velocity updates per grain per step rounds to eps |v|; independent
// rounding errors add like a random walk, sqrt(6 N steps) eps m |v|, against sum |p| ~ N m |v|.
// 1e-12 is above that by more than 1e3 for every configuration used here (N <= 1e3, steps <= 1e4)
// and below any physical violation (a force missing its reaction changes p by O(1)).
inline constexpr double momentum_relative = 1e-12;

}  // namespace saltation::test::tolerance
