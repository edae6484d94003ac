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

TEST(FormatFloat, WithDigitsKeepsTrailingZerosAndAPoint) {
  EXPECT_EQ(FormatFloat(0.99, 6), "0.990000");
  EXPECT_EQ(FormatFloat(1.0, 9), "1.00000000");
  EXPECT_EQ(FormatFloat(1.0051696085779263, 9), "1.00516961");
  EXPECT_EQ(FormatFloat(0.98751152896031724, 6), "0.987512");
  EXPECT_EQ(FormatFloat(0.0, 6), "0.0");
}

TEST(FormatSignificant, WritesPrintfPercentG) {
  EXPECT_EQ(FormatSignificant(1.234e-4, 2), "0.00012");
  EXPECT_EQ(FormatSignificant(5.6e-6, 2), "5.6e-06");
  EXPECT_EQ(FormatSignificant(7.0e-5, 2), "7e-05");
}

TEST(PrintableText, ControlCharactersAndLineBreaksBecomeVisibleEscapes) {
  EXPECT_EQ(PrintableText("run-01"), "run-01");
  EXPECT_EQ(PrintableText("caf\xc3\xa9 \xe2\x9c\x93"),
            "caf\xc3\xa9 \xe2\x9c\x93");
  EXPECT_EQ(PrintableText("\x1b[2J\x1b]0;x\x07"), "\\x1b[2J\\x1b]0;x\\x07");
  EXPECT_EQ(PrintableText("a\nb\rc\td\x7f"), "a\\x0ab\\x0dc\\x09d\\x7f");
  EXPECT_EQ(PrintableText(std::string("nul\0!", 5)), "nul\\x00!");
  // C1 controls (CSI U+009B, NEL U+0085) and the separators U+2028/9.
  EXPECT_EQ(PrintableText("\xc2\x9b"
                          "31m \xc2\x85 \xe2\x80\xa8 \xe2\x80\xa9"),
            "\\u009b31m \\u0085 \\u2028 \\u2029");
  // Invalid UTF-8: a raw 0x9B (CSI in 8-bit terminals), a truncated
  // sequence, an overlong '/', a surrogate: one U+FFFD per maximal subpart.
  EXPECT_EQ(PrintableText("\x9b"
                          "1m"),
            "\xef\xbf\xbd"
            "1m");
  EXPECT_EQ(PrintableText("a\xe2\x82"), "a\xef\xbf\xbd");
  EXPECT_EQ(PrintableText("\xc0\xaf"), "\xef\xbf\xbd\xef\xbf\xbd");
  EXPECT_EQ(PrintableText("\xed\xa0\x80"),
            "\xef\xbf\xbd\xef\xbf\xbd\xef\xbf\xbd");
}

}  // namespace
}  // namespace odocal::internal
