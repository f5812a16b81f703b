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

namespace saltation {

// Smallest n_c = t_c/dt for which velocity Verlet integrates one contact of restitution e stably.
double single_contact_stability_limit(double restitution);

inline constexpr double stability_margin = 4.0;

// Smallest n_c a scene may ask for: stability_margin x the single-contact limit.
inline double min_steps_per_contact(double restitution) {
  return stability_margin * single_contact_stability_limit(restitution);
}

}  // namespace saltation
