// What the case analysis reads from ch. 7's observer tables (cases/common/chapter7_tables.hpp):
// E(y), eq. 7.5, per area is the per-grain mean times the grains per sample over the slice's
// volume, a slice without grains carries none, and "near the bed" is the mean over the slices
// within 10 D above h0 (per area) or over the grains there (per grain).
#include <gtest/gtest.h>

#include <cmath>

#include "common/chapter7_tables.hpp"

namespace saltation::cases {
namespace {

// Slices of 1 D from the wall, h0 = 2 D: slices 2.5 ... 11.5 lie within (h0, h0 + 10]; 0.5, 1.5
// below, 12.5 above. Each slice holds grains falling at v_y = -2 (reduced units): per grain
// E = (m / rho_s D^3) v_y |v|^2 = (pi / 6) (-2) 4 (a sphere of the mean diameter, as in
// chapter7_observers_test); slice k holds k grains per sample, slice 5 (5.5 D) none.
RunRecord falling_grains() {
  RunRecord r;
  r.scalars["bed_height_D"] = 2.0;
  Table& t = r.tables["granular_profiles"];
  std::vector<double>& y = t.add("y_D");
  for (int k = 0; k < 13; ++k) y.push_back(k + 0.5);
  std::vector<double>& n = t.add("grains_per_sample");
  for (int k = 0; k < 13; ++k) n.push_back(k == 5 ? 0.0 : double(k));
  std::vector<double>& e = t.add("energy_flux");
  for (int k = 0; k < 13; ++k) e.push_back(k == 5 || k == 0 ? NAN : -8.0 * M_PI / 6.0);  // the observer's NaN without grains
  return r;
}

// Per area, sum m v_y v^2 / (rho_s V): k grains of E each over V = 1 D x 375 D^2, so E k / 375;
// 1e-14: one product and one quotient of numbers of order one.
TEST(EnergyFluxPerArea, GrainsPerSampleOverTheSliceVolume) {
  const RunRecord r = falling_grains();
  const std::vector<double> e = energy_flux_per_area(r, 50.0 * 7.5);
  ASSERT_EQ(e.size(), 13u);
  const double per_grain = -8.0 * M_PI / 6.0;
  for (int k = 0; k < 13; ++k) EXPECT_NEAR(e[k], k == 5 ? 0.0 : per_grain * k / 375.0, 1e-14) << "slice " << k;
  EXPECT_EQ(e[0], 0.0);  // no grains, no flux: 0, not the observer's NaN
}

// Near the bed: per area, the mean over slices 2 ... 11 (the empty slice counts as 0):
// E (2 + 3 + 4 + 0 + 6 + ... + 11) / 375 / 10 = E 60 / 3750; per grain, the grain-weighted mean
// over the same slices, E itself (every grain carries E). 1e-12: sums of ten terms.
TEST(EnergyFluxPerArea, NearTheBedMeansOverSlicesOrGrains) {
  const RunRecord r = falling_grains();
  const double per_grain = -8.0 * M_PI / 6.0;
  EXPECT_NEAR(energy_flux_per_area_near_bed(r, 375.0), per_grain * 60.0 / 3750.0, 1e-12);
  EXPECT_NEAR(energy_flux_per_grain_near_bed(r), per_grain, 1e-12);
  RunRecord none;
  none.scalars["bed_height_D"] = 2.0;
  EXPECT_TRUE(std::isnan(energy_flux_per_area_near_bed(none, 375.0)));
  EXPECT_TRUE(energy_flux_per_area(none, 375.0).empty());
}

}  // namespace
}  // namespace saltation::cases
