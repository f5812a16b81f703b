#include "bed_height.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace saltation {

PackingSlabs::PackingSlabs(double dy) : spacing(dy) {
  const double per_D = 1.0 / dy;  // slices per D_mean
  slices = per_D > 1.0 ? static_cast<std::size_t>(std::lround(per_D)) : 1;
  for (std::size_t j = 0; j < bulk.size(); ++j) bulk[j] = static_cast<std::size_t>(static_cast<double>(j + 1) * per_D);
}

double bed_height_from_packing(const std::vector<double>& filled, double ratio, std::size_t top, const PackingSlabs& slabs) {
  const std::size_t n = filled.size(), m = slabs.slices;
  // A slab: the m slices from k up (bed_height.hpp says why).
  const auto sum = [&](std::size_t k) {
    double s = 0.0;
    for (std::size_t i = k; i < std::min(k + m, n); ++i) s += filled[i];
    return s;
  };
  const auto slab = [&](std::size_t k) { return m == 1 ? filled[k] : sum(k); };
  if (slabs.bulk[2] + m > n) return 0.0;
  std::array<double, 3> bulk{slab(slabs.bulk[0]), slab(slabs.bulk[1]), slab(slabs.bulk[2])};
  std::sort(bulk.begin(), bulk.end());
  const double threshold = ratio * bulk[1];
  if (!(threshold > 0.0)) return 0.0;
  // The highest slab at or above the threshold; h0 is interpolated between its centre and the
  // centre of the slab one slice above it (which is below the threshold).
  // With slabs of one slice the scan down through the saltation cloud, every step's, reads the
  // slices themselves, in the loop it had before there were slabs.
  std::size_t k = std::min(top, n - 2) + 1;  // from just above the highest filled slice
  if (m == 1)
    while (k-- > 1 && filled[k] < threshold) {}
  else
    while (k-- > 1 && sum(k) < threshold) {}
  if (k + 1 >= n) return static_cast<double>(n) * slabs.spacing;  // the bed fills the column
  const double here = slab(k), fraction = (here - threshold) / (here - slab(k + 1));
  return (static_cast<double>(k) + 0.5 * static_cast<double>(m) + fraction) * slabs.spacing;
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
