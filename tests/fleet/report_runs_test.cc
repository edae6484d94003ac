#include "odocal/fleet/report_runs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

using testing::SimulateSquare;

// Odometry of the true robot re-integrated from noise-free counts ends where
// the simulator put the measured end, up to rounding of the counts.
constexpr double kEndTolerance_m = 1e-3;

std::vector<Pose2> Line(size_t count) {
  std::vector<Pose2> poses(count);
  for (size_t i = 0; i < count; ++i) poses[i].x_m = static_cast<double>(i);
  return poses;
}

TEST(Downsample, KeepsEveryStrideThPoseAndTheLast) {
  EXPECT_TRUE(Downsample({}).empty());
  EXPECT_EQ(Downsample(Line(400)).size(), 400u);  // Stride 1.
  // 1000 poses: stride ceil(1000 / 400) = 3, indices 0, 3, ..., 999.
  const std::vector<Point> points = Downsample(Line(1000));
  ASSERT_EQ(points.size(), 334u);
  EXPECT_EQ(points.back().x_m, 999.0);
  // 402 poses: stride 2, indices 0 ... 400 and the last one, 401.
  const std::vector<Point> odd = Downsample(Line(402));
  ASSERT_EQ(odd.size(), 202u);
  EXPECT_EQ(odd[odd.size() - 2].x_m, 400.0);
  EXPECT_EQ(odd.back().x_m, 401.0);
}

TEST(Downsample, SkipsNonFinitePoses) {
  std::vector<Pose2> poses = Line(3);
  poses[1].y_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(Downsample(poses).size(), 2u);
}

TEST(MakeRunPlot, ReturnErrorsAreMeasuredEndMinusOdometryEnd) {
  // The nominal robot is the true one: no systematic error, eps ~ 0.
  const Dataset dataset = SimulateSquare(1.0, 1.0, 1.0, 1);
  ASSERT_FALSE(dataset.runs.empty());
  const DatasetRun& run = dataset.runs[0];
  const RunPlot plot = MakeRunPlot(run, run.encoders, dataset.robot, nullptr);
  EXPECT_EQ(plot.id, run.id);
  ASSERT_TRUE(plot.has_end);
  EXPECT_EQ(plot.end.x_m, run.end.x_m);
  ASSERT_TRUE(plot.has_errors);
  EXPECT_NEAR(plot.error_before.x_m, 0.0, kEndTolerance_m);
  EXPECT_NEAR(plot.error_before.y_m, 0.0, kEndTolerance_m);
  EXPECT_TRUE(plot.corrected.empty());  // No corrected robot.
  EXPECT_EQ(plot.error_after.x_m, plot.error_before.x_m);
  EXPECT_FALSE(plot.nominal.empty());
}

TEST(MakeRunPlot, AWrongNominalWheelbaseShowsAsAReturnErrorTheTruthRemoves) {
  // Truth E_b = 1.02: odometry with b_n over-turns each corner; the run
  // with the true wheelbase (the "corrected" robot) closes the square.
  const Dataset dataset = SimulateSquare(1.0, 1.02, 1.0, 1);
  RobotParams truth = dataset.robot;
  truth.wheelbase_m *= 1.02;
  const RunPlot plot = MakeRunPlot(
      dataset.runs[0], dataset.runs[0].encoders, dataset.robot, &truth);
  ASSERT_TRUE(plot.has_errors);
  EXPECT_GT(std::hypot(plot.error_before.x_m, plot.error_before.y_m),
            10.0 * kEndTolerance_m);
  EXPECT_NEAR(plot.error_after.x_m, 0.0, kEndTolerance_m);
  EXPECT_NEAR(plot.error_after.y_m, 0.0, kEndTolerance_m);
  EXPECT_FALSE(plot.corrected.empty());
}

TEST(GroupRuns, GroupsRunsByDirectionALoglessOneWithItsCommandedSquare) {
  Dataset dataset = SimulateSquare(1.0, 1.0, 1.0, 2);
  dataset.runs[0].encoders.clear();  // A CW run without a log.
  CalibrationResult result;          // No estimates, no return errors.
  const RunGroups groups = GroupRuns(dataset, result, "");
  ASSERT_EQ(groups.cw.runs.size(), 2u);
  EXPECT_EQ(groups.ccw.runs.size(), 2u);
  EXPECT_TRUE(groups.trajectories.runs.empty());
  // The commanded 1 m square: its nominal odometry spans 1 m in x.
  double max_x_m = 0.0;
  for (const Point& p : groups.cw.runs[0].nominal) {
    max_x_m = std::max(max_x_m, p.x_m);
  }
  EXPECT_NEAR(max_x_m, 1.0, kEndTolerance_m);
  EXPECT_TRUE(groups.cw.errors.empty());  // Not in the result: not drawn.
  // Without a side no square can be commanded: nothing to draw.
  for (DatasetRun& run : dataset.runs) run.encoders.clear();
  dataset.side_m = 0.0;
  EXPECT_TRUE(GroupRuns(dataset, result, "").empty());
}

TEST(GroupRuns, SquareErrorsAndCentresAreTheResultsOwn) {
  const Dataset dataset = SimulateSquare(2.0, 0.99, 1.01, 3);
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  const RunGroups groups = GroupRuns(dataset, result, "umbmark");
  const ReturnErrors* after = result.ReturnErrorsAfter("umbmark");
  ASSERT_NE(after, nullptr);
  ASSERT_TRUE(result.return_errors.has_value());
  std::vector<ErrorPoint> points = groups.cw.errors;
  points.insert(
      points.end(), groups.ccw.errors.begin(), groups.ccw.errors.end());
  ASSERT_EQ(points.size(), result.return_errors->runs.size());
  for (const ErrorPoint& point : points) {
    bool found = false;
    for (size_t i = 0; i < result.return_errors->runs.size(); ++i) {
      const RunReturnError& run = result.return_errors->runs[i];
      if (run.id != point.id) continue;
      found = true;
      EXPECT_EQ(point.before.x_m, run.x_m);
      EXPECT_EQ(point.before.y_m, run.y_m);
      ASSERT_TRUE(point.has_after);
      EXPECT_EQ(point.after.x_m, after->runs[i].x_m);
      EXPECT_EQ(point.after.y_m, after->runs[i].y_m);
    }
    EXPECT_TRUE(found) << point.id;
  }
  const MethodEstimate& umbmark = *result.Find("umbmark");
  EXPECT_EQ(groups.cw.centres.before.x_m, result.before->cw.x_m);
  EXPECT_EQ(groups.ccw.centres.after.y_m, umbmark.after->ccw.y_m);
  EXPECT_TRUE(groups.cw.centres.has_after);
  // Without a method: the errors before only.
  const RunGroups nominal = GroupRuns(dataset, result, "");
  EXPECT_FALSE(nominal.cw.centres.has_after);
  EXPECT_FALSE(nominal.cw.errors.at(0).has_after);
  EXPECT_TRUE(nominal.cw.runs.at(0).corrected.empty());
}

}  // namespace
}  // namespace odocal::internal
