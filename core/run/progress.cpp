#include "progress.hpp"

#include <cmath>
#include <cstdio>

namespace saltation {

std::string format_duration(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  return buf;
}

Progress::Progress(std::string label, double total, bool enabled, double interval_s)
    : label_(std::move(label)), total_(total), enabled_(enabled), interval_s_(interval_s),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double done, std::uint64_t particle_steps) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
  last_ = now;
  const double elapsed = elapsed_s(), fraction = total_ > 0 ? done / total_ : 1.0;
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "[%s] %5.1f%%  %.3g particle-steps/s  elapsed %s  ETA %s\n", label_.c_str(), 100.0 * fraction,
               static_cast<double>(particle_steps) / std::max(elapsed, 1e-9), format_duration(elapsed).c_str(),
               format_duration(eta).c_str());
}

void Progress::finish(std::uint64_t particle_steps) {
  if (!enabled_) return;
  const double elapsed = elapsed_s();
  std::fprintf(stderr, "[%s] done in %s (%.3g particle-steps/s)\n", label_.c_str(), format_duration(elapsed).c_str(),
               static_cast<double>(particle_steps) / std::max(elapsed, 1e-9));
}

}  // namespace saltation
