#include "odocal/odometry.h"

#include <cmath>
#include <random>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/odometry_arcs.h"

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

// A random log of 'num_samples' samples: segments of 1 to 400 samples, each
// a straight, a turn in place, an arc or a pause (increments proportional
// within a segment, so that the pass merges them), some with +-2 counts of
// jitter per sample (no merging), and backwards driving.
std::vector<EncoderSample> RandomLog(std::mt19937* rng, int num_samples) {
  std::uniform_int_distribution<int> length(1, 400);
  std::uniform_int_distribution<int> counts(-60, 60);
  std::uniform_int_distribution<int> kind(0, 4);
  std::uniform_int_distribution<int> jitter(-2, 2);
  std::vector<EncoderSample> log = {{0.0, 0, 0}};
  while (static_cast<int>(log.size()) < num_samples) {
    const int k = kind(*rng);
    const int left = counts(*rng);
    const int right = k == 0   ? left
                      : k == 1 ? -left
                      : k == 2 ? 0
                               : counts(*rng);
    const bool jittered = k == 4;
    for (int i = length(*rng); i > 0; --i) {
      EncoderSample next = log.back();
      next.t_s += 0.01;
      next.left_ticks += k == 2 ? 0 : left + (jittered ? jitter(*rng) : 0);
      next.right_ticks += k == 2 ? 0 : right + (jittered ? jitter(*rng) : 0);
      log.push_back(next);
    }
  }
  return log;
}

// The pass (one sin/cos pair per step, merged same-curvature samples)
// against the kinematics template stepped sample by sample
// (StepExactArc: the heading's sin and cos recomputed at every sample), on
// 20 random logs of 5000 samples (about 250 m of path each). Both are exact
// arcs; they differ by rounding only: ~1e-16 relative per step over 5000
// steps of a ~100 m pose is ~1e-10 m at most, so kPositionTolerance_m =
// 1e-9 m and kYawTolerance_rad = 1e-11 rad (yaw adds the same increments in
// another grouping: ~5000 x 1e-16 x |yaw| < 1e-11 for |yaw| < 20 rad).
TEST(IntegrateOdometry, MatchesTheKinematicsTemplateStepBySampleOnRandomLogs) {
  constexpr double kPositionTolerance_m = 1e-9;
  constexpr double kYawTolerance_rad = 1e-11;
  const RobotParams robot = PaperRobot();
  const auto scales = internal::WheelScalesOf<double>(robot);
  std::mt19937 rng(20261215);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<EncoderSample> log = RandomLog(&rng, 5000);
    internal::Pose2T<double> expected;
    for (size_t i = 1; i < log.size(); ++i) {
      internal::StepExactArc(
          scales.left_m_per_count *
              double(log[i].left_ticks - log[i - 1].left_ticks),
          scales.right_m_per_count *
              double(log[i].right_ticks - log[i - 1].right_ticks),
          scales.wheelbase_m,
          &expected);
    }
    const Pose2 end = IntegrateOdometry(robot, log);
    EXPECT_NEAR(end.x_m, expected.x_m, kPositionTolerance_m) << trial;
    EXPECT_NEAR(end.y_m, expected.y_m, kPositionTolerance_m) << trial;
    EXPECT_NEAR(end.yaw_rad, expected.yaw_rad, kYawTolerance_rad) << trial;
    const Pose2 last = OdometryTrajectory(robot, log).back();
    EXPECT_NEAR(last.x_m, expected.x_m, kPositionTolerance_m) << trial;
    EXPECT_NEAR(last.y_m, expected.y_m, kPositionTolerance_m) << trial;
    EXPECT_NEAR(last.yaw_rad, expected.yaw_rad, kYawTolerance_rad) << trial;
  }
}

// The stored arcs integrate to IntegrateOdometry's pose to the bit (the
// same steps), for any robot.
TEST(IntegrateOdometryArcs, EqualsIntegrateOdometryOnRandomLogs) {
  std::mt19937 rng(11);
  RobotParams robot = MillimetreRobot();
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<EncoderSample> log = RandomLog(&rng, 3000);
    const std::vector<internal::CountIncrement> arcs =
        internal::OdometryArcs(log);
    EXPECT_LT(arcs.size(), log.size());  // The straights' samples merge.
    robot.wheelbase_m *= 1.01;
    robot.wheel_diameter_left_m *= 0.999;
    const Pose2 direct = IntegrateOdometry(robot, log);
    const Pose2 stored = internal::IntegrateOdometryArcs(robot, arcs);
    EXPECT_EQ(stored.x_m, direct.x_m) << trial;
    EXPECT_EQ(stored.y_m, direct.y_m) << trial;
    EXPECT_EQ(stored.yaw_rad, direct.yaw_rad) << trial;
  }
}

// Hand-derived cases of the merge test on both sides of 2^30 (int64
// products below it, 128-bit ones beyond).
TEST(SameDirectionCounts, ParallelAndSameWayExactlyOnBothSidesOfThirtyBits) {
  using internal::SameDirectionCounts;
  EXPECT_TRUE(SameDirectionCounts(3, 6, 1, 2));
  EXPECT_FALSE(SameDirectionCounts(3, 6, -1, -2));  // Opposite ways.
  EXPECT_FALSE(SameDirectionCounts(3, 6, 1, 3));    // Not parallel.
  EXPECT_TRUE(SameDirectionCounts(5, 0, 7, 0));     // Both on one axis.
  constexpr int64_t kBelow = (int64_t{1} << 30) - 1;
  EXPECT_TRUE(SameDirectionCounts(kBelow, kBelow, 1, 1));
  EXPECT_TRUE(SameDirectionCounts(-kBelow - 1, kBelow + 1, -1, 1));
  constexpr int64_t k2e40 = int64_t{1} << 40;
  EXPECT_TRUE(SameDirectionCounts(k2e40, 2 * k2e40, 1, 2));
  EXPECT_FALSE(SameDirectionCounts(k2e40, 2 * k2e40, -1, -2));
  // 2^32 x 2^32 = 2^64 wraps to 0 = 0 x 5 in 64 bits: not parallel.
  constexpr int64_t k2e32 = int64_t{1} << 32;
  EXPECT_FALSE(SameDirectionCounts(k2e32, 0, 5, k2e32));
}

// Straight samples of 2^29 counts: the pending arc passes 2^30 after two
// and 2^31 after four, and stays one arc of the summed counts.
TEST(OdometryArcs, MergesParallelSamplesBeyondThirtyBits) {
  constexpr int64_t kStep = int64_t{1} << 29;
  std::vector<EncoderSample> log = {{0.0, 0, 0}};
  for (int i = 1; i <= 4; ++i) {
    log.push_back({0.1 * i, i * kStep, i * 3 * kStep});
  }
  log.push_back({0.5, 4 * kStep, 12 * kStep});  // Standing still.
  log.push_back({0.6, 3 * kStep, 9 * kStep});   // Backwards: a new arc.
  const std::vector<internal::CountIncrement> arcs =
      internal::OdometryArcs(log);
  ASSERT_EQ(arcs.size(), 2u);
  EXPECT_EQ(arcs[0].left, 4.0 * double(kStep));
  EXPECT_EQ(arcs[0].right, 12.0 * double(kStep));
  EXPECT_EQ(arcs[1].left, -double(kStep));
  EXPECT_EQ(arcs[1].right, -3.0 * double(kStep));
}

}  // namespace
}  // namespace odocal
