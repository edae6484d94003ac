#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/odometry.h"
#include "test_util/commanded.h"

namespace odocal {
namespace {

// Hand-derived for the paper's robot (D = 0.150 m, b = 0.385 m, 10000
// counts/rev): a 4 m side is 4e4/(0.15 pi) = 84882.6363 counts; a 90-degree
// turn moves each wheel (pi/2)(b/2) = b/(4 D) cpr = 6416.6667 counts.
TEST(CommandedSquareCounts, SegmentEndCountsOfTheFourMetreCcwSquare) {
  const RobotParams robot = PaperRobot();
  const auto log =
      testing::CommandedCounts(robot, 4.0, Direction::kCcw, 0.2, 0.1);
  // 4 x (200 straight + ceil(0.30238/0.2/0.1) = 16 turn) samples, plus t=0.
  ASSERT_EQ(log.size(), 865u);
  const double side = 84882.6363156775, turn = 6416.666666666667;
  // Segment ends: after straight k and turn k, cumulative rounded targets.
  int index = 0;
  for (int k = 1; k <= 4; ++k) {
    index += 200;
    EXPECT_EQ(log[index].left_ticks, std::llround(k * side - (k - 1) * turn))
        << k;
    EXPECT_EQ(log[index].right_ticks, std::llround(k * side + (k - 1) * turn))
        << k;
    index += 16;
    EXPECT_EQ(log[index].left_ticks, std::llround(k * side - k * turn)) << k;
    EXPECT_EQ(log[index].right_ticks, std::llround(k * side + k * turn)) << k;
  }
  EXPECT_NEAR(log.back().t_s, 86.4, 1e-9);
  // Inside the first straight: N_prev + llround(N * k / K).
  EXPECT_EQ(log[1].left_ticks, std::llround(84883.0 * 1 / 200));
  EXPECT_EQ(log[77].right_ticks, std::llround(84883.0 * 77 / 200));
}

TEST(CommandedSquareCounts, CwSquareTurnsRightAndCloses) {
  const RobotParams robot = PaperRobot();
  for (double side_m : {0.2, 1.0, 4.0, 16.0}) {
    const auto log =
        testing::CommandedCounts(robot, side_m, Direction::kCw, 0.2, 0.1);
    const Pose2 end = IntegrateOdometry(robot, log);
    // Rounding to whole counts leaves at most ~1 count (4.7e-5 m of arc,
    // 1.2e-4 rad of heading) per segment end; over a 16 m side a heading
    // error of 4 x 1.2e-4 rad moves the end by < 1e-2 m. Scale with the side.
    const double tolerance_m = 5e-4 * std::max(1.0, side_m);
    EXPECT_NEAR(end.x_m, 0.0, tolerance_m) << side_m;
    EXPECT_NEAR(end.y_m, 0.0, tolerance_m) << side_m;
    EXPECT_NEAR(end.yaw_rad, -2.0 * M_PI, 1e-3) << side_m;
    // The CW square lies in y <= 0: after the first straight and turn the
    // robot heads -y.
    const auto poses = OdometryTrajectory(robot, log);
    const size_t straight =
        static_cast<size_t>(std::ceil(side_m / 0.02 - 1e-9));
    EXPECT_NEAR(poses[straight].x_m, side_m, 1e-3 * side_m);
    EXPECT_LT(poses[poses.size() / 2].y_m, -0.5 * side_m);
  }
}

TEST(CommandedSquareCounts, RefusesWhatCannotBeDrivenWithOneNamedLine) {
  const RobotParams robot = PaperRobot();
  std::vector<EncoderSample> counts;
  std::string error;
  EXPECT_FALSE(CommandedSquareCounts(
      robot, 1.0, Direction::kNone, 0.2, 0.1, &counts, &error));
  EXPECT_EQ(error, "commanded square: the direction must be cw or ccw");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(CommandedSquareCounts(
        robot, bad, Direction::kCw, 0.2, 0.1, &counts, nullptr));
    EXPECT_FALSE(CommandedSquareCounts(
        robot, 1.0, Direction::kCw, bad, 0.1, &counts, nullptr));
    EXPECT_FALSE(CommandedSquareCounts(
        robot, 1.0, Direction::kCw, 0.2, bad, &counts, nullptr));
  }
  RobotParams broken = robot;
  broken.counts_per_rev = 0.0;
  EXPECT_FALSE(CommandedSquareCounts(
      broken, 1.0, Direction::kCw, 0.2, 0.1, &counts, nullptr));
  EXPECT_TRUE(counts.empty());
}

// A 300 km side at 0.2 m/s and 0.1 s is 6e7 samples on the straights alone:
// refused before anything is allocated, not a bad_alloc.
TEST(CommandedSquareCounts, RefusesASquareBeyondTheSampleBound) {
  std::vector<EncoderSample> counts;
  std::string error;
  EXPECT_FALSE(CommandedSquareCounts(
      PaperRobot(), 3e5, Direction::kCcw, 0.2, 0.1, &counts, &error));
  EXPECT_NE(error.find("more than 50000000 samples"), std::string::npos)
      << error;
  EXPECT_FALSE(CommandedSquareCounts(
      PaperRobot(), 1e300, Direction::kCcw, 0.2, 1e-300, &counts, nullptr));
  // Just below the bound it is driven: 4 x 1e6 samples per straight.
  ASSERT_TRUE(CommandedSquareCounts(
      PaperRobot(), 2e4, Direction::kCcw, 0.2, 0.1, &counts, nullptr));
  EXPECT_EQ(counts.size(), 1u + 4u * (1000000u + 16u));
}

}  // namespace
}  // namespace odocal
