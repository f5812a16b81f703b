// The reference checker of the cases (cases/common/checks.hpp) must be able to fail: a value just
// outside its tolerance, a NaN and a quantity the case did not produce are misses.
#include <gtest/gtest.h>

#include <cmath>

#include "common/checks.hpp"
#include "common/fit.hpp"
#include "support/files.hpp"
#include "support/temp_dir.hpp"

namespace saltation::cases {
namespace {

TEST(Checks, PassWithinToleranceMissOutsideAndWhenAbsent) {
  const std::vector<Reference> refs = {{"a", "fig. 1", 1.0, 0.1, ""}, {"b", "fig. 2", 2.0, 0.0, ""},
                                       {"c", "fig. 3", 3.0, 1.0, ""}, {"d", "fig. 4", 4.0, 1.0, ""}};
  const auto checks = compare(refs, {{"a", 1.0999}, {"b", 2.0}, {"c", NAN}});
  ASSERT_EQ(checks.size(), 4u);
  EXPECT_TRUE(checks[0].pass());   // inside by 1e-4
  EXPECT_TRUE(checks[1].pass());   // exact, zero tolerance
  EXPECT_FALSE(checks[2].pass());  // NaN is never a pass
  EXPECT_FALSE(checks[3].pass());  // not produced at all
  EXPECT_FALSE(compare(refs, {{"a", 1.1001}})[0].pass());  // outside by 1e-4
}

TEST(Checks, ReferenceTableRoundTripAndBadRowsNameTheLine) {
  test::TempDir tmp;
  test::write_text(tmp.path() / "ok.tsv", "# comment\ntheta_c\tfig. 4.5\t0.048\t0.005\twhy\n");
  const auto refs = read_references(tmp.path() / "ok.tsv");
  ASSERT_EQ(refs.size(), 1u);
  EXPECT_EQ(refs[0].quantity, "theta_c");
  EXPECT_DOUBLE_EQ(refs[0].value, 0.048);
  test::write_text(tmp.path() / "bad.tsv", "# comment\ntheta_c\tfig. 4.5\tabc\t0.005\n");
  try {
    read_references(tmp.path() / "bad.tsv");
    FAIL() << "a non-number was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tsv:2"), std::string::npos) << e.what();
  }
}

// The straight-line fit behind "the momentum peak grows with theta": points on y = 2 + 3x with
// residuals +-0.1 placed symmetrically, so that the line is exactly y = 2 + 3x and the slope's
// error follows by hand: s^2 = 0.04 / (4 - 2), var(slope) = s^2 / sum (x - 1.5)^2 = 0.02 / 5.
// 1e-12: a handful of roundings of numbers of order 1.
TEST(Fit, LineSlopeAndItsErrorFromTheScatter) {
  const LineFit f = fit_line({0, 1, 2, 3}, {2.1, 4.9, 7.9, 11.1});
  EXPECT_NEAR(f.slope, 3.0, 1e-12);
  EXPECT_NEAR(f.intercept, 2.0, 1e-12);
  EXPECT_NEAR(f.slope_error, std::sqrt(0.004), 1e-12);
  EXPECT_THROW(fit_line({0, 1}, {0, 1}), std::runtime_error);
}

}  // namespace
}  // namespace saltation::cases
