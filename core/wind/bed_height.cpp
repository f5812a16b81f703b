#include "bed_height.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace saltation {

double bed_height_from_packing(const std::vector<double>& filled, double ratio, std::size_t top, double spacing) {
  const std::size_t n = filled.size();
  // A slab: the m slices from k up, one D_mean (one slice at Dy >= D_mean); bed_height.hpp says why.
  const std::size_t m = spacing < 1.0 ? static_cast<std::size_t>(std::lround(1.0 / spacing)) : 1;
  const auto slab = [&](std::size_t k) {
    if (m == 1) return filled[k];
    double sum = 0.0;
    for (std::size_t i = k; i < std::min(k + m, n); ++i) sum += filled[i];
    return sum;
  };
  const auto slice_at = [&](double y) { return static_cast<std::size_t>(y / spacing); };
  if (slice_at(3.0) + m > n) return 0.0;
  std::array<double, 3> bulk{slab(slice_at(1.0)), slab(slice_at(2.0)), slab(slice_at(3.0))};
  std::sort(bulk.begin(), bulk.end());
  const double threshold = ratio * bulk[1];
  if (!(threshold > 0.0)) return 0.0;
  // The highest slab at or above the threshold; h0 is interpolated between its centre and the
  // centre of the slab one slice above it (which is below the threshold).
  std::size_t k = std::min(top, n - 2) + 1;  // from just above the highest filled slice
  while (k-- > 1 && slab(k) < threshold) {}
  if (k + 1 >= n) return static_cast<double>(n) * spacing;  // the bed fills the column
  const double here = slab(k), fraction = (here - threshold) / (here - slab(k + 1));
  return (static_cast<double>(k) + 0.5 * static_cast<double>(m) + fraction) * spacing;
}

double bed_height_from_wind(const std::vector<double>& u, double h0, double threshold, double spacing) {
  double h = h0;
  // From the node at or above h0 (h0 / Dy rounds; a node at h0 holds u = 0 and keeps h = h0).
  for (std::size_t j = static_cast<std::size_t>(std::max(std::floor(h0 / spacing), 0.0)) + 1; j < u.size(); ++j) {
    if (u[j] > threshold) break;
    h = static_cast<double>(j) * spacing;
  }
  return h;
}

}  // namespace saltation
