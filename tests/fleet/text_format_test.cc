#include "odocal/fleet/text_format.h"

#include <cmath>
#include <limits>
#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

TEST(FormatFixed, RoundsToTheGivenDecimalsAsPrintfDoes) {
  EXPECT_EQ(FormatFixed(0.385, 7, "-"), "0.3850000");
  EXPECT_EQ(FormatFixed(1.0 / 3.0, 8, "-"), "0.33333333");
  EXPECT_EQ(FormatFixed(-2.5e-7, 6, "-"), "-0.000000");
  EXPECT_EQ(FormatFixed(0.125, 2, "-"), "0.12");  // 0.125 is exact: to even.
  EXPECT_EQ(FormatFixed(12345.678, 0, "-"), "12346");
}

TEST(FormatFixed, NonFiniteValuesGiveThePlaceholder) {
  EXPECT_EQ(FormatFixed(std::numeric_limits<double>::infinity(), 3, "-"), "-");
  EXPECT_EQ(FormatFixed(std::nan(""), 3, "n/a"), "n/a");
}

TEST(FormatFloat, IntegersGetAPointZeroOthersTheShortestRoundTrip) {
  EXPECT_EQ(FormatFloat(4.0), "4.0");
  EXPECT_EQ(FormatFloat(10000.0), "10000.0");
  EXPECT_EQ(FormatFloat(0.385), "0.385");
  EXPECT_EQ(FormatFloat(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(FormatFloat(1e-7), "1e-07");
  EXPECT_EQ(std::stod(FormatFloat(2.0 / 3.0)), 2.0 / 3.0);
}

}  // namespace
}  // namespace odocal::internal
