// How many time steps a contact needs: the stability bound of the integrator on the contact law.
//
// dt = t_c / n_c (MODEL.md §2). Velocity Verlet applied to one spring-dashpot contact is a linear
// map of (xi, xi', xi'') per step; it is stable when the map's spectral radius is at most 1. That
// gives the smallest n_c at which one isolated contact stays bounded: about 1.6 for e near 1 and
// more for small e, where the dashpot is stiff. A grain in a bed is held by several contacts at
// once; its fastest mode is up to sqrt(z) times the pair frequency (z the number of contacts,
// about 6-12 in a dense packing), so the core refuses n_c below `stability_margin` times the
// single-contact bound. Accuracy asks for more: restitution and contact time are met to about
// 1/n_c (tests/unit/contact_test.cpp), which is why the presets use n_c = 50.
#pragma once

#include <algorithm>
#include <cmath>

namespace saltation {

// Smallest n_c = t_c/dt for which velocity Verlet integrates one contact of restitution e stably.
double single_contact_stability_limit(double restitution);

inline constexpr double stability_margin = 4.0;

// The tangential dashpot (ContactClasses::tangential_dashpot) damps the sliding of a pair with the
// rate c = 2 eta and no spring. Velocity Verlet on v' = -c v is stable for c dt <= 2; in a dense
// packing the fastest sliding mode is damped up to 8 times faster than one pair (FCC, zone
// boundary: sum over the 12 neighbours of 1 - cos(k.r) = 16, times c/2), so that needs
// 8 c dt <= 2, n_c >= 4 c t_c = 8 ln(1/e) (c t_c = 2 ln(1/e)). A quarter more than that, for the
// springs that the same modes also feel: n_c >= 10 ln(1/e), the binding bound below e ~ 0.06.
// Found by tests/stability/extremes_test.cpp: at e = 0.01 the normal bound (23.7) let the lattice blow up.
inline double sliding_damping_limit(double restitution) { return 10.0 * std::log(1.0 / restitution); }

// Smallest n_c a scene may ask for: stability_margin x the single-contact limit, and with the
// tangential dashpot also the sliding modes' bound.
inline double min_steps_per_contact(double restitution, bool tangential_dashpot = false) {
  const double normal = stability_margin * single_contact_stability_limit(restitution);
  return tangential_dashpot ? std::max(normal, sliding_damping_limit(restitution)) : normal;
}

}  // namespace saltation
