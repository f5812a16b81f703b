// What a saltation run measures (MODEL.md §5): the sand flux, its saturated value with an error,
// profiles in horizontal slices, and when saltation has stopped. Outputs are physical (SI) or
// dimensionless; heights are in D_mean (the thesis' plots use y / D_mean).
#pragma once

#include <cstddef>
#include <vector>

#include "../box.hpp"
#include "../grains.hpp"
#include "../units.hpp"

namespace saltation {

class WindField;

// q = sum_i m_i v^x_i / A (PRL 107 eq. 6), kg/(m s), over all grains, with A the bed area in
// D_mean^2 (box.bed_area(): L_x L_z in 3D, L_x W in 2D; the 2D case also reports (50 x 7.5) D^2).
double flux(const Grains& g, double area_D2, const Material& m);
inline double flux(const Grains& g, const Box& box, const Material& m) { return flux(g, box.bed_area(), m); }
// The same sum over the grains whose centre lies above `height` (D_mean) only.
double flux_above(const Grains& g, double height, double area_D2, const Material& m);
// q~ = q / (rho_s sqrt((s - 1) g D_mean^3)) (eq. 4.1).
double dimensionless_flux(double q, const Material& m);

// The saturated flux from a time series sampled at a fixed interval. Method: drop the samples
// before t_transient; drop the oldest few of the rest so that it splits into `blocks` (>= 10)
// blocks of equal length; the estimate is the mean of the block means and its error the
// standard deviation of the block means over sqrt(blocks) (the standard error of a mean of
// independent blocks). Block means are independent only when a block is much longer than the
// correlation time of the series: the integrated autocorrelation time
//     tau_int = dt (1/2 + sum_{k >= 1} rho_k),  summed while rho_k > 0,
// is reported, and `reliable` says whether every block is at least 5 tau_int long (then the
// correlation between neighbouring block means is below ~10%, and the error is not
// underestimated by more than ~10%).
struct SaturatedFlux {
  double mean = 0.0, error = 0.0;  // in the unit of the series
  std::size_t samples = 0, blocks = 0;
  double block_duration = 0.0;     // in the unit of t
  double correlation_time = 0.0;   // tau_int, in the unit of t
  bool reliable = false;
};
SaturatedFlux saturated_flux(const std::vector<double>& t, const std::vector<double>& q, double t_transient,
                             std::size_t blocks = 10);

// Profiles in horizontal slices [y_k, y_k + slice) from the wall up (MODEL.md §5; 3D: 2.5 D,
// L3706). Per slice, with the grains whose centres lie in it:
// - packing_fraction: sphere volumes over slab volume (3D), great-circle areas over slab area (2D);
// - concentration: grain mass over the slice's volume A slice, kg/m^3 (2D: the feedback's slab,
//   A = L_x W), the c of figs. 4.13 and 4.15a, comparable between 2D and 3D;
// - mean_vx: mass-weighted mean v_x (m/s), so that flux = concentration x mean_vx exactly;
// - flux: sum m v_x / (A slice), kg/(m^2 s): the flux density, whose integral over y is q;
// - momentum_transfer: the wind's drag x-force on the slice's grains per bed area and height,
//   sum F^x / (A slice), N/m^3: the momentum per volume and time the grains take from the air,
//   which is -d tau_g / dy (eq. 2.22); its integral from y up is tau_g(y). From the wind's
//   current profile (one relaxation update after the forces of the last step were computed);
//   zero without a wind;
// - wind: the wind at the slice centre, m/s; zero without a wind.
// The slices are the measurement's own: the drag is each grain's and the wind is read between the
// wind's nodes as the grains read it, so the profiles do not change with the wind's grid spacing
// ([wind] grid_D) except as the wind itself does.
struct SliceProfiles {
  double slice_D = 1.0;
  std::vector<double> y_D;  // slice centres, D_mean
  std::vector<double> packing_fraction, concentration, mean_vx, flux, momentum_transfer, wind;
};
SliceProfiles slice_profiles(const Grains& g, const Box& box, const Material& m, double slice_D,
                             const WindField* wind = nullptr);

// "Saltation has stopped": the dimensionless flux has stayed below `floor` for at least `hold`
// (in the unit of t). Defaults: floor 1e-4, one hundredth of the smallest saturated flux of the
// thesis (q~0 ~ 0.01 at the jump, fig. 4.6), below what a single grain in flight carries (one
// grain at 1 m/s gives q~ ~ 2.5e-3 in the 2D box of 75 x 1.3 D, 7e-4 in the 3D 50 x 7.5 D box);
// hold 0.5 s, longer than the longest hops (~0.3 s), so that a grain in flight between two
// impacts does not end it. `stopped_since()` is the time the flux first went below the floor
// in the quiet interval: the settling time of fig. 4.7.
class SaltationStop {
 public:
  explicit SaltationStop(double floor = 1e-4, double hold = 0.5) : floor_(floor), hold_(hold) {}
  // Feed one sample; returns stopped().
  bool feed(double t, double dimensionless_flux);
  bool stopped() const { return stopped_; }
  double stopped_since() const { return since_; }
  // For checkpoints: {below, stopped, since}.
  std::vector<double> state() const { return {double(below_), double(stopped_), since_}; }
  void restore(const std::vector<double>& s) { below_ = s.at(0) != 0, stopped_ = s.at(1) != 0, since_ = s.at(2); }

 private:
  double floor_, hold_;
  bool below_ = false, stopped_ = false;
  double since_ = 0.0;
};

}  // namespace saltation
