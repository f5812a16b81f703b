// PNG image files through libpng (Debian libpng-dev): the laser sheet's grey frames
// (run/laser_sheet.hpp) are written with it, and the video pipeline (tools/video/) reads a
// camera's frames with it. A frame is written to <file>.partial and renamed into place
// (atomic_file.hpp), so that a reader never sees half a frame.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace saltation {

// An image as a file holds it: width x height pixels, row-major from the top row, `channels`
// values a pixel (1 grey, 3 red green blue), each in [0, max_value] (255 for 8 bits, 65535 for 16).
struct Image {
  std::size_t width = 0, height = 0;
  int channels = 1;
  unsigned max_value = 255;
  std::vector<std::uint16_t> values;  // width * height * channels
};

// An 8-bit grey PNG of `grey` (width * height values, top row first); <file>.partial, then
// renamed. IoFailure when it cannot be written; std::invalid_argument for a size that does not
// match the pixels.
void write_grey_png(const std::filesystem::path& file, std::size_t width, std::size_t height,
                    const std::vector<std::uint8_t>& grey);

// A PNG of any kind as grey (1 channel) or RGB (3 channels): palettes are expanded to RGB, grey
// of 1, 2 or 4 bits to 8 (scaled to 0..255, as libpng does), an alpha channel dropped (MATLAB's
// imread returns it apart, and im2bw never sees it); 16-bit files keep 16 bits (max_value 65535).
// std::invalid_argument naming the file when it is no PNG or a damaged one.
Image read_png(const std::filesystem::path& file);

}  // namespace saltation
