#include "odocal/refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Dense"
#include "gtest/gtest.h"
#include "odocal/closed_form.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"
#include "test_util/study.h"

namespace odocal {
namespace {

// Table 1 of the paper: per-axis std of the final position on a 4 m square.
constexpr double kTable1Std4m_m = 0.293;

Dataset SimulatedSquare(double side_m,
                        ErrorParams truth,
                        int runs_per_direction,
                        double endpoint_std_m,
                        uint64_t seed,
                        double yaw_std_rad = -1.0) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = side_m;
  options.errors = truth;
  options.runs_per_direction = runs_per_direction;
  options.endpoint_std_m = endpoint_std_m;
  options.yaw_std_rad = yaw_std_rad;
  options.seed = seed;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

// The umbmark_xy closed form as the start (the CLI's default start for
// UMBmark datasets).
ErrorParams ClosedFormStart(const Dataset& dataset) {
  ErrorParams start;
  std::string error;
  ReturnErrors errors;
  EXPECT_TRUE(ComputeReturnErrors(dataset, &errors, &error)) << error;
  ClosedFormEstimate estimate;
  EXPECT_TRUE(EstimateClosedForm(ClosedFormMethod::kUmbmarkXy,
                                 errors,
                                 dataset.side_m,
                                 dataset.robot,
                                 &estimate,
                                 &error))
      << error;
  start.e_b = estimate.e_b;
  start.e_d = estimate.e_d;
  return start;
}

RefinementResult Refine(
    const Dataset& dataset,
    const ErrorParams& start,
    const RefinementOptions& options = RefinementOptions()) {
  RefinementResult result;
  std::string error;
  EXPECT_TRUE(RefineCalibration(dataset, options, start, &result, &error))
      << error;
  return result;
}

// An independent evaluation of the end-pose least squares: each run's log
// integrated by the odometry (RobotParams path, odometry.h) with the robot
// that (E_b, E_d) describe (types.h ApplyErrors); x and y whitened by
// 'std_m', and, when yaw_std_rad > 0, the yaw too.
std::vector<double> IndependentResiduals(const Dataset& dataset,
                                         double e_b,
                                         double e_d,
                                         double std_m,
                                         double yaw_std_rad = 0.0) {
  const RobotParams robot = ApplyErrors(dataset.robot, {e_b, e_d, 1.0});
  std::vector<double> residuals;
  for (const DatasetRun& run : dataset.runs) {
    const Pose2 end = IntegrateOdometry(robot, run.encoders);
    residuals.push_back((end.x_m - run.end.x_m) / std_m);
    residuals.push_back((end.y_m - run.end.y_m) / std_m);
    if (yaw_std_rad > 0.0) {
      residuals.push_back(
          internal::NormalizeAngle(end.yaw_rad - run.end.yaw_rad) /
          yaw_std_rad);
    }
  }
  return residuals;
}

double IndependentCost(const Dataset& dataset,
                       double e_b,
                       double e_d,
                       double std_m) {
  double cost = 0.0;
  for (double r : IndependentResiduals(dataset, e_b, e_d, std_m)) {
    cost += 0.5 * r * r;
  }
  return cost;
}

// Central-difference Jacobian of IndependentResiduals, step h.
Eigen::MatrixXd NumericJacobian(
    const Dataset& dataset, double e_b, double e_d, double std_m, double h) {
  const auto rp = IndependentResiduals(dataset, e_b + h, e_d, std_m);
  const auto rm = IndependentResiduals(dataset, e_b - h, e_d, std_m);
  const auto dp = IndependentResiduals(dataset, e_b, e_d + h, std_m);
  const auto dm = IndependentResiduals(dataset, e_b, e_d - h, std_m);
  Eigen::MatrixXd jacobian(rp.size(), 2);
  for (size_t i = 0; i < rp.size(); ++i) {
    jacobian(i, 0) = (rp[i] - rm[i]) / (2 * h);
    jacobian(i, 1) = (dp[i] - dm[i]) / (2 * h);
  }
  return jacobian;
}

TEST(RefineCalibration, RecoversTheErrorsFromNoiselessSquaresExactly) {
  // CONVENTIONS §8: the refinement is exact without noise (< 1e-12 there);
  // 1e-9 leaves room for the solver's parameter tolerance of 1e-12.
  constexpr double kRecoveryTolerance = 1e-9;
  for (const ErrorParams truth : {ErrorParams{0.99, 0.99, 1.0},
                                  ErrorParams{1.03, 1.015, 1.0},
                                  ErrorParams{0.97, 0.985, 1.0}}) {
    for (double side_m : {1.0, 4.0}) {
      const Dataset dataset = SimulatedSquare(side_m, truth, 5, 0.0, 1);
      const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
      EXPECT_TRUE(result.usable) << result.reason;
      EXPECT_NEAR(result.e_b, truth.e_b, kRecoveryTolerance) << side_m;
      EXPECT_NEAR(result.e_d, truth.e_d, kRecoveryTolerance) << side_m;
      EXPECT_EQ(result.e_s, 1.0);  // Held: a square does not observe it.
      EXPECT_FALSE(result.estimated_scale);
      EXPECT_FALSE(result.ambiguous);
      EXPECT_EQ(result.termination, ceres::CONVERGENCE);
    }
  }
}

TEST(RefineCalibration, RecoversFromTheNominalStartToo) {
  constexpr double kRecoveryTolerance = 1e-9;  // As above.
  const ErrorParams truth{1.02, 0.99, 1.0};
  const Dataset dataset = SimulatedSquare(4.0, truth, 1, 0.0, 1, 0.0);
  RefinementOptions options;
  options.start_strategy = StartStrategy::kGiven;
  const RefinementResult result = Refine(dataset, ErrorParams(), options);
  EXPECT_NEAR(result.e_b, truth.e_b, kRecoveryTolerance);
  EXPECT_NEAR(result.e_d, truth.e_d, kRecoveryTolerance);
  EXPECT_EQ(result.num_residuals, 6);  // x, y, yaw of two runs.
}

TEST(RefineCalibration, NoisySolutionIsTheLeastSquaresOptimum) {
  const ErrorParams truth{0.99, 1.01, 1.0};
  const Dataset dataset = SimulatedSquare(4.0, truth, 5, kTable1Std4m_m, 7);
  const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
  ASSERT_TRUE(result.usable) << result.reason;
  // Same cost from the independent evaluation (rounding of ~1e-15 relative).
  const double cost =
      IndependentCost(dataset, result.e_b, result.e_d, kTable1Std4m_m);
  EXPECT_NEAR(result.final_cost, cost, 1e-9 * cost);
  // Gradient ~ 0: the central-difference gradient of the independent cost,
  // relative to the gradient a 1-std move would produce (J^T r ~ cost/std).
  const double h = 1e-6;
  const double g_b =
      (IndependentCost(dataset, result.e_b + h, result.e_d, kTable1Std4m_m) -
       IndependentCost(dataset, result.e_b - h, result.e_d, kTable1Std4m_m)) /
      (2 * h);
  const double g_d =
      (IndependentCost(dataset, result.e_b, result.e_d + h, kTable1Std4m_m) -
       IndependentCost(dataset, result.e_b, result.e_d - h, kTable1Std4m_m)) /
      (2 * h);
  // A 1e-9 error in E_b changes the gradient by H * 1e-9 ~ 1e-9/std^2 ~ 1e-3.
  // (std(E_b) ~ 1e-3 here, so H ~ 1e6): 1e-2 bounds an error of ~1e-8.
  EXPECT_LT(std::abs(g_b) * result.e_b_std * result.e_b_std, 1e-8);
  EXPECT_LT(std::abs(g_d) * result.e_d_std * result.e_d_std, 1e-8);
  // No better point on a fine grid of +-3 std around it (21 x 21).
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      if (i == 0 && j == 0) continue;
      const double e_b = result.e_b + i * 0.3 * result.e_b_std;
      const double e_d = result.e_d + j * 0.3 * result.e_d_std;
      EXPECT_GT(IndependentCost(dataset, e_b, e_d, kTable1Std4m_m),
                result.final_cost)
          << i << " " << j;
    }
  }
}

TEST(RefineCalibration, CovarianceIsTheInverseInformationFromANumericJacobian) {
  const ErrorParams truth{1.01, 0.995, 1.0};
  // Std known: sigma^2 = 1.
  Dataset dataset = SimulatedSquare(3.0, truth, 5, 0.2, 11);
  RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
  ASSERT_TRUE(result.usable);
  EXPECT_FALSE(result.noise_estimated);
  Eigen::MatrixXd jacobian =
      NumericJacobian(dataset, result.e_b, result.e_d, 0.2, 1e-6);
  Eigen::Matrix2d expected = (jacobian.transpose() * jacobian).inverse();
  ASSERT_EQ(result.covariance.rows(), 2);
  // Central differences with h = 1e-6: truncation ~h^2 f''' ~ 1e-12 relative,
  // rounding ~1e-16/1e-6 = 1e-10 relative; 1e-6 is a safe bound.
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(result.covariance(i, j),
                  expected(i, j),
                  1e-6 * std::abs(expected(i, i)))
          << i << j;
    }
  }
  // Std unknown: the covariance is scaled by sigma^2 = 2 cost / (m - p).
  dataset.has_measurement = false;
  result = Refine(dataset, ClosedFormStart(dataset));
  ASSERT_TRUE(result.usable);
  EXPECT_TRUE(result.noise_estimated);
  jacobian = NumericJacobian(dataset, result.e_b, result.e_d, 1.0, 1e-6);
  const double cost = IndependentCost(dataset, result.e_b, result.e_d, 1.0);
  const double sigma2 = 2.0 * cost / (20 - 2);
  expected = (jacobian.transpose() * jacobian).inverse() * sigma2;
  EXPECT_NEAR(result.sigma2, sigma2, 1e-9 * sigma2);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(result.covariance(i, j),
                  expected(i, j),
                  1e-6 * std::abs(expected(i, i)))
          << i << j;
    }
  }
  EXPECT_NEAR(result.e_b_std, std::sqrt(expected(0, 0)), 1e-6 * result.e_b_std);
}

TEST(RefineCalibration, HuberLossResistsAOneMetreOutlier) {
  const ErrorParams truth{0.99, 1.01, 1.0};
  const Dataset clean = SimulatedSquare(4.0, truth, 5, kTable1Std4m_m, 3);
  Dataset dirty = clean;
  dirty.runs[2].end.x_m += 1.0;  // One CW run of ten.
  RefinementOptions huber;
  huber.loss = LossType::kHuber;
  huber.loss_scale_m = 1.345 * kTable1Std4m_m;
  const RefinementResult reference = Refine(clean, ClosedFormStart(clean));
  const RefinementResult robust = Refine(dirty, ClosedFormStart(dirty), huber);
  ASSERT_TRUE(robust.usable) << robust.reason;
  EXPECT_LT(std::abs(robust.e_b - reference.e_b), 3 * reference.e_b_std);
  EXPECT_LT(std::abs(robust.e_d - reference.e_d), 3 * reference.e_d_std);
  // Automatic scale (from the known std) gives the same answer.
  RefinementOptions automatic;
  automatic.loss = LossType::kHuber;
  const RefinementResult automatic_result =
      Refine(dirty, ClosedFormStart(dirty), automatic);
  EXPECT_NEAR(automatic_result.e_b, robust.e_b, 1e-9);
  EXPECT_NEAR(automatic_result.e_d, robust.e_d, 1e-9);
  // Cauchy too.
  RefinementOptions cauchy;
  cauchy.loss = LossType::kCauchy;
  const RefinementResult cauchy_result =
      Refine(dirty, ClosedFormStart(dirty), cauchy);
  EXPECT_LT(std::abs(cauchy_result.e_b - reference.e_b), 3 * reference.e_b_std);
  EXPECT_LT(std::abs(cauchy_result.e_d - reference.e_d), 3 * reference.e_d_std);
}

TEST(RefineCalibration, OneDirectionIsNotUsable) {
  Dataset dataset = SimulatedSquare(4.0, {0.99, 1.01, 1.0}, 5, 0.0, 1);
  dataset.runs.erase(dataset.runs.begin() + 5, dataset.runs.end());  // CW only.
  RefinementResult result;
  std::string error;
  ASSERT_TRUE(RefineCalibration(
      dataset, RefinementOptions(), ErrorParams(), &result, &error))
      << error;
  EXPECT_FALSE(result.usable);
  EXPECT_NE(result.reason.find("only CW runs"), std::string::npos)
      << result.reason;
  EXPECT_NE(result.BriefReport().find("NOT usable"), std::string::npos);
}

TEST(RefineCalibration, RejectsInvalidInput) {
  Dataset dataset = SimulatedSquare(1.0, {1.0, 1.0, 1.0}, 1, 0.0, 1);
  RefinementResult result;
  std::string error;
  RefinementOptions options;
  options.max_iterations = 0;
  EXPECT_FALSE(
      RefineCalibration(dataset, options, ErrorParams(), &result, &error));
  EXPECT_NE(error.find("max_iterations"), std::string::npos) << error;
  options = RefinementOptions();
  options.box.e_d_min = 1.2;
  EXPECT_FALSE(
      RefineCalibration(dataset, options, ErrorParams(), &result, &error));
  EXPECT_NE(error.find("e_d"), std::string::npos) << error;
  dataset.runs[0].has_end = false;
  EXPECT_FALSE(RefineCalibration(
      dataset, RefinementOptions(), ErrorParams(), &result, &error));
  EXPECT_NE(error.find("cw-01"), std::string::npos) << error;
  LossType loss;
  EXPECT_TRUE(ParseLossType("cauchy", &loss));
  EXPECT_EQ(loss, LossType::kCauchy);
  EXPECT_FALSE(ParseLossType("l1", &loss));
}

TEST(RefineCalibration, RunsWithoutLogsUseTheCommandedCounts) {
  // CONVENTIONS §6: a run without a log executed the commanded square.
  const ErrorParams truth{1.01, 1.005, 1.0};
  Dataset dataset = SimulatedSquare(2.0, truth, 2, 0.0, 1);
  for (DatasetRun& run : dataset.runs) run.encoders.clear();
  const RefinementResult result = Refine(dataset, ErrorParams());
  EXPECT_NEAR(result.e_b, truth.e_b, 1e-9);  // As the noiseless recovery.
  EXPECT_NEAR(result.e_d, truth.e_d, 1e-9);
}

// Refined RMSE over seeded Monte-Carlo trials against the Cramer-Rao bound
// (the covariance at the truth, std known). 200 trials estimate an RMSE to
// a relative std of 1/sqrt(2 * 200) = 5 %; the bound of 15 % is 3 of those.
TEST(RefineCalibration, MonteCarloErrorIsOnTheCramerRaoBound) {
  const ErrorParams truth{0.99, 1.01, 1.0};
  constexpr int kTrials = 200;
  constexpr double kRelativeTolerance = 0.15;
  double sum_b = 0.0, sum_d = 0.0;
  Eigen::Matrix2d crlb = Eigen::Matrix2d::Zero();
  for (int trial = 0; trial < kTrials; ++trial) {
    const Dataset dataset =
        SimulatedSquare(4.0, truth, 5, kTable1Std4m_m, 1000 + trial);
    if (trial == 0) {
      // The bound: (J^T J)^-1 at the truth, numeric Jacobian (std known).
      const Eigen::MatrixXd jacobian =
          NumericJacobian(dataset, truth.e_b, truth.e_d, kTable1Std4m_m, 1e-6);
      crlb = (jacobian.transpose() * jacobian).inverse();
    }
    RefinementOptions options;
    options.start_strategy = StartStrategy::kGiven;
    const RefinementResult result =
        Refine(dataset, ClosedFormStart(dataset), options);
    sum_b += (result.e_b - truth.e_b) * (result.e_b - truth.e_b);
    sum_d += (result.e_d - truth.e_d) * (result.e_d - truth.e_d);
  }
  const double rmse_b = std::sqrt(sum_b / kTrials);
  const double rmse_d = std::sqrt(sum_d / kTrials);
  EXPECT_NEAR(rmse_b / std::sqrt(crlb(0, 0)), 1.0, kRelativeTolerance);
  EXPECT_NEAR(rmse_d / std::sqrt(crlb(1, 1)), 1.0, kRelativeTolerance);
}

// Position and yaw are two noise groups: a group whose std the dataset does
// not give (measurement.yaw_std_rad = 0: unknown) has its variance estimated
// from its own residuals, the other one keeps its known std. The reported
// covariance must then be the inverse information with the TRUE stds
// (central-difference Jacobian at the truth), and the estimator must reach
// that bound. Yaw is measured ~25x more precisely than position here (one
// 2 mrad heading error is ~8 mm after a 4 m side, against 50 mm position
// noise), so ignoring it or pooling it with the position residuals (one
// shared sigma^2, 1 m treated as 1 rad) is far off.
TEST(RefineCalibration, UnknownYawStdIsEstimatedAsItsOwnNoiseGroup) {
  const ErrorParams truth{1.01, 0.995, 1.0};
  constexpr double kPositionStd_m = 0.05;
  constexpr double kYawStd_rad = 0.002;
  constexpr int kTrials = 200;
  // Mean of the reported variances over 200 trials: each trial's yaw variance
  // comes from ~10 residuals (relative std sqrt(2/10) = 0.45 on sigma^2, at
  // most that on the covariance), so the mean has a relative std <= 3.2 %
  // and its square root <= 1.6 %; 5 % is 3 of those.
  constexpr double kReportedStdTolerance = 0.05;
  // RMSE over 200 trials: relative std 1/sqrt(2 * 200) = 5 %; 3 of those (as
  // MonteCarloErrorIsOnTheCramerRaoBound).
  constexpr double kRmseTolerance = 0.15;
  for (const bool position_known : {true, false}) {
    SCOPED_TRACE(position_known ? "position std known" : "no std known");
    Eigen::Matrix2d bound = Eigen::Matrix2d::Zero();
    double sum_b = 0.0, sum_d = 0.0;
    double sum_var_b = 0.0, sum_var_d = 0.0;
    for (int trial = 0; trial < kTrials; ++trial) {
      Dataset dataset = SimulatedSquare(
          4.0, truth, 5, kPositionStd_m, 3000 + trial, kYawStd_rad);
      ASSERT_TRUE(dataset.runs.front().has_end_yaw);
      dataset.measurement.yaw_std_rad = 0.0;  // Unknown.
      if (!position_known) dataset.measurement.position_std_m = 0.0;
      if (trial == 0) {
        // The runs of one direction share their counts: the Jacobian at the
        // truth does not depend on the noise.
        constexpr double h = 1e-6;
        const auto jacobian_column = [&](double db, double dd) {
          const auto plus = IndependentResiduals(dataset,
                                                 truth.e_b + db,
                                                 truth.e_d + dd,
                                                 kPositionStd_m,
                                                 kYawStd_rad);
          const auto minus = IndependentResiduals(dataset,
                                                  truth.e_b - db,
                                                  truth.e_d - dd,
                                                  kPositionStd_m,
                                                  kYawStd_rad);
          Eigen::VectorXd column(plus.size());
          for (size_t i = 0; i < plus.size(); ++i) {
            column(i) = (plus[i] - minus[i]) / (2 * h);
          }
          return column;
        };
        const Eigen::VectorXd j_b = jacobian_column(h, 0.0);
        Eigen::MatrixXd jacobian(j_b.size(), 2);
        jacobian.col(0) = j_b;
        jacobian.col(1) = jacobian_column(0.0, h);
        bound = (jacobian.transpose() * jacobian).inverse();
      }
      RefinementOptions options;
      options.start_strategy = StartStrategy::kGiven;
      const RefinementResult result =
          Refine(dataset, ClosedFormStart(dataset), options);
      ASSERT_TRUE(result.usable) << result.reason;
      EXPECT_TRUE(result.noise_estimated);
      sum_b += (result.e_b - truth.e_b) * (result.e_b - truth.e_b);
      sum_d += (result.e_d - truth.e_d) * (result.e_d - truth.e_d);
      sum_var_b += result.covariance(0, 0);
      sum_var_d += result.covariance(1, 1);
    }
    const double std_b = std::sqrt(bound(0, 0));
    const double std_d = std::sqrt(bound(1, 1));
    const std::string key = position_known ? "position_known" : "none_known";
    RecordProperty(key + "_reported_over_bound_b",
                   std::to_string(std::sqrt(sum_var_b / kTrials) / std_b));
    RecordProperty(key + "_reported_over_bound_d",
                   std::to_string(std::sqrt(sum_var_d / kTrials) / std_d));
    RecordProperty(key + "_rmse_over_bound_b",
                   std::to_string(std::sqrt(sum_b / kTrials) / std_b));
    RecordProperty(key + "_rmse_over_bound_d",
                   std::to_string(std::sqrt(sum_d / kTrials) / std_d));
    EXPECT_NEAR(
        std::sqrt(sum_var_b / kTrials) / std_b, 1.0, kReportedStdTolerance);
    EXPECT_NEAR(
        std::sqrt(sum_var_d / kTrials) / std_d, 1.0, kReportedStdTolerance);
    EXPECT_NEAR(std::sqrt(sum_b / kTrials) / std_b, 1.0, kRmseTolerance);
    EXPECT_NEAR(std::sqrt(sum_d / kTrials) / std_d, 1.0, kRmseTolerance);
  }
}

}  // namespace
}  // namespace odocal

namespace odocal {
namespace {

// Issue 8: the 16 m square, E_b = 0.96, E_d = 0.98, one noise-free run per
// direction. An independent implementation measured that Levenberg-Marquardt
// from the closed-form start settles in a wrong minimum near E_b = 0.8806,
// E_d = 1.0120; from a coarse grid it finds the truth.
TEST(RefineCalibrationGlobal, FindsTheTrueMinimumOnTheSixteenMetreSquare) {
  constexpr double kRecoveryTolerance = 1e-8;  // Issue 8: noise-free, 1e-8.
  const ErrorParams truth{0.96, 0.98, 1.0};
  const Dataset dataset = SimulatedSquare(16.0, truth, 1, 0.0, 1);
  const ErrorParams start = ClosedFormStart(dataset);
  EXPECT_GT(std::abs(start.e_b - truth.e_b), 0.03);  // The start is far off.
  RefinementOptions given;
  given.start_strategy = StartStrategy::kGiven;
  const RefinementResult local = Refine(dataset, start, given);
  EXPECT_NEAR(local.e_b, 0.8806, 1e-3);  // The independent measurement.
  EXPECT_NEAR(local.e_d, 1.0120, 1e-3);
  const RefinementResult global = Refine(dataset, start);
  EXPECT_NEAR(global.e_b, truth.e_b, kRecoveryTolerance);
  EXPECT_NEAR(global.e_d, truth.e_d, kRecoveryTolerance);
  EXPECT_TRUE(global.usable) << global.reason;
  EXPECT_FALSE(global.ambiguous);
  EXPECT_GT(global.grid_points, 0);
  // The wrong minimum was found too and reported as the runner-up.
  ASSERT_TRUE(global.has_runner_up);
  EXPECT_GT(global.runner_up.cost, global.final_cost);
}

TEST(RefineCalibrationGlobal, RecoversLargeTracksWithLargeErrorsExactly) {
  constexpr double kRecoveryTolerance = 1e-8;  // Issue 8: noise-free, 1e-8.
  for (double side_m : {10.0, 13.0, 16.0}) {
    for (const ErrorParams truth : {ErrorParams{0.95, 0.975, 1.0},
                                    ErrorParams{1.05, 1.025, 1.0},
                                    ErrorParams{0.95, 1.025, 1.0},
                                    ErrorParams{1.05, 0.975, 1.0},
                                    ErrorParams{1.02, 0.99, 1.0}}) {
      for (int runs : {1, 3}) {
        const Dataset dataset = SimulatedSquare(side_m, truth, runs, 0.0, 1);
        const RefinementResult result =
            Refine(dataset, ClosedFormStart(dataset));
        EXPECT_NEAR(result.e_b, truth.e_b, kRecoveryTolerance)
            << side_m << " m " << truth.e_b << " " << truth.e_d << " " << runs;
        EXPECT_NEAR(result.e_d, truth.e_d, kRecoveryTolerance)
            << side_m << " m " << truth.e_b << " " << truth.e_d << " " << runs;
      }
    }
  }
}

TEST(RefineCalibrationGlobal, AGoodStartGivesTheSameAnswerAsBefore) {
  const ErrorParams truth{0.99, 1.01, 1.0};
  for (uint64_t seed : {1, 2, 3}) {
    const Dataset dataset =
        SimulatedSquare(4.0, truth, 5, kTable1Std4m_m, seed);
    RefinementOptions given;
    given.start_strategy = StartStrategy::kGiven;
    const RefinementResult before =
        Refine(dataset, ClosedFormStart(dataset), given);
    const RefinementResult after = Refine(dataset, ClosedFormStart(dataset));
    // Same minimum: both converge to it to the solver's tolerance.
    EXPECT_NEAR(after.e_b, before.e_b, 1e-9) << seed;
    EXPECT_NEAR(after.e_d, before.e_d, 1e-9) << seed;
    EXPECT_FALSE(after.ambiguous) << seed;
  }
}

TEST(RefineCalibrationGlobal, FlagsTwoMinimaThatTheNoiseCannotTellApart) {
  // One run per direction on a 16 m square with 4 m of endpoint noise per
  // axis (std known): four residuals, two parameters, and minima of the box
  // whose costs differ by less than the noise explains. Ten seeds; the flag
  // must be raised exactly when the runner-up's cost is within the 95 %
  // chi-square(2) quantile (5.991, sigma^2 = 1) and it lies outside the
  // answer's 95 % confidence ellipse.
  const ErrorParams truth{0.99, 1.01, 1.0};
  constexpr double kChi2Quantile95Dof2 = 5.991;
  int flagged = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    const Dataset dataset = SimulatedSquare(16.0, truth, 1, 4.0, seed);
    const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
    ASSERT_TRUE(result.usable) << result.reason;
    ASSERT_TRUE(result.has_runner_up) << seed;
    const double delta_chi2 = 2 * (result.runner_up.cost - result.final_cost);
    EXPECT_GE(delta_chi2, 0.0);
    const Eigen::Vector2d d(result.runner_up.e_b - result.e_b,
                            result.runner_up.e_d - result.e_d);
    const double mahalanobis2 = d.dot(result.covariance.inverse() * d);
    const bool expected =
        delta_chi2 < kChi2Quantile95Dof2 && mahalanobis2 > kChi2Quantile95Dof2;
    EXPECT_EQ(result.ambiguous, expected) << seed;
    if (result.ambiguous) {
      ++flagged;
      EXPECT_NE(result.BriefReport().find("AMBIGUOUS"), std::string::npos);
    }
  }
  EXPECT_GT(flagged, 0);
}

}  // namespace
}  // namespace odocal

namespace odocal {
namespace {

// A trajectory data set simulated in memory: piecewise-constant wheel rates
// (straights, arcs both ways, turns in place), ground truth from the
// odometry of the true robot at every sample.
Dataset SimulatedTrajectories(const ErrorParams& truth, bool turn) {
  Dataset dataset;
  dataset.robot = PaperRobot();
  dataset.name = "trajectories";
  dataset.type = ExperimentType::kTrajectories;
  const RobotParams actual = ApplyErrors(dataset.robot, truth);
  for (int r = 0; r < 3; ++r) {
    DatasetRun run;
    run.id = "loop-" + std::to_string(r);
    run.encoders = {EncoderSample{}};
    const double pattern[][3] = {{120, 400, 400},
                                 {80, 300, 500},
                                 {40, -300, 300},
                                 {100, 500, 350.0 + 20 * r},
                                 {60, 400, 400},
                                 {50, 250, -250}};
    for (const auto& p : pattern) {
      for (int k = 0; k < int(p[0]); ++k) {
        const EncoderSample& last = run.encoders.back();
        const double right = turn ? p[2] : p[1];
        run.encoders.push_back({last.t_s + 0.1,
                                last.left_ticks + int64_t(p[1]),
                                last.right_ticks + int64_t(right)});
      }
    }
    const std::vector<Pose2> poses = OdometryTrajectory(actual, run.encoders);
    for (size_t i = 0; i < poses.size(); ++i) {
      run.ground_truth.push_back({run.encoders[i].t_s, poses[i]});
    }
    dataset.runs.push_back(std::move(run));
  }
  return dataset;
}

TEST(RefineCalibrationTrajectories, RecoversAllThreeErrorsWithoutNoise) {
  constexpr double kRecoveryTolerance = 1e-9;  // Noise-free: exact.
  const ErrorParams truth{1.03, 0.985, 0.97};
  const Dataset dataset = SimulatedTrajectories(truth, true);
  // 4 m segments: E_s is observable apart from E_b and recovered exactly.
  // The truth shares the wheels' clock: its offset is held at 0 (estimated,
  // the noise-free profile pins it to ~1e-6 s only, see
  // sensor_mount_refinement_test.cc).
  RefinementOptions options;
  options.segmentation.max_distance_m = 4.0;
  options.max_clock_offset_s = 0.0;
  const RefinementResult result = Refine(dataset, ErrorParams(), options);
  EXPECT_TRUE(result.usable) << result.reason;
  EXPECT_TRUE(result.estimated_scale);
  EXPECT_TRUE(result.e_s_observable) << result.e_s_reason;
  EXPECT_NEAR(result.e_b, truth.e_b, kRecoveryTolerance);
  EXPECT_NEAR(result.e_d, truth.e_d, kRecoveryTolerance);
  EXPECT_NEAR(result.e_s, truth.e_s, kRecoveryTolerance);
  EXPECT_EQ(result.covariance.rows(), 3);
  EXPECT_GT(result.num_residual_blocks, 3);  // Cut into segments.
  // One segment per run (3 residual blocks): these three runs see E_b and
  // E_s only together (|corr| > 0.99); noise-free, E_s is determined all the
  // same (its std is ~0, below 0.5 %) and estimated exactly.
  RefinementOptions rest_to_rest;
  rest_to_rest.segmentation.min_segments = 1;
  rest_to_rest.max_clock_offset_s = 0.0;
  const RefinementResult whole = Refine(dataset, ErrorParams(), rest_to_rest);
  EXPECT_EQ(whole.num_residual_blocks, 3);
  EXPECT_TRUE(whole.e_s_observable) << whole.e_s_reason;
  EXPECT_NEAR(whole.e_s, truth.e_s, 1e-6);
  // The default: fewer than 4 rest-to-rest segments, so the runs are cut
  // into rest-free windows (1/64 of the travel each).
  RefinementOptions windows;
  windows.max_clock_offset_s = 0.0;
  const RefinementResult windowed = Refine(dataset, ErrorParams(), windows);
  EXPECT_GT(windowed.num_residual_blocks, 48);
  EXPECT_TRUE(windowed.e_s_observable) << windowed.e_s_reason;
  EXPECT_NEAR(windowed.e_b, truth.e_b, kRecoveryTolerance);
  EXPECT_NEAR(windowed.e_s, truth.e_s, kRecoveryTolerance);
}

TEST(RefineCalibrationTrajectories, WithoutTurningIsNotUsable) {
  const Dataset dataset = SimulatedTrajectories({1.02, 1.0, 0.99}, false);
  const RefinementResult result = Refine(dataset, ErrorParams());
  EXPECT_FALSE(result.usable);
  EXPECT_NE(result.reason.find("turn"), std::string::npos) << result.reason;
}

// OptiOdom's measure: max over the runs of the final position error of the
// odometry against the ground truth.
double MaxFinalPositionError(const Dataset& dataset, const RobotParams& robot) {
  double worst = 0.0;
  for (const DatasetRun& run : dataset.runs) {
    const Pose2 end = IntegrateOdometry(robot, run.encoders);
    const Pose2& truth = run.ground_truth.back().T_w_b;
    worst =
        std::max(worst, std::hypot(end.x_m - truth.x_m, end.y_m - truth.y_m));
  }
  return worst;
}

Dataset LoadOptiOdom(const std::string& name) {
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(LoadDataset(
      std::string(ODOCAL_DATASETS_DIR) + "/optiodom/" + name, &dataset, &error))
      << error;
  return dataset;
}

// The authors' published OptiOdom "max final position error" of the same
// recording, calibrated on it (datasets/optiodom/published-results.csv).
TEST(RefineCalibrationOptiOdom,
     CircularRecordingsBeatNominalAndThePublishedFit) {
  const struct {
    const char* name;
    double published_m;
  } recordings[] = {{"circular/231220200121", 0.028542},
                    {"circular/250620202104", 0.009155}};
  for (const auto& recording : recordings) {
    const Dataset dataset = LoadOptiOdom(recording.name);
    const RefinementResult result = Refine(dataset, ErrorParams());
    ASSERT_TRUE(result.usable) << recording.name << ": " << result.reason;
    const double nominal = MaxFinalPositionError(dataset, dataset.robot);
    const double refined = MaxFinalPositionError(dataset, result.corrected);
    EXPECT_LT(refined, nominal) << recording.name;
    EXPECT_LT(refined, recording.published_m) << recording.name;
  }
}

TEST(RefineCalibrationOptiOdom,
     CalibrationFromCircularAndFreeBeatsNominalOnEverySquare) {
  // A held-out study over every square recording (77 s under clang's
  // ASan): its numbers are the plain build's to check (study.h).
  ODOCAL_SKIP_STUDY_IF_SANITIZED();
  // Calibrated on both circular recordings and the free one; evaluated on the
  // three square recordings (measured 26.8, 32.0, 53.8 mm vs nominal 33.3,
  // 33.5, 113.9 mm). It does not beat UMBmark fitted to square runs:
  // docs/refinement.md, "OptiOdom".
  Dataset merged = LoadOptiOdom("circular/231220200121");
  for (const char* name : {"circular/250620202104", "free/020120212354"}) {
    for (DatasetRun run : LoadOptiOdom(name).runs) {
      run.id = std::string(name) + "/" + run.id;
      merged.runs.push_back(std::move(run));
    }
  }
  const RefinementResult result = Refine(merged, ErrorParams());
  ASSERT_TRUE(result.usable) << result.reason;
  for (const char* name :
       {"square/230620202042", "square/230620202317", "square/231220200040"}) {
    const Dataset square = LoadOptiOdom(name);
    EXPECT_LT(MaxFinalPositionError(square, result.corrected),
              MaxFinalPositionError(square, square.robot))
        << name;
  }
}

TEST(RefineCalibration, AFailedEvaluationIsNotUsableAndDoesNotCrash) {
  // E_b down to 1e-200: the grid reaches wheelbases of ~1e-200 m, whose
  // headings overflow; Problem::Evaluate fails there.
  const Dataset dataset = SimulatedSquare(4.0, {0.99, 1.01, 1.0}, 2, 0.01, 3);
  RefinementOptions options;
  options.box.e_b_min = 1e-200;
  RefinementResult result;
  std::string error;
  ASSERT_TRUE(RefineCalibration(
      dataset, options, ClosedFormStart(dataset), &result, &error))
      << error;
  // counts_per_rev 1e-150: arcs of ~1e149 m per count, nowhere evaluable.
  Dataset huge_arcs = dataset;
  huge_arcs.robot.counts_per_rev = 1e-150;
  std::string message;
  if (huge_arcs.robot.IsValid(&message)) {
    ASSERT_TRUE(RefineCalibration(
        huge_arcs, RefinementOptions(), ErrorParams(), &result, &error))
        << error;
    EXPECT_FALSE(result.usable);
    EXPECT_FALSE(result.reason.empty());
  } else {
    EXPECT_FALSE(RefineCalibration(
        huge_arcs, RefinementOptions(), ErrorParams(), &result, nullptr));
  }
}

TEST(RefineCalibration, ErrorMayBeNull) {
  Dataset dataset = SimulatedSquare(1.0, {1.0, 1.0, 1.0}, 1, 0.0, 1);
  RefinementOptions options;
  options.max_iterations = 0;
  RefinementResult result;
  EXPECT_FALSE(
      RefineCalibration(dataset, options, ErrorParams(), &result, nullptr));
  // A null result is a programmer error: ErrorContractDeathTest.
}

TEST(RefineCalibrationFit, AFitWithinTheStatedNoisePassesTheChiSquareTest) {
  // With the noise stated correctly, 2 cost is chi-square with m - p dof:
  // the 99.9 % quantile rejects 0.1 % of fits, 0.2 expected in 200 trials;
  // 3 or more happen with probability ~1e-3.
  constexpr int kTrials = 200;
  constexpr int kMaxRejections = 2;
  int rejected = 0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Dataset dataset =
        SimulatedSquare(4.0, {0.99, 1.01, 1.0}, 5, 0.01, 500 + trial);
    const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
    ASSERT_TRUE(result.fit_tested);
    // 20 residuals (x, y of 10 runs), 2 parameters: 18 dof, 42.312 in the
    // tables; Wilson-Hilferty is within 1 %.
    EXPECT_NEAR(result.chi_square_quantile, 42.312, 0.42);
    if (!result.usable) ++rejected;
  }
  EXPECT_LE(rejected, kMaxRejections);
}

TEST(RefineCalibrationFit, NoiseFarBeyondTheStatedStdIsNotUsable) {
  // The runs scatter with 10 mm but the dataset states 1 mm: 2 cost is
  // ~100 x 18 dof, far above the quantile 42.3.
  Dataset dataset = SimulatedSquare(4.0, {0.99, 1.01, 1.0}, 5, 0.01, 7);
  dataset.measurement.position_std_m = 0.001;
  const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
  EXPECT_TRUE(result.fit_tested);
  EXPECT_GT(result.chi_square, 10.0 * result.chi_square_quantile);
  EXPECT_FALSE(result.usable);
  EXPECT_NE(result.reason.find("more error than the stated noise"),
            std::string::npos)
      << result.reason;
  // Unknown noise: nothing to test against.
  dataset.measurement.position_std_m = 0.0;
  EXPECT_FALSE(Refine(dataset, ClosedFormStart(dataset)).fit_tested);
}

TEST(RefineCalibrationScale, ASquareNeverObservesTheScale) {
  const Dataset dataset = SimulatedSquare(4.0, {0.99, 1.01, 1.0}, 5, 0.01, 3);
  const RefinementResult result = Refine(dataset, ClosedFormStart(dataset));
  EXPECT_FALSE(result.e_s_observable);
  EXPECT_NE(result.e_s_reason.find("closed square"), std::string::npos);
}

TEST(RefineCalibrationScale, HoldModeHoldsTheScaleOnTrajectories) {
  const ErrorParams truth{1.03, 0.985, 1.0};
  const Dataset dataset = SimulatedTrajectories(truth, true);
  RefinementOptions options;
  options.scale = ScaleMode::kHold;
  options.max_clock_offset_s = 0.0;  // One clock (see above).
  const RefinementResult result = Refine(dataset, ErrorParams(), options);
  EXPECT_TRUE(result.usable) << result.reason;
  EXPECT_FALSE(result.estimated_scale);
  EXPECT_FALSE(result.e_s_observable);
  EXPECT_EQ(result.e_s, 1.0);
  EXPECT_EQ(result.covariance.rows(), 2);
  EXPECT_NEAR(result.e_b, truth.e_b, 1e-9);  // Noise-free, E_s really 1.
  EXPECT_NEAR(result.e_d, truth.e_d, 1e-9);
}

TEST(RefineCalibrationOptiOdom, EveryCircularAndFreeRecordingIsCalibrated) {
  // A study over the circular and free recordings (42 s under clang's
  // ASan); CircularRecordingsBeatNominalAndThePublishedFit runs the real
  // recordings there (study.h).
  ODOCAL_SKIP_STUDY_IF_SANITIZED();
  // None refused: the free recording has one run, cut into rest-free
  // windows (docs/refinement.md, "Rest-free drives"), enough to estimate
  // position and yaw slip apart; with one segment it could not (its ratio is
  // fixed then: "Noise groups").
  for (const char* name : {"circular/231220200121",
                           "circular/250620202104",
                           "free/020120212354"}) {
    const Dataset dataset = LoadOptiOdom(name);
    const RefinementResult result = Refine(dataset, ErrorParams());
    EXPECT_TRUE(result.usable) << name << ": " << result.reason;
    EXPECT_LT(MaxFinalPositionError(dataset, result.corrected),
              MaxFinalPositionError(dataset, dataset.robot))
        << name;
    // Held or estimated, the result says which and why.
    EXPECT_EQ(result.estimated_scale, result.e_s_observable) << name;
    if (!result.e_s_observable) {
      EXPECT_EQ(result.e_s, 1.0) << name;
      EXPECT_EQ(result.covariance.rows(), 2) << name;
      EXPECT_FALSE(result.e_s_reason.empty()) << name;
    }
  }
  const RefinementResult windowed =
      Refine(LoadOptiOdom("free/020120212354"), ErrorParams());
  EXPECT_FALSE(windowed.segment_noise_ratio_fixed);
  EXPECT_GT(windowed.num_residual_blocks, 48);
  RefinementOptions rest_to_rest;
  rest_to_rest.segmentation.min_segments = 1;
  const RefinementResult free_run =
      Refine(LoadOptiOdom("free/020120212354"), ErrorParams(), rest_to_rest);
  EXPECT_TRUE(free_run.segment_noise_ratio_fixed);
  EXPECT_NEAR(free_run.segment_yaw_std_rad / free_run.segment_position_std_m,
              kFixedSegmentYawPerPosition_rad_per_m,
              1e-12);
}

}  // namespace
}  // namespace odocal
