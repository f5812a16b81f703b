#include "grains.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "fnv1a.hpp"
#include "units.hpp"

namespace saltation {

namespace {
template <class T>
void apply_order(std::vector<T>& a, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = a[order[k]];
  a.swap(scratch);
}
}  // namespace

void Grains::reserve(std::size_t n) {
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass}) a->reserve(n);
  id.reserve(n);
  for (GrainColumn& c : columns_) c.values.reserve(n);
}

void Grains::add(double diameter, double px, double py, double pz, double ux, double uy, double uz) {
  id.push_back(static_cast<std::uint32_t>(x.size()));
  x.push_back(px), y.push_back(py), z.push_back(pz);
  vx.push_back(ux), vy.push_back(uy), vz.push_back(uz);
  fx.push_back(0.0), fy.push_back(0.0), fz.push_back(0.0);
  radius.push_back(0.5 * diameter);
  const double m = sphere_mass(diameter);
  mass.push_back(m);
  inv_mass.push_back(1.0 / m);
  for (GrainColumn& c : columns_) c.values.push_back(c.initial);
}

void Grains::permute(const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass})
    apply_order(*a, order, scratch);
  std::vector<std::uint32_t> id_scratch;
  apply_order(id, order, id_scratch);
  for (GrainColumn& c : columns_) apply_order(c.values, order, scratch);
}

namespace {
template <class T>
void apply_order_from(std::vector<T>& a, std::size_t first, const std::vector<std::uint32_t>& order, std::vector<T>& scratch) {
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = a[first + order[k]];
  std::copy(scratch.begin(), scratch.end(), a.begin() + static_cast<std::ptrdiff_t>(first));
}
}  // namespace

void Grains::permute_tail(std::size_t first, const std::vector<std::uint32_t>& order) {
  std::vector<double> scratch;
  for (auto* a : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass})
    apply_order_from(*a, first, order, scratch);
  std::vector<std::uint32_t> id_scratch;
  apply_order_from(id, first, order, id_scratch);
  for (GrainColumn& c : columns_) apply_order_from(c.values, first, order, scratch);
}

std::size_t Grains::add_column(std::string name, double initial) {
  const bool word = !name.empty() && name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                                            "0123456789_") == std::string::npos;
  if (!word) throw std::invalid_argument("grain column \"" + name + "\": a name is letters, digits and '_'");
  if (has_column(name)) throw std::invalid_argument("grain column \"" + name + "\" exists already");
  columns_.push_back({std::move(name), initial, std::vector<double>(size(), initial)});
  return columns_.size() - 1;
}

std::size_t Grains::ensure_column(std::string name, double initial) {
  return has_column(name) ? column_index(name) : add_column(std::move(name), initial);
}

bool Grains::has_column(std::string_view name) const {
  for (const GrainColumn& c : columns_)
    if (c.name == name) return true;
  return false;
}

std::size_t Grains::column_index(std::string_view name) const {
  for (std::size_t k = 0; k < columns_.size(); ++k)
    if (columns_[k].name == name) return k;
  throw std::out_of_range("no grain column \"" + std::string(name) + "\"");
}

std::vector<std::uint32_t> Grains::order_by_id() const {
  std::vector<std::uint32_t> order(size());
  for (std::size_t i = 0; i < size(); ++i) order[id[i]] = static_cast<std::uint32_t>(i);
  return order;
}

double Grains::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < size(); ++i) e += mass[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
  return 0.5 * e;
}

std::uint64_t Grains::state_checksum() const {
  Fnv1a h;
  for (std::uint32_t i : order_by_id())
    for (double v : {x[i], y[i], z[i], vx[i], vy[i], vz[i]}) h.add(v);
  return h.value();
}

double Grains::total_mass() const { return std::accumulate(mass.begin(), mass.end(), 0.0); }

}  // namespace saltation
