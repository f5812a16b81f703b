// The laser sheet (core/run/laser_sheet.hpp): a sphere cut by the sheet is drawn as the disk of
// radius sqrt(R^2 - d^2) at the pixels its position says; frames are written then renamed and
// numbered by step, so that a resumed run continues (and reproduces) the numbering; with the
// sheet off there is no camera, no frame and no line in the run's key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include "io/png.hpp"
#include "io/scene.hpp"
#include "run/laser_sheet.hpp"
#include "run/scene_run.hpp"
#include "support/process.hpp"
#include "support/temp_dir.hpp"

namespace saltation {
namespace {

namespace fs = std::filesystem;

// The lit radius: d = |dz| - thickness/2 outside the slab, 0 inside. One square root of exact
// inputs: 1e-15.
TEST(LaserSheet, LitRadiusOfACutSphere) {
  EXPECT_NEAR(lit_radius(0.5, 0.3, 0.0), 0.4, 1e-15);           // sqrt(0.25 - 0.09)
  EXPECT_NEAR(lit_radius(0.5, -0.3, 0.0), 0.4, 1e-15);
  EXPECT_NEAR(lit_radius(0.5, 0.4, 0.2), std::sqrt(0.16), 1e-15); // d = 0.3
  EXPECT_EQ(lit_radius(0.5, 0.05, 0.2), 0.5);                    // centre inside the slab
  EXPECT_EQ(lit_radius(0.5, 0.61, 0.2), 0.0);                    // d = 0.51 > R: not lit
}

// The pixels whose centres lie within `radius` pixels of the centre of pixel (c, r).
std::set<std::pair<long, long>> disk_around(long c, long r, double radius) {
  std::set<std::pair<long, long>> px;
  for (long i = -5; i <= 5; ++i)
    for (long j = -5; j <= 5; ++j)
      if (double(i * i + j * j) <= radius * radius) px.insert({c + i, r + j});
  return px;
}

std::set<std::pair<long, long>> lit_pixels(const SheetFrame& f) {
  std::set<std::pair<long, long>> px;
  for (std::size_t r = 0; r < f.rows; ++r)
    for (std::size_t c = 0; c < f.columns; ++c)
      if (f.grey[r * f.columns + c]) {
        EXPECT_EQ(f.grey[r * f.columns + c], 255);
        px.insert({long(c), long(r)});
      }
  return px;
}

// A sphere of radius 2.5 D centred on pixel (7, 4) of a frame of 1-D pixels over x in [10, 30],
// heights h0 + 1 to h0 + 11 (h0 = 3): at d = sqrt(6.25 - 1.44) from the slab it lights a disk of
// radius 1.2 (the centre pixel and its four neighbours: i^2 + j^2 <= 1.44), at d = sqrt(1.84) one
// of radius 2.1 (13 pixels: i^2 + j^2 <= 4.41). Both radii are 0.4 away from the squared distances
// of pixel centres (1, 2, 4, 5), far beyond the rounding of the sheet's arithmetic. Beyond d = R
// nothing is lit; a grain across the box's end x = L shows through its periodic image.
TEST(LaserSheet, SphereDrawnAsItsCutDisk) {
  Box box;
  box.dimension = 3, box.length = 40, box.width = 8, box.height = 100;
  MeasureSetup::LaserSheet sheet;
  sheet.interval_s = 0.04, sheet.z_D = 4.0, sheet.thickness_D = 1.0, sheet.pixel_D = 1.0;
  sheet.x_from_D = 10, sheet.x_to_D = 30, sheet.y_from_D = 1, sheet.y_to_D = 11;
  const double h0 = 3.0;
  SheetFrame f = blank_frame(sheet);
  ASSERT_EQ(f.columns, 20u);
  ASSERT_EQ(f.rows, 10u);
  const double x = 10 + 7.5, y = h0 + 11 - 4.5;  // the centre of pixel (7, 4)
  for (const double lit : {1.2, 2.1}) {
    const double d = std::sqrt(2.5 * 2.5 - lit * lit);
    for (const double side : {1.0, -1.0}) {
      Grains g;
      g.add(5.0, x, y, 4.0 + side * (d + 0.5 * sheet.thickness_D));
      render_laser_sheet(g, box, h0, sheet, f);
      EXPECT_EQ(lit_pixels(f), disk_around(7, 4, lit)) << "lit radius " << lit << ", side " << side;
    }
  }
  Grains beyond;
  beyond.add(5.0, x, y, 4.0 + 2.51 + 0.5);  // d = 2.51 > R
  render_laser_sheet(beyond, box, h0, sheet, f);
  EXPECT_EQ(f.lit(), 0u);
  // The whole box in x: a grain at x = 39.5 (R = 1.2, in the slab) lights pixels 38, 39 and,
  // through its image at -0.5, pixel 0 of its row (centres 1 D away), not pixel 1 (2 D).
  sheet.x_from_D = 0, sheet.x_to_D = 40;
  SheetFrame whole = blank_frame(sheet);
  Grains edge;
  edge.add(2.4, 39.5, y, 4.0);
  render_laser_sheet(edge, box, h0, sheet, whole);
  const auto px = lit_pixels(whole);
  EXPECT_TRUE(px.count({0, 4}) && px.count({39, 4}) && px.count({38, 4})) << px.size() << " pixels";
  EXPECT_FALSE(px.count({1, 4}));
}

// write_grey_png writes <file>.partial and renames it: the pixels read back are the ones written,
// no partial file stays, and a frame written again replaces the old file's directory entry (a hard
// link to the old file keeps the old pixels: the new frame never was written into it).
TEST(LaserSheet, FramesWrittenThenRenamed) {
  test::TempDir tmp("sheet");
  const fs::path file = tmp.path() / "frame_000000.png";
  std::vector<std::uint8_t> px(12, 0);
  px[5] = 255;
  write_grey_png(file, 4, 3, px);
  EXPECT_FALSE(fs::exists(tmp.path() / "frame_000000.png.partial"));
  Image back = read_png(file);
  ASSERT_EQ(back.width, 4u);
  ASSERT_EQ(back.height, 3u);
  ASSERT_EQ(back.channels, 1);
  EXPECT_EQ(back.values, std::vector<std::uint16_t>(px.begin(), px.end()));
  fs::create_hard_link(file, tmp.path() / "old.png");
  px[5] = 0, px[6] = 255;
  write_grey_png(file, 4, 3, px);
  EXPECT_EQ(read_png(tmp.path() / "old.png").values[5], 255);
  EXPECT_EQ(read_png(file).values[6], 255);
  EXPECT_THROW(write_grey_png(file, 5, 3, px), std::invalid_argument);  // 12 pixels are not 5 x 3
}

// Sixteen grains falling in a 2D box onto its floor for 0.01 s (2215 steps); with the sheet, a
// frame every 0.002 s (443 steps): frames 0 to 5.
std::string falling_scene(const fs::path& out, bool sheet) {
  std::ostringstream s;
  s << std::setprecision(17) << "[scene]\ndimension = 2\nseed = 3\nduration_s = 0.01\n"
    << "[domain]\nlength_D = 20\nheight_D = 30\n[contact]\ntau_c = 0.05\nrestitution = 0.8\n[bed]\nsource = \"grains\"\n";
  if (sheet) s << "[measure]\nlaser_sheet_interval_s = 0.002\nlaser_sheet_y_from_D = 0\nlaser_sheet_y_to_D = 12\n";
  s << "[output]\ndirectory = \"" << out.string() << "\"\nseries_interval_s = 1e-3\ncheckpoint_interval_steps = 500\nprogress = false\n";
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 2; ++j) s << "[[grain]]\nx = " << 1.25 + 2.5 * i << "\ny = " << 2 + 5 * j << "\nvy = " << -3.0 * j << "\n";
  return s.str();
}

std::vector<fs::path> frames_in(const fs::path& dir) {
  std::vector<fs::path> f;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) f.push_back(e.path().filename());
  std::sort(f.begin(), f.end());
  return f;
}

// The sheet on: one frame per 443 steps from t = 0, each 100 x 60 pixels (20 D x 12 D at 0.2 D),
// the grains lit (16 grains of about pi (2.5 px)^2 = 20 pixels each, fewer where they leave the
// window's top: at least a few grains' worth). A run stopped at step 1000 (its checkpoint at 500)
// and resumed writes the same files, byte for byte, as the uninterrupted one.
TEST(LaserSheet, RunWritesNumberedFramesAndResumesTheNumbering) {
  test::TempDir tmp("sheet");
  std::ostringstream quiet;
  const Scene whole = parse_scene(falling_scene(tmp.path() / "whole", true), "whole.toml");
  RunOptions options;
  options.log = &quiet;
  ASSERT_TRUE(run_scene(whole, options).completed);
  const std::vector<fs::path> expected = {"frame_000000.png", "frame_000001.png", "frame_000002.png", "frame_000003.png",
                                          "frame_000004.png", "frame_000005.png", "sheet.tsv"};
  EXPECT_EQ(frames_in(tmp.path() / "whole" / "laser_sheet"), expected);
  const Image first = read_png(tmp.path() / "whole" / "laser_sheet" / "frame_000000.png");
  EXPECT_EQ(first.width, 100u);
  EXPECT_EQ(first.height, 60u);
  std::size_t lit = 0;
  for (auto v : first.values) lit += v != 0;
  EXPECT_GT(lit, 5u * 20u);

  const Scene pieces = parse_scene(falling_scene(tmp.path() / "pieces", true), "pieces.toml");
  options.stop_after_steps = 1000;
  ASSERT_FALSE(run_scene(pieces, options).completed);
  options.stop_after_steps = 0, options.resume = true;
  ASSERT_TRUE(run_scene(pieces, options).completed);
  EXPECT_EQ(frames_in(tmp.path() / "pieces" / "laser_sheet"), expected);
  for (const fs::path& f : expected)
    if (f.extension() == ".png") {
      EXPECT_EQ(test::text_of(tmp.path() / "pieces" / "laser_sheet" / f), test::text_of(tmp.path() / "whole" / "laser_sheet" / f))
          << f;
    }
}

// --overwrite removes a run's frames and sheet.tsv with its other outputs, and nothing else: a
// user's file in laser_sheet/ stays (output_directory.hpp).
TEST(LaserSheet, OverwriteRemovesTheFramesOnly) {
  test::TempDir tmp("sheet");
  std::ostringstream quiet;
  RunOptions options;
  options.log = &quiet;
  ASSERT_TRUE(run_scene(parse_scene(falling_scene(tmp.path() / "out", true), "on.toml"), options).completed);
  std::ofstream(tmp.path() / "out" / "laser_sheet" / "notes.txt") << "mine";
  options.overwrite = true;
  ASSERT_TRUE(run_scene(parse_scene(falling_scene(tmp.path() / "out", false), "off.toml"), options).completed);
  EXPECT_EQ(frames_in(tmp.path() / "out" / "laser_sheet"), std::vector<fs::path>{"notes.txt"});
  fs::remove(tmp.path() / "out" / "laser_sheet" / "notes.txt");
  ASSERT_TRUE(run_scene(parse_scene(falling_scene(tmp.path() / "out", false), "off.toml"), options).completed);
  ASSERT_TRUE(run_scene(parse_scene(falling_scene(tmp.path() / "out", true), "on.toml"), options).completed);
  ASSERT_TRUE(run_scene(parse_scene(falling_scene(tmp.path() / "out", false), "off.toml"), options).completed);
  EXPECT_FALSE(fs::exists(tmp.path() / "out" / "laser_sheet"));  // emptied, then removed
}

// Off (no laser_sheet_interval_s): no camera exists (nothing runs between the steps: no cost), the
// run leaves no laser_sheet directory, and the run's key (canonical text) has no laser-sheet line;
// on, the key holds every one of its settings, resolved.
TEST(LaserSheet, OffCostsNothingAndLeavesTheKey) {
  test::TempDir tmp("sheet");
  const Scene off = parse_scene(falling_scene(tmp.path() / "off", false), "off.toml");
  EXPECT_EQ(laser_sheet_camera(off, tmp.path() / "off"), nullptr);
  EXPECT_EQ(canonical_text(off).find("laser_sheet"), std::string::npos);
  std::ostringstream quiet;
  RunOptions options;
  options.log = &quiet;
  ASSERT_TRUE(run_scene(off, options).completed);
  EXPECT_FALSE(fs::exists(tmp.path() / "off" / "laser_sheet"));
  const Scene on = parse_scene(falling_scene(tmp.path() / "on", true), "on.toml");
  EXPECT_NE(laser_sheet_camera(on, tmp.path() / "on"), nullptr);
  const std::string key = canonical_text(on);
  for (const char* k : {"laser_sheet_interval_s = 0.002\n", "laser_sheet_z_D = 0.0\n", "laser_sheet_x_to_D = 20.0\n",
                        "laser_sheet_thickness_D = 1.0\n", "laser_sheet_y_to_D = 12.0\n", "laser_sheet_pixel_D = 0.2"})
    EXPECT_NE(key.find(std::string("measure.") + k), std::string::npos) << k << " in\n" << key;
}

// Bad sheets are refused with the key, its value and the valid range.
TEST(LaserSheet, BadSheetNamed) {
  const std::string base = "[scene]\ndimension = 3\n[domain]\nlength_D = 50\nwidth_D = 7.5\nheight_D = 100\n[bed]\nlayers = 2\n"
                           "[measure]\nlaser_sheet_interval_s = 0.04\n";
  auto error = [&](const std::string& extra) {
    try {
      parse_scene(base + extra, "s.toml");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error("laser_sheet_z_D = 7.5\n").find("[measure] laser_sheet_z_D: value 7.5 is out of range: [0, width_D = 7.5)"),
            std::string::npos);
  EXPECT_NE(error("laser_sheet_x_from_D = 20\nlaser_sheet_x_to_D = 10\n").find("laser_sheet_x_to_D: value 10 is out of range"),
            std::string::npos);
  EXPECT_NE(error("laser_sheet_y_to_D = 0.5\n").find("must exceed laser_sheet_y_from_D = 1"), std::string::npos);
  EXPECT_NE(error("laser_sheet_pixel_D = 0.0001\n").find("more than 2^26"), std::string::npos);
  EXPECT_NE(error("laser_sheet_thickness_D = -1\n").find("laser_sheet_thickness_D: value -1 is out of range: >= 0"),
            std::string::npos);
}

}  // namespace
}  // namespace saltation
