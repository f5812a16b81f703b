#include "png.hpp"

#include <png.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include "../exit_codes.hpp"
#include "atomic_file.hpp"

namespace saltation {

namespace {

// libpng reports errors through a callback that must not return: it records the message and
// longjmps back to the setjmp of the function that called libpng. Those functions hold only
// objects made before their setjmp (no destructor is skipped: libpng's frames are C).
struct Failure {
  char message[256] = {};
};

void on_error(png_structp png, png_const_charp message) {
  auto* f = static_cast<Failure*>(png_get_error_ptr(png));
  std::snprintf(f->message, sizeof f->message, "%s", message);
  png_longjmp(png, 1);
}
void on_warning(png_structp, png_const_charp) {}  // e.g. an unknown chunk: the pixels are what count

class File {
 public:
  File(const std::filesystem::path& path, const char* mode) : f_(std::fopen(path.c_str(), mode)) {}
  ~File() {
    if (f_) std::fclose(f_);
  }
  File(const File&) = delete;
  File& operator=(const File&) = delete;
  std::FILE* get() const { return f_; }
  bool close() {
    const bool ok = std::fclose(f_) == 0;
    f_ = nullptr;
    return ok;
  }

 private:
  std::FILE* f_;
};

// Writes the rows; returns the error message, empty on success.
std::string write_rows(std::FILE* out, std::size_t width, std::size_t height, const std::uint8_t* grey) {
  Failure failure;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
  if (!png) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return "out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return failure.message;
  }
  png_init_io(png, out);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8, PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (std::size_t r = 0; r < height; ++r) png_write_row(png, grey + r * width);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return {};
}

// Reads the image into `image` through the buffer `row`, both the caller's (a longjmp must skip
// no destructor of this frame); returns the error message, empty on success.
std::string read_rows(std::FILE* in, Image& image, std::vector<png_byte>& row) {
  unsigned char signature[8];
  if (std::fread(signature, 1, 8, in) != 8 || png_sig_cmp(signature, 0, 8) != 0) return "not a PNG file (no PNG signature)";
  Failure failure;
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &failure, on_error, on_warning);
  if (!png) return "out of memory";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "out of memory";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return failure.message;
  }
  png_init_io(png, in);
  png_set_sig_bytes(png, 8);
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info), depth = png_get_bit_depth(png, info);
  // The pixels as stored, no gamma correction (MATLAB's imread applies none either).
  png_set_expand(png);  // palette -> RGB, grey of 1-4 bits -> 8, tRNS -> alpha (then dropped)
  png_set_strip_alpha(png);
  if (depth == 16) png_set_swap(png);  // PNG's big-endian samples into host-order uint16
  png_read_update_info(png, info);
  const std::size_t width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  const int channels = png_get_channels(png, info), bits = png_get_bit_depth(png, info);
  if ((channels != 1 && channels != 3) || (bits != 8 && bits != 16)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "unsupported PNG layout (colour type " + std::to_string(colour) + ", " + std::to_string(depth) + " bits)";
  }
  image.width = width, image.height = height, image.channels = channels, image.max_value = bits == 16 ? 65535u : 255u;
  row.resize(png_get_rowbytes(png, info));
  image.values.assign(width * height * std::size_t(channels), 0);
  for (std::size_t r = 0; r < height; ++r) {
    png_read_row(png, row.data(), nullptr);
    std::uint16_t* out = image.values.data() + r * width * std::size_t(channels);
    const std::size_t n = width * std::size_t(channels);
    if (bits == 16)
      std::memcpy(out, row.data(), n * sizeof(std::uint16_t));
    else
      for (std::size_t k = 0; k < n; ++k) out[k] = row[k];
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return {};
}

}  // namespace

void write_grey_png(const std::filesystem::path& file, std::size_t width, std::size_t height,
                    const std::vector<std::uint8_t>& grey) {
  if (width == 0 || height == 0 || grey.size() != width * height || width > PNG_UINT_31_MAX || height > PNG_UINT_31_MAX)
    throw std::invalid_argument("write_grey_png " + file.string() + ": " + std::to_string(grey.size()) +
                                " pixels for a frame of " + std::to_string(width) + " x " + std::to_string(height));
  const std::filesystem::path partial = partial_path(file);
  std::string error;
  {
    File out(partial, "wb");
    if (!out.get()) throw IoFailure("cannot write " + partial.string() + ": " + std::strerror(errno));
    error = write_rows(out.get(), width, height, grey.data());
    if (error.empty() && !out.close()) error = std::strerror(errno);
  }
  if (!error.empty()) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw IoFailure("cannot write " + partial.string() + ": " + error);
  }
  commit_partial(file);
}

Image read_png(const std::filesystem::path& file) {
  File in(file, "rb");
  if (!in.get()) throw std::invalid_argument(file.string() + ": cannot open (" + std::strerror(errno) + ")");
  Image image;
  std::vector<png_byte> row;
  const std::string error = read_rows(in.get(), image, row);
  if (!error.empty()) throw std::invalid_argument(file.string() + ": " + error);
  return image;
}

}  // namespace saltation
