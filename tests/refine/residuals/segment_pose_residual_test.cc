#include "odocal/refine/residuals/segment_pose_residual.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "ceres/ceres.h"
#include "ceres/gradient_checker.h"
#include "gtest/gtest.h"
#include "odocal/core/count_increments.h"
#include "odocal/odometry.h"
#include "odocal/refine/segment_predictions.h"
#include "odocal/simulation.h"
#include "test_util/commanded.h"

namespace odocal::internal {
namespace {

// A few hundred double operations: a few ulps of metres.
constexpr double kExactTolerance = 1e-12;

std::shared_ptr<const std::vector<CountIncrement>> Share(
    std::vector<CountIncrement> increments) {
  return std::make_shared<const std::vector<CountIncrement>>(
      std::move(increments));
}

TEST(SegmentPoseResidual, IsZeroAtTheTrueParameters) {
  const RobotParams nominal = PaperRobot();
  const ErrorParams truth{0.97, 1.02, 1.01};
  const auto log =
      testing::CommandedCounts(nominal, 2.0, Direction::kCcw, 0.2, 0.1);
  // The measured end: the counts integrated by the odometry with the true
  // robot (RobotParams path, not the error-parameter path of the residual).
  const Pose2 end = IntegrateOdometry(ApplyErrors(nominal, truth), log);
  const Pose2 measured{end.x_m, end.y_m, NormalizeAngle(end.yaw_rad)};
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share(IncrementsFromLog(log)), nominal, measured, true, 0.01, 0.002));
  const double params[3] = {truth.e_b, truth.e_d, truth.e_s};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  // Whitened by 1/0.01 and 1/0.002: 1e-12 m becomes 1e-10.
  EXPECT_NEAR(residuals[0], 0.0, 100 * kExactTolerance);
  EXPECT_NEAR(residuals[1], 0.0, 100 * kExactTolerance);
  EXPECT_NEAR(residuals[2], 0.0, 500 * kExactTolerance);
}

TEST(SegmentPoseResidual, GoldenValueOfAStraightAndATurnInPlace) {
  // Nominal D = 0.15 m, b = 0.385 m, cpr = 10000. Increments: 1000 counts
  // straight on both wheels, then -500/+500 (turn in place, left).
  // With E_b = 1.1, E_d = 1, E_s = 1.2: arc per count k = 1.2 pi 0.15/1e4,
  // x = 1000 k, y = 0, yaw = 1000 k / (1.1 * 0.385) (d_R - d_L = 1000 k).
  const RobotParams nominal = PaperRobot();
  const double k = 1.2 * M_PI * 0.15 / 1e4;
  const double x = 1000 * k;
  const double yaw = 1000 * k / (1.1 * 0.385);
  const Pose2 measured{0.5, 0.25, 0.1};
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share({{1000, 1000}, {-500, 500}}), nominal, measured, true, 0.5, 0.2));
  const double params[3] = {1.1, 1.0, 1.2};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  EXPECT_NEAR(residuals[0], (x - 0.5) / 0.5, kExactTolerance);
  EXPECT_NEAR(residuals[1], (0.0 - 0.25) / 0.5, kExactTolerance);
  EXPECT_NEAR(residuals[2], (yaw - 0.1) / 0.2, kExactTolerance);
  // Without yaw: two residuals.
  std::unique_ptr<ceres::CostFunction> no_yaw(SegmentPoseResidual::Create(
      Share({{1000, 1000}}), nominal, measured, false, 0.5, 0.2));
  EXPECT_EQ(no_yaw->num_residuals(), 2);
}

TEST(SegmentPoseResidual, YawResidualWrapsAcrossFullTurns) {
  // A CW square turns -2 pi; a measured yaw of ~0 must give a small residual.
  const RobotParams nominal = PaperRobot();
  const auto log =
      testing::CommandedCounts(nominal, 1.0, Direction::kCw, 0.2, 0.1);
  const Pose2 end = IntegrateOdometry(nominal, log);
  ASSERT_LT(end.yaw_rad, -6.0);
  const Pose2 measured{end.x_m, end.y_m, end.yaw_rad + 2 * M_PI + 0.01};
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share(IncrementsFromLog(log)), nominal, measured, true, 1.0, 1.0));
  const double params[3] = {1.0, 1.0, 1.0};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  EXPECT_NEAR(residuals[2], -0.01, 1e-9);
}

TEST(SegmentPoseResidual, JacobianMatchesNumericDifferentiation) {
  const RobotParams nominal = PaperRobot();
  // A curved, irregular log: every sample different.
  std::vector<CountIncrement> increments;
  for (int i = 0; i < 200; ++i) {
    increments.push_back({300.0 + (i % 7) * 11.0, 280.0 + (i % 5) * 23.0});
  }
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share(increments), nominal, {1.0, 0.5, 0.3}, true, 0.05, 0.01));
  std::vector<const ceres::Manifold*>* manifolds = nullptr;  // 2.1: typed null.
  // Ridders' method from a small initial step (the default 1e-2 relative step
  // gives 1 % errors on 1/b terms; see the common rules).
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-6;
  ceres::GradientChecker checker(cost.get(), manifolds, numeric_options);
  // The checker compares entry by entry. Ridders' differences carry an
  // absolute rounding noise of ~10 eps |r| / h = 10 * 1e-16 * 60 / 1e-6 ~ 6e-8
  // (|r| ~ 60 whitened, h ~ 1e-6): on the smallest entry here (d x / d E_b ~
  // 0.1) that is ~6e-7 relative, so the bound is 2e-6; the large entries
  // (~1e2..1e3) agree to ~1e-10.
  constexpr double kRelativePrecision = 2e-6;
  for (const auto& at : {std::vector<double>{0.97, 1.03, 0.99},
                         std::vector<double>{1.2, 0.92, 1.1}}) {
    const double* blocks[] = {at.data()};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(blocks, kRelativePrecision, &results))
        << results.error_log;
  }
}

TEST(MergeProportionalIncrements, LeavesTheIntegratedPoseUnchanged) {
  const RobotParams nominal = PaperRobot();
  const auto log =
      testing::CommandedCounts(nominal, 4.0, Direction::kCw, 0.2, 0.1);
  const auto increments = IncrementsFromLog(log);
  const auto merged = MergeProportionalIncrements(increments);
  // Left and right segment ends are rounded separately (CONVENTIONS §7), so
  // samples inside a segment differ by a count now and then and only runs of
  // equal samples merge; what matters is that the pose does not change.
  EXPECT_EQ(increments.size(), 864u);
  EXPECT_LT(merged.size(), increments.size() / 4);
  for (const auto& e : {ErrorParams{1.0, 1.0, 1.0},
                        ErrorParams{0.96, 1.03, 1.02},
                        ErrorParams{1.2, 0.9, 0.8}}) {
    const auto scales = WheelScalesFromErrors(nominal, e.e_b, e.e_d, e.e_s);
    const auto a = IntegrateIncrements(increments, scales);
    const auto b = IntegrateIncrements(merged, scales);
    // 864 vs 8 steps of rounding on a 4 m square: ~1e-14 m.
    EXPECT_NEAR(a.x_m, b.x_m, kExactTolerance);
    EXPECT_NEAR(a.y_m, b.y_m, kExactTolerance);
    EXPECT_NEAR(a.yaw_rad, b.yaw_rad, kExactTolerance);
  }
  // Different directions of travel are never merged (a reversal is a cusp).
  EXPECT_EQ(MergeProportionalIncrements({{10, 20}, {-10, -20}}).size(), 2u);
  EXPECT_EQ(MergeProportionalIncrements({{10, 20}, {20, 40}, {0, 0}}).size(),
            1u);
  EXPECT_EQ(MergeProportionalIncrements({{10, 20}, {20, 41}}).size(), 2u);
  // Straights and turns in place: one arc each.
  const auto arcs = MergeProportionalIncrements(
      {{10, 10}, {20, 20}, {-5, 5}, {-10, 10}, {0, 0}, {3, 4}});
  ASSERT_EQ(arcs.size(), 3u);
  EXPECT_EQ(arcs[0].left, 30.0);
  EXPECT_EQ(arcs[1].right, 15.0);
  EXPECT_EQ(arcs[2].right, 4.0);
}

TEST(IncrementsBetween, InterpolatesPartialSamples) {
  const std::vector<EncoderSample> log = {
      {0.0, 0, 0}, {1.0, 10, 20}, {2.0, 30, 40}, {3.0, 30, 100}};
  // [0.5, 2.5]: half of the first sample, the second, half of the third.
  const auto increments = IncrementsBetween(log, 0.5, 2.5);
  ASSERT_EQ(increments.size(), 3u);
  EXPECT_DOUBLE_EQ(increments[0].left, 5.0);
  EXPECT_DOUBLE_EQ(increments[0].right, 10.0);
  EXPECT_DOUBLE_EQ(increments[1].left, 20.0);
  EXPECT_DOUBLE_EQ(increments[1].right, 20.0);
  EXPECT_DOUBLE_EQ(increments[2].left, 0.0);
  EXPECT_DOUBLE_EQ(increments[2].right, 30.0);
  // On sample times exactly: whole samples.
  const auto whole = IncrementsBetween(log, 1.0, 3.0);
  ASSERT_EQ(whole.size(), 2u);
  EXPECT_DOUBLE_EQ(whole[0].left, 20.0);
  EXPECT_DOUBLE_EQ(whole[1].right, 60.0);
}

TEST(SharedSegmentPoseCostFunction, EqualsTheAutodiffTwinForEveryRunOfALog) {
  const RobotParams nominal = PaperRobot();
  std::vector<CountIncrement> log;
  for (int i = 0; i < 300; ++i) {
    log.push_back({250.0 + (i % 9) * 13.0, 310.0 - (i % 4) * 17.0});
  }
  const auto increments = Share(log);
  double point[3] = {1.0, 1.0, 1.0};
  SegmentPredictions predictions({increments}, nominal, point);
  const Pose2 measured[2] = {{1.0, 2.0, 0.3}, {1.1, 1.9, -3.0}};
  const bool use_yaw[2] = {true, false};
  std::unique_ptr<ceres::CostFunction> shared[2], twin[2];
  for (int k = 0; k < 2; ++k) {
    SegmentPoseMeasurement measurement;
    ASSERT_TRUE(MakeSegmentPoseMeasurement(
        measured[k], use_yaw[k], 0.05, 0.01, &measurement));
    shared[k] = std::make_unique<SharedSegmentPoseCostFunction>(
        predictions.prediction(0), measurement);
    twin[k].reset(SegmentPoseResidual::Create(
        increments, nominal, measured[k], use_yaw[k], 0.05, 0.01));
    EXPECT_EQ(shared[k]->num_residuals(), twin[k]->num_residuals());
  }
  // Alternate points, with and without Jacobians, as Ceres drives the
  // callback: PrepareForEvaluation, then every residual block.
  const double points[][3] = {{0.97, 1.03, 0.99},
                              {0.97, 1.03, 0.99},
                              {1.1, 0.95, 1.0},
                              {0.97, 1.03, 0.99}};
  for (int p = 0; p < 4; ++p) {
    for (bool with_jacobian : {false, true}) {
      std::copy(points[p], points[p] + 3, point);
      predictions.PrepareForEvaluation(with_jacobian, /*new_point=*/true);
      for (int k = 0; k < 2; ++k) {
        const double* blocks[] = {points[p]};
        double r_shared[3], r_twin[3], j_shared[9], j_twin[9];
        double* jac_shared[] = {j_shared};
        double* jac_twin[] = {j_twin};
        ASSERT_TRUE(shared[k]->Evaluate(
            blocks, r_shared, with_jacobian ? jac_shared : nullptr));
        ASSERT_TRUE(twin[k]->Evaluate(
            blocks, r_twin, with_jacobian ? jac_twin : nullptr));
        // Residuals: the same template steps in double, equal to the last
        // bit; with the Jacobian the twin's values come from Jet arithmetic
        // (ceres divides by multiplying with the inverse): a few ulps. The
        // Jacobian is the callback's analytic one against autodiff: the same
        // derivatives by different sums over 300 steps, ~1e-13 relative
        // (segment_predictions_test bounds the pass at 1e-10).
        constexpr double kJetValueTolerance = 1e-13;
        constexpr double kJacobianTolerance = 1e-10;
        for (int i = 0; i < twin[k]->num_residuals(); ++i) {
          if (!with_jacobian) {
            EXPECT_EQ(r_shared[i], r_twin[i]) << p << k << i;
            continue;
          }
          EXPECT_NEAR(r_shared[i],
                      r_twin[i],
                      kJetValueTolerance * std::max(1.0, std::abs(r_twin[i])))
              << p << k << i;
          for (int j = 0; j < 3; ++j) {
            const double expected = j_twin[i * 3 + j];
            EXPECT_NEAR(j_shared[i * 3 + j],
                        expected,
                        kJacobianTolerance * std::max(1.0, std::abs(expected)))
                << p << k << i;
          }
        }
      }
    }
  }
}

TEST(SharedSegmentPoseCostFunction, HasTheJacobianAfterACostOnlyPass) {
  // Ceres evaluates a candidate's cost, then asks for the Jacobian at the
  // accepted point without a new evaluation point: one pass serves both.
  const RobotParams nominal = PaperRobot();
  double point[3] = {1.0, 1.0, 1.0};
  const auto increments = Share({{100, 120}, {300, 250}});
  SegmentPredictions predictions({increments}, nominal, point);
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/false, true);
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/true, false);
  SegmentPoseMeasurement measurement;
  ASSERT_TRUE(
      MakeSegmentPoseMeasurement(Pose2(), true, 0.1, 0.1, &measurement));
  SharedSegmentPoseCostFunction cost(predictions.prediction(0), measurement);
  std::unique_ptr<ceres::CostFunction> twin(SegmentPoseResidual::Create(
      increments, nominal, Pose2(), true, 0.1, 0.1));
  const double* blocks[] = {point};
  double residuals[3], jacobian[9], twin_residuals[3], twin_jacobian[9];
  double* jacobians[] = {jacobian};
  double* twin_jacobians[] = {twin_jacobian};
  ASSERT_TRUE(cost.Evaluate(blocks, residuals, jacobians));
  ASSERT_TRUE(twin->Evaluate(blocks, twin_residuals, twin_jacobians));
  EXPECT_EQ(predictions.num_passes(), 1);
  // Two steps: a few roundings of derivatives ~1e2 (whitened by 10).
  constexpr double kJacobianTolerance = 1e-12;
  for (int i = 0; i < 9; ++i) {
    EXPECT_NEAR(jacobian[i], twin_jacobian[i], kJacobianTolerance) << i;
  }
}

TEST(MakeSegmentPoseMeasurement, RejectsNonPositiveStds) {
  SegmentPoseMeasurement measurement;
  EXPECT_FALSE(
      MakeSegmentPoseMeasurement(Pose2(), false, 0.0, 1.0, &measurement));
  EXPECT_FALSE(
      MakeSegmentPoseMeasurement(Pose2(), true, 1.0, -1.0, &measurement));
  EXPECT_FALSE(
      MakeSegmentPoseMeasurement(Pose2(), false, 1e-320, 1.0, &measurement));
  // Without yaw the yaw std is not used.
  EXPECT_TRUE(
      MakeSegmentPoseMeasurement(Pose2(), false, 1.0, 0.0, &measurement));
  EXPECT_EQ(measurement.num_residuals(), 2);
}

std::vector<EncoderSample> Cumulative(const std::vector<CountIncrement>& incs) {
  std::vector<EncoderSample> log = {EncoderSample{}};
  for (const auto& inc : incs) {
    log.push_back({log.back().t_s + 0.1,
                   log.back().left_ticks + int64_t(inc.left),
                   log.back().right_ticks + int64_t(inc.right)});
  }
  return log;
}

TEST(SegmentPoseResidual, IsZeroOnAGroundTruthSegmentAtTheTrueParameters) {
  const RobotParams nominal = PaperRobot();
  const ErrorParams truth{1.03, 0.98, 0.97};
  std::vector<CountIncrement> increments;
  for (int i = 0; i < 100; ++i) increments.push_back({200.0 + i, 260.0 - i});
  // Ground truth of the whole path from the odometry with the true robot;
  // the segment [30, 80] is measured between two of its poses.
  const auto poses =
      OdometryTrajectory(ApplyErrors(nominal, truth), Cumulative(increments));
  // T_b0_b1 = T_o_b0^-1 T_o_b1, written out here (core/pose2.h has
  // RelativePose).
  const Pose2& b0 = poses[30];
  const Pose2& b1 = poses[80];
  const double c = std::cos(b0.yaw_rad), s = std::sin(b0.yaw_rad);
  const Pose2 measured{c * (b1.x_m - b0.x_m) + s * (b1.y_m - b0.y_m),
                       -s * (b1.x_m - b0.x_m) + c * (b1.y_m - b0.y_m),
                       NormalizeAngle(b1.yaw_rad - b0.yaw_rad)};
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share(std::vector<CountIncrement>(increments.begin() + 30,
                                        increments.begin() + 80)),
      nominal,
      measured,
      /*use_yaw=*/true,
      0.01,
      0.01));
  const double params[3] = {truth.e_b, truth.e_d, truth.e_s};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  for (double r : residuals) EXPECT_NEAR(r, 0.0, 100 * kExactTolerance);
}

TEST(SegmentPoseResidual, GoldenValueOfOneArc) {
  // One increment (l, r) = (1000, 2000) with E = (1, 1, 1): d_L = 1000 k,
  // d_R = 2000 k, k = pi 0.15/1e4; ds = 1500 k, dtheta = 1000 k / 0.385;
  // x = ds sinc(dtheta/2) cos(dtheta/2), y = ... sin(dtheta/2).
  const RobotParams nominal = PaperRobot();
  const double k = M_PI * 0.15 / 1e4;
  const double ds = 1500 * k, dtheta = 1000 * k / 0.385;
  const double chord = ds * std::sin(dtheta / 2) / (dtheta / 2);
  const double x = chord * std::cos(dtheta / 2),
               y = chord * std::sin(dtheta / 2);
  const Pose2 measured{0.1, 0.02, 0.05};
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share({{1000, 2000}}), nominal, measured, /*use_yaw=*/true, 0.1, 0.5));
  const double params[3] = {1.0, 1.0, 1.0};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  EXPECT_NEAR(residuals[0], (x - 0.1) / 0.1, kExactTolerance);
  EXPECT_NEAR(residuals[1], (y - 0.02) / 0.1, kExactTolerance);
  EXPECT_NEAR(residuals[2], (dtheta - 0.05) / 0.5, kExactTolerance);
}

TEST(SegmentPoseResidual, SegmentJacobianMatchesNumericDifferentiation) {
  const RobotParams nominal = PaperRobot();
  std::vector<CountIncrement> increments;
  for (int i = 0; i < 60; ++i) {
    increments.push_back({400.0 - (i % 3) * 50.0, 300.0 + (i % 4) * 40.0});
  }
  std::unique_ptr<ceres::CostFunction> cost(SegmentPoseResidual::Create(
      Share(increments), nominal, {0.8, 0.3, 0.4}, true, 0.02, 0.01));
  std::vector<const ceres::Manifold*>* manifolds = nullptr;  // 2.1: typed null.
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-6;
  ceres::GradientChecker checker(cost.get(), manifolds, numeric_options);
  // As for the end pose above: Ridders' differences agree to ~1e-9 relative.
  constexpr double kRelativePrecision = 1e-7;
  for (const auto& at : {std::vector<double>{1.0, 1.0, 1.0},
                         std::vector<double>{0.85, 1.08, 1.15}}) {
    const double* blocks[] = {at.data()};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(blocks, kRelativePrecision, &results))
        << results.error_log;
  }
}

}  // namespace
}  // namespace odocal::internal
