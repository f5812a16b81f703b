// Grains as structure of arrays: one contiguous array per component, so that the contact and
// integration loops stream through memory and vectorise.
//
// Reduced units (units.hpp). Grains are reordered in memory by the pair search (cells close in
// space sit close in memory); `id` keeps each grain's identity across reorderings, and every
// output is written in id order so that results never depend on the memory order.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace saltation {

// A per-grain quantity that belongs to a model, not to the core: a turbulence tracer's velocity,
// a hop's take-off time. The core carries it with its grain (the pair search's re-sorting,
// Grains::add, checkpoints) and never reads it; the model that added it owns its meaning.
struct GrainColumn {
  std::string name;            // letters, digits and '_': also its dataset's name in a file
  double initial = 0.0;        // the value of every grain it did not hold yet
  std::vector<double> values;  // one per grain, in memory order
};

struct Grains {
  std::vector<double> x, y, z;     // centre
  std::vector<double> vx, vy, vz;  // velocity
  std::vector<double> fx, fy, fz;  // total force of the current step
  std::vector<double> radius, mass, inv_mass;
  std::vector<std::uint32_t> id;

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }

  void reserve(std::size_t n);
  // Appends a grain at rest-free state (given velocity, zero force); its id is its index. Its
  // value in every column is the column's initial value.
  void add(double diameter, double px, double py, double pz, double ux = 0.0, double uy = 0.0,
           double uz = 0.0);
  // Reorders every per-grain array, the columns too, so that new index k holds old grain order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // The same for grains [first, size()) alone: grain first + k takes grain first + order[k]'s values.
  void permute_tail(std::size_t first, const std::vector<std::uint32_t>& order);
  // Indices of grains sorted by id: the order in which outputs list them.
  std::vector<std::uint32_t> order_by_id() const;

  // A new column, `initial` for every grain; returns its index, which stays valid (columns are
  // never removed). Throws std::invalid_argument for a name taken or not of letters, digits, '_'.
  std::size_t add_column(std::string name, double initial = 0.0);
  // The column of that name, added as add_column does if the grains do not hold it yet: for a
  // force field's add_columns (force_field.hpp), since a resumed run's grains come with it.
  std::size_t ensure_column(std::string name, double initial = 0.0);
  std::vector<double>& column(std::size_t k) { return columns_[k].values; }
  const std::vector<double>& column(std::size_t k) const { return columns_[k].values; }
  // The index of the column of that name; throws std::out_of_range naming it when there is none.
  std::size_t column_index(std::string_view name) const;
  bool has_column(std::string_view name) const;
  const std::vector<GrainColumn>& columns() const { return columns_; }

  double kinetic_energy() const;  // sum of m v^2 / 2
  double total_mass() const;
  // FNV-1a over the positions and velocities in id order: equal checksums, bit-equal states
  // (whatever the memory order the pair list chose).
  std::uint64_t state_checksum() const;

 private:
  // Private so that every column keeps one value per grain: only add, permute and add_column
  // change their lengths. With none, those loops run zero times: no cost to the core.
  std::vector<GrainColumn> columns_;
};

}  // namespace saltation
