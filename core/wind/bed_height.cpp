#include "bed_height.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace saltation {

namespace {
// The highest slab below `start` at or above the threshold, k >= 1, or 0 when none is: the scan
// down through the saltation cloud, every step's.
template <class Slab>
std::size_t highest_reaching(const Slab& slab, std::size_t start, double threshold) {
  std::size_t k = start;
  while (k-- > 1 && slab(k) < threshold) {}
  return k;
}
}  // namespace

double bed_height_from_packing(const std::vector<double>& filled, double ratio, std::size_t top, double spacing) {
  const std::size_t n = filled.size();
  // A slab: the m slices from k up, one D_mean (one slice at Dy >= D_mean); bed_height.hpp says why.
  const double per_D = 1.0 / spacing;  // slices per D_mean
  const std::size_t m = per_D > 1.0 ? static_cast<std::size_t>(std::lround(per_D)) : 1;
  const auto sum = [&](std::size_t k) {
    double s = 0.0;
    for (std::size_t i = k; i < std::min(k + m, n); ++i) s += filled[i];
    return s;
  };
  const auto slice = [&](std::size_t k) { return filled[k]; };
  const auto slab = [&](std::size_t k) { return m == 1 ? slice(k) : sum(k); };
  const auto slice_at = [&](double y) { return static_cast<std::size_t>(y * per_D); };
  if (slice_at(3.0) + m > n) return 0.0;
  std::array<double, 3> bulk{slab(slice_at(1.0)), slab(slice_at(2.0)), slab(slice_at(3.0))};
  std::sort(bulk.begin(), bulk.end());
  const double threshold = ratio * bulk[1];
  if (!(threshold > 0.0)) return 0.0;
  // The highest slab at or above the threshold; h0 is interpolated between its centre and the
  // centre of the slab one slice above it (which is below the threshold).
  // (From just above the highest filled slice; with slabs of one slice the scan takes the slices
  // themselves, as fast as it was before there were slabs.)
  const std::size_t start = std::min(top, n - 2) + 1;
  const std::size_t k = m == 1 ? highest_reaching(slice, start, threshold) : highest_reaching(sum, start, threshold);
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
