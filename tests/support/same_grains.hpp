// Bit-for-bit comparison of two grain states (same seed, resumed runs, stored beds).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "grains.hpp"

namespace saltation::test {

// Every per-grain array equal, element by element; `with_forces` also compares the forces.
inline void expect_same_grains(const Grains& a, const Grains& b, const std::string& what = "",
                               bool with_forces = false) {
  ASSERT_EQ(a.size(), b.size()) << what;
  EXPECT_EQ(a.id, b.id) << what;
  EXPECT_EQ(a.x, b.x) << what;
  EXPECT_EQ(a.y, b.y) << what;
  EXPECT_EQ(a.z, b.z) << what;
  EXPECT_EQ(a.vx, b.vx) << what;
  EXPECT_EQ(a.vy, b.vy) << what;
  EXPECT_EQ(a.vz, b.vz) << what;
  EXPECT_EQ(a.radius, b.radius) << what;
  EXPECT_EQ(a.mass, b.mass) << what;
  if (with_forces) {
    EXPECT_EQ(a.fx, b.fx) << what;
    EXPECT_EQ(a.fy, b.fy) << what;
    EXPECT_EQ(a.fz, b.fz) << what;
  }
}

}  // namespace saltation::test
