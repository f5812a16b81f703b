// Snapshots: one small HDF5 file per output time (grains in id order, physical and reduced
// scales as attributes) and an XDMF index over all of them that ParaView opens as a time series
// of point clouds. Each file and the index are written atomically.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "../box.hpp"
#include "../grains.hpp"

namespace saltation {

class SnapshotWriter {
 public:
  // Continues the numbering at `already_written` (a resumed run).
  SnapshotWriter(std::filesystem::path directory, double length_scale_m, double time_scale_s,
                 std::uint64_t already_written = 0);
  // The grains in id order, positions wrapped into the box's periodic period (write_grains).
  void write(const Grains& g, const Box& box, double time_reduced);
  std::uint64_t written() const { return count_; }
  std::filesystem::path index_path() const { return dir_ / "snapshots.xdmf"; }

 private:
  void write_index() const;
  std::filesystem::path dir_;
  double length_scale_, time_scale_;
  std::uint64_t count_;
  struct Entry { std::string file; double time_s; std::size_t grains; };
  std::vector<Entry> entries_;
};

}  // namespace saltation
