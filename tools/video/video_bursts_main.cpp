// video_bursts: the wind tunnel's video pipeline (video_bursts.hpp) on a directory or pattern of
// frames: white pixels per frame, the bursts by the tunnel's rule, both as TSV, and a summary.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <sstream>

#include "exit_codes.hpp"
#include "video_bursts.hpp"

int main(int argc, char** argv) {
  using namespace saltation;
  using namespace saltation::video;
  CLI::App app{
      "video_bursts: the wind tunnel's burst measurement (thesis ch. 3, 5; Sci. Rep. 5, 11109) on video frames. "
      "Frames to grey (MATLAB's rgb2gray), binary at --threshold (im2bw: white above it), white pixels per frame "
      "(one frame per --sample-s), a burst from the first to the last of consecutive samples whose count changes "
      "by more than --jump pixels; size = the count's integral over the burst (pixels x s). The choices the "
      "sources leave open: tools/video/video_bursts.hpp."};
  std::string frames, out = "bursts.tsv", series_out;
  PipelineSettings p;
  app.add_option("frames", frames, "a directory of frames (.png, .pgm, .ppm) or a pattern, e.g. 'video/img-*.png'")->required();
  app.add_option("--threshold", p.threshold, "im2bw's level on [0, 1): white where grey > level x the maximum (default 0.06)");
  app.add_option("--sample-s", p.sample_s, "time between frames, s (default 0.04: every second frame of 50 fps)");
  app.add_option("--jump", p.jump, "the change of the white-pixel count between samples that starts or ends a burst, in "
                                   "pixels of a frame of --jump-frame-pixels (default 70, the tunnel's)");
  app.add_option("--jump-frame-pixels", p.jump_frame_pixels,
                 "the frame --jump is counted in (default 2073600 = 1920 x 1080, the tunnel's 2-megapixel camera); the "
                 "jump is scaled by this frame's area over it; 0: --jump in this frame's pixels");
  app.add_option("--merge-gap", p.merge_gap, "quiet samples a burst may hold (default 0: the letter of the rule)");
  app.add_option("--out", out, "the bursts' table (default bursts.tsv)");
  app.add_option("--series", series_out, "the per-sample table (default: --out with .series.tsv for .tsv)");
  app.footer(exit_codes_help(false));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? exit_code::ok : exit_code::bad_input;
  }
  if (series_out.empty()) {
    series_out = out;
    if (series_out.ends_with(".tsv")) series_out.resize(series_out.size() - 4);
    series_out += ".series.tsv";
  }
  try {
    p.validate();
    const WhiteSeries series = count_white(frame_files(frames), p.threshold);
    const double jump = p.jump_pixels(series.width * series.height);
    const std::vector<Burst> bursts = tunnel_bursts(series.white, jump, p.sample_s, p.merge_gap);
    const BurstSummary s = summarise(bursts, series.white.size(), p.sample_s);
    std::ostringstream c;
    c.precision(6);
    c << "# video_bursts " << frames << ": " << series.white.size() << " frames of " << series.width << " x " << series.height
      << " pixels, " << p.sample_s << " s apart\n"
      << "# threshold " << p.threshold << " (white: grey > " << p.threshold << " x maximum); jump ";
    if (p.jump_frame_pixels > 0)
      c << p.jump << " px of a " << p.jump_frame_pixels << "-pixel frame = " << jump << " px of these frames";
    else
      c << jump << " px of these frames (not scaled)";
    c << "; merge_gap " << p.merge_gap << "\n"
      << "# bursts " << s.bursts << " (" << s.complete << " complete), in bursts " << s.active_fraction
      << " of the samples; mean size " << s.mean_size << " pixel s, mean wait " << s.mean_wait_s << " s (" << s.waits
      << " waits)\n"
      << "# size = sum over the burst's samples of white_pixels x sample_s; wait = next start - this end; complete = 0: "
         "at the series' first or last sample\n";
    write_series(series_out, series, bursts, jump, p.sample_s, c.str());
    write_bursts(out, bursts, p.sample_s, c.str());
    std::cout << c.str().substr(0, c.str().find("# size")) << "# exponential rates (1/mean, maximum likelihood): size "
              << s.size_rate << " per pixel s (" << s.complete << " bursts), wait " << s.wait_rate << " per s (" << s.waits
              << " waits)\n# wrote " << out << " and " << series_out << "\n";
    return exit_code::ok;
  } catch (const std::bad_alloc&) {
    std::cerr << "video_bursts: error: out of memory\n";
    return exit_code::internal_error;
  } catch (const std::exception& e) {
    std::cerr << "video_bursts: error: " << e.what() << "\n";
    return exit_code_for(e);
  }
}
