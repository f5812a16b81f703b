// The wind tunnel's camera on a run (MODEL.md §7; thesis L2499-2520, fig. 3.6): "saltating
// particles are illuminated when they pass a vertical laser sheet", filmed from the side. Here the
// sheet is the slab |z - z_s| <= thickness/2 (periodic z) of the x-y plane at z_s = [measure]
// laser_sheet_z_D, seen along z (orthographic: the camera is far from the sheet). A sphere of
// radius R whose centre lies at a distance d = max(0, |z - z_s| - thickness/2) from the slab
// (d = 0 when the centre is inside it) is cut by the slab in a disk of radius sqrt(R^2 - d^2)
// (none for d >= R), lit and seen as that disk: its pixels are white (255) on black (0). The
// grain's full disk would be the sheet's thickness going to infinity; a sheet of 0 thickness is
// the plane itself. In 2D every grain lies in the sheet (d = 0).
//
// The frame covers x in [x_from_D, x_to_D] (periodic images drawn) and the heights
// [h0 + y_from_D, h0 + y_to_D] above the bed height h0 of the frame's step (the bed the wind
// sees; the default 1 D crops the bed's top grains out as the tunnel cropped its bed, fig. 3.8),
// with square pixels of pixel_D: columns = ceil((x_to - x_from)/pixel), rows likewise, top row
// the highest. A pixel is lit when its centre lies in a lit disk (distance <= radius): the binary
// image a camera's threshold would make of a bright grain, with no grey edge to depend on.
//
// Frames every [measure] laser_sheet_interval_s (steps_in of it: frame k is the state after step
// k * every, at t_k = k * every * dt); frame 0 is the state at t = 0. Each frame's white pixels
// n_k are kept as a series (table `laser_sheet`: t_s, white_pixels): the count the tunnel's
// pipeline (tools/video/video_bursts.hpp) takes from a frame, since a frame here is binary already
// (255 > 0.06 x 255, 0 not). With a frames directory the frames are also written as 8-bit grey PNG
// (io/png.hpp) to <frames>/frame_NNNNNN.png via a .partial file, then renamed, with sheet.tsv
// saying what they show (the window, the pixel, the exact interval); without one, only the series
// (a paper run of 30 s is 750 frames: the series is a few kB, the frames megabytes). The number is
// the step's, so a resumed run continues the numbering (and rewrites, with the same pixels, the
// frames written after its checkpoint); the series goes through the checkpoint (state, restore)
// with the sheet it was filmed with, so a resumed run continues it, sample for sample. No sheet
// asked for: no observer, no cost.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <vector>

#include "../box.hpp"
#include "../grains.hpp"
#include "../io/scene.hpp"
#include "run_record.hpp"
#include "scene_steps.hpp"

namespace saltation {

// One frame of the sheet: columns x rows grey pixels, top row first.
struct SheetFrame {
  std::size_t columns = 0, rows = 0;
  std::vector<std::uint8_t> grey;
  std::size_t lit() const;  // pixels not black
};

// The frame's size for a sheet (the scene's, with its defaults resolved by parse_scene).
SheetFrame blank_frame(const MeasureSetup::LaserSheet& sheet);

// The grains the sheet lights, drawn into `frame` (cleared first): bed height h0 (D_mean).
void render_laser_sheet(const Grains& g, const Box& box, double h0, const MeasureSetup::LaserSheet& sheet, SheetFrame& frame);

// The radius of the disk the slab lights on a sphere of radius r whose centre is dz from the
// sheet's plane (0 when the slab misses it).
double lit_radius(double r, double dz, double thickness);

class LaserSheetCamera : public Observer {
 public:
  // Frames into `frames_dir` (created at start); an empty path: the series only, no file.
  LaserSheetCamera(const MeasureSetup::LaserSheet& sheet, std::filesystem::path frames_dir);
  void start(const SceneSteps& s) override;
  void after_step(const SceneSteps& s) override;
  bool reads_after(std::uint64_t step) const override { return step % every_ == 0; }
  // The sheet (its 8 numbers) and the white pixels of every frame so far.
  std::vector<double> state() const override;
  // std::invalid_argument for the state of another sheet (films(state) is false).
  void restore(const std::vector<double>& state) override;
  // Whether `state` is this sheet's: a checkpoint's series continues only under the same sheet.
  bool films(const std::vector<double>& state) const;
  // Table `laser_sheet`: t_s, white_pixels, one row a frame.
  void record(RunRecord& r) const;
  const std::vector<double>& white_pixels() const { return white_; }
  static std::filesystem::path frame_file(const std::filesystem::path& frames_dir, std::uint64_t k);

 private:
  std::vector<double> sheet_numbers() const;
  void shoot(const SceneSteps& s, std::uint64_t k);
  MeasureSetup::LaserSheet sheet_;
  std::filesystem::path dir_;
  std::uint64_t every_ = 1;
  double dt_s_ = 0.0;
  bool described_ = false;  // sheet.tsv written (start runs again at every piece of a run)
  SheetFrame frame_;
  std::vector<double> white_;  // n_k of frame k
};

// The camera a scene asks for ([measure] laser_sheet_interval_s > 0), into <output>/laser_sheet;
// null without one.
std::unique_ptr<LaserSheetCamera> laser_sheet_camera(const Scene& scene, const std::filesystem::path& output_directory);

}  // namespace saltation
