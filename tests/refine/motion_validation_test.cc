// Tests of ValidateMotions (odocal/validation.h): the RMS of predicted minus
// measured relative motions, against hand-derived values, and over a
// noisy session with gross outliers against the noise it was given.
#include <cmath>
#include <random>
#include <string>

#include "gtest/gtest.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/validation.h"

namespace odocal {
namespace {

// Nominal wheels of radius 0.1 m (0.1 m per radian) and wheelbase 0.5 m;
// the true wheelbase is 0.4 m (E_b = 0.8), the lidar at (0.1, 0, 0).
constexpr double kTrueEb = 0.8;
constexpr double kStd_m = 0.002;    // The hand-made noise, per axis.
constexpr double kStd_rad = 0.001;  // ... and on the yaw.
constexpr double kExact = 1e-12;    // Rounding of sums of a few terms.

Dataset MotionsDataset(bool yaw_only) {
  Dataset dataset;
  dataset.name = "hand";
  dataset.type = ExperimentType::kRelativeMotions;
  dataset.motions_yaw_only = yaw_only;
  dataset.robot.wheel_diameter_left_m = 0.2;
  dataset.robot.wheel_diameter_right_m = 0.2;
  dataset.robot.wheelbase_m = 0.5;
  dataset.robot.counts_per_rev = internal::kRadiansPerRev;
  return dataset;
}

// Two intervals, by hand. A: the wheels turn -pi and +pi rad, 0.1 pi m
// each way: the true robot turns 0.2 pi / 0.4 = pi / 2 on the spot, and the
// lidar at (0.1, 0) goes to (0, 0.1): it sees (-0.1, 0.1, pi / 2). B: both
// wheels 5 rad, 0.5 m straight: (0.5, 0, 0). Measured with the noise
// (+s, -s, +t) on A and (-s, +s, -t) on B.
Dataset HandMadeLidar() {
  Dataset dataset = MotionsDataset(false);
  DatasetRun run;
  run.id = "hand";
  run.motions.push_back({0.0,
                         1.0,
                         -M_PI,
                         M_PI,
                         {-0.1 + kStd_m, 0.1 - kStd_m, M_PI_2 + kStd_rad}});
  run.motions.push_back(
      {1.0, 1.0, 5.0, 5.0, {0.5 - kStd_m, kStd_m, -kStd_rad}});
  dataset.runs.push_back(run);
  return dataset;
}

TEST(ValidateMotions, TheTrueCalibrationLeavesTheNoise) {
  MotionCalibration truth;
  truth.errors = {kTrueEb, 1.0, 1.0};
  truth.sensor_mount = {0.1, 0.0, 0.0};
  MotionValidation validation;
  std::string error;
  ASSERT_TRUE(ValidateMotions(HandMadeLidar(), truth, &validation, &error))
      << error;
  EXPECT_EQ(validation.dataset, "hand");
  EXPECT_EQ(validation.intervals, 2);
  EXPECT_FALSE(validation.yaw_only);
  EXPECT_NEAR(validation.calibrated.position_m, kStd_m, kExact);
  EXPECT_NEAR(validation.calibrated.yaw_rad, kStd_rad, kExact);
}

// The nominal wheelbase 0.5 m turns A by 0.2 pi / 0.5 = 0.4 pi: the lidar
// is predicted at 0.1 (cos 0.4 pi - 1, sin 0.4 pi); B is a straight, the
// same under any E_b. The errors are predicted minus measured.
TEST(ValidateMotions, TheNominalRobotLeavesTheHandDerivedError) {
  MotionCalibration truth;
  truth.errors = {kTrueEb, 1.0, 1.0};
  truth.sensor_mount = {0.1, 0.0, 0.0};
  MotionValidation validation;
  std::string error;
  ASSERT_TRUE(ValidateMotions(HandMadeLidar(), truth, &validation, &error));
  const double ex_a = 0.1 * (std::cos(0.4 * M_PI) - 1.0) - (-0.1 + kStd_m);
  const double ey_a = 0.1 * std::sin(0.4 * M_PI) - (0.1 - kStd_m);
  const double eyaw_a = 0.4 * M_PI - (M_PI_2 + kStd_rad);
  const double position_m = std::sqrt(
      (ex_a * ex_a + ey_a * ey_a + kStd_m * kStd_m + kStd_m * kStd_m) / 4.0);
  const double yaw_rad =
      std::sqrt((eyaw_a * eyaw_a + kStd_rad * kStd_rad) / 2.0);
  EXPECT_NEAR(validation.nominal.position_m, position_m, kExact);
  EXPECT_NEAR(validation.nominal.yaw_rad, yaw_rad, kExact);
  EXPECT_GT(validation.nominal.yaw_rad, 50.0 * kStd_rad);
  // The same wrong wheelbase given as the calibration.
  MotionCalibration wrong = truth;
  wrong.errors.e_b = 1.0;
  ASSERT_TRUE(ValidateMotions(HandMadeLidar(), wrong, &validation, &error));
  EXPECT_NEAR(validation.calibrated.position_m, position_m, kExact);
  EXPECT_NEAR(validation.calibrated.yaw_rad, yaw_rad, kExact);
}

// A gyro over two 2 s intervals with a bias of 0.01 rad/s: with the bias
// the noise (+t, -t) is left; without it each error also carries
// -0.01 * 2 rad: RMS sqrt(0.02^2 + t^2).
TEST(ValidateMotions, AYawOnlySensorIsValidatedWithItsBias) {
  Dataset dataset = MotionsDataset(true);
  DatasetRun run;
  run.id = "gyro";
  constexpr double kBias_rad_s = 0.01;
  run.motions.push_back(
      {0.0, 2.0, -M_PI, M_PI, {0.0, 0.0, M_PI_2 + 0.02 + kStd_rad}});
  run.motions.push_back({2.0, 2.0, 5.0, 5.0, {0.0, 0.0, 0.02 - kStd_rad}});
  dataset.runs.push_back(run);
  MotionCalibration calibration;
  calibration.errors = {kTrueEb, 1.0, 1.0};
  calibration.sensor_mount = {0.3, -0.2, 2.0};  // No effect on the yaw.
  calibration.gyro_bias_rad_s = kBias_rad_s;
  MotionValidation validation;
  std::string error;
  ASSERT_TRUE(ValidateMotions(dataset, calibration, &validation, &error));
  EXPECT_TRUE(validation.yaw_only);
  EXPECT_EQ(validation.calibrated.position_m, 0.0);
  EXPECT_NEAR(validation.calibrated.yaw_rad, kStd_rad, kExact);
  calibration.gyro_bias_rad_s = 0.0;
  ASSERT_TRUE(ValidateMotions(dataset, calibration, &validation, &error));
  EXPECT_NEAR(validation.calibrated.yaw_rad,
              std::sqrt(0.02 * 0.02 + kStd_rad * kStd_rad),
              kExact);
}

// 4000 intervals of random arcs, Gaussian noise (2 mm per axis, 1 mrad) and
// 200 gross errors of 0.05-0.3 m or rad (25-150 stds): all of those and
// nothing else are dropped, and the inliers' RMS is the noise std.
TEST(ValidateMotions, DropsTheGrossOutliersAndRecoversTheNoiseStd) {
  Dataset dataset = MotionsDataset(false);
  const ErrorParams truth{1.03, 0.99, 1.01};
  const Pose2 mount{0.15, -0.04, -1.6};
  const internal::WheelScales<double> radii = internal::WheelScalesFromErrors(
      dataset.robot, truth.e_b, truth.e_d, truth.e_s);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  DatasetRun run;
  run.id = "noisy";
  constexpr int kIntervals = 4000;
  constexpr int kOutliers = 200;
  for (int i = 0; i < kIntervals; ++i) {
    RelativeMotion motion;
    motion.t_s = 0.8 * i;
    motion.dt_s = 0.8;
    motion.left_rad = 2.0 + 2.0 * uniform(rng);
    motion.right_rad = 2.0 + 2.0 * uniform(rng);
    const internal::Pose2T<double> s = internal::PredictSensorMotion(
        radii,
        motion.left_rad,
        motion.right_rad,
        internal::Pose2T<double>{mount.x_m, mount.y_m, mount.yaw_rad});
    motion.sensor_motion = {s.x_m + kStd_m * noise(rng),
                            s.y_m + kStd_m * noise(rng),
                            s.yaw_rad + kStd_rad * noise(rng)};
    if (i % (kIntervals / kOutliers) == 3) {
      const double gross = 0.05 + 0.125 * (uniform(rng) + 1.0);
      (uniform(rng) > 0.0 ? motion.sensor_motion.x_m
                          : motion.sensor_motion.yaw_rad) +=
          uniform(rng) > 0.0 ? gross : -gross;
    }
    run.motions.push_back(motion);
  }
  dataset.runs.push_back(run);
  MotionCalibration calibration{truth, mount, 0.0};
  MotionValidation validation;
  std::string error;
  ASSERT_TRUE(ValidateMotions(dataset, calibration, &validation, &error));
  EXPECT_EQ(validation.outliers, kOutliers);
  // The RMS of 3800 x 2 (position) and 3800 (yaw) Gaussian samples has a
  // relative std of 1 / sqrt(2 n): 0.8 % and 1.1 %; 5 % is over 4 of them.
  constexpr double kRmsTolerance = 0.05;
  EXPECT_NEAR(
      validation.calibrated_inliers.position_m / kStd_m, 1.0, kRmsTolerance);
  EXPECT_NEAR(
      validation.calibrated_inliers.yaw_rad / kStd_rad, 1.0, kRmsTolerance);
  // With the outliers the RMS is far above the noise.
  EXPECT_GT(validation.calibrated.position_m, 5.0 * kStd_m);
  EXPECT_GT(validation.calibrated.yaw_rad, 5.0 * kStd_rad);
  // The nominal robot (3 % off in wheelbase) leaves more than the noise on
  // the same inliers.
  EXPECT_GT(validation.nominal_inliers.yaw_rad, 3.0 * kStd_rad);
}

TEST(ValidateMotions, RefusesOtherKindsEmptyDatasetsAndBadCalibrations) {
  MotionCalibration calibration;
  MotionValidation validation;
  std::string error;
  Dataset umbmark;
  umbmark.name = "square";
  EXPECT_FALSE(ValidateMotions(umbmark, calibration, &validation, &error));
  EXPECT_EQ(error, "dataset square: not a relative_motions dataset");
  Dataset empty = MotionsDataset(false);
  EXPECT_FALSE(ValidateMotions(empty, calibration, &validation, &error));
  EXPECT_EQ(error, "dataset hand: no intervals");
  calibration.errors.e_d = 7.0;
  EXPECT_FALSE(
      ValidateMotions(HandMadeLidar(), calibration, &validation, &error));
  EXPECT_EQ(error, "calibration: E_d: 7 is outside [0.2, 5]");
  calibration.errors.e_d = 1.0;
  calibration.sensor_mount.yaw_rad = NAN;
  EXPECT_FALSE(
      ValidateMotions(HandMadeLidar(), calibration, &validation, &error));
  EXPECT_EQ(error, "calibration: sensor_mount: not finite");
}

}  // namespace
}  // namespace odocal
