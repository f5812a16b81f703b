// The snapshot index (io/snapshots.hpp) grows by appends, each leaving a whole index on disk,
// the same bytes a writer that writes it whole gives; a resumed writer removes the snapshots
// written after its checkpoint and lists exactly the ones before.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "io/snapshots.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace saltation {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> listed(const fs::path& index_file) {
  const std::string index = test::file_bytes(index_file);
  EXPECT_TRUE(index.ends_with("  </Grid>\n </Domain>\n</Xdmf>\n")) << "the index is whole:\n" << index;
  std::vector<std::string> files;
  const std::regex file(R"((snapshots/snap_\d+\.h5):/x<)");
  for (auto it = std::sregex_iterator(index.begin(), index.end(), file); it != std::sregex_iterator(); ++it)
    files.push_back((*it)[1]);
  return files;
}

Grains three_grains() {
  Grains g;
  for (int k = 0; k < 3; ++k) g.add(1.0, 1.0 + 2.0 * k, 1.0, 0.0);
  return g;
}

TEST(Snapshots, TheIndexGrowsByAppendsAndAResumeListsExactlyTheSnapshotsBeforeIt) {
  test::TempDir tmp("snapshots");
  Box box;
  box.dimension = 2, box.length = 10, box.height = 10;
  const Grains g = three_grains();
  std::string after_five;
  {
    SnapshotWriter w(tmp.path(), 1e-3, 0.01, Provenance{});
    for (int k = 0; k < 5; ++k) {
      w.write(g, box, 0.5 * k);
      ASSERT_EQ(listed(w.index_path()).size(), static_cast<std::size_t>(k + 1));
    }
    EXPECT_EQ(listed(w.index_path()).back(), "snapshots/snap_000004.h5");
    after_five = test::file_bytes(w.index_path());
  }
  {  // written whole from the five files: the bytes the appends gave
    SnapshotWriter w(tmp.path(), 1e-3, 0.01, Provenance{}, 5);
    EXPECT_EQ(test::file_bytes(w.index_path()), after_five);
  }
  SnapshotWriter resumed(tmp.path(), 1e-3, 0.01, Provenance{}, 3);  // its checkpoint came after snapshot 2
  EXPECT_FALSE(fs::exists(tmp / "snapshots/snap_000003.h5"));
  EXPECT_FALSE(fs::exists(tmp / "snapshots/snap_000004.h5"));
  EXPECT_EQ(listed(resumed.index_path()),
            (std::vector<std::string>{"snapshots/snap_000000.h5", "snapshots/snap_000001.h5", "snapshots/snap_000002.h5"}));
  resumed.write(g, box, 1.5);
  EXPECT_EQ(listed(resumed.index_path()).size(), 4u);
}

}  // namespace
}  // namespace saltation
