// The frames' side of the pipeline (video_bursts.hpp): files, grey, white pixels.
#include <glob.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "video_bursts.hpp"

namespace saltation::video {

namespace fs = std::filesystem;

namespace {
std::string text_of(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
[[noreturn]] void bad(const std::string& parameter, double value, const std::string& range) {
  throw std::invalid_argument(parameter + " = " + text_of(value) + " is out of range: " + range);
}
}  // namespace

void PipelineSettings::validate() const {
  if (!(threshold >= 0.0 && threshold < 1.0)) bad("--threshold", threshold, "[0, 1) (a level on the grey range)");
  if (!(sample_s > 0.0 && std::isfinite(sample_s))) bad("--sample-s", sample_s, "> 0 seconds");
  if (!(jump >= 0.0 && std::isfinite(jump))) bad("--jump", jump, ">= 0 pixels");
  if (!(jump_frame_pixels >= 0.0 && std::isfinite(jump_frame_pixels)))
    bad("--jump-frame-pixels", jump_frame_pixels, ">= 0 (0: the jump in this frame's pixels)");
}

double PipelineSettings::jump_pixels(std::size_t pixels) const {
  return jump_frame_pixels > 0.0 ? jump * static_cast<double>(pixels) / jump_frame_pixels : jump;
}

std::uint16_t rgb_to_grey(std::uint16_t r, std::uint16_t g, std::uint16_t b) {
  // MATLAB's rgb2gray weights; the result rounded to the nearest value of the class (halves away
  // from zero, as MATLAB's conversion to an integer class rounds).
  return static_cast<std::uint16_t>(std::lround(0.2989 * r + 0.5870 * g + 0.1140 * b));
}

Image to_grey(const Image& image) {
  if (image.channels == 1) return image;
  Image grey;
  grey.width = image.width, grey.height = image.height, grey.channels = 1, grey.max_value = image.max_value;
  grey.values.resize(image.width * image.height);
  for (std::size_t i = 0; i < grey.values.size(); ++i)
    grey.values[i] = std::min<std::uint16_t>(static_cast<std::uint16_t>(image.max_value),
                                             rgb_to_grey(image.values[3 * i], image.values[3 * i + 1], image.values[3 * i + 2]));
  return grey;
}

std::size_t white_pixels(const Image& grey, double level) {
  const double above = level * static_cast<double>(grey.max_value);
  return static_cast<std::size_t>(
      std::count_if(grey.values.begin(), grey.values.end(), [&](std::uint16_t v) { return static_cast<double>(v) > above; }));
}

namespace {
// Netpbm grey (P2, P5) and colour (P3, P6) maps: the thesis' first pipeline used `convert` to
// *.ppm (L2524-2527).
Image read_netpbm(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open");
  auto fail = [&](const std::string& why) -> Image { throw std::invalid_argument(file.string() + ": " + why); };
  auto token = [&]() {
    std::string t;
    for (;;) {
      const int c = in.get();
      if (c == EOF) return t;
      if (c == '#' && t.empty()) {
        std::string comment;
        std::getline(in, comment);
        continue;
      }
      if (std::isspace(c)) {
        if (!t.empty()) return t;
        continue;
      }
      t.push_back(static_cast<char>(c));
    }
  };
  const std::string magic = token();
  if (magic != "P2" && magic != "P5" && magic != "P3" && magic != "P6")
    return fail("not a PGM/PPM file (magic '" + magic + "', expected P2, P3, P5 or P6)");
  Image image;
  auto number = [&](const char* what) -> std::size_t {
    const std::string t = token();
    if (t.empty() || !std::all_of(t.begin(), t.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
      fail(std::string("bad ") + what + " '" + t + "'");
    return std::stoul(t);
  };
  image.width = number("width"), image.height = number("height");
  const std::size_t max_value = number("maximum value");
  if (image.width == 0 || image.height == 0) fail("a frame of 0 pixels");
  if (max_value == 0 || max_value > 65535) fail("maximum value " + std::to_string(max_value) + " outside 1..65535");
  image.max_value = static_cast<unsigned>(max_value);
  image.channels = (magic == "P3" || magic == "P6") ? 3 : 1;
  const std::size_t n = image.width * image.height * std::size_t(image.channels);
  image.values.resize(n);
  if (magic == "P2" || magic == "P3") {
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t v = number("pixel value");
      if (v > max_value) fail("pixel value " + std::to_string(v) + " above the maximum " + std::to_string(max_value));
      image.values[k] = static_cast<std::uint16_t>(v);
    }
  } else {
    const std::size_t bytes = max_value > 255 ? 2 : 1;  // 16-bit samples are big-endian
    std::vector<unsigned char> raw(n * bytes);
    if (!in.read(reinterpret_cast<char*>(raw.data()), static_cast<std::streamsize>(raw.size())))
      fail("truncated: " + std::to_string(in.gcount()) + " of " + std::to_string(raw.size()) + " pixel bytes");
    for (std::size_t k = 0; k < n; ++k)
      image.values[k] = static_cast<std::uint16_t>(bytes == 2 ? (raw[2 * k] << 8) | raw[2 * k + 1] : raw[k]);
  }
  return image;
}

std::string lower_extension(const fs::path& f) {
  std::string e = f.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool is_frame(const fs::path& f) {
  const std::string e = lower_extension(f);
  return e == ".png" || e == ".pgm" || e == ".ppm";
}

// Names compared with their runs of digits as numbers: img-2 < img-10.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      std::string x = a.substr(i, i2 - i), y = b.substr(j, j2 - j);
      x.erase(0, std::min(x.find_first_not_of('0'), x.size() - 1)), y.erase(0, std::min(y.find_first_not_of('0'), y.size() - 1));
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = i2, j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// The last run of digits of a file's stem, or -1.
long long frame_number(const fs::path& f) {
  const std::string s = f.stem().string();
  const auto last = s.find_last_of("0123456789");
  if (last == std::string::npos) return -1;
  auto first = last;
  while (first > 0 && std::isdigit(static_cast<unsigned char>(s[first - 1]))) --first;
  if (last - first > 17) return -1;
  return std::stoll(s.substr(first, last - first + 1));
}
}  // namespace

Image read_frame(const fs::path& file) {
  const std::string e = lower_extension(file);
  if (e == ".png") return read_png(file);
  if (e == ".pgm" || e == ".ppm") return read_netpbm(file);
  throw std::invalid_argument(file.string() + ": not a frame (.png, .pgm or .ppm)");
}

std::vector<fs::path> frame_files(const std::string& dir_or_glob) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir_or_glob)) {
    for (const auto& entry : fs::directory_iterator(dir_or_glob))
      if (entry.is_regular_file() && is_frame(entry.path())) files.push_back(entry.path());
    if (files.empty()) throw std::invalid_argument(dir_or_glob + ": no frames in the directory (.png, .pgm or .ppm files)");
  } else {
    glob_t found{};
    const int rc = ::glob(dir_or_glob.c_str(), 0, nullptr, &found);
    for (std::size_t k = 0; rc == 0 && k < found.gl_pathc; ++k)
      if (fs::is_regular_file(found.gl_pathv[k])) files.emplace_back(found.gl_pathv[k]);
    globfree(&found);
    if (files.empty())
      throw std::invalid_argument(dir_or_glob + ": no such directory, and no file matches it as a pattern");
  }
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  // The numbering: every file numbered, in one even step (img-2, img-4, ... has step 2).
  std::vector<long long> numbers;
  for (const fs::path& f : files) numbers.push_back(frame_number(f));
  if (files.size() > 1 && std::all_of(numbers.begin(), numbers.end(), [](long long n) { return n >= 0; })) {
    long long step = 0;
    for (std::size_t k = 1; k < numbers.size(); ++k) {
      const long long d = numbers[k] - numbers[k - 1];
      if (d == 0)
        throw std::invalid_argument(files[k - 1].string() + " and " + files[k].string() + " carry the same frame number " +
                                    std::to_string(numbers[k]));
      step = step == 0 ? d : std::min(step, d);
    }
    for (std::size_t k = 1; k < numbers.size(); ++k)
      if (numbers[k] - numbers[k - 1] != step)
        throw std::invalid_argument("frames missing between " + files[k - 1].filename().string() + " and " +
                                    files[k].filename().string() + " (numbers " + std::to_string(numbers[k - 1]) + " and " +
                                    std::to_string(numbers[k]) + "; the others go in steps of " + std::to_string(step) +
                                    "): a missing frame would shift every later sample's time");
  }
  return files;
}

WhiteSeries count_white(const std::vector<fs::path>& files, double threshold) {
  WhiteSeries s;
  s.files = files;
  for (const fs::path& f : files) {
    const Image grey = to_grey(read_frame(f));
    if (s.white.empty()) {
      s.width = grey.width, s.height = grey.height;
    } else if (grey.width != s.width || grey.height != s.height) {
      throw std::invalid_argument(f.string() + " is " + std::to_string(grey.width) + " x " + std::to_string(grey.height) +
                                  " pixels, the frames before it " + std::to_string(s.width) + " x " +
                                  std::to_string(s.height) + ": a series of frames of one size is needed");
    }
    s.white.push_back(static_cast<double>(white_pixels(grey, threshold)));
  }
  return s;
}

}  // namespace saltation::video
