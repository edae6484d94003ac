#include "odocal/fleet/report_runs.h"

#include <cmath>
#include <limits>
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
  const RunPlot plot = MakeRunPlot(run, dataset.robot, nullptr);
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
  const RunPlot plot = MakeRunPlot(dataset.runs[0], dataset.robot, &truth);
  ASSERT_TRUE(plot.has_errors);
  EXPECT_GT(std::hypot(plot.error_before.x_m, plot.error_before.y_m),
            10.0 * kEndTolerance_m);
  EXPECT_NEAR(plot.error_after.x_m, 0.0, kEndTolerance_m);
  EXPECT_NEAR(plot.error_after.y_m, 0.0, kEndTolerance_m);
  EXPECT_FALSE(plot.corrected.empty());
}

TEST(GroupRuns, GroupsRunsWithEncoderLogsByDirection) {
  Dataset dataset = SimulateSquare(1.0, 1.0, 1.0, 2);
  dataset.runs[0].encoders.clear();  // A CW run without a log: skipped.
  const RunGroups groups = GroupRuns(dataset, nullptr);
  EXPECT_EQ(groups.cw.runs.size(), 1u);
  EXPECT_EQ(groups.ccw.runs.size(), 2u);
  EXPECT_TRUE(groups.trajectories.runs.empty());
  EXPECT_FALSE(groups.empty());
  for (DatasetRun& run : dataset.runs) run.encoders.clear();
  EXPECT_TRUE(GroupRuns(dataset, nullptr).empty());
}

}  // namespace
}  // namespace odocal::internal
