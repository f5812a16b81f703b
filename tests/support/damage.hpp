// Damaging a file as a flipped bit, a bad write or an older program would: for the tests that a
// corrupted checkpoint is refused.
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/hdf5.hpp"

namespace saltation::test {

// One value of a dataset of an HDF5 file changed in place (the file stays valid HDF5).
inline void set_value(const std::filesystem::path& file, const char* dataset, std::size_t k, double value) {
  h5::Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  h5::Handle d(H5Dopen2(f.id(), dataset, H5P_DEFAULT), H5Dclose);
  if (f.id() < 0 || d.id() < 0) throw std::runtime_error("cannot open " + file.string() + ":" + dataset);
  h5::Handle space(H5Dget_space(d.id()), H5Sclose);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space.id())));
  if (k >= v.size()) throw std::runtime_error(std::string(dataset) + " has no value " + std::to_string(k));
  H5Dread(d.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  v[k] = value;
  H5Dwrite(d.id(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
}

// A string attribute of the file's root replaced.
inline void set_attribute(const std::filesystem::path& file, const char* name, const std::string& value) {
  h5::Handle f(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  if (f.id() < 0) throw std::runtime_error("cannot open " + file.string());
  H5Adelete(f.id(), name);
  h5::write_attribute(f.id(), name, value);
}

// `bytes` random bytes written over the file from `offset` on.
inline void overwrite_bytes(const std::filesystem::path& file, std::uintmax_t offset, std::size_t bytes) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  std::mt19937 rng(5);
  for (std::size_t k = 0; k < bytes; ++k) f.put(static_cast<char>(rng()));
}

}  // namespace saltation::test
