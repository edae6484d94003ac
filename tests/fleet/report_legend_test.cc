#include "odocal/fleet/report_legend.h"

#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

bool Contains(const SvgWriter& svg, const std::string& text) {
  return svg.svg().find(text) != std::string::npos;
}

TEST(DrawMethodsTable, ListsEveryEstimateTheTruthAndTheStateBefore) {
  CalibrationResult result;
  MethodEstimate umbmark;
  umbmark.method = "umbmark";
  umbmark.e_b = 1.0123456;
  umbmark.e_d = 0.99;
  SystematicErrorMeasure after;
  after.e_max_syst_m = 0.0048571;
  umbmark.after = after;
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
  // E_max,syst with the text table's 6 decimals.
  EXPECT_TRUE(Contains(svg, ">0.123450 m</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">0.004857 m</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">E_max after</text>"));
  // The chosen method is bold.
  EXPECT_TRUE(Contains(svg, "font-weight=\"bold\">umbmark</text>"));
}

TEST(DrawMethodsTable, TrajectoriesShowEsAndTheStdOfTheRefinement) {
  CalibrationResult result;
  result.type = ExperimentType::kTrajectories;
  MethodEstimate refined;
  refined.method = "refined";
  refined.e_b = 1.02;
  refined.e_d = 0.995;
  RefinementRecord record;
  record.result.usable = true;
  record.result.estimated_scale = true;
  record.result.e_s = 1.003;
  record.result.e_b_std = 1.234e-4;
  record.result.e_d_std = 5.6e-6;
  record.result.e_s_std = 7.0e-5;
  refined.refinement = record;
  result.estimates = {refined};
  ASSERT_TRUE(refined.EstimatedScale().has_value());
  SvgWriter svg;
  DrawMethodsTable(result, "refined", 0.0, 0.0, &svg);
  EXPECT_TRUE(Contains(svg, ">E_s</text>")) << svg.svg();
  EXPECT_FALSE(Contains(svg, ">E_max after</text>"));
  EXPECT_TRUE(Contains(svg, ">1.003000</text>")) << svg.svg();
  // Two significant digits of each std.
  EXPECT_TRUE(Contains(svg, ">\u00b1 0.00012</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">\u00b1 5.6e-06</text>")) << svg.svg();
  EXPECT_TRUE(Contains(svg, ">\u00b1 7e-05</text>")) << svg.svg();
}

TEST(DrawLegend, NamesTheMethodTheSourceAndTheMeasures) {
  CalibrationResult result;
  result.side_m = 4.0;
  result.num_cw = 5;
  result.num_ccw = 5;
  SvgWriter svg;
  const std::string long_path(60, 'p');
  DrawLegend(
      result, "/data/" + long_path, "", LegendMarks(), 800.0, 50.0, &svg);
  EXPECT_TRUE(Contains(svg, "corrected (no usable method)"));
  EXPECT_TRUE(Contains(svg, ">source: ..." + long_path.substr(11) + "<"))
      << svg.svg();
  EXPECT_TRUE(Contains(svg, "UMBmark square, side 4.000 m: 5 CW + 5 CCW runs"));
}

TEST(DrawLegend, ExplainsOnlyTheMarksThePanelsDrew) {
  CalibrationResult result;
  SvgWriter without;
  DrawLegend(result, "", "umbmark", LegendMarks(), 0.0, 0.0, &without);
  EXPECT_FALSE(Contains(without, "ground truth"));
  EXPECT_FALSE(Contains(without, "measured end pose"));
  EXPECT_FALSE(Contains(without, "return error"));
  LegendMarks marks;
  marks.corrected = marks.truth_paths = marks.ends = marks.errors = true;
  SvgWriter with;
  DrawLegend(result, "", "umbmark", marks, 0.0, 0.0, &with);
  EXPECT_TRUE(Contains(with, ">ground truth</text>"));
  EXPECT_TRUE(Contains(with, ">measured end pose</text>"));
  EXPECT_TRUE(Contains(with, ">return error before / after, run id beside<"));
}

TEST(MarksOf, SeesTruthPathsEndsAndErrors) {
  RunGroups groups;
  EXPECT_FALSE(MarksOf(groups, false).truth_paths);
  RunPlot run;
  run.truth = {{0.0, 0.0}};  // One point: no polyline is drawn.
  run.has_end = true;
  groups.trajectories.runs.push_back(run);
  LegendMarks marks = MarksOf(groups, true);
  EXPECT_FALSE(marks.truth_paths);
  EXPECT_TRUE(marks.ends);
  EXPECT_FALSE(marks.errors);
  EXPECT_TRUE(marks.corrected);
  groups.trajectories.runs[0].truth.push_back({1.0, 0.0});
  groups.cw.errors.push_back({"cw-01", {}, false, {}});
  marks = MarksOf(groups, false);
  EXPECT_TRUE(marks.truth_paths);
  EXPECT_TRUE(marks.errors);
}

}  // namespace
}  // namespace odocal::internal
