#include "snapshots.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "atomic_file.hpp"
#include "checkpoint.hpp"
#include "hdf5.hpp"

namespace saltation {

namespace {
constexpr const char* index_head =
    "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
constexpr const char* index_closing = "  </Grid>\n </Domain>\n</Xdmf>\n";
}  // namespace

std::string SnapshotWriter::file_name(std::uint64_t k) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "snapshots/snap_%06llu.h5", static_cast<unsigned long long>(k));
  return buf;
}

SnapshotWriter::SnapshotWriter(std::filesystem::path directory, double length_scale_m, double time_scale_s,
                               Provenance provenance, std::uint64_t already_written)
    : dir_(std::move(directory)), length_scale_(length_scale_m), time_scale_(time_scale_s),
      provenance_(std::move(provenance)), count_(already_written) {
  std::filesystem::create_directories(dir_ / "snapshots");
  if (count_ == 0) return;  // the index appears with the first snapshot
  // A resumed run: the entries of the snapshots before the checkpoint, read back once.
  std::string entries;
  for (std::uint64_t k = 0; k < count_; ++k) {
    const std::string file = file_name(k);
    auto f = h5::open_file(dir_ / file);
    entries += index_entry(file, h5::read_attribute_double(f.id(), "time_s"),
                           static_cast<std::size_t>(h5::read_attribute_double(f.id(), "grains")));
  }
  for (std::uint64_t k = count_; std::filesystem::exists(dir_ / file_name(k)); ++k)
    std::filesystem::remove(dir_ / file_name(k));
  write_whole_index(entries);
}

SnapshotWriter::~SnapshotWriter() {
  if (index_fd_ >= 0) ::close(index_fd_);
}

void SnapshotWriter::write(const Grains& g, const Box& box, double time_reduced) {
  const std::string file = file_name(count_);
  const double time_s = time_reduced * time_scale_;
  {
    auto f = h5::create_file(partial_path(dir_ / file));
    write_grains(f.id(), g, /*memory_order=*/false, &box);
    h5::write_attribute(f.id(), "time_s", time_s);
    h5::write_attribute(f.id(), "time_reduced", time_reduced);
    h5::write_attribute(f.id(), "grains", static_cast<double>(g.size()));
    h5::write_attribute(f.id(), "length_unit_m", length_scale_);
    h5::write_attribute(f.id(), "units", "lengths in D_mean, velocities in sqrt(g D_mean)");
    write_provenance(f.id(), provenance_);
  }
  commit_partial(dir_ / file);
  ++count_;
  const std::string entry = index_entry(file, time_s, g.size());
  if (index_fd_ < 0) write_whole_index(entry);
  else append_to_index(entry);
}

std::string SnapshotWriter::index_entry(const std::string& file, double time_s, std::size_t grains) const {
  auto item = [&](const char* name) {
    return "<DataItem Dimensions=\"" + std::to_string(grains) + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
           file + ":/" + name + "</DataItem>";
  };
  std::ostringstream out;
  out.precision(17);
  out << "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"" << time_s << "\"/>\n"
      << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << grains << "\"/>\n"
      << "    <Geometry GeometryType=\"X_Y_Z\">" << item("x") << item("y") << item("z") << "</Geometry>\n";
  for (const char* a : {"diameter", "vx", "vy", "vz"})
    out << "    <Attribute Name=\"" << a << "\" Center=\"Node\">" << item(a) << "</Attribute>\n";
  out << "   </Grid>\n";
  return out.str();
}

// The index with these entries, written to a partial file and renamed, then opened for appends.
void SnapshotWriter::write_whole_index(const std::string& entries) {
  {
    AtomicTextFile index(index_path());
    index.stream() << index_head << entries << index_closing;
    index.commit();
  }
  if (index_fd_ >= 0) ::close(index_fd_);
  index_fd_ = ::open(index_path().c_str(), O_WRONLY | O_CLOEXEC);
  if (index_fd_ < 0) throw std::runtime_error("cannot open " + index_path().string() + ": " + std::strerror(errno));
  closing_at_ = std::filesystem::file_size(index_path()) - std::strlen(index_closing);
}

// One write of the entry and the closing tags over the old closing tags: the index only grows.
void SnapshotWriter::append_to_index(const std::string& entry) {
  const std::string text = entry + index_closing;
  const auto n = ::pwrite(index_fd_, text.data(), text.size(), static_cast<off_t>(closing_at_));
  if (n != static_cast<ssize_t>(text.size()))
    throw std::runtime_error("cannot append to " + index_path().string() + ": " + std::strerror(errno));
  closing_at_ += entry.size();
}

}  // namespace saltation
