// The wind tunnel's video pipeline (MODEL.md §7; thesis ch. 3 L2514-2620 with its MATLAB routine L2557-2608,
// ch. 5 L3193-3260, fig. 5.4; bursts paper L5285-5299, fig. 4), for a camera's frames and for the
// laser sheet's frames of a run (core/run/laser_sheet.hpp) alike:
//   frames -> grey -> binary at `threshold` -> white pixels n_k per frame, one frame per sample
//   of sample_s -> bursts: start and end where n changes by more than `jump` between samples ->
//   burst size = the integral of n between start and end.
// A library apart from the core (it reads images, not grains: editing it changes no run's physics
// fingerprint) and apart from any case, so that the case of the bursts and a user's own video use
// the same code (the command: tools/video/video_bursts_main.cpp, build/bin/video_bursts).
//
// What the sources leave open, and what is chosen here:
//  - Grey. The MATLAB routine (L2576) calls im2bw(I, 0.06) on a PNG frame: im2bw converts an RGB
//    image with rgb2gray, Y = 0.2989 R + 0.5870 G + 0.1140 B (MATLAB's documented luminance, the
//    Rec. 601 weights), rounded to the image's class (uint8: 0..255), as rgb2gray returns it. A grey
//    frame is taken as it is. Palettes are expanded to RGB first (im2bw's ind2gray applies the same
//    weights to the map), alpha is ignored (imread returns it apart).
//  - Binary. "pixels have values between [0, 1] ... under and above the threshold (0.06) are turned
//    into black and white" (L2545-2547): 0.06 is a level on [0, 1] of the class's range, and white
//    means strictly above it: im2bw's "luminance greater than level", i.e. value > 0.06 * 255 =
//    15.3 for 8 bits (values >= 16 white), value > 0.06 * 65535 for 16 bits.
//  - Samples. The routine takes every second frame, img-2, img-4, ... (its loop i = 2:2:Num) at
//    t = i/50 s, so one sample every 0.04 s of a 50 fps video; here every frame given is a sample,
//    sample_s apart (give the frames to be used), at t_k = k * sample_s from the first (the
//    routine's first sample is at 0.04 s: a shift that changes no size and no delay).
//  - The change. The routine's third column is white - white_ant, the count minus the previous
//    sample's, with white_ant = 0 before the first frame: c_k = n_k - n_{k-1}, n_{-1} = 0 (a video
//    that starts bright starts with a change). "More than 70" is |c_k| > jump, strictly, up or down.
//  - Start and end. "We define the start and end of a burst to occur when the change in the number
//    of white pixels from one frame to the next is more than 70" (L5296-5298): a sample k is
//    active when |c_k| > jump; a burst is a run of consecutive active samples: it starts at its
//    first active sample s (where the count has jumped) and ends at its last e (the last jump,
//    normally the drop back to the quiet level). A burst whose count stays high but changes by
//    less than `jump` for a sample is, by the letter of the rule, two bursts: merge_gap > 0 joins
//    runs separated by at most that many quiet samples into one (default 0, the letter).
//  - Size. "The burst size distribution is obtained from the integration of the burst" (fig. 5.4b):
//    size = sum_{k=s}^{e} n_k * sample_s, white pixels times seconds (the rectangle rule over the
//    burst's samples, each standing for its sample_s). No background is subtracted (none is
//    described). The sources give no unit for their fits' x.
//  - Waiting time ("time delay" t_b, the blue arrows of fig. 5.4a): from the end of a burst to the
//    start of the next, t_{s'} - t_e; the start-to-start interval is written too. A burst at the
//    series' first or last sample is incomplete (its start or end is outside the video): written,
//    flagged, and left out of the statistics, as is the wait that follows or precedes it.
//  - Frame size. 70 pixels are of the tunnel's frames: a "standard video camera (2 megapixels)"
//    (L2499), taken as 1920 x 1080 = 2,073,600 pixels (full HD). For a frame of another size the
//    jump is scaled by frame area: jump_pixels = jump * (width * height) / jump_frame_pixels. The
//    tunnel's frames were cropped to cut the bed out (fig. 3.8) by an amount not given, so the
//    tunnel's 70 was a larger share of its frame than of 2 megapixels: the scaled jump is a lower
//    bound of the tunnel's. jump_frame_pixels = 0 takes the jump in this frame's own pixels.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/png.hpp"

namespace saltation::video {

struct PipelineSettings {
  double threshold = 0.06;               // im2bw's level, on [0, 1)
  double sample_s = 0.04;                // time between frames, s
  double jump = 70.0;                    // white pixels between samples, in frames of jump_frame_pixels
  double jump_frame_pixels = 1920.0 * 1080.0;  // the tunnel's frame; 0: the jump in this frame's pixels
  std::size_t merge_gap = 0;             // quiet samples a burst may hold (0: the letter of the rule)
  // std::invalid_argument naming the parameter, its value and the valid range.
  void validate() const;
  // The jump in pixels of a frame of `pixels` pixels.
  double jump_pixels(std::size_t pixels) const;
};

// MATLAB's rgb2gray of one pixel, rounded to the class as rgb2gray returns it.
std::uint16_t rgb_to_grey(std::uint16_t r, std::uint16_t g, std::uint16_t b);
// A frame as grey (channels = 1): RGB through rgb_to_grey, grey as it is.
Image to_grey(const Image& image);
// im2bw's white pixels of a grey image: value > level * max_value.
std::size_t white_pixels(const Image& grey, double level);

// A frame file by its extension: .png (io/png.hpp), .pgm (P2, P5) or .ppm (P3, P6);
// std::invalid_argument naming the file for any other or a damaged one.
Image read_frame(const std::filesystem::path& file);
// The frames of a directory (its .png, .pgm and .ppm files) or of a glob pattern (img-*.png), in
// natural order (img-2 before img-10). std::invalid_argument when there are none, and when their
// numbers (the last run of digits in the name) skip some: a missing frame would shift every later
// sample's time, so it is named rather than passed over.
std::vector<std::filesystem::path> frame_files(const std::string& dir_or_glob);

struct WhiteSeries {
  std::vector<std::filesystem::path> files;
  std::vector<double> white;  // n_k, one per frame
  std::size_t width = 0, height = 0;
};
// n_k of every frame; std::invalid_argument naming the first frame of another size than the first.
WhiteSeries count_white(const std::vector<std::filesystem::path>& files, double threshold);

struct Burst {
  std::size_t start = 0, end = 0;  // samples s and e
  double size = 0.0;               // white pixels * s
  double peak = 0.0;               // the largest n_k in it
  bool complete = true;            // neither at the series' first nor at its last sample
};
// The change c_k = n_k - n_{k-1} (n_{-1} = 0).
std::vector<double> changes(const std::vector<double>& white);
// The bursts of a series by the tunnel's rule (header), `jump` in pixels.
std::vector<Burst> tunnel_bursts(const std::vector<double>& white, double jump_pixels, double sample_s,
                                 std::size_t merge_gap = 0);

// What the complete bursts show: their number, mean size, mean wait (end to next start, between
// complete bursts), the fraction of the series' samples inside bursts, and the maximum-likelihood
// rates of exponential laws of size and wait (1/mean; standard error rate/sqrt(n)).
struct BurstSummary {
  std::size_t bursts = 0, complete = 0, waits = 0;
  double mean_size = 0.0, mean_wait_s = 0.0, active_fraction = 0.0;
  double size_rate = 0.0, wait_rate = 0.0;  // 1/mean
};
BurstSummary summarise(const std::vector<Burst>& bursts, std::size_t samples, double sample_s);

// The per-sample series (sample, t_s, white_pixels, change, active, burst, file) and the bursts
// (burst, start/end sample and time, duration, size, peak, wait to the next, start to start,
// complete) as TSV, each written then renamed, with `comments` (lines starting with #) on top.
void write_series(const std::filesystem::path& file, const WhiteSeries& series, const std::vector<Burst>& bursts,
                  double jump_pixels, double sample_s, const std::string& comments);
void write_bursts(const std::filesystem::path& file, const std::vector<Burst>& bursts, double sample_s,
                  const std::string& comments);

}  // namespace saltation::video
