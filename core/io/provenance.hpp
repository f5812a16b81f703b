// Where an output comes from, carried by every file a run writes: the program and its version,
// the source's commit, when the run was started, on how many threads, and the scene (its file,
// its seed and its resolved text, every key with its default filled in), so that a file found
// on its own says how to make it again. HDF5 files hold it as attributes, text files as `#`
// lines.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>

namespace saltation {

struct Scene;

// What the build knows of itself. The programs get theirs from a file the build generates
// (app/build_info.hpp), outside the core, so that a new commit rebuilds only that file.
struct BuildInfo {
  std::string version = "unknown";
  std::string commit = "unknown";  // `git describe --always --dirty` of the source tree
};

struct Provenance {
  std::string program;  // "saltation 0.1.0", "owen_fit_3d 0.1.0"
  std::string commit;
  std::string date;     // UTC, ISO 8601: when this invocation started
  unsigned threads = 1;
  std::uint64_t seed = 0;
  std::string scene_file;
  std::string scene;    // canonical_text (io/scene.hpp)
};

// The provenance of a run of `scene` started now by `program` of `build` on the OpenMP threads
// this process runs with.
Provenance provenance_of(const Scene& scene, const std::string& program, const BuildInfo& build);

// The current time, UTC, ISO 8601 (2026-12-20T09:30:00Z).
std::string utc_now();

// The attributes program, commit, date, threads, seed, scene_file, scene on `object`.
void write_provenance(hid_t object, const Provenance& p);

// `#` lines for a text table: `# provenance: ` and the program, commit, date, threads, seed and
// scene file, then, with `with_scene`, one `# scene: section.key = value` line per key.
std::string provenance_comments(const Provenance& p, bool with_scene = true);

}  // namespace saltation
