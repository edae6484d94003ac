// The clock offset of a motion sensor from the yaw rates (clock_offset.h),
// on series made here: a robot whose wheels follow known angle curves, its
// heading from the TRUE radii and wheelbase (not the nominal ones the
// coarse search uses), seen by a sensor on a clock 'offset' ahead, with a
// rate bias.
#include "odocal/ros/clock_offset.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

using ::testing::HasSubstr;

// Nominal robot (the wheels' nominal heading) and the true one.
constexpr double kNominalRadius_m = 0.075, kNominalWheelbase_m = 0.385;
constexpr double kTrueLeft_m = 0.0753, kTrueRight_m = 0.0746;
constexpr double kTrueWheelbase_m = 0.40;

// Wheel angles (rad) at t: a forward drive with turns that change in an
// irregular way (three incommensurate periods), or a steady circle.
double LeftAngle(double t_s, bool steady) {
  return steady ? 3.0 * t_s
                : 4.0 * t_s + 1.5 * std::sin(0.9 * t_s) +
                      0.8 * std::sin(2.3 * t_s + 1.0);
}
double RightAngle(double t_s, bool steady) {
  return steady ? 4.0 * t_s
                : 4.0 * t_s - 1.5 * std::sin(0.9 * t_s) +
                      0.6 * std::sin(3.7 * t_s);
}

WheelSeries Wheels(double duration_s, bool steady) {
  WheelSeries wheels;
  for (double t_s = 0.0; t_s <= duration_s; t_s += 0.02) {
    const double left = LeftAngle(t_s, steady);
    const double right = RightAngle(t_s, steady);
    wheels.t_s.push_back(t_s);
    wheels.left_rad.push_back(left);
    wheels.right_rad.push_back(right);
    wheels.nominal_yaw_rad.push_back(kNominalRadius_m * (right - left) /
                                     kNominalWheelbase_m);
  }
  return wheels;
}

// The sensor's heading read every period_s on its clock (offset_s ahead of
// the wheels'), from the true robot, plus bias_rad_s * t; 'sign' -1 turns
// it upside down.
YawSeries Sensor(double duration_s,
                 double period_s,
                 double offset_s,
                 double bias_rad_s,
                 bool steady,
                 double sign = 1.0) {
  YawSeries sensor;
  for (double t_s = 0.013; t_s <= duration_s; t_s += period_s) {
    const double yaw = (kTrueRight_m * RightAngle(t_s, steady) -
                        kTrueLeft_m * LeftAngle(t_s, steady)) /
                       kTrueWheelbase_m;
    sensor.t_s.push_back(t_s + offset_s);
    sensor.yaw_rad.push_back(sign * yaw + bias_rad_s * t_s);
  }
  return sensor;
}

TEST(EstimateClockOffset, FindsTheOffsetOfALidarAndOfABiasedGyro) {
  // The wheels' angles are smooth here, interpolated linearly between 50 Hz
  // readings: over 0.2 s windows that error is below 1e-4 of the rates
  // (h^2 / 8 of the curvature), so the best fit lies within a fraction of
  // the 10 us search bracket of the truth; 1e-4 s leaves room for both.
  constexpr double kTolerance_s = 1e-4;
  const WheelSeries wheels = Wheels(60.0, false);
  ClockOffsetEstimate estimate;
  std::string reason;
  ASSERT_TRUE(EstimateClockOffset(
      wheels, Sensor(60.0, 0.1, 0.7, 0.0, false), 5.0, &estimate, &reason))
      << reason;
  EXPECT_NEAR(estimate.clock_offset_s, 0.7, kTolerance_s);
  EXPECT_GT(estimate.correlation, 0.9);
  ASSERT_TRUE(EstimateClockOffset(wheels,
                                  Sensor(60.0, 0.005, -2.345, 0.02, false),
                                  5.0,
                                  &estimate,
                                  &reason))
      << reason;
  EXPECT_NEAR(estimate.clock_offset_s, -2.345, kTolerance_s);
}

TEST(EstimateClockOffset, RefusesWhatTheRatesCannotShow) {
  ClockOffsetEstimate estimate;
  std::string reason;
  // A steady circle: one constant yaw rate.
  EXPECT_FALSE(EstimateClockOffset(Wheels(60.0, true),
                                   Sensor(60.0, 0.1, 0.7, 0.0, true),
                                   5.0,
                                   &estimate,
                                   &reason));
  EXPECT_THAT(reason, HasSubstr("hardly varies"));
  // A sensor frame upside down: its yaw turns the other way.
  const WheelSeries wheels = Wheels(60.0, false);
  EXPECT_FALSE(EstimateClockOffset(wheels,
                                   Sensor(60.0, 0.1, 0.7, 0.0, false, -1.0),
                                   5.0,
                                   &estimate,
                                   &reason));
  EXPECT_THAT(reason, HasSubstr("a sensor frame upside down"));
  // An offset beyond the search window.
  EXPECT_FALSE(EstimateClockOffset(
      wheels, Sensor(60.0, 0.1, 7.0, 0.0, false), 5.0, &estimate, &reason));
  EXPECT_THAT(reason,
              ::testing::AnyOf(HasSubstr("do not correlate"),
                               HasSubstr("end of the search")));
}

TEST(EstimateClockOffset, RefusesADriveThatRepeatsItself) {
  // Zigzags of period 2 s: the rates match as well 2 s either way.
  WheelSeries wheels;
  YawSeries sensor;
  for (double t_s = 0.0; t_s <= 60.0; t_s += 0.02) {
    const double left = 4.0 * t_s + 2.0 * std::sin(M_PI * t_s);
    const double right = 4.0 * t_s - 2.0 * std::sin(M_PI * t_s);
    wheels.t_s.push_back(t_s);
    wheels.left_rad.push_back(left);
    wheels.right_rad.push_back(right);
    wheels.nominal_yaw_rad.push_back(kNominalRadius_m * (right - left) /
                                     kNominalWheelbase_m);
    sensor.t_s.push_back(t_s + 0.5);
    sensor.yaw_rad.push_back(kNominalRadius_m * (right - left) /
                             kNominalWheelbase_m);
  }
  ClockOffsetEstimate estimate;
  std::string reason;
  EXPECT_FALSE(EstimateClockOffset(wheels, sensor, 5.0, &estimate, &reason));
  EXPECT_THAT(reason, HasSubstr("repeats itself"));
}

}  // namespace
}  // namespace odocal::internal
