// Plain-text grain files, as exchanged with other engines (../shared/bench/*.txt): one grain per
// line "diameter x y z" in reduced units, '#' comments, and a header line
//     # box: xlo xhi xlo xhi ; ylo yhi ylo yhi ; zlo zhi zlo zhi
// A file whose grains all have z = 0 is a 2D bed.
#pragma once

#include <filesystem>

#include "../box.hpp"
#include "../grains.hpp"

namespace saltation {

struct GrainFile {
  Box box;  // positions shifted so that the box starts at 0 in x and z
  Grains grains;
};

// Throws std::invalid_argument naming the file, the line and the field on malformed content, on
// a file that does not exist or is a directory; IoFailure (exit_codes.hpp) on one that cannot be read.
GrainFile read_grain_file(const std::filesystem::path& path);
void write_grain_file(const std::filesystem::path& path, const Box& box, const Grains& grains);

}  // namespace saltation
