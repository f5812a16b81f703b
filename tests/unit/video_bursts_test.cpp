// The wind tunnel's video pipeline (tools/video/video_bursts.hpp): MATLAB's grey and im2bw on
// hand-computed pixels, and a frame sequence written here with known white counts giving the
// series and the bursts of the tunnel's rule exactly; bad input named. Every count is an integer
// and every time a whole number of samples, so the expectations are exact (sizes to the rounding
// of a sum of a few products, 1e-12).
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "exit_codes.hpp"
#include "io/png.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"
#include "video_bursts.hpp"

#ifndef VIDEO_BURSTS_BINARY
#error "VIDEO_BURSTS_BINARY (the path of build/bin/video_bursts) must be defined by the build"
#endif

namespace saltation::video {
namespace {

namespace fs = std::filesystem;

// rgb2gray's documented weights 0.2989 R + 0.5870 G + 0.1140 B, rounded to uint8, by hand.
TEST(VideoGrey, MatlabLuminanceRoundedToTheClass) {
  EXPECT_EQ(rgb_to_grey(255, 0, 0), 76);    // 76.22
  EXPECT_EQ(rgb_to_grey(0, 255, 0), 150);   // 149.69
  EXPECT_EQ(rgb_to_grey(0, 0, 255), 29);    // 29.07
  EXPECT_EQ(rgb_to_grey(10, 20, 30), 18);   // 2.989 + 11.74 + 3.42 = 18.149
  EXPECT_EQ(rgb_to_grey(255, 255, 255), 255);  // 254.97
}

// im2bw(I, 0.06): white where the grey value exceeds 0.06 of the range: 8 bits, > 15.3 (16 white,
// 15 black); an RGB pixel is rounded to grey before the threshold, so pure blue 135 (0.114 x 135
// = 15.39, above 15.3 unrounded) is grey 15, black. 16 bits: > 3932.1.
TEST(VideoGrey, Im2bwThresholdOnTheRoundedGrey) {
  Image grey;
  grey.width = 4, grey.height = 1, grey.values = {15, 16, 0, 255};
  EXPECT_EQ(white_pixels(grey, 0.06), 2u);
  Image rgb;
  rgb.width = 3, rgb.height = 1, rgb.channels = 3;
  rgb.values = {0, 0, 135, 52, 0, 0, 16, 16, 16};  // grey 15 (black), 15.54 -> 16 (white), 15.998 -> 16 (white)
  const Image g = to_grey(rgb);
  ASSERT_EQ(g.channels, 1);
  EXPECT_EQ(g.values, (std::vector<std::uint16_t>{15, 16, 16}));
  EXPECT_EQ(white_pixels(g, 0.06), 2u);
  Image deep;
  deep.width = 2, deep.height = 1, deep.max_value = 65535, deep.values = {3932, 3933};
  EXPECT_EQ(white_pixels(deep, 0.06), 1u);
}

// A frame of 6 x 4 pixels with its first n pixels lit (16: just white) on a background of 15
// (just black).
void write_frame(const fs::path& file, std::size_t n) {
  std::vector<std::uint8_t> px(24, 15);
  for (std::size_t k = 0; k < n; ++k) px[k] = 16;
  write_grey_png(file, 6, 4, px);
}

// n_k = 0 0 5 9 6 0 0 0 7 7 0 1 0 with a jump of 2 pixels: changes 0 0 5 4 -3 -6 0 0 7 0 -7 1 -1,
// active at 2-5, 8 and 10. By the letter, three bursts: 2-5 (size (5+9+6+0) dt), 8 (7 dt), 10
// (0: the drop after the plateau at 9, whose change of 0 ended the burst at 8); merge_gap = 1
// joins 8-10 (size 14 dt). The noise of 1 at 11-12 starts none.
TEST(VideoBursts, KnownSeriesFromFrames) {
  test::TempDir tmp("video");
  const std::vector<std::size_t> n = {0, 0, 5, 9, 6, 0, 0, 0, 7, 7, 0, 1, 0};
  for (std::size_t k = 0; k < n.size(); ++k) write_frame(tmp.path() / ("img-" + std::to_string(2 * k + 2) + ".png"), n[k]);
  const std::vector<fs::path> files = frame_files(tmp.path().string());
  ASSERT_EQ(files.size(), n.size());
  EXPECT_EQ(files[4].filename(), "img-10.png");  // natural order: img-8 before img-10
  const WhiteSeries s = count_white(files, 0.06);
  ASSERT_EQ(s.white.size(), n.size());
  for (std::size_t k = 0; k < n.size(); ++k) EXPECT_EQ(s.white[k], double(n[k])) << "frame " << k;
  EXPECT_EQ(changes(s.white), (std::vector<double>{0, 0, 5, 4, -3, -6, 0, 0, 7, 0, -7, 1, -1}));

  const double dt = 0.04;
  const std::vector<Burst> letter = tunnel_bursts(s.white, 2.0, dt);
  ASSERT_EQ(letter.size(), 3u);
  EXPECT_EQ(letter[0].start, 2u);
  EXPECT_EQ(letter[0].end, 5u);
  EXPECT_NEAR(letter[0].size, 20 * dt, 1e-12);
  EXPECT_EQ(letter[0].peak, 9.0);
  EXPECT_EQ(letter[1].start, 8u);
  EXPECT_EQ(letter[1].end, 8u);
  EXPECT_NEAR(letter[1].size, 7 * dt, 1e-12);
  EXPECT_EQ(letter[2].start, 10u);
  EXPECT_EQ(letter[2].end, 10u);
  EXPECT_EQ(letter[2].size, 0.0);
  for (const Burst& b : letter) EXPECT_TRUE(b.complete);
  const BurstSummary sum = summarise(letter, n.size(), dt);
  EXPECT_EQ(sum.waits, 2u);
  EXPECT_NEAR(sum.mean_wait_s, (3 + 2) * dt / 2, 1e-12);  // 8 - 5 and 10 - 8 samples
  EXPECT_NEAR(sum.active_fraction, 6.0 / 13.0, 1e-12);

  const std::vector<Burst> merged = tunnel_bursts(s.white, 2.0, dt, 1);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[1].start, 8u);
  EXPECT_EQ(merged[1].end, 10u);
  EXPECT_NEAR(merged[1].size, 14 * dt, 1e-12);
  // A jump of 7 pixels or more: "more than" is strict, only the 7s would pass a jump of 6.9.
  EXPECT_TRUE(tunnel_bursts(s.white, 9.0, dt).empty());
  EXPECT_EQ(tunnel_bursts(s.white, 6.9, dt).size(), 2u);  // 8 (+7) and 10 (-7)
}

// A series that starts bright (n_{-1} = 0, as the MATLAB routine's white_ant) or whose last
// sample is still active has incomplete bursts, kept out of the mean size: changes 50 0 -50 0 0
// 40 40 give bursts at 0 (+50, incomplete), 2 (-50, size n_2 = 0) and 5-6 (incomplete).
TEST(VideoBursts, BurstsAtTheEdgesAreIncomplete) {
  const std::vector<Burst> b = tunnel_bursts({50, 50, 0, 0, 0, 40, 80}, 10.0, 1.0);
  ASSERT_EQ(b.size(), 3u);
  EXPECT_FALSE(b[0].complete);
  EXPECT_TRUE(b[1].complete);
  EXPECT_FALSE(b[2].complete);
  const BurstSummary s = summarise(b, 7, 1.0);
  EXPECT_EQ(s.complete, 1u);
  EXPECT_EQ(s.mean_size, 0.0);
}

// 70 pixels of a 1920 x 1080 frame are 70 x 24 / 2073600 of a 6 x 4 one; 0 keeps the jump as given.
TEST(VideoBursts, JumpScaledByFrameArea) {
  PipelineSettings p;
  EXPECT_DOUBLE_EQ(p.jump_pixels(1920 * 1080), 70.0);
  EXPECT_DOUBLE_EQ(p.jump_pixels(24), 70.0 * 24 / 2073600.0);
  p.jump_frame_pixels = 0;
  EXPECT_DOUBLE_EQ(p.jump_pixels(24), 70.0);
}

// PGM (P2, P5) and PPM (P6) frames read as PNG's: the thesis' first pipeline wrote *.ppm.
TEST(VideoBursts, NetpbmFrames) {
  test::TempDir tmp("video");
  std::ofstream(tmp.path() / "a.pgm") << "P2\n# a comment\n3 1\n255\n15 16 200\n";
  {
    std::ofstream f(tmp.path() / "b.ppm", std::ios::binary);
    f << "P6\n2 1\n255\n";
    const unsigned char px[] = {0, 0, 135, 52, 0, 0};  // grey 15 (black) and 16 (white)
    f.write(reinterpret_cast<const char*>(px), 6);
  }
  {
    std::ofstream f(tmp.path() / "c.pgm", std::ios::binary);
    f << "P5 2 1 65535\n";
    const unsigned char px[] = {0x0f, 0x5c, 0x0f, 0x5d};  // 3932 (black) and 3933 (white)
    f.write(reinterpret_cast<const char*>(px), 4);
  }
  EXPECT_EQ(white_pixels(to_grey(read_frame(tmp.path() / "a.pgm")), 0.06), 2u);
  EXPECT_EQ(white_pixels(to_grey(read_frame(tmp.path() / "b.ppm")), 0.06), 1u);
  EXPECT_EQ(white_pixels(to_grey(read_frame(tmp.path() / "c.pgm")), 0.06), 1u);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

// Bad input is named: a gap in the numbering, a frame of another size, a parameter out of range,
// a file that is no frame.
TEST(VideoBursts, BadInputNamed) {
  test::TempDir tmp("video");
  for (int k : {1, 2, 4}) write_frame(tmp.path() / ("img-" + std::to_string(k) + ".png"), 3);
  EXPECT_NE(error_of([&] { frame_files(tmp.path().string()); }).find("frames missing between img-2.png and img-4.png"),
            std::string::npos);
  fs::remove(tmp.path() / "img-4.png");
  write_grey_png(tmp.path() / "img-3.png", 5, 4, std::vector<std::uint8_t>(20, 0));
  EXPECT_NE(error_of([&] { count_white(frame_files(tmp.path().string()), 0.06); }).find("img-3.png is 5 x 4 pixels, the frames before it 6 x 4"),
            std::string::npos);
  EXPECT_NE(error_of([&] { frame_files((tmp.path() / "none-*.png").string()); }).find("no file matches"), std::string::npos);
  std::ofstream(tmp.path() / "fake.png") << "not an image";
  EXPECT_NE(error_of([&] { read_frame(tmp.path() / "fake.png"); }).find("not a PNG file"), std::string::npos);
  PipelineSettings p;
  p.threshold = 1.5;
  EXPECT_EQ(error_of([&] { p.validate(); }), "--threshold = 1.5 is out of range: [0, 1) (a level on the grey range)");
  p = PipelineSettings{}, p.sample_s = 0;
  EXPECT_EQ(error_of([&] { p.validate(); }), "--sample-s = 0 is out of range: > 0 seconds");
  p = PipelineSettings{}, p.jump = -1;
  EXPECT_EQ(error_of([&] { p.validate(); }), "--jump = -1 is out of range: >= 0 pixels");
}

// The command on the frames of KnownSeriesFromFrames: both tables, the bursts' rows as the
// library's; a bad parameter ends it with the bad-input code and names the parameter.
TEST(VideoBursts, Command) {
  test::TempDir tmp("video");
  const std::vector<std::size_t> n = {0, 0, 5, 9, 6, 0, 0, 0, 7, 7, 0, 1, 0};
  for (std::size_t k = 0; k < n.size(); ++k) write_frame(tmp.path() / (std::to_string(k) + ".png"), n[k]);
  const fs::path out = tmp.path() / "b.tsv", log = tmp.path() / "log";
  ASSERT_EQ(test::run_child(VIDEO_BURSTS_BINARY,
                            {(tmp.path() / "*.png").string(), "--jump", "2", "--jump-frame-pixels", "0", "--out", out.string()},
                            log),
            exit_code::ok)
      << test::text_of(log);
  std::ifstream in(out);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  ASSERT_EQ(rows.size(), 4u);  // the header and three bursts
  EXPECT_EQ(rows[1].rfind("0\t2\t5\t", 0), 0u) << rows[1];  // burst 0 from sample 2 to 5
  EXPECT_TRUE(fs::exists(tmp.path() / "b.series.tsv"));
  EXPECT_EQ(test::run_child(VIDEO_BURSTS_BINARY, {tmp.path().string(), "--threshold", "2"}, log), exit_code::bad_input);
  EXPECT_NE(test::text_of(log).find("--threshold = 2 is out of range"), std::string::npos) << test::text_of(log);
}

}  // namespace
}  // namespace saltation::video
