#include "odocal/fleet/report_plot_area.h"

#include <cmath>
#include <limits>
#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

constexpr double kPxTolerance = 1e-9;

TEST(NiceStep, RoundsToOneTwoOrFiveTimesAPowerOfTen) {
  EXPECT_DOUBLE_EQ(NiceStep(0.3), 0.2);    // 3 x 0.1 -> 2 x 0.1.
  EXPECT_DOUBLE_EQ(NiceStep(0.07), 0.05);  // 7 x 0.01 -> 5 x 0.01.
  EXPECT_DOUBLE_EQ(NiceStep(0.9), 1.0);    // 9 x 0.1 -> 10 x 0.1.
  EXPECT_DOUBLE_EQ(NiceStep(12.0), 10.0);
}

TEST(Bounds, IgnoresNonFinitePoints) {
  Bounds bounds;
  bounds.Add(std::numeric_limits<double>::quiet_NaN(), 1.0);
  EXPECT_TRUE(bounds.empty);
  bounds.Add(1.0, -2.0);
  bounds.Add(-3.0, 4.0);
  bounds.Add(1.0, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(bounds.empty);
  EXPECT_EQ(bounds.min_x_m, -3.0);
  EXPECT_EQ(bounds.max_x_m, 1.0);
  EXPECT_EQ(bounds.min_y_m, -2.0);
  EXPECT_EQ(bounds.max_y_m, 4.0);
}

TEST(PlotArea, CentresTheBoundsWithOneScaleAndAnEightPercentMargin) {
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  bounds.Add(1.0, 0.5);  // The x range (1 m) sets the scale.
  const PlotArea area(100.0, 50.0, bounds);
  // Half range 0.5 m x 1.08 = 0.54 m either side of (0.5, 0.25):
  // 320 px / 1.08 m.
  const double scale_px_per_m = kReportPlotPx / 1.08;
  EXPECT_NEAR(area.X(0.5), 100.0 + 0.5 * kReportPlotPx, kPxTolerance);
  EXPECT_NEAR(area.Y(0.25), 50.0 + 0.5 * kReportPlotPx, kPxTolerance);
  EXPECT_NEAR(area.X(1.0) - area.X(0.0), scale_px_per_m, kPxTolerance);
  // y up: a larger y is higher on the page (smaller pixel y), same scale.
  EXPECT_NEAR(area.Y(0.0) - area.Y(0.5), 0.5 * scale_px_per_m, kPxTolerance);
}

TEST(PlotArea, CoincidentPointsGetTheMinimumRange) {
  Bounds bounds;
  bounds.Add(2.0, 2.0);
  const PlotArea area(0.0, 0.0, bounds);
  EXPECT_NEAR(area.X(2.0 + kReportMinHalfRangeM) - area.X(2.0),
              0.5 * kReportPlotPx,
              kPxTolerance);
}

TEST(PlotArea, MarksAreSvgElementsAtTheMappedPixels) {
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  bounds.Add(1.0, 1.0);
  const PlotArea area(0.0, 0.0, bounds);
  SvgWriter svg;
  area.Circle({0.5, 0.5}, 3.0, "#123456", true, "", &svg);
  EXPECT_NE(svg.svg().find("<circle cx=\"160.00\" cy=\"160.00\" r=\"3.00\" "
                           "fill=\"#123456\""),
            std::string::npos)
      << svg.svg();
  area.Polyline({{0.5, 0.5}}, "#000000", 1.0, nullptr, "", &svg);
  EXPECT_EQ(svg.svg().find("<polyline"), std::string::npos);  // One point.
  area.Polyline({{0.5, 0.5}, {0.5, 0.5}}, "#000000", 1.0, "5 3", "", &svg);
  EXPECT_NE(svg.svg().find("stroke-dasharray=\"5 3\" "
                           "points=\"160.00,160.00 160.00,160.00\"/>"),
            std::string::npos)
      << svg.svg();
}

TEST(PlotArea, ATitleBecomesTheMarksTooltip) {
  Bounds bounds;
  bounds.Add(0.0, 0.0);
  bounds.Add(1.0, 1.0);
  const PlotArea area(0.0, 0.0, bounds);
  SvgWriter svg;
  area.Circle({0.5, 0.5}, 3.0, "#123456", true, "run <7>", &svg);
  area.Polyline({{0.0, 0.0}, {1.0, 1.0}}, "#000000", 1.0, nullptr, "r2", &svg);
  const std::string& text = svg.svg();
  EXPECT_NE(text.find("stroke-width=\"1.2\">\n<title>run &lt;7&gt;</title>\n"
                      "</circle>\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\">\n<title>r2</title>\n</polyline>\n"),
            std::string::npos)
      << text;
}

TEST(CrossPath, DrawsBothDiagonalsOfTheSquare) {
  EXPECT_EQ(CrossPath(10.0, 20.0, 2.0),
            "M8.00,18.00 L12.00,22.00 M8.00,22.00 L12.00,18.00");
}

}  // namespace
}  // namespace odocal::internal
