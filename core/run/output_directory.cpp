#include "output_directory.hpp"

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "../exit_codes.hpp"
#include "../fnv1a.hpp"
#include "../io/atomic_file.hpp"

namespace saltation {

namespace fs = std::filesystem;

namespace {
const char* const run_files[] = {"provenance.txt", "series.tsv", "profiles.tsv", "final.h5", "checkpoint.h5",
                                 "snapshots.xdmf"};

bool is_snapshot(const fs::path& file) {
  const std::string name = file.filename().string();
  return name.rfind("snap_", 0) == 0 && (name.ends_with(".h5") || name.ends_with(".h5.partial"));
}

// The laser sheet's frames and their description (run/laser_sheet.hpp).
bool is_sheet_file(const fs::path& file) {
  const std::string name = file.filename().string();
  return (name.rfind("frame_", 0) == 0 && (name.ends_with(".png") || name.ends_with(".png.partial"))) ||
         name == "sheet.tsv" || name == "sheet.tsv.partial";
}

// The `key: value` lines at the head of provenance.txt.
std::map<std::string, std::string> read_owner(const fs::path& dir) {
  std::map<std::string, std::string> owner;
  std::ifstream in(dir / "provenance.txt");
  for (std::string line; std::getline(in, line) && !line.empty();) {
    const auto colon = line.find(": ");
    if (colon != std::string::npos) owner[line.substr(0, colon)] = line.substr(colon + 2);
  }
  return owner;
}

void write_owner(const Scene& scene, const Provenance& p) {
  AtomicTextFile out(scene.output_directory / "provenance.txt");
  out.stream() << "program: " << p.program << "\ncommit: " << p.commit << "\ndate: " << p.date << "\nthreads: " << p.threads
               << "\nseed: " << p.seed << "\nscene_file: " << p.scene_file << "\nscene_fingerprint: " << scene.fingerprint()
               << "\n\n# The scene resolved (every key that sets what the run computes, defaults filled in):\n"
               << p.scene << "\n# The scene as written:\n"
               << scene.text;
  out.commit();
}

std::string where(const Scene& scene) {
  return scene.source_name + ": [output] directory = " + scene.output_directory.string();
}

// FNV-1a of the first `bytes` of `file`: what the run's series checksum was when it had written them.
std::uint64_t checksum_of_head(const fs::path& file, std::uint64_t bytes) {
  std::ifstream in(file, std::ios::binary);
  Fnv1a h;
  std::vector<char> buf(1 << 16);
  while (bytes > 0 && in) {
    in.read(buf.data(), static_cast<std::streamsize>(std::min<std::uint64_t>(bytes, buf.size())));
    const auto got = static_cast<std::size_t>(in.gcount());
    h.add(buf.data(), got);
    bytes -= got;
  }
  return h.value();
}
}  // namespace

std::vector<fs::path> run_outputs(const fs::path& dir) {
  std::vector<fs::path> found;
  if (!fs::is_directory(dir)) return found;
  for (const char* name : run_files)
    for (const fs::path& f : {dir / name, partial_path(dir / name)})
      if (fs::exists(f)) found.push_back(f);
  if (fs::is_directory(dir / "snapshots"))
    for (const auto& entry : fs::directory_iterator(dir / "snapshots"))
      if (is_snapshot(entry.path())) found.push_back(entry.path());
  if (fs::is_directory(dir / "laser_sheet"))
    for (const auto& entry : fs::directory_iterator(dir / "laser_sheet"))
      if (is_sheet_file(entry.path())) found.push_back(entry.path());
  return found;
}

void check_output_directory(const Scene& scene, bool overwrite) {
  const fs::path& dir = scene.output_directory;
  const std::vector<fs::path> old = run_outputs(dir);
  if (!old.empty() && !overwrite) {
    auto owner = read_owner(dir);
    const auto fingerprint = owner.find("scene_fingerprint");
    const std::string choose = ": write to another directory, or pass --overwrite to remove them first";
    if (fingerprint == owner.end())
      throw std::invalid_argument(where(scene) + " holds the outputs of another run (" + old.front().filename().string() +
                                  " and " + std::to_string(old.size() - 1) +
                                  " more; no provenance.txt says whose)" + choose);
    if (fingerprint->second != scene.fingerprint())
      throw std::invalid_argument(where(scene) + " holds the outputs of another scene (" + owner["scene_file"] +
                                  ", started " + owner["date"] + "; provenance.txt)" + choose);
    if (fs::exists(dir / "checkpoint.h5") && !fs::exists(dir / "final.h5"))
      throw std::invalid_argument(where(scene) + " holds an unfinished run of this scene (checkpoint.h5, started " +
                                  owner["date"] + "): pass --resume to continue it, or --overwrite to start it again");
  }
}

void claim_output_directory(const Scene& scene, const Provenance& provenance, bool overwrite) {
  check_output_directory(scene, overwrite);
  const fs::path& dir = scene.output_directory;
  for (const fs::path& f : run_outputs(dir)) fs::remove(f);
  for (const char* sub : {"snapshots", "laser_sheet"})
    if (fs::is_directory(dir / sub) && fs::is_empty(dir / sub)) fs::remove(dir / sub);
  try {
    fs::create_directories(dir);
  } catch (const fs::filesystem_error& e) {
    throw IoFailure(where(scene) + ": cannot create it (" + e.code().message() + ")");
  }
  write_owner(scene, provenance);
}

Checkpoint prepare_resume(const Scene& scene) {
  const fs::path& dir = scene.output_directory;
  const fs::path checkpoint_file = dir / "checkpoint.h5", series = partial_path(dir / "series.tsv");
  if (fs::exists(dir / "final.h5") || (fs::exists(dir / "series.tsv") && !fs::exists(series)))
    throw std::invalid_argument("--resume: the run in " + dir.string() +
                                " has completed (final.h5, series.tsv): there is nothing to continue (run it again "
                                "without --resume)");
  if (!fs::exists(checkpoint_file))
    throw std::invalid_argument(
        "--resume: no checkpoint at " + checkpoint_file.string() +
        (scene.checkpoint_interval_steps ? ": the run stopped before its first one, or never ran here; run it again without "
                                           "--resume"
                                         : " (set [output] checkpoint_interval_steps, or stop the run with SIGTERM, and run "
                                           "without --resume first)"));
  Checkpoint checkpoint;
  try {
    checkpoint = read_checkpoint(checkpoint_file);
  } catch (const CorruptCheckpoint& e) {
    throw CorruptCheckpoint(std::string(e.what()) + "; start the run again with --overwrite, or put back a copy of it");
  }
  if (checkpoint.scene_fingerprint != scene.fingerprint())
    throw std::invalid_argument("--resume: " + checkpoint_file.string() + " belongs to a different scene than " +
                                scene.source_name + " (the scene file changed since the checkpoint)");
  std::string why;
  if (!fs::exists(series)) why = "is missing";
  else if (fs::file_size(series) < checkpoint.series_bytes)
    why = "holds " + std::to_string(fs::file_size(series)) + " bytes, the checkpoint's series " +
          std::to_string(checkpoint.series_bytes);
  else if (checksum_of_head(series, checkpoint.series_bytes) != checkpoint.series_checksum)
    why = "is not the series the checkpoint was written with (its first " + std::to_string(checkpoint.series_bytes) +
          " bytes differ)";
  if (!why.empty())
    throw std::invalid_argument("--resume: " + series.string() + " " + why +
                                ": checkpoint.h5 is stale, from an earlier run; start the run again with --overwrite");
  fs::resize_file(series, checkpoint.series_bytes);
  return checkpoint;
}

}  // namespace saltation
