// The series' side of the pipeline (video_bursts.hpp): the tunnel's burst rule and its outputs.
#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "video_bursts.hpp"

namespace saltation::video {

std::vector<double> changes(const std::vector<double>& white) {
  std::vector<double> c(white.size());
  for (std::size_t k = 0; k < white.size(); ++k) c[k] = white[k] - (k > 0 ? white[k - 1] : 0.0);
  return c;
}

std::vector<Burst> tunnel_bursts(const std::vector<double>& white, double jump_pixels, double sample_s,
                                 std::size_t merge_gap) {
  const std::vector<double> c = changes(white);
  std::vector<Burst> bursts;
  const std::size_t n = white.size();
  std::size_t k = 0;
  while (k < n) {
    if (!(std::abs(c[k]) > jump_pixels)) {
      ++k;
      continue;
    }
    Burst b;
    b.start = b.end = k;
    // The run of active samples, across at most merge_gap quiet ones at a time.
    for (std::size_t next = k + 1; next < n && next <= b.end + merge_gap + 1; ++next)
      if (std::abs(c[next]) > jump_pixels) b.end = next;
    for (std::size_t i = b.start; i <= b.end; ++i) b.size += white[i] * sample_s, b.peak = std::max(b.peak, white[i]);
    b.complete = b.start > 0 && b.end + 1 < n;
    bursts.push_back(b);
    k = b.end + 1;
  }
  return bursts;
}

BurstSummary summarise(const std::vector<Burst>& bursts, std::size_t samples, double sample_s) {
  BurstSummary s;
  s.bursts = bursts.size();
  double size_sum = 0.0, wait_sum = 0.0, active = 0.0;
  for (std::size_t i = 0; i < bursts.size(); ++i) {
    const Burst& b = bursts[i];
    active += static_cast<double>(b.end - b.start + 1);
    if (b.complete) ++s.complete, size_sum += b.size;
    // Both ends of a wait lie inside the series (a burst's end, the next one's start), whether or
    // not the bursts around it are complete.
    if (i + 1 < bursts.size()) ++s.waits, wait_sum += static_cast<double>(bursts[i + 1].start - b.end) * sample_s;
  }
  s.active_fraction = samples ? active / static_cast<double>(samples) : 0.0;
  if (s.complete) s.mean_size = size_sum / static_cast<double>(s.complete), s.size_rate = s.mean_size > 0 ? 1.0 / s.mean_size : 0.0;
  if (s.waits) s.mean_wait_s = wait_sum / static_cast<double>(s.waits), s.wait_rate = s.mean_wait_s > 0 ? 1.0 / s.mean_wait_s : 0.0;
  return s;
}

void write_series(const std::filesystem::path& file, const WhiteSeries& series, const std::vector<Burst>& bursts,
                  double jump_pixels, double sample_s, const std::string& comments) {
  std::vector<long> in_burst(series.white.size(), -1);
  for (std::size_t i = 0; i < bursts.size(); ++i)
    for (std::size_t k = bursts[i].start; k <= bursts[i].end; ++k) in_burst[k] = static_cast<long>(i);
  const std::vector<double> c = changes(series.white);
  AtomicTextFile out(file);
  out.stream().precision(10);
  out.stream() << comments << "sample\tt_s\twhite_pixels\tchange\tactive\tburst\tfile\n";
  for (std::size_t k = 0; k < series.white.size(); ++k)
    out.stream() << k << '\t' << static_cast<double>(k) * sample_s << '\t' << series.white[k] << '\t' << c[k] << '\t'
                 << (std::abs(c[k]) > jump_pixels ? 1 : 0) << '\t' << in_burst[k] << '\t'
                 << (k < series.files.size() ? series.files[k].filename().string() : std::string("-")) << '\n';
  out.commit();
}

void write_bursts(const std::filesystem::path& file, const std::vector<Burst>& bursts, double sample_s,
                  const std::string& comments) {
  AtomicTextFile out(file);
  out.stream().precision(10);
  out.stream() << comments
               << "burst\tstart_sample\tend_sample\tstart_s\tend_s\tduration_s\tsize_pixel_s\tpeak_pixels\twait_to_next_s\t"
                  "start_to_next_start_s\tcomplete\n";
  for (std::size_t i = 0; i < bursts.size(); ++i) {
    const Burst& b = bursts[i];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double wait = i + 1 < bursts.size() ? static_cast<double>(bursts[i + 1].start - b.end) * sample_s : nan;
    const double cycle = i + 1 < bursts.size() ? static_cast<double>(bursts[i + 1].start - b.start) * sample_s : nan;
    out.stream() << i << '\t' << b.start << '\t' << b.end << '\t' << static_cast<double>(b.start) * sample_s << '\t'
                 << static_cast<double>(b.end) * sample_s << '\t' << static_cast<double>(b.end - b.start + 1) * sample_s
                 << '\t' << b.size << '\t' << b.peak << '\t' << wait << '\t' << cycle << '\t' << (b.complete ? 1 : 0)
                 << '\n';
  }
  out.commit();
}

}  // namespace saltation::video
