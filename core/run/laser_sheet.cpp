#include "laser_sheet.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "../io/atomic_file.hpp"
#include "../io/png.hpp"

namespace saltation {

namespace fs = std::filesystem;

std::size_t SheetFrame::lit() const {
  return static_cast<std::size_t>(std::count_if(grey.begin(), grey.end(), [](std::uint8_t v) { return v != 0; }));
}

SheetFrame blank_frame(const MeasureSetup::LaserSheet& sheet) {
  SheetFrame f;
  f.columns = static_cast<std::size_t>(std::ceil((sheet.x_to_D - sheet.x_from_D) / sheet.pixel_D));
  f.rows = static_cast<std::size_t>(std::ceil((sheet.y_to_D - sheet.y_from_D) / sheet.pixel_D));
  f.grey.assign(f.columns * f.rows, 0);
  return f;
}

double lit_radius(double r, double dz, double thickness) {
  const double d = std::max(0.0, std::abs(dz) - 0.5 * thickness);
  return d < r ? std::sqrt(r * r - d * d) : 0.0;
}

namespace {
// Lights the pixels whose centre lies within `radius` of (cx, cy), both in the frame's pixel
// coordinates (x from the left edge, y down from the top edge, in pixels).
void draw_disk(SheetFrame& f, double cx, double cy, double radius) {
  const double r2 = radius * radius;
  // Pixel c's centre is at c + 0.5: the rows and columns whose centres can be within the radius.
  const long c0 = std::max(0L, static_cast<long>(std::ceil(cx - radius - 0.5)));
  const long c1 = std::min(static_cast<long>(f.columns) - 1, static_cast<long>(std::floor(cx + radius - 0.5)));
  const long r0 = std::max(0L, static_cast<long>(std::ceil(cy - radius - 0.5)));
  const long r1 = std::min(static_cast<long>(f.rows) - 1, static_cast<long>(std::floor(cy + radius - 0.5)));
  for (long r = r0; r <= r1; ++r) {
    const double dy = static_cast<double>(r) + 0.5 - cy;
    for (long c = c0; c <= c1; ++c) {
      const double dx = static_cast<double>(c) + 0.5 - cx;
      if (dx * dx + dy * dy <= r2) f.grey[static_cast<std::size_t>(r) * f.columns + static_cast<std::size_t>(c)] = 255;
    }
  }
}
}  // namespace

void render_laser_sheet(const Grains& g, const Box& box, double h0, const MeasureSetup::LaserSheet& sheet, SheetFrame& frame) {
  std::fill(frame.grey.begin(), frame.grey.end(), std::uint8_t{0});
  const double inv_pixel = 1.0 / sheet.pixel_D;
  const double top = h0 + sheet.y_to_D, bottom = h0 + sheet.y_from_D;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double r = g.radius[i];
    if (g.y[i] + r < bottom || g.y[i] - r > top) continue;  // most grains: the bed below the window
    const double dz = box.periodic_z() ? minimum_image(g.z[i] - sheet.z_D, box.width, 1.0 / box.width) : 0.0;
    const double lit = lit_radius(r, dz, sheet.thickness_D);
    if (lit <= 0.0) continue;
    const double x = wrap_into_period(g.x[i], box.length);
    // The grain and its periodic images either side: a window reaching an end of the box sees
    // the grain across it.
    for (const double image : {x - box.length, x, x + box.length}) {
      if (image + lit < sheet.x_from_D || image - lit > sheet.x_to_D) continue;
      draw_disk(frame, (image - sheet.x_from_D) * inv_pixel, (top - g.y[i]) * inv_pixel, lit * inv_pixel);
    }
  }
}

LaserSheetCamera::LaserSheetCamera(const MeasureSetup::LaserSheet& sheet, fs::path frames_dir)
    : sheet_(sheet), dir_(std::move(frames_dir)), frame_(blank_frame(sheet)) {}

fs::path LaserSheetCamera::frame_file(const fs::path& frames_dir, std::uint64_t k) {
  char name[40];
  std::snprintf(name, sizeof name, "frame_%06llu.png", static_cast<unsigned long long>(k));
  return frames_dir / name;
}

void LaserSheetCamera::start(const SceneSteps& s) {
  every_ = s.steps_in(sheet_.interval_s), dt_s_ = s.dt_s();
  if (!dir_.empty() && !described_) {
    fs::create_directories(dir_);
    const Material& m = s.scene().material;
    AtomicTextFile out(dir_ / "sheet.tsv");
    out.stream().precision(10);
    out.stream() << "# The laser sheet of the run's frames (core/run/laser_sheet.hpp): frame_NNNNNN.png is the state at\n"
                 << "# t = N * interval_s; pixels white (255) where a grain lies in the sheet, black (0) elsewhere.\n"
                 << "key\tvalue\n"
                 << "interval_s\t" << static_cast<double>(every_) * s.dt_s() << "\n"
                 << "interval_steps\t" << every_ << "\n"
                 << "z_D\t" << sheet_.z_D << "\n"
                 << "thickness_D\t" << sheet_.thickness_D << "\n"
                 << "x_from_D\t" << sheet_.x_from_D << "\n"
                 << "x_to_D\t" << sheet_.x_to_D << "\n"
                 << "y_from_above_h0_D\t" << sheet_.y_from_D << "\n"
                 << "y_to_above_h0_D\t" << sheet_.y_to_D << "\n"
                 << "pixel_D\t" << sheet_.pixel_D << "\n"
                 << "columns\t" << frame_.columns << "\n"
                 << "rows\t" << frame_.rows << "\n"
                 << "D_mean_m\t" << m.diameter_mean_m << "\n";
    out.commit();
    described_ = true;
  }
  if (s.sim().steps() == 0 && white_.empty()) shoot(s, 0);
}

void LaserSheetCamera::after_step(const SceneSteps& s) {
  const std::uint64_t step = s.sim().steps();
  if (step % every_ == 0) shoot(s, step / every_);
}

void LaserSheetCamera::shoot(const SceneSteps& s, std::uint64_t k) {
  render_laser_sheet(s.sim().grains(), s.sim().box(), s.bed_height(), sheet_, frame_);
  // Frame k in its place: a resumed run's first frame follows its checkpoint's last one (a run
  // resumed without the series, as the scene runner's, leaves the frames before it as NaN).
  if (white_.size() <= k) white_.resize(k + 1, NAN);
  white_[k] = static_cast<double>(frame_.lit());
  if (!dir_.empty()) write_grey_png(frame_file(dir_, k), frame_.columns, frame_.rows, frame_.grey);
}

std::vector<double> LaserSheetCamera::sheet_numbers() const {
  return {sheet_.interval_s, sheet_.z_D, sheet_.thickness_D, sheet_.x_from_D, sheet_.x_to_D,
          sheet_.y_from_D,   sheet_.y_to_D, sheet_.pixel_D};
}

std::vector<double> LaserSheetCamera::state() const {
  std::vector<double> s = sheet_numbers();
  s.insert(s.end(), white_.begin(), white_.end());
  return s;
}

bool LaserSheetCamera::films(const std::vector<double>& state) const {
  const std::vector<double> mine = sheet_numbers();
  return state.size() >= mine.size() && std::equal(mine.begin(), mine.end(), state.begin());
}

void LaserSheetCamera::restore(const std::vector<double>& state) {
  if (!films(state)) throw std::invalid_argument("laser sheet: the checkpoint's series was filmed with another sheet");
  white_.assign(state.begin() + static_cast<std::ptrdiff_t>(sheet_numbers().size()), state.end());
}

void LaserSheetCamera::record(RunRecord& r) const {
  Table& t = r.tables["laser_sheet"];
  t = Table{};
  std::vector<double>& time = t.add("t_s");
  for (std::size_t k = 0; k < white_.size(); ++k) time.push_back(static_cast<double>(k * every_) * dt_s_);
  t.add("white_pixels") = white_;
}

std::unique_ptr<LaserSheetCamera> laser_sheet_camera(const Scene& scene, const fs::path& output_directory) {
  if (!scene.measure.laser_sheet.on()) return nullptr;
  return std::make_unique<LaserSheetCamera>(scene.measure.laser_sheet, output_directory / "laser_sheet");
}

}  // namespace saltation
