#include "snapshots.hpp"

#include <cstdio>

#include "atomic_file.hpp"
#include "checkpoint.hpp"
#include "hdf5.hpp"

namespace saltation {

namespace {
std::string snapshot_name(std::uint64_t k) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "snap_%06llu.h5", static_cast<unsigned long long>(k));
  return buf;
}
}  // namespace

SnapshotWriter::SnapshotWriter(std::filesystem::path directory, double length_scale_m, double time_scale_s,
                               std::uint64_t already_written)
    : dir_(std::move(directory)), length_scale_(length_scale_m), time_scale_(time_scale_s), count_(already_written) {
  std::filesystem::create_directories(dir_ / "snapshots");
  // A resumed run re-reads the entries it had written before the checkpoint.
  for (std::uint64_t k = 0; k < count_; ++k) {
    const std::string file = "snapshots/" + snapshot_name(k);
    auto f = h5::open_file(dir_ / file);
    entries_.push_back({file, h5::read_attribute_double(f.id(), "time_s"),
                        static_cast<std::size_t>(h5::read_attribute_double(f.id(), "grains"))});
  }
}

void SnapshotWriter::write(const Grains& g, const Box& box, double time_reduced) {
  const std::string file = "snapshots/" + snapshot_name(count_);
  const double time_s = time_reduced * time_scale_;
  {
    auto f = h5::create_file(partial_path(dir_ / file));
    write_grains(f.id(), g, /*memory_order=*/false, &box);
    h5::write_attribute(f.id(), "time_s", time_s);
    h5::write_attribute(f.id(), "time_reduced", time_reduced);
    h5::write_attribute(f.id(), "grains", static_cast<double>(g.size()));
    h5::write_attribute(f.id(), "length_unit_m", length_scale_);
    h5::write_attribute(f.id(), "units", "lengths in D_mean, velocities in sqrt(g D_mean)");
  }
  commit_partial(dir_ / file);
  entries_.push_back({file, time_s, g.size()});
  ++count_;
  write_index();
}

void SnapshotWriter::write_index() const {
  AtomicTextFile index(index_path());
  auto& out = index.stream();
  out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
         "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const Entry& e : entries_) {
    auto item = [&](const char* name) {
      return "<DataItem Dimensions=\"" + std::to_string(e.grains) + "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" +
             e.file + ":/" + name + "</DataItem>";
    };
    out << "   <Grid Name=\"t\" GridType=\"Uniform\">\n    <Time Value=\"" << e.time_s << "\"/>\n"
        << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << e.grains << "\"/>\n"
        << "    <Geometry GeometryType=\"X_Y_Z\">" << item("x") << item("y") << item("z") << "</Geometry>\n";
    for (const char* a : {"diameter", "vx", "vy", "vz"})
      out << "    <Attribute Name=\"" << a << "\" Center=\"Node\">" << item(a) << "</Attribute>\n";
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  index.commit();
}

}  // namespace saltation
