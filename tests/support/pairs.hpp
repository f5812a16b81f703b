// Pair sets for checking the pair search against brute force. The neighbour list is read only
// through its public CSR arrays `start` / `partners` (grain i's partners are
// partners[start[i] .. start[i+1]), indices into the grains' memory order), so a change of its
// internal layout does not touch the tests.
#pragma once

#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

#include "box.hpp"
#include "grains.hpp"
#include "neighbour_list.hpp"

namespace saltation::test {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;  // grain ids, first < second

inline std::pair<std::uint32_t, std::uint32_t> ordered(std::uint32_t a, std::uint32_t b) {
  return a < b ? std::pair{a, b} : std::pair{b, a};
}

struct Listed {
  PairSet pairs;
  std::size_t entries = 0;     // pairs as listed, counting repeats
  std::size_t self_pairs = 0;  // a grain listed as its own partner
};

// The pairs the list holds, as ids of `g` (the grains in the memory order of the list's last build).
inline Listed listed_pairs(const NeighbourList& list, const Grains& g) {
  Listed out;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::uint32_t k = list.start[i]; k < list.start[i + 1]; ++k) {
      const std::uint32_t j = list.partners[k];
      ++out.entries;
      if (j == i) ++out.self_pairs;
      else out.pairs.insert(ordered(g.id[i], g.id[j]));
    }
  return out;
}

// Minimum-image separation of grains i and j (x periodic, z periodic in 3D).
inline double separation(const Grains& g, const Box& box, std::size_t i, std::size_t j) {
  const double dx = minimum_image(g.x[i] - g.x[j], box.length, box.inv_length()), dy = g.y[i] - g.y[j];
  const double dz = minimum_image(g.z[i] - g.z[j], box.width_periodic(), box.inv_width_periodic());
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Every pair whose surfaces are closer than `gap` (gap = skin: the pairs a list must hold;
// gap = 0: the pairs in contact), by brute force over all pairs and the nearest periodic image.
inline PairSet brute_force_pairs(const Grains& g, const Box& box, double gap) {
  PairSet out;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      if (separation(g, box, i, j) - g.radius[i] - g.radius[j] < gap) out.insert(ordered(g.id[i], g.id[j]));
  return out;
}

}  // namespace saltation::test
