#include "odocal/validation.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"
#include "test_util/sensor_session.h"

namespace odocal {
namespace {

constexpr double kScale = 1.02;  // True E_s of the simulated robot.

// A straight run of 'ticks' counts on both wheels, in 100 steps, whose
// ground truth is the distance a robot with E_s = kScale drives:
// ticks / counts_per_rev * pi * D * kScale along x.
DatasetRun StraightRun(const RobotParams& nominal,
                       const std::string& id,
                       int64_t ticks) {
  DatasetRun run;
  run.id = id;
  for (int k = 0; k <= 100; ++k) {
    const int64_t count = ticks * k / 100;
    const double x_m = kScale * M_PI * nominal.MeanDiameterM() * double(count) /
                       nominal.counts_per_rev;
    run.encoders.push_back({0.1 * k, count, count});
    run.ground_truth.push_back({0.1 * k, {x_m, 0.0, 0.0}});
  }
  return run;
}

Dataset Straights() {
  Dataset dataset;
  dataset.robot = PaperRobot();
  dataset.name = "straights";
  dataset.type = ExperimentType::kTrajectories;
  dataset.runs.push_back(StraightRun(dataset.robot, "short", 10000));
  dataset.runs.push_back(StraightRun(dataset.robot, "long", 30000));
  return dataset;
}

TEST(ValidateCalibration, ComparesNominalAndCalibratedFinalPositions) {
  // Hand-derived: the nominal odometry falls short by (kScale - 1) times
  // the nominal distance, pi * 0.15 m per 10000 counts; the true E_s
  // closes the gap.
  constexpr double kTolerance_m = 1e-12;
  const Dataset dataset = Straights();
  const double per_rev_m = M_PI * dataset.robot.MeanDiameterM();
  DatasetValidation validation;
  std::string error;
  ASSERT_TRUE(
      ValidateCalibration(dataset, {1.0, 1.0, kScale}, &validation, &error))
      << error;
  EXPECT_EQ(validation.dataset, "straights");
  ASSERT_EQ(validation.runs.size(), 2u);
  EXPECT_EQ(validation.runs[0].id, "short");
  EXPECT_NEAR(validation.runs[0].nominal_error_m,
              (kScale - 1.0) * per_rev_m,
              kTolerance_m);
  EXPECT_NEAR(validation.runs[1].nominal_error_m,
              3.0 * (kScale - 1.0) * per_rev_m,
              kTolerance_m);
  EXPECT_NEAR(validation.nominal_mean_m,
              2.0 * (kScale - 1.0) * per_rev_m,
              kTolerance_m);
  EXPECT_NEAR(
      validation.nominal_max_m, 3.0 * (kScale - 1.0) * per_rev_m, kTolerance_m);
  EXPECT_NEAR(validation.calibrated_max_m, 0.0, kTolerance_m);
  EXPECT_NEAR(validation.calibrated_mean_m, 0.0, kTolerance_m);
}

TEST(ValidateCalibration, UsesTheMeasuredEndOfRunsWithoutGroundTruth) {
  Dataset dataset = Straights();
  DatasetRun& run = dataset.runs[0];
  run.end = run.ground_truth.back().T_w_b;
  run.has_end = true;
  run.ground_truth.clear();
  dataset.runs.resize(1);
  DatasetValidation validation;
  ASSERT_TRUE(
      ValidateCalibration(dataset, {1.0, 1.0, kScale}, &validation, nullptr));
  ASSERT_EQ(validation.runs.size(), 1u);
  EXPECT_NEAR(validation.runs[0].calibrated_error_m, 0.0, 1e-12);
}

TEST(ValidateCalibration, RejectsBadErrorsAndDatasetsWithoutFinalPositions) {
  Dataset dataset = Straights();
  DatasetValidation validation;
  std::string error;
  EXPECT_FALSE(
      ValidateCalibration(dataset, {0.0, 1.0, 1.0}, &validation, &error));
  EXPECT_NE(error.find("E_b"), std::string::npos) << error;
  EXPECT_FALSE(
      ValidateCalibration(dataset, {1.0, NAN, 1.0}, &validation, nullptr));
  // Finite but absurd: no real robot is 1e308 or 10 times off its nominal.
  EXPECT_FALSE(
      ValidateCalibration(dataset, {1e308, 1.0, 1.0}, &validation, &error));
  EXPECT_NE(error.find("E_b: 1e+308 is outside"), std::string::npos) << error;
  EXPECT_FALSE(
      ValidateCalibration(dataset, {1.0, 1.0, 10.0}, &validation, &error));
  EXPECT_NE(error.find("E_s: 10 is outside"), std::string::npos) << error;
  for (DatasetRun& run : dataset.runs) run.ground_truth.clear();
  EXPECT_FALSE(
      ValidateCalibration(dataset, {1.0, 1.0, 1.0}, &validation, &error));
  EXPECT_NE(error.find("straights"), std::string::npos) << error;
}

// A calibration fitted through a sensor mount and a clock offset validates
// through them: noise-free, the true errors leave no final position error,
// while the same truth read as the base on the wheels' clock leaves metres.
TEST(ValidateCalibration, AppliesTheCalibrationsMountAndClockOffset) {
  testing::SensorSession session;
  session.runs = {testing::FigureEight(2), testing::FigureEight(1)};
  session.truth = {1.03, 0.995, 1.01};
  session.T_b_s = {0.1, -0.05, 2.5};
  session.clock_offset_s = 1.4;
  const Dataset dataset = testing::SimulateSensorSession(session);
  GroundTruthSensor fitted;
  fitted.mount = session.T_b_s;
  fitted.clock_offset_s = session.clock_offset_s;
  DatasetValidation aligned, plain;
  std::string error;
  ASSERT_TRUE(
      ValidateCalibration(dataset, session.truth, fitted, &aligned, &error))
      << error;
  ASSERT_TRUE(ValidateCalibration(dataset, session.truth, &plain, &error));
  ASSERT_EQ(aligned.runs.size(), 2u);
  // Noise-free: the truth's interval inside the log is integrated exactly
  // (1e-9 m: rounding over ~1000 exact arcs).
  EXPECT_LT(aligned.calibrated_max_m, 1e-9);
  EXPECT_GT(aligned.nominal_max_m, 0.01);  // The nominal robot is off.
  EXPECT_GT(plain.calibrated_max_m, 0.5);
  // A dataset that fixes its own alignment uses it, not the calibration's.
  Dataset fixed = dataset;
  fixed.ground_truth_sensor.mount_fixed = true;
  fixed.ground_truth_sensor.mount = session.T_b_s;
  fixed.ground_truth_sensor.clock_offset_fixed = true;
  fixed.ground_truth_sensor.clock_offset_s = session.clock_offset_s;
  DatasetValidation own;
  ASSERT_TRUE(ValidateCalibration(
      fixed, session.truth, GroundTruthSensor(), &own, &error));
  EXPECT_LT(own.calibrated_max_m, 1e-9);
}

}  // namespace
}  // namespace odocal
