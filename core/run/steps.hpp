// Turning an interval in seconds into a whole number of time steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace saltation {

// The nearest whole number of steps of dt_s in `seconds`, at least one. An interval longer than
// 2^62 steps (no run has that many: io/scene_size.hpp) is that many, never an overflowed integer.
inline std::uint64_t steps_in(double seconds, double dt_s) {
  const double steps = seconds / dt_s;
  if (!(steps < 0x1p62)) return std::uint64_t{1} << 62;
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(steps)));
}

}  // namespace saltation
