// Grains as structure of arrays: one contiguous array per component, so that the contact and
// integration loops stream through memory and vectorise.
//
// Reduced units (units.hpp). Grains are reordered in memory by the pair search (cells close in
// space sit close in memory); `id` keeps each grain's identity across reorderings, and every
// output is written in id order so that results never depend on the memory order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace saltation {

struct Grains {
  std::vector<double> x, y, z;     // centre
  std::vector<double> vx, vy, vz;  // velocity
  std::vector<double> fx, fy, fz;  // total force of the current step
  std::vector<double> radius, mass, inv_mass;
  std::vector<std::uint32_t> id;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }

  void reserve(std::size_t n);
  // Appends a grain at rest-free state (given velocity, zero force); its id is its index.
  void add(double diameter, double px, double py, double pz, double ux = 0.0, double uy = 0.0,
           double uz = 0.0);
  // Reorders every per-grain array so that new index k holds old grain order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Indices of grains sorted by id: the order in which outputs list them.
  std::vector<std::uint32_t> order_by_id() const;

  double kinetic_energy() const;  // sum of m v^2 / 2
  double total_mass() const;
  // FNV-1a over the positions and velocities in id order: equal checksums, bit-equal states
  // (whatever the memory order the pair list chose).
  std::uint64_t state_checksum() const;
};

}  // namespace saltation
