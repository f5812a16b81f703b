// The wind tunnel's instrument on a run against the flux-series detector (bursts.hpp): the laser
// sheet's white-pixel series of a run (core/run/laser_sheet.hpp; the case runner keeps it as the
// table `laser_sheet` of the record when the preset films its runs, case_runner.hpp) through the
// tunnel's pipeline (tools/video/video_bursts.hpp: frames -> grey -> binary at 0.06 -> white
// pixels every 0.04 s -> bursts where the count changes by more than the jump between samples ->
// size = the count's integral), beside the bursts the detector finds in the run's flux.
//
// The sheet's frames are binary (a lit pixel is 255, above 0.06 x 255; the rest 0), so the series
// is the count video_bursts would take from the frames (the unit test shows it frame by frame),
// and the pipeline here starts from it: tunnel_bursts and summarise on the samples from the
// transient on, as on a video that starts there (n_{-1} = 0, as the tunnel's routine: a count
// above the jump at the first sample is a burst cut by the video's start, out of the statistics).
//
// Per run and jump (in the frame's pixels; the tunnel's 70 as it stands, as one grain image, and
// scaled by frame area from the tunnel's 2-megapixel frame, video_bursts.hpp) one row of
// instrument_vs_detector.tsv: the time observed, the fraction of the samples in bursts, the
// complete bursts, their mean size (pixel s) and duration, the mean wait, and the agreement with
// the detector (the fraction of the sheet's samples at which both say "burst" or both say
// "quiet"); one row for the detector in its units. The correlation of the count with the airborne flux at the sheet's
// times (Pearson's r, sample by sample and in blocks of block_samples), and laser_sheet/<label>.tsv
// (t, count, flux, active by each rule) for the figure.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "bursts.hpp"
#include "io/atomic_file.hpp"
#include "run/run_record.hpp"

namespace saltation::cases {

// Pearson's correlation coefficient of two series of one length (NaN when either is constant or
// they hold fewer than 3 values); std::invalid_argument for series of different lengths.
double pearson(const std::vector<double>& x, const std::vector<double>& y);

// Means of consecutive blocks of n values (the last, incomplete block dropped).
std::vector<double> block_means(const std::vector<double>& x, std::size_t n);

// The value of a series q(t) (sample k standing for [t_k, t_{k+1})) at each time of `at`: the
// sample whose interval holds it (to within a millionth of an interval, for times that are
// multiples of a common step computed apart).
std::vector<double> sample_at(const std::vector<double>& t, const std::vector<double>& q, const std::vector<double>& at);

struct InstrumentRule {
  std::string name;    // the rule's name in values and tables: "70px", "grain", "tunnel_scaled"
  double jump_pixels;  // in the sheet's frame's own pixels
};

class InstrumentComparison {
 public:
  // Tables in `out` (instrument_vs_detector.tsv, instrument_bursts.tsv, laser_sheet/<label>.tsv);
  // the series from from_s on; `how` heads the tables (the detector's definition).
  InstrumentComparison(const std::filesystem::path& out, std::vector<InstrumentRule> rules, double from_s,
                       std::size_t block_samples, const std::string& how);
  // One run: its record's `laser_sheet` table, its flux q(t) (kg/(m s), the detector's series) and
  // the detector's statistics of it; values under <quantity>_<rule>_<tag>.
  void add(const std::string& label, const std::string& tag, const RunRecord& record, const std::vector<double>& t_s,
           const std::vector<double>& q, const BurstStatistics& detector, std::map<std::string, double>& values);
  void commit();

 private:
  std::filesystem::path out_;
  std::vector<InstrumentRule> rules_;
  double from_s_;
  std::size_t block_;
  AtomicTextFile table_, events_;
};

// The rules of a frame of `pixels` pixels: each jump of `jumps` (frame pixels; named by it, as
// "70px"), one grain image (pi (D_mean / 2 / pixel_D)^2 pixels), and the tunnel's 70 scaled by
// frame area (video_bursts.hpp).
std::vector<InstrumentRule> instrument_rules(const std::vector<double>& jumps, std::size_t pixels, double pixel_D);

}  // namespace saltation::cases
