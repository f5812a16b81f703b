// FNV-1a, the 64-bit hash used for file names, fingerprints and state checksums: short, fast
// enough for a few megabytes, and the same on every machine (no seed, no pointer values).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace saltation {

class Fnv1a {
 public:
  Fnv1a() = default;
  // Continues a hash from its value (a file's checksum carried through a checkpoint).
  explicit Fnv1a(std::uint64_t value) : hash_(value) {}
  void add(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) hash_ = (hash_ ^ p[k]) * 1099511628211ull;
  }
  void add(std::string_view text) { add(text.data(), text.size()); }
  // A double by its bit pattern, 8 bytes at once: equal checksums mean bit-equal values.
  void add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    hash_ = (hash_ ^ bits) * 1099511628211ull;
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 1469598103934665603ull;
};

}  // namespace saltation
