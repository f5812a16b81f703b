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

// Throws std::runtime_error naming the file and line on any malformed content.
GrainFile read_grain_file(const std::filesystem::path& path);
void write_grain_file(const std::filesystem::path& path, const Box& box, const Grains& grains);

}  // namespace saltation
