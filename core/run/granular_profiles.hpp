// The velocity statistics of thesis ch. 7 in horizontal slices (MODEL.md §5): granular
// temperature T(y) (eq. 7.1), alignment sigma_alpha^2 (eq. 7.3), anisotropy a(y) = T_y/T_x
// (eq. 7.4) and energy flux E(y) (eq. 7.5), in the slices and at the samples of the slice profiles
// ([measure] slice_D, profiles_from_s, profiles_interval_s), asked for by [measure]
// granular_profiles = true (otherwise no observer exists: no cost).
//
// Every sample adds its grains to per-slice sums, and the profiles come from the pooled sums: the
// time average is over all grains that were in the slice at any sample, so that a slice empty in
// most samples is no 0 in a mean of means (as ProfileMean's <v_x>). The means are over grains
// (N(y) in the thesis' sums), not mass-weighted, except where the equation carries m_i:
//   T     = sum m_i |v_i - v_m|^2 / (3 N), v_m = sum v_i / N          (7.1)
//         = (sum m v^2 - 2 v_m . sum m v + |v_m|^2 sum m) / (3 N);
//   sigma_alpha^2 = <alpha^2> - <alpha>^2, alpha = atan(v_y / v_x)     (7.3; in (-pi/2, pi/2));
//   a     = T_y / T_x, T_y = <v_y^2> (not centred), T_x = <(v_x - <v_x>)^2>  (7.4);
//   E     = sum (m_i / (rho_s D^3)) v_y |v|^2 / ((g D)^{3/2} N)        (7.5).
// Eq. 7.5 as printed, sum m v_y v^2 / (rho_s (g D)^{3/2} N), has the unit of a volume; the D^3
// that makes it a number (Choice) is the D_mean^3 of the reduced mass unit, so E is the
// reduced-unit mean of m v_y v^2. T is in the same unit, rho_s D_mean^3 g D_mean (units.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "../box.hpp"
#include "../grains.hpp"
#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

// Per-slice sums over grains and samples; slice k is [k slice_D, (k + 1) slice_D) from the wall.
class SliceVelocityMoments {
 public:
  SliceVelocityMoments(double slice_D, double height_D);
  void add(const Grains& g);  // one sample: every grain below the lid, by its centre
  std::size_t slices() const { return s_.size(); }
  double slice_D() const { return slice_D_; }
  double grains(std::size_t k) const { return s_[k][Sum::n]; }  // summed over samples

  double temperature(std::size_t k) const;    // eq. 7.1, reduced units; NaN below two grains
  double alignment(std::size_t k) const;      // sigma_alpha^2, rad^2 (7.3)
  double temperature_x(std::size_t k) const;  // T_x of eq. 7.4, (g D)
  double temperature_y(std::size_t k) const;  // T_y of eq. 7.4, (g D)
  double anisotropy(std::size_t k) const;     // a = T_y / T_x (7.4)
  double energy_flux(std::size_t k) const;    // E (7.5)

  std::vector<double> state() const;
  void restore(const std::vector<double>& s);

 private:
  // The sums of one slice: grains, mass, v (3), m v (3), m v^2, v_x^2, v_y^2, alpha, alpha^2, m v_y v^2.
  enum Sum { n, m, vx, vy, vz, mvx, mvy, mvz, mv2, vx2, vy2, alpha, alpha2, energy, count };
  using Sums = std::array<double, Sum::count>;
  double slice_D_;
  std::vector<Sums> s_;
};

// The observer: SliceVelocityMoments at the profile samples; record() writes the table
// `granular_profiles` (y_D, grains per sample, temperature, temperature_x, temperature_y,
// alignment_rad2, anisotropy, energy_flux) and the scalar granular_profile_samples.
class GranularProfileMean : public Observer {
 public:
  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  bool reads_after(std::uint64_t step) const override { return step >= from_ && step % every_ == 0; }
  std::vector<double> state() const override;
  void restore(const std::vector<double>& s) override;
  void record(RunRecord& r) const;

 private:
  std::uint64_t from_ = 0, every_ = 1, samples_ = 0;
  std::optional<SliceVelocityMoments> sums_;  // made at start (the slices need the box)
  std::vector<double> restored_;              // a checkpoint's sums, applied at start
};

}  // namespace saltation
