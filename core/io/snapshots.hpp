// Snapshots: one small HDF5 file per output time (grains in id order, physical and reduced
// scales and the run's provenance as attributes) and an XDMF index over all of them that
// ParaView opens as a time series of point clouds.
//
// The index grows by one entry per snapshot at a cost that does not grow with the run: each new
// entry and the closing tags go out in one write at the offset of the old closing tags, so the
// file on disk is always a whole index (the one before or the one after), never rewritten in
// full (a run of 1,773 snapshots rewrote 1,773 indexes, quadratic). A snapshot file itself is
// written to <name>.partial and renamed.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "../box.hpp"
#include "../grains.hpp"
#include "provenance.hpp"

namespace saltation {

class SnapshotWriter {
 public:
  // Continues the numbering at `already_written` (a resumed run): those snapshots must exist,
  // later ones (written after the checkpoint by the run that stopped) are removed, and the index
  // is written anew, listing exactly the snapshots 0 .. already_written - 1.
  SnapshotWriter(std::filesystem::path directory, double length_scale_m, double time_scale_s, Provenance provenance,
                 std::uint64_t already_written = 0);
  ~SnapshotWriter();
  SnapshotWriter(const SnapshotWriter&) = delete;
  SnapshotWriter& operator=(const SnapshotWriter&) = delete;

  // The grains in id order, positions wrapped into the box's periodic period (write_grains).
  void write(const Grains& g, const Box& box, double time_reduced);
  std::uint64_t written() const { return count_; }
  std::filesystem::path index_path() const { return dir_ / "snapshots.xdmf"; }

 private:
  static std::string file_name(std::uint64_t k);  // snapshots/snap_NNNNNN.h5
  std::string index_entry(const std::string& file, double time_s, std::size_t grains) const;
  void write_whole_index(const std::string& entries);
  void append_to_index(const std::string& entry);
  std::filesystem::path dir_;
  double length_scale_, time_scale_;
  Provenance provenance_;
  std::uint64_t count_;
  int index_fd_ = -1;             // the index, open for the appends
  std::uint64_t closing_at_ = 0;  // offset of its closing tags
};

}  // namespace saltation
