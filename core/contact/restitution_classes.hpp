// Which restitution a pair of grains gets (thesis ch. 7, L3673-3702; MODEL.md §2).
//
// Chapters 4 and 6 use one restitution for every pair (`Uniform`). Chapter 7 tells pairs apart by
// where they are: a pair with at least one centre at or below the bed height h0 is a bed pair
// (e_bed), a pair with both centres above h0 is a mid-air pair (e, or no collision at all when
// mid-air collisions are off). The wall has its own class (walls.hpp).
//
// Both are small value types with the same call signature, so that the pair loop is compiled once
// per type and never branches on a switch; the one that fits the scene is chosen once per step.
#pragma once

#include "../simd.hpp"
#include "spring_dashpot.hpp"

namespace saltation {

struct ContactClasses {
  double contact_time = 0.05;            // t_c in sqrt(D_mean/g), the same for every class
  double restitution_bed = 0.7;          // e_bed: pairs touching the bed
  double restitution_midair = 0.7;       // e: pairs above the bed
  bool midair_collisions = true;         // false: mid-air pairs pass through each other
  double restitution_wall = 0.5;         // e_w: grain and its mirror image at y = 0
  // true: the wall's dashpot also damps the grain's tangential velocity (walls.hpp), so that a
  // frictionless bed cannot slide on it. false: the mirror image alone, normal force only.
  bool wall_tangential_damping = false;
  // true: the grain-grain dashpot acts on the full relative velocity v_ij, as eq. 2.17 writes it,
  // not on its normal part only (MODEL.md §2 Choice, L1651): a contact then also damps the
  // sliding of the two grains past each other, a viscous stand-in for friction (spring_dashpot.hpp).
  bool tangential_dashpot = false;
  // true: each class's damping is calibrated to the time step, so that the integrated contact
  // leaves with its e at any n_c (spring_dashpot.hpp, discrete_restitution.hpp; MODEL.md §2).
  // false: the continuous eta = -omega ln(e)/pi, which the integrator meets to O(1/n_c).
  bool calibrated_restitution = true;

  // Uniform when every pair has the same law: then the bed height is not needed in the pair loop.
  bool uniform() const { return midair_collisions && restitution_midair == restitution_bed; }
  // The law of a class for n_c = t_c / dt steps per contact.
  SpringDashpot law(double restitution, double steps_per_contact) const {
    return calibrated_restitution ? SpringDashpot::for_time_step(contact_time, restitution, steps_per_contact)
                                  : SpringDashpot::from_contact_time(contact_time, restitution);
  }
  SpringDashpot bed(double steps_per_contact) const { return law(restitution_bed, steps_per_contact); }
  SpringDashpot midair(double steps_per_contact) const {
    return midair_collisions ? law(restitution_midair, steps_per_contact) : SpringDashpot::pass_through();
  }
  SpringDashpot wall(double steps_per_contact) const { return law(restitution_wall, steps_per_contact); }
};

// A class rule gives the normal force of a pair from its heights, reduced mass, overlap and normal
// velocity, and its damping rate per unit reduced mass (for the tangential dashpot). It is
// templated on the number type, so the same line serves one pair (double) and a pack of SIMD
// lanes (simd::Pack).

// Every pair the same law.
struct UniformContact {
  static constexpr bool needs_heights = false;
  SpringDashpot law;
  template <class T>
  T force(T /*y_i*/, T /*y_j*/, T reduced_mass, T overlap, T normal_velocity) const {
    return law.force(reduced_mass, overlap, normal_velocity);
  }
  template <class T>
  T damping(T /*y_i*/, T /*y_j*/) const {
    return T{} + law.damping;
  }
};

// Bed pairs and mid-air pairs told apart by the bed height h0.
struct BedOrMidairContact {
  static constexpr bool needs_heights = true;
  SpringDashpot bed, midair;
  double bed_height;
  // At least one centre at or below h0. The rule selects on it instead of branching, so that the
  // pair kernel stays in SIMD lanes.
  template <class T>
  auto bed_pair(T y_i, T y_j) const {
    return (y_i <= bed_height) | (y_j <= bed_height);
  }
  template <class T>
  T force(T y_i, T y_j, T reduced_mass, T overlap, T normal_velocity) const {
    const T stiffness = simd::select(bed_pair(y_i, y_j), T{} + bed.stiffness, T{} + midair.stiffness);
    return spring_dashpot_force(reduced_mass, stiffness, damping(y_i, y_j), overlap, normal_velocity);
  }
  template <class T>
  T damping(T y_i, T y_j) const {
    return simd::select(bed_pair(y_i, y_j), T{} + bed.damping, T{} + midair.damping);
  }
};

}  // namespace saltation
