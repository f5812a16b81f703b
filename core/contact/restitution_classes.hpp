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

#include "spring_dashpot.hpp"

namespace saltation {

struct ContactClasses {
  double contact_time = 0.05;            // t_c in sqrt(D_mean/g), the same for every class
  double restitution_bed = 0.7;          // e_bed: pairs touching the bed
  double restitution_midair = 0.7;       // e: pairs above the bed
  bool midair_collisions = true;         // false: mid-air pairs pass through each other
  double restitution_wall = 0.5;         // e_w: grain and its mirror image at y = 0

  // Uniform when every pair has the same law: then the bed height is not needed in the pair loop.
  bool uniform() const { return midair_collisions && restitution_midair == restitution_bed; }
  SpringDashpot bed() const { return SpringDashpot::from_contact_time(contact_time, restitution_bed); }
  SpringDashpot midair() const {
    return midair_collisions ? SpringDashpot::from_contact_time(contact_time, restitution_midair)
                             : SpringDashpot::pass_through();
  }
  SpringDashpot wall() const { return SpringDashpot::from_contact_time(contact_time, restitution_wall); }
};

// Every pair the same law.
struct UniformContact {
  SpringDashpot law;
  const SpringDashpot& operator()(double /*y_i*/, double /*y_j*/) const { return law; }
};

// Bed pairs and mid-air pairs told apart by the bed height h0.
struct BedOrMidairContact {
  SpringDashpot bed, midair;
  double bed_height;
  const SpringDashpot& operator()(double y_i, double y_j) const {
    return (y_i <= bed_height || y_j <= bed_height) ? bed : midair;
  }
};

}  // namespace saltation
