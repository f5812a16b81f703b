// A thin RAII layer over the HDF5 C API: files, groups, 1D datasets and scalar attributes.
// Everything the core stores (beds, snapshots, checkpoints) is a handful of 1D arrays.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace saltation::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t));
  ~Handle();
  Handle(Handle&& o) noexcept;
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

Handle create_file(const std::filesystem::path& path);  // truncates
Handle open_file(const std::filesystem::path& path);    // read-only
Handle create_group(hid_t parent, const std::string& name);
Handle open_group(hid_t parent, const std::string& name);
bool exists(hid_t parent, const std::string& name);

void write(hid_t parent, const std::string& name, const std::vector<double>& v);
void write(hid_t parent, const std::string& name, const std::vector<std::uint32_t>& v);
void write(hid_t parent, const std::string& name, const std::vector<std::uint64_t>& v);
void write(hid_t parent, const std::string& name, const std::vector<unsigned char>& v);
std::vector<double> read_doubles(hid_t parent, const std::string& name);
std::vector<std::uint32_t> read_u32(hid_t parent, const std::string& name);
std::vector<std::uint64_t> read_u64(hid_t parent, const std::string& name);
std::vector<unsigned char> read_bytes(hid_t parent, const std::string& name);

void write_attribute(hid_t object, const std::string& name, double value);
void write_attribute(hid_t object, const std::string& name, std::uint64_t value);
void write_attribute(hid_t object, const std::string& name, const std::string& value);
bool attribute_exists(hid_t object, const std::string& name);
double read_attribute_double(hid_t object, const std::string& name);
std::uint64_t read_attribute_u64(hid_t object, const std::string& name);
std::string read_attribute_string(hid_t object, const std::string& name);

// While one exists, HDF5 prints nothing of its own on a failure (the callers throw a message of
// theirs): for reading files that may be damaged.
class QuietErrors {
 public:
  QuietErrors();
  ~QuietErrors();
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

}  // namespace saltation::h5
