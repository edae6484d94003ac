#include "odocal/ros/wheel_logs.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/odometry.h"
#include "ros/recording.h"

namespace odocal::internal {
namespace {

constexpr int64_t kStep_ns = 20'000'000;  // 50 Hz.

TEST(CountsFromTicks, UnwrapsA16BitCounterThatWrapsBothWays) {
  // The true cumulative counts go up past 2^16 and back down below 0; the
  // recorded values are their low 16 bits, as a Kobuki reports them.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step(-3000, 9000);
  std::vector<int64_t> left_truth = {40000}, right_truth = {-5};
  for (int i = 1; i < 200; ++i) {
    left_truth.push_back(left_truth.back() + step(rng));
    right_truth.push_back(right_truth.back() - step(rng));
  }
  std::vector<WheelReading> readings;
  for (size_t i = 0; i < left_truth.size(); ++i) {
    WheelReading r;
    r.t_ns = int64_t(i) * kStep_ns;
    r.left_ticks = left_truth[i] & 0xffff;
    r.right_ticks = right_truth[i] & 0xffff;
    readings.push_back(r);
  }
  std::vector<EncoderSample> log;
  std::string error;
  ASSERT_TRUE(CountsFromTicks(readings, 16, 0, &log, &error)) << error;
  ASSERT_EQ(log.size(), left_truth.size());
  for (size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].left_ticks, left_truth[i] - left_truth[0]) << i;
    EXPECT_EQ(log[i].right_ticks, right_truth[i] - right_truth[0]) << i;
    EXPECT_DOUBLE_EQ(log[i].t_s, double(i) * 0.02);
  }
}

TEST(CountsFromTicks, RefusesADifferenceBeyondInt64WithoutCounterBits) {
  std::vector<WheelReading> readings(2);
  readings[0].left_ticks = INT64_MIN;
  readings[1].left_ticks = INT64_MAX;
  readings[1].t_ns = 1;
  std::vector<EncoderSample> log;
  std::string error;
  EXPECT_FALSE(CountsFromTicks(readings, 0, 0, &log, &error));
  EXPECT_NE(error.find("counter_bits"), std::string::npos) << error;
}

TEST(CountsFromAngles, StoresAnglesAtTheResolutionGiven) {
  std::vector<WheelReading> readings(3);
  readings[0].left_rad = 100.0;  // Relative to the first reading.
  readings[1].left_rad = 100.0 + 2.0 * M_PI;
  readings[2].right_rad = -M_PI / 2;
  for (int i = 0; i < 3; ++i) readings[i].t_ns = 5 + i * kStep_ns;
  std::vector<EncoderSample> log;
  std::string error;
  ASSERT_TRUE(CountsFromAngles(readings, 1000.0, 5, &log, &error)) << error;
  EXPECT_EQ(log[1].left_ticks, 1000);
  EXPECT_EQ(log[2].left_ticks, -15915);  // -100 rad = -15.9155 rev.
  EXPECT_EQ(log[2].right_ticks, -250);
  EXPECT_DOUBLE_EQ(log[2].t_s, 0.04);
}

TEST(CountsFromOdometry, InvertsTheNominalOdometryToTheCountsThatDroveIt) {
  // An odometry node integrates counts with the nominal robot; inverting its
  // poses must give back those counts (to rounding: one count).
  const Dataset session = ::odocal::testing::SimulatedSession(1.0, 1.0, 2.0, 1);
  const RobotParams robot = PaperRobot();
  for (const DatasetRun& run : session.runs) {
    const std::vector<Pose2> path = OdometryTrajectory(robot, run.encoders);
    std::vector<StampedPose> poses;
    for (size_t i = 0; i < path.size(); ++i) {
      poses.push_back({int64_t(i) * kStep_ns, path[i]});
    }
    std::vector<EncoderSample> log;
    std::string error;
    ASSERT_TRUE(CountsFromOdometry(poses, robot, 0, &log, &error)) << error;
    ASSERT_EQ(log.size(), run.encoders.size());
    for (size_t i = 0; i < log.size(); ++i) {
      EXPECT_NEAR(log[i].left_ticks, run.encoders[i].left_ticks, 1) << i;
      EXPECT_NEAR(log[i].right_ticks, run.encoders[i].right_ticks, 1) << i;
    }
  }
}

TEST(CountsFromAngles, RefusesAnAngleBeyondInt64Counts) {
  std::vector<WheelReading> readings(2);
  readings[1].t_ns = kStep_ns;
  readings[1].right_rad = 1e300;
  std::vector<EncoderSample> log;
  std::string error;
  EXPECT_FALSE(CountsFromAngles(readings, 10000.0, 0, &log, &error));
  EXPECT_NE(error.find("wheel reading 1: the wheel travel is beyond"),
            std::string::npos)
      << error;
}

TEST(SortByStamp, SortsAndDropsRepeatedStamps) {
  std::vector<WheelReading> readings(4);
  readings[0].t_ns = 30;
  readings[1].t_ns = 10;
  readings[2].t_ns = 30;
  readings[3].t_ns = 20;
  EXPECT_EQ(SortByStamp(&readings), 1);
  ASSERT_EQ(readings.size(), 3u);
  EXPECT_EQ(readings[0].t_ns, 10);
  EXPECT_EQ(readings[2].t_ns, 30);
}

}  // namespace
}  // namespace odocal::internal
