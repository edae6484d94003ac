#include "odocal/fleet/report_panels.h"

#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

bool Contains(const SvgWriter& svg, const std::string& text) {
  return svg.svg().find(text) != std::string::npos;
}

RunPlot PlotWithErrors(Point before, Point after) {
  RunPlot run;
  run.has_end = true;
  run.has_errors = true;
  run.error_before = before;
  run.error_after = after;
  return run;
}

TEST(DrawScatterPanel, CentresOfGravityAreTheMeanErrors) {
  RunGroup group{Direction::kCw, "cw", "CW", {}};
  // Means: before (0.03, 0.04) -> r_cg = 0.05 m; after (0.003, -0.004) ->
  // r_cg = 0.005 m.
  group.runs.push_back(PlotWithErrors({0.02, 0.05}, {0.001, -0.004}));
  group.runs.push_back(PlotWithErrors({0.04, 0.03}, {0.005, -0.004}));
  SvgWriter svg;
  DrawScatterPanel(group, 0.0, 0.0, /*has_corrected=*/true, &svg);
  EXPECT_TRUE(Contains(svg, "<g id=\"scatter-cw\" class=\"panel\">"));
  EXPECT_TRUE(Contains(svg, ">before: r_cg = 0.0500 m</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">after: r_cg = 0.0050 m</text>")) << svg.svg();
  SvgWriter nominal_only;
  DrawScatterPanel(group, 0.0, 0.0, /*has_corrected=*/false, &nominal_only);
  EXPECT_FALSE(Contains(nominal_only, "after: r_cg"));
}

TEST(DrawPathsPanel, AnEmptyGroupSaysSo) {
  const RunGroup group{Direction::kCcw, "ccw", "CCW", {}};
  SvgWriter svg;
  DrawPathsPanel(group, 400.0, 50.0, true, &svg);
  EXPECT_TRUE(Contains(svg, "<g id=\"paths-ccw\" class=\"panel\">"));
  EXPECT_TRUE(Contains(svg, ">no CCW runs</text>"));
}

TEST(DrawMethodsTable, ListsEveryEstimateTheTruthAndTheStateBefore) {
  CalibrationResult result;
  MethodEstimate umbmark;
  umbmark.method = "umbmark";
  umbmark.e_b = 1.0123456;
  umbmark.e_d = 0.99;
  MethodEstimate coupled;
  coupled.method = "coupled";
  coupled.usable = false;
  result.estimates = {umbmark, coupled};
  result.has_truth = true;
  result.truth.e_b = 1.01;
  SystematicErrorMeasure before;
  before.e_max_syst_m = 0.12345;
  result.before = before;
  SvgWriter svg;
  DrawMethodsTable(result, "umbmark", 0.0, 0.0, &svg);
  EXPECT_TRUE(Contains(svg, ">1.012346</text>")) << svg.svg();  // 6 decimals.
  EXPECT_TRUE(Contains(svg, ">not usable</text>"));
  EXPECT_TRUE(Contains(svg, ">truth</text>"));
  EXPECT_TRUE(Contains(svg, ">1.010000</text>"));
  EXPECT_TRUE(Contains(svg, ">0.1235 m</text>")) << svg.svg();
  // The chosen method is bold.
  EXPECT_TRUE(Contains(svg, "font-weight=\"bold\">umbmark</text>"));
}

TEST(DrawLegend, NamesTheMethodTheSourceAndTheMeasures) {
  CalibrationResult result;
  result.side_m = 4.0;
  result.num_cw = 5;
  result.num_ccw = 5;
  SvgWriter svg;
  const std::string long_path(60, 'p');
  DrawLegend(result, "/data/" + long_path, "", 800.0, 50.0, &svg);
  EXPECT_TRUE(Contains(svg, "corrected (no usable method)"));
  EXPECT_TRUE(Contains(svg, ">source: ..." + long_path.substr(11) + "<"))
      << svg.svg();
  EXPECT_TRUE(Contains(svg, "UMBmark square, side 4.000 m: 5 CW + 5 CCW runs"));
}

}  // namespace
}  // namespace odocal::internal
