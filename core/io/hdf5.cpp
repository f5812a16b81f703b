#include "hdf5.hpp"

#include "../exit_codes.hpp"

namespace saltation::h5 {

namespace {
hid_t check(hid_t id, const std::string& what) {
  if (id < 0) throw IoFailure("HDF5: cannot " + what);
  return id;
}
void check(herr_t status, const std::string& what, int) {
  if (status < 0) throw IoFailure("HDF5: cannot " + what);
}

template <class T>
void write_array(hid_t parent, const std::string& name, const std::vector<T>& v, hid_t type) {
  const hsize_t n = v.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), "make a dataspace"), H5Sclose);
  Handle set(check(H5Dcreate2(parent, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   "create dataset " + name),
             H5Dclose);
  if (n > 0) check(H5Dwrite(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name, 0);
}

template <class T>
std::vector<T> read_array(hid_t parent, const std::string& name, hid_t type) {
  Handle set(check(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), "open dataset " + name), H5Dclose);
  Handle space(check(H5Dget_space(set.id()), "read the shape of " + name), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(set.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name, 0);
  return v;
}
}  // namespace

Handle::Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
Handle::~Handle() {
  if (id_ >= 0 && close_) close_(id_);
}
Handle::Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && close_) close_(id_);
    id_ = o.id_, close_ = o.close_, o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

Handle create_file(const std::filesystem::path& path) {
  return {check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create " + path.string()),
          H5Fclose};
}
Handle open_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw IoFailure("no such file: " + path.string());
  return {check(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "open " + path.string()), H5Fclose};
}
Handle create_group(hid_t parent, const std::string& name) {
  return {check(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name),
          H5Gclose};
}
Handle open_group(hid_t parent, const std::string& name) {
  return {check(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), "open group " + name), H5Gclose};
}
bool exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

void write(hid_t p, const std::string& n, const std::vector<double>& v) { write_array(p, n, v, H5T_NATIVE_DOUBLE); }
void write(hid_t p, const std::string& n, const std::vector<std::uint32_t>& v) { write_array(p, n, v, H5T_NATIVE_UINT32); }
void write(hid_t p, const std::string& n, const std::vector<std::uint64_t>& v) { write_array(p, n, v, H5T_NATIVE_UINT64); }
void write(hid_t p, const std::string& n, const std::vector<unsigned char>& v) { write_array(p, n, v, H5T_NATIVE_UCHAR); }
std::vector<double> read_doubles(hid_t p, const std::string& n) { return read_array<double>(p, n, H5T_NATIVE_DOUBLE); }
std::vector<std::uint32_t> read_u32(hid_t p, const std::string& n) { return read_array<std::uint32_t>(p, n, H5T_NATIVE_UINT32); }
std::vector<std::uint64_t> read_u64(hid_t p, const std::string& n) { return read_array<std::uint64_t>(p, n, H5T_NATIVE_UINT64); }
std::vector<unsigned char> read_bytes(hid_t p, const std::string& n) { return read_array<unsigned char>(p, n, H5T_NATIVE_UCHAR); }

void write_attribute(hid_t object, const std::string& name, double value) {
  Handle space(check(H5Screate(H5S_SCALAR), "make a dataspace"), H5Sclose);
  Handle attr(check(H5Acreate2(object, name.c_str(), H5T_NATIVE_DOUBLE, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "create attribute " + name),
              H5Aclose);
  check(H5Awrite(attr.id(), H5T_NATIVE_DOUBLE, &value), "write attribute " + name, 0);
}

void write_attribute(hid_t object, const std::string& name, std::uint64_t value) {
  Handle space(check(H5Screate(H5S_SCALAR), "make a dataspace"), H5Sclose);
  Handle attr(check(H5Acreate2(object, name.c_str(), H5T_NATIVE_UINT64, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "create attribute " + name),
              H5Aclose);
  check(H5Awrite(attr.id(), H5T_NATIVE_UINT64, &value), "write attribute " + name, 0);
}

void write_attribute(hid_t object, const std::string& name, const std::string& value) {
  Handle type(check(H5Tcopy(H5T_C_S1), "copy a string type"), H5Tclose);
  H5Tset_size(type.id(), value.size() + 1);
  Handle space(check(H5Screate(H5S_SCALAR), "make a dataspace"), H5Sclose);
  Handle attr(check(H5Acreate2(object, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
                    "create attribute " + name),
              H5Aclose);
  check(H5Awrite(attr.id(), type.id(), value.c_str()), "write attribute " + name, 0);
}

double read_attribute_double(hid_t object, const std::string& name) {
  Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  double v = 0;
  check(H5Aread(attr.id(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name, 0);
  return v;
}

bool attribute_exists(hid_t object, const std::string& name) { return H5Aexists(object, name.c_str()) > 0; }

std::uint64_t read_attribute_u64(hid_t object, const std::string& name) {
  Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  std::uint64_t v = 0;
  check(H5Aread(attr.id(), H5T_NATIVE_UINT64, &v), "read attribute " + name, 0);
  return v;
}

std::string read_attribute_string(hid_t object, const std::string& name) {
  Handle attr(check(H5Aopen(object, name.c_str(), H5P_DEFAULT), "open attribute " + name), H5Aclose);
  Handle type(check(H5Aget_type(attr.id()), "read the type of " + name), H5Tclose);
  std::string v(H5Tget_size(type.id()), '\0');
  check(H5Aread(attr.id(), type.id(), v.data()), "read attribute " + name, 0);
  while (!v.empty() && v.back() == '\0') v.pop_back();
  return v;
}

QuietErrors::QuietErrors() {
  H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}
QuietErrors::~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }

}  // namespace saltation::h5
