#include "odocal/fleet/report_panels.h"

#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

bool Contains(const SvgWriter& svg, const std::string& text) {
  return svg.svg().find(text) != std::string::npos;
}

size_t Count(const SvgWriter& svg, const std::string& text) {
  size_t count = 0;
  for (size_t p = svg.svg().find(text); p != std::string::npos;
       p = svg.svg().find(text, p + 1)) {
    ++count;
  }
  return count;
}

TEST(DrawScatterPanel, WritesTheCentresDistancesWithSixDecimals) {
  RunGroup group{Direction::kCw, "cw", "CW", {}, {}, {}};
  group.errors.push_back({"cw-01", {0.02, 0.05}, true, {0.001, -0.004}});
  group.errors.push_back({"cw-02", {0.04, 0.03}, true, {0.005, -0.004}});
  // (0.03, 0.04): r_cg = 0.05 m; (0.003, -0.004): r_cg = 0.005 m.
  group.centres = {true, {0.03, 0.04}, true, {0.003, -0.004}};
  SvgWriter svg;
  DrawScatterPanel(group, 0.0, 0.0, &svg);
  EXPECT_TRUE(Contains(svg, "<g id=\"scatter-cw\" class=\"panel\">"));
  EXPECT_TRUE(Contains(svg, ">before: r_cg = 0.050000 m</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">after: r_cg = 0.005000 m</text>")) << svg.svg();
  group.centres.has_after = false;
  SvgWriter nominal_only;
  DrawScatterPanel(group, 0.0, 0.0, &nominal_only);
  EXPECT_FALSE(Contains(nominal_only, "after: r_cg"));
}

TEST(DrawScatterPanel, EveryPointCarriesItsRunIdAndAnOutlierItsLabel) {
  RunGroup group{Direction::kCcw, "ccw", "CCW", {}, {}, {}};
  // Three runs within 0.1 mm of each other and one 10 cm away. On a panel
  // of ~0.11 m across 320 px, the cluster's points lie < 1 px apart: one
  // label for the cluster, and the outlier's own.
  group.errors.push_back({"ccw-01", {0.0100, 0.0200}, false, {}});
  group.errors.push_back({"ccw-02", {0.0101, 0.0200}, false, {}});
  group.errors.push_back({"ccw-03", {0.0100, 0.0201}, false, {}});
  group.errors.push_back({"ccw-04", {0.1100, 0.0200}, false, {}});
  group.centres = {true, {0.035, 0.02}, false, {}};
  SvgWriter svg;
  DrawScatterPanel(group, 0.0, 0.0, &svg);
  for (const char* id : {"ccw-01", "ccw-02", "ccw-03", "ccw-04"}) {
    EXPECT_TRUE(Contains(svg, std::string("<title>") + id + ": before: eps"))
        << id;
  }
  size_t labels = 0;
  for (const char* id : {"ccw-01", "ccw-02", "ccw-03", "ccw-04"}) {
    labels += Count(svg, std::string(">") + id + "</text>");
  }
  EXPECT_EQ(labels, 2u) << svg.svg();
  // The outlier is at the right edge: its label is right-aligned left of it.
  EXPECT_TRUE(Contains(svg, "text-anchor=\"end\">ccw-04</text>")) << svg.svg();
}

TEST(DrawScatterPanel, ControlCharactersInARunIdAreShownNotWritten) {
  RunGroup group{Direction::kCw, "cw", "CW", {}, {}, {}};
  group.errors.push_back({"r\x1b[31m1", {0.01, 0.02}, false, {}});
  group.centres = {true, {0.01, 0.02}, false, {}};
  SvgWriter svg;
  DrawScatterPanel(group, 0.0, 0.0, &svg);
  EXPECT_FALSE(Contains(svg, "\x1b"));
  EXPECT_TRUE(Contains(svg, ">r\\x1b[31m1</text>")) << svg.svg();
}

TEST(DrawPathsPanel, AnEmptyGroupSaysSo) {
  const RunGroup group{Direction::kCcw, "ccw", "CCW", {}, {}, {}};
  SvgWriter svg;
  DrawPathsPanel(group, 400.0, 50.0, true, &svg);
  EXPECT_TRUE(Contains(svg, "<g id=\"paths-ccw\" class=\"panel\">"));
  EXPECT_TRUE(Contains(svg, ">no CCW runs</text>"));
}

TEST(DrawPathsPanel, EveryPathCarriesItsRunId) {
  RunGroup group{Direction::kCw, "cw", "CW", {}, {}, {}};
  RunPlot run;
  run.id = "cw-07";
  run.nominal = {{0.0, 0.0}, {1.0, 0.0}};
  run.corrected = {{0.0, 0.0}, {1.0, -0.1}};
  run.truth = {{0.0, 0.0}, {1.0, -0.2}};
  group.runs.push_back(run);
  SvgWriter svg;
  DrawPathsPanel(group, 0.0, 0.0, true, &svg);
  EXPECT_TRUE(Contains(svg, "<title>cw-07: odometry, nominal parameters"));
  EXPECT_TRUE(Contains(svg, "<title>cw-07: odometry, corrected</title>"));
  EXPECT_TRUE(Contains(svg, "<title>cw-07: ground truth</title>"));
}

}  // namespace
}  // namespace odocal::internal
