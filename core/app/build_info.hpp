// The programs' own version and commit (`--version`, and the provenance of every output),
// defined by a source the build generates (cmake/build_info.cmake) and links into the programs
// (target saltation_build_info), not into the core: a new commit rebuilds that one file.
#pragma once

#include <string>

#include "../io/provenance.hpp"

namespace saltation {

BuildInfo this_build();

// "saltation 0.1.0 (commit 5df94f5)", the line of --version.
inline std::string version_line(const std::string& program, const BuildInfo& build) {
  return program + " " + build.version + " (commit " + build.commit + ")";
}

}  // namespace saltation
