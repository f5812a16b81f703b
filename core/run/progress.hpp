// Progress of a long run on stderr: fraction done, speed in particle-steps per second and the
// time left, one line every few seconds of wall time (log-friendly: no carriage returns).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace saltation {

class Progress {
 public:
  Progress(std::string label, double total, bool enabled, double interval_s = 5.0);
  // `done` in the same unit as `total`; `particle_steps` since start.
  void update(double done, std::uint64_t particle_steps);
  void finish(std::uint64_t particle_steps);
  double elapsed_s() const;

 private:
  std::string label_;
  double total_;
  bool enabled_;
  double interval_s_;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);  // h:mm:ss

}  // namespace saltation
