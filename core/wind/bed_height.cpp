#include "bed_height.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace saltation {

double bed_height_from_packing(const std::vector<double>& filled, double ratio, std::size_t top) {
  const std::size_t n = filled.size();
  if (n < 4) return 0.0;
  std::array<double, 3> bulk{filled[1], filled[2], filled[3]};
  std::sort(bulk.begin(), bulk.end());
  const double threshold = ratio * bulk[1];
  if (!(threshold > 0.0)) return 0.0;
  // The highest slice at or above the threshold; h0 is interpolated between its centre and the
  // centre of the slice above it (which is below the threshold).
  std::size_t k = std::min(top, n - 2) + 1;  // from just above the highest filled slice
  while (k-- > 1 && filled[k] < threshold) {}
  if (k + 1 >= n) return static_cast<double>(n);  // the bed fills the column
  const double fraction = (filled[k] - threshold) / (filled[k] - filled[k + 1]);
  return static_cast<double>(k) + 0.5 + fraction;
}

double bed_height_from_wind(const std::vector<double>& u, double h0, double threshold) {
  double h = h0;
  for (std::size_t j = static_cast<std::size_t>(std::max(std::floor(h0), 0.0)) + 1; j < u.size(); ++j) {
    if (u[j] > threshold) break;
    h = static_cast<double>(j);
  }
  return h;
}

}  // namespace saltation
