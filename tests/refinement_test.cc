#include "odocal/refinement.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Dense"
#include "gtest/gtest.h"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/internal/normalize_angle.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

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

ErrorParams ClosedFormStart(const Dataset& dataset) {
  ErrorParams start;
  std::string error;
  EXPECT_TRUE(DefaultRefinementStart(dataset, &start, &error)) << error;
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
// that (E_b, E_d) describe (types.h ApplyErrors), whitened by 'std_m'.
std::vector<double> IndependentResiduals(const Dataset& dataset,
                                         double e_b,
                                         double e_d,
                                         double std_m) {
  const RobotParams robot = ApplyErrors(dataset.robot, {e_b, e_d, 1.0});
  std::vector<double> residuals;
  for (const DatasetRun& run : dataset.runs) {
    const Pose2 end = IntegrateOdometry(robot, run.encoders);
    residuals.push_back((end.x_m - run.end.x_m) / std_m);
    residuals.push_back((end.y_m - run.end.y_m) / std_m);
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
  // No better point on a fine grid of +-3 std around it (41 x 41).
  for (int i = -20; i <= 20; ++i) {
    for (int j = -20; j <= 20; ++j) {
      if (i == 0 && j == 0) continue;
      const double e_b = result.e_b + i * 0.15 * result.e_b_std;
      const double e_d = result.e_d + j * 0.15 * result.e_d_std;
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

}  // namespace
}  // namespace odocal
