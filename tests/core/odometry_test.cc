#include "odocal/odometry.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"

namespace odocal {
namespace {

// A round number of metres per count: D = 1/pi m and 1000 counts per
// revolution give 1 mm of arc per count, b = 0.5 m.
RobotParams MillimetreRobot() {
  RobotParams robot = PaperRobot();
  robot.wheel_diameter_left_m = 1.0 / M_PI;
  robot.wheel_diameter_right_m = 1.0 / M_PI;
  robot.wheelbase_m = 0.5;
  robot.counts_per_rev = 1000.0;
  return robot;
}

// Hand-derived: 2000 counts on both wheels is 2 m straight ahead; then the
// right wheel +785.398 and the left -785.398 counts turn in place by
// dtheta = (d_R - d_L) / b = 1.5708 / 0.5 = pi (to the rounding of counts).
TEST(IntegrateOdometry, StraightThenHalfTurnInPlace) {
  const RobotParams robot = MillimetreRobot();
  const std::vector<EncoderSample> log = {
      {0.0, 0, 0}, {1.0, 1000, 1000}, {2.0, 2000, 2000}, {3.0, 1215, 2785}};
  const Pose2 end = IntegrateOdometry(robot, log);
  EXPECT_NEAR(end.x_m, 2.0, 1e-12);
  EXPECT_NEAR(end.y_m, 0.0, 1e-12);
  // 785 counts: 2 x 0.785 / 0.5 = 3.14 rad, pi - 0.0015926 short of pi.
  EXPECT_NEAR(std::abs(end.yaw_rad), 3.14, 1e-12);
  const std::vector<Pose2> trajectory = OdometryTrajectory(robot, log);
  ASSERT_EQ(trajectory.size(), log.size());
  EXPECT_EQ(trajectory[0].x_m, 0.0);
  EXPECT_NEAR(trajectory[1].x_m, 1.0, 1e-12);
  EXPECT_EQ(trajectory.back().yaw_rad, end.yaw_rad);
  // |ds| per sample: 1, 1, then 0 (a turn in place has no mean arc).
  EXPECT_NEAR(OdometryPathLengthM(robot, log), 2.0, 1e-12);
}

// A quarter circle of radius R = 1 m: outer wheel arc (R + b/2) pi/2, inner
// (R - b/2) pi/2, in one sample; the exact arc ends at (R, R) with yaw pi/2.
TEST(IntegrateOdometry, ExactArcEndsOnTheCircle) {
  const RobotParams robot = MillimetreRobot();
  const double quarter = M_PI / 2;
  const int64_t left = std::llround(1000.0 * (1.0 - 0.25) * quarter);
  const int64_t right = std::llround(1000.0 * (1.0 + 0.25) * quarter);
  const Pose2 end = IntegrateOdometry(robot, {{0.0, 0, 0}, {1.0, left, right}});
  // Rounding to whole counts moves the arc by < 0.5 mm per wheel.
  EXPECT_NEAR(end.x_m, 1.0, 2e-3);
  EXPECT_NEAR(end.y_m, 1.0, 2e-3);
  EXPECT_NEAR(end.yaw_rad, quarter, 2e-3);
  EXPECT_NEAR(end.yaw_rad, double(right - left) * 1e-3 / 0.5, 1e-12);
}

TEST(IntegrateOdometry, EmptyAndSingleSampleLogsStayAtTheOrigin) {
  const RobotParams robot = MillimetreRobot();
  const Pose2 none = IntegrateOdometry(robot, {});
  EXPECT_EQ(none.x_m, 0.0);
  const Pose2 one = IntegrateOdometry(robot, {{0.0, 5, 5}});
  EXPECT_EQ(one.x_m, 0.0);
  EXPECT_EQ(one.yaw_rad, 0.0);
  EXPECT_TRUE(OdometryTrajectory(robot, {}).empty());
}

}  // namespace
}  // namespace odocal
