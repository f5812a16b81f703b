// The one form of a bad-parameter error: "key = value is out of range: range".
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace saltation {

// Throws std::invalid_argument naming the key, its value and the valid range unless `ok`.
inline void require(bool ok, const std::string& key, double value, const std::string& range) {
  if (ok) return;
  std::ostringstream msg;
  msg << key << " = " << value << " is out of range: " << range;
  throw std::invalid_argument(msg.str());
}

}  // namespace saltation
