#include "discrete_restitution.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace saltation {

namespace {
// One contact of unit approach speed that begins `phase` of a step after a step's end: the speed
// once the overlap is over. The same operations as the step (simulation.cpp, grain_pass): half
// kick with the force of the last step, drift, the force of the new overlap with the half-step
// velocity, closing half kick.
// A contact still on after 100 contact times has stuck (a strong dashpot on a coarse step can
// hold the overlap above zero as it decays): it leaves with nothing.
double bounce(double stiffness, double damping, double dt, double phase, long max_steps) {
  double xi = -(1.0 + phase) * dt, rate = 1.0, accel = 0.0;  // rate = d(xi)/dt = approach speed
  bool touched = false;
  for (long step = 0; step < max_steps; ++step) {
    const double half = rate + 0.5 * dt * accel;
    xi += dt * half;
    accel = xi > 0.0 ? -stiffness * xi - damping * half : 0.0;
    rate = half + 0.5 * dt * accel;
    touched |= xi > 0.0;
    if (touched && xi <= 0.0) return -rate;
  }
  return 0.0;
}
}  // namespace

double discrete_restitution(double contact_time, double eta, double dt) {
  const double omega = M_PI / contact_time;
  const double stiffness = omega * omega + eta * eta, damping = 2.0 * eta;
  const long max_steps = 2 + static_cast<long>(100.0 * contact_time / dt);
  double sum = 0.0;
  for (int k = 0; k < restitution_phases; ++k)
    sum += bounce(stiffness, damping, dt, (k + 0.5) / restitution_phases, max_steps);
  return sum / restitution_phases;
}

double calibrated_eta(double contact_time, double restitution, double steps_per_contact) {
  if (restitution >= 1.0) return 0.0;
  const double dt = contact_time / steps_per_contact;
  const double continuous = -std::log(restitution) / contact_time;  // eta = -omega ln(e) / pi
  // The discrete contact loses more than the continuous one at the same eta, so the answer lies
  // below it (0.98 of it for e = 0.2 at n_c = 50, 0.88 for e = 0.01). Far above it a coarse step
  // turns unstable and gains energy, so the bracket is not widened blindly.
  double low = 0.0, high = 1.25 * continuous;
  if (discrete_restitution(contact_time, high, dt) > restitution) {
    std::ostringstream msg;
    msg << "steps_per_contact = " << steps_per_contact << " is too coarse to calibrate restitution " << restitution
        << ": no damping up to 1.25 x the continuous one gives it (velocity Verlet is near its stability limit)";
    throw std::invalid_argument(msg.str());
  }
  while (high - low > 1e-12 * high) {
    const double mid = 0.5 * (low + high);
    (discrete_restitution(contact_time, mid, dt) > restitution ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace saltation
