// Tests of the text table, the warnings and the SVG report
// (src/odocal/design/design_report.cc), on a result written by hand.
#include <string>
#include <vector>

#include "design/hand_made_result.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/track_design.h"

namespace odocal {
namespace {

using testing::HandMadeResult;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  size_t start = 0;
  for (size_t end; (end = text.find('\n', start)) != std::string::npos;
       start = end + 1) {
    lines.push_back(text.substr(start, end - start));
  }
  return lines;
}

TEST(FormatDesignTable, OneLinePerSideMethodAndTheRecommendation) {
  const std::string table = FormatDesignTable(HandMadeResult());
  ASSERT_EQ(table.back(), '\n');
  const std::vector<std::string> lines = Lines(table);
  ASSERT_EQ(lines.size(), 7u);
  EXPECT_THAT(lines[0], StartsWith("side_m   method"));
  EXPECT_THAT(lines[0], HasSubstr("E_b_rmse"));
  EXPECT_THAT(lines[0], HasSubstr("validation_m  failed"));
  // %-8g side, %-11s name, %10.3e stds.
  EXPECT_THAT(lines[1], StartsWith("2        crlb "));
  EXPECT_THAT(lines[1], HasSubstr(" 1.000e-03  2.000e-03"));
  // %10.3e RMSEs, %10.2e biases, %12.4f validation, %7d failures.
  EXPECT_THAT(lines[2], StartsWith("2        umbmark "));
  EXPECT_THAT(lines[2],
              HasSubstr(" 1.000e-02  2.000e-02  -1.00e-03   2.00e-03       "
                        "0.3000       1"));
  // No statistics: dashes, and the failure count.
  EXPECT_THAT(lines[3], StartsWith("2        refined "));
  EXPECT_THAT(lines[3],
              HasSubstr("         -          -          -          -"));
  EXPECT_THAT(lines[3], ::testing::EndsWith("      4"));
  EXPECT_EQ(lines[4],
            "uncalibrated validation error on the 4 m square: 0.3750 m "
            "(CW 0.5000, CCW 0.2500)");
  EXPECT_EQ(lines[5], "recommended side:");
  EXPECT_EQ(lines[6], "  umbmark     2 m");
}

TEST(DesignFailureWarnings, NamesEveryFailingMethodAndItsFirstMessage) {
  const std::vector<std::string> warnings =
      DesignFailureWarnings(HandMadeResult());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0],
            "umbmark failed in 1 of 4 trials at side 2 m "
            "(first: umbmark: degenerate)");
  EXPECT_EQ(warnings[1],
            "refined failed in 4 of 4 trials at side 2 m "
            "(first: refined: no convergence)");
}

TEST(DesignReportSvg, PlotsEveryMethodTheBoundAndTheUncalibratedError) {
  const std::string svg = DesignReportSvg(HandMadeResult());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_THAT(svg, HasSubstr("4 trials per side"));
  EXPECT_THAT(svg, HasSubstr("Validation error on the 4 m square"));
  EXPECT_THAT(svg, HasSubstr("E_b RMSE (dashed: Cramer-Rao bound)"));
  EXPECT_THAT(svg, HasSubstr("E_d RMSE (dashed: Cramer-Rao bound)"));
  for (const char* name : {"umbmark", "refined", "CRLB", "uncalibrated"}) {
    EXPECT_THAT(svg, HasSubstr(name));
  }
}

TEST(DesignReportSvg, ToleratesASideWithoutStats) {
  DesignResult result = HandMadeResult();
  result.sides[0].methods.clear();
  EXPECT_THAT(DesignReportSvg(result), HasSubstr("</svg>"));
}

}  // namespace
}  // namespace odocal
