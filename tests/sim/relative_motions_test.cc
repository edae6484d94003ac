// SimulateRelativeMotions against hand-derived motions: a straight line and
// a spin on the spot seen by a sensor at a known mount, a gyro's yaw, and
// the noise and outlier rates it states.
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

// Noise-free rows are computed in closed form below; the simulator goes
// through the exact-arc template and the pose compositions, which agree with
// the closed forms to rounding (a few ulp of values below 1).
constexpr double kExactTol = 1e-12;

MotionSimulationOptions NoiseFree(MotionPath path) {
  MotionSimulationOptions options;
  options.nominal = PaperRobot();  // D = 0.150 m, b = 0.385 m.
  options.path = path;
  options.intervals_per_run = 50;
  options.motion_position_std_m = 0.0;
  options.motion_yaw_std_rad = 0.0;
  return options;
}

Dataset Simulate(const MotionSimulationOptions& options) {
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateRelativeMotions(options, &dataset, &error)) << error;
  return dataset;
}

TEST(SimulateRelativeMotions, DatasetKindRobotAndTimes) {
  MotionSimulationOptions options = NoiseFree(MotionPath::kMixed);
  options.runs = 3;
  options.interval_s = 0.5;
  const Dataset dataset = Simulate(options);
  EXPECT_EQ(dataset.type, ExperimentType::kRelativeMotions);
  EXPECT_FALSE(dataset.motions_yaw_only);
  EXPECT_DOUBLE_EQ(dataset.robot.counts_per_rev, 2.0 * M_PI);
  EXPECT_DOUBLE_EQ(dataset.robot.wheelbase_m, 0.385);
  ASSERT_EQ(dataset.runs.size(), 3u);
  EXPECT_EQ(dataset.runs[2].id, "run-03");
  ASSERT_EQ(dataset.runs[0].motions.size(), 50u);
  EXPECT_DOUBLE_EQ(dataset.runs[0].motions[4].t_s, 2.0);
  EXPECT_DOUBLE_EQ(dataset.runs[0].motions[4].dt_s, 0.5);
  EXPECT_TRUE(dataset.runs[0].encoders.empty());
  EXPECT_TRUE(dataset.has_truth);
}

// A straight line: both wheels turn by the same angle a, the actual base
// moves d = E_s r_n a straight ahead (E_d = 1), and a sensor turned by psi
// sees (d cos psi, -d sin psi, 0), whatever its lever arm.
TEST(SimulateRelativeMotions, StraightLineSeenByATurnedSensor) {
  MotionSimulationOptions options = NoiseFree(MotionPath::kStraightsOnly);
  options.errors = {1.03, 1.0, 1.02};
  const double psi = 0.3;
  options.sensor_mount = {0.1, 0.05, psi};
  const Dataset dataset = Simulate(options);
  for (const RelativeMotion& m : dataset.runs[0].motions) {
    ASSERT_DOUBLE_EQ(m.left_rad, m.right_rad);
    const double d = 1.02 * 0.075 * m.left_rad;
    EXPECT_NEAR(m.sensor_motion.x_m, d * std::cos(psi), kExactTol);
    EXPECT_NEAR(m.sensor_motion.y_m, -d * std::sin(psi), kExactTol);
    EXPECT_NEAR(m.sensor_motion.yaw_rad, 0.0, kExactTol);
    // The commanded speed is within [0.3, 1] of max_speed_mps (0.3 m/s).
    const double speed = std::abs(0.075 * m.left_rad / m.dt_s);
    EXPECT_GE(speed, 0.09 - 1e-12);
    EXPECT_LE(speed, 0.3 + 1e-12);
  }
}

// A spin on the spot: right = -left = a, the base turns theta = 2 r a / b
// with b = E_b b_n. A sensor 0.2 m ahead of the axle looking left (yaw
// pi/2) moves to R(theta) p: in its start frame that is
// (0.2 sin theta, 0.2 (1 - cos theta), theta).
TEST(SimulateRelativeMotions, SpinOnTheSpotSeenByALeverArm) {
  MotionSimulationOptions options = NoiseFree(MotionPath::kTurnsOnly);
  options.errors = {1.1, 1.0, 1.0};
  options.sensor_mount = {0.2, 0.0, M_PI / 2};
  const Dataset dataset = Simulate(options);
  for (const RelativeMotion& m : dataset.runs[0].motions) {
    ASSERT_DOUBLE_EQ(m.left_rad, -m.right_rad);
    const double theta = 2.0 * 0.075 * m.right_rad / (1.1 * 0.385);
    EXPECT_NEAR(m.sensor_motion.x_m, 0.2 * std::sin(theta), kExactTol);
    EXPECT_NEAR(m.sensor_motion.y_m, 0.2 * (1.0 - std::cos(theta)), kExactTol);
    EXPECT_NEAR(m.sensor_motion.yaw_rad, theta, kExactTol);
  }
}

// A gyro measures the base's yaw (any mount) plus bias * dt; no dx, dy. With
// E_d = 1.02 the wheels' radii are r_L = 2 r / 2.02, r_R = 2.04 r / 2.02 (avg
// model), and theta = (r_R a_R - r_L a_L) / b.
TEST(SimulateRelativeMotions, YawOnlyIsTheBaseYawPlusTheBias) {
  MotionSimulationOptions options = NoiseFree(MotionPath::kMixed);
  options.errors = {0.97, 1.02, 1.05};
  options.sensor_mount = {0.3, -0.2, 2.0};
  options.yaw_only = true;
  options.gyro_bias_rad_s = 0.004;
  options.interval_s = 0.8;
  const Dataset dataset = Simulate(options);
  EXPECT_TRUE(dataset.motions_yaw_only);
  const double r_left = 1.05 * 0.075 * 2.0 / 2.02;
  const double r_right = 1.05 * 0.075 * 2.04 / 2.02;
  for (const RelativeMotion& m : dataset.runs[0].motions) {
    const double theta =
        (r_right * m.right_rad - r_left * m.left_rad) / (0.97 * 0.385);
    EXPECT_EQ(m.sensor_motion.x_m, 0.0);
    EXPECT_EQ(m.sensor_motion.y_m, 0.0);
    EXPECT_NEAR(m.sensor_motion.yaw_rad, theta + 0.004 * 0.8, kExactTol);
  }
}

// The stated stds and outlier fraction, over 20000 intervals: the sample std
// of N Gaussian draws is within 3 sqrt(1 / (2 N)) = 1.5 % of the truth at
// 3 sigma, and the count of N Bernoulli(p) draws within 3 sqrt(N p (1 - p)).
TEST(SimulateRelativeMotions, NoiseAndOutliersAtTheirStatedRates) {
  MotionSimulationOptions options;
  options.nominal = PaperRobot();
  options.intervals_per_run = 20000;
  options.motion_position_std_m = 0.002;
  options.motion_yaw_std_rad = 0.003;
  options.outlier_fraction = 0.05;
  options.seed = 7;
  const Dataset noisy = Simulate(options);
  // The sensor is at the base (identity mount) and E = 1: its true motion is
  // the exact arc of the nominal wheels, r = 0.075 m, b = 0.385 m.
  int outliers = 0;
  int inliers = 0;
  double sum_xx = 0.0, sum_yy = 0.0, sum_tt = 0.0;
  for (const RelativeMotion& m : noisy.runs[0].motions) {
    const double ds = 0.075 * 0.5 * (m.left_rad + m.right_rad);
    const double theta = 0.075 * (m.right_rad - m.left_rad) / 0.385;
    const double h = 0.5 * theta;
    const double chord = h == 0.0 ? ds : ds * std::sin(h) / h;
    const double ex = m.sensor_motion.x_m - chord * std::cos(h);
    const double ey = m.sensor_motion.y_m - chord * std::sin(h);
    const double et = m.sensor_motion.yaw_rad - theta;
    // 10 std: a Gaussian draw beyond it has probability ~1e-23.
    if (std::abs(ex) > 0.02 || std::abs(ey) > 0.02 || std::abs(et) > 0.03) {
      ++outliers;
      continue;
    }
    ++inliers;
    sum_xx += ex * ex;
    sum_yy += ey * ey;
    sum_tt += et * et;
  }
  const double n = 20000.0;
  EXPECT_NEAR(outliers, 0.05 * n, 3.0 * std::sqrt(n * 0.05 * 0.95));
  const double rel_tol = 3.0 * std::sqrt(1.0 / (2.0 * inliers));
  EXPECT_NEAR(std::sqrt(sum_xx / inliers), 0.002, 0.002 * rel_tol);
  EXPECT_NEAR(std::sqrt(sum_yy / inliers), 0.002, 0.002 * rel_tol);
  EXPECT_NEAR(std::sqrt(sum_tt / inliers), 0.003, 0.003 * rel_tol);
}

TEST(SimulateRelativeMotions, SameSeedSameSessionOtherSeedAnother) {
  MotionSimulationOptions options;
  options.nominal = PaperRobot();
  options.intervals_per_run = 20;
  options.outlier_fraction = 0.2;
  const Dataset a = Simulate(options);
  const Dataset b = Simulate(options);
  options.seed = 2;
  const Dataset c = Simulate(options);
  for (size_t k = 0; k < 20; ++k) {
    EXPECT_EQ(a.runs[0].motions[k].sensor_motion.x_m,
              b.runs[0].motions[k].sensor_motion.x_m);
    EXPECT_EQ(a.runs[0].motions[k].left_rad, b.runs[0].motions[k].left_rad);
  }
  EXPECT_NE(a.runs[0].motions[0].left_rad, c.runs[0].motions[0].left_rad);
}

TEST(SimulateRelativeMotions, RefusesInvalidOptions) {
  MotionSimulationOptions options;
  std::string error;
  Dataset dataset;
  EXPECT_FALSE(SimulateRelativeMotions(options, &dataset, &error));
  EXPECT_NE(error.find("robot"), std::string::npos) << error;
  options.nominal = PaperRobot();
  options.outlier_fraction = 1.0;
  EXPECT_FALSE(SimulateRelativeMotions(options, &dataset, &error));
  EXPECT_NE(error.find("outlier_fraction"), std::string::npos) << error;
  options.outlier_fraction = 0.0;
  options.errors.e_s = 0.0;
  EXPECT_FALSE(SimulateRelativeMotions(options, &dataset, &error));
  EXPECT_NE(error.find("e_s"), std::string::npos) << error;
  options.errors.e_s = 1.0;
  options.interval_s = NAN;
  EXPECT_FALSE(SimulateRelativeMotions(options, &dataset, &error));
  EXPECT_NE(error.find("interval_s"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal
