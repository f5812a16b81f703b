// Turning an interval in seconds into a whole number of time steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace saltation {

// The nearest whole number of steps of dt_s in `seconds`, at least one.
inline std::uint64_t steps_in(double seconds, double dt_s) {
  return std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::llround(seconds / dt_s)));
}

}  // namespace saltation
