// The reference checker of the cases (cases/common/checks.hpp) must be able to fail: a value just
// outside its tolerance, a NaN and a quantity the case did not produce are misses.
#include <gtest/gtest.h>

#include <cmath>

#include "common/checks.hpp"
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

}  // namespace
}  // namespace saltation::cases
