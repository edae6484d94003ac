#include "odocal/refine/residuals/relative_pose_residual.h"

#include <cmath>
#include <memory>
#include <vector>

#include "ceres/ceres.h"
#include "ceres/gradient_checker.h"
#include "gtest/gtest.h"
#include "odocal/odometry.h"

namespace odocal::internal {
namespace {

constexpr double kExactTolerance = 1e-12;

TEST(RelativePose, ExpressesTheMotionInTheStartFrame) {
  // b0 at (1, 2) heading +y; b1 at (1, 3) heading -x: one metre forward,
  // then a left turn of pi/2.
  const Pose2 motion = RelativePose({1.0, 2.0, M_PI / 2}, {1.0, 3.0, M_PI});
  EXPECT_NEAR(motion.x_m, 1.0, kExactTolerance);
  EXPECT_NEAR(motion.y_m, 0.0, kExactTolerance);
  EXPECT_NEAR(motion.yaw_rad, M_PI / 2, kExactTolerance);
  // Wrapping: from yaw 3 to yaw -3 is a turn of 2 pi - 6.
  EXPECT_NEAR(RelativePose({0, 0, 3.0}, {0, 0, -3.0}).yaw_rad,
              2 * M_PI - 6.0,
              kExactTolerance);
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

TEST(RelativePoseResidual, IsZeroAtTheTrueParameters) {
  const RobotParams nominal;
  const ErrorParams truth{1.03, 0.98, 0.97};
  std::vector<CountIncrement> increments;
  for (int i = 0; i < 100; ++i) increments.push_back({200.0 + i, 260.0 - i});
  // Ground truth of the whole path from the odometry with the true robot;
  // the segment [30, 80] is measured between two of its poses.
  const auto poses =
      OdometryTrajectory(ApplyErrors(nominal, truth), Cumulative(increments));
  const Pose2 measured = RelativePose(poses[30], poses[80]);
  std::unique_ptr<ceres::CostFunction> cost(RelativePoseResidual::Create(
      std::vector<CountIncrement>(increments.begin() + 30,
                                  increments.begin() + 80),
      nominal,
      measured,
      0.01,
      0.01));
  const double params[3] = {truth.e_b, truth.e_d, truth.e_s};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  for (double r : residuals) EXPECT_NEAR(r, 0.0, 100 * kExactTolerance);
}

TEST(RelativePoseResidual, GoldenValueOfOneArc) {
  // One increment (l, r) = (1000, 2000) with E = (1, 1, 1): d_L = 1000 k,
  // d_R = 2000 k, k = pi 0.15/1e4; ds = 1500 k, dtheta = 1000 k / 0.385;
  // x = ds sinc(dtheta/2) cos(dtheta/2), y = ... sin(dtheta/2).
  const RobotParams nominal;
  const double k = M_PI * 0.15 / 1e4;
  const double ds = 1500 * k, dtheta = 1000 * k / 0.385;
  const double chord = ds * std::sin(dtheta / 2) / (dtheta / 2);
  const double x = chord * std::cos(dtheta / 2),
               y = chord * std::sin(dtheta / 2);
  const Pose2 measured{0.1, 0.02, 0.05};
  std::unique_ptr<ceres::CostFunction> cost(RelativePoseResidual::Create(
      {{1000, 2000}}, nominal, measured, 0.1, 0.5));
  const double params[3] = {1.0, 1.0, 1.0};
  const double* blocks[] = {params};
  double residuals[3];
  ASSERT_TRUE(cost->Evaluate(blocks, residuals, nullptr));
  EXPECT_NEAR(residuals[0], (x - 0.1) / 0.1, kExactTolerance);
  EXPECT_NEAR(residuals[1], (y - 0.02) / 0.1, kExactTolerance);
  EXPECT_NEAR(residuals[2], (dtheta - 0.05) / 0.5, kExactTolerance);
}

TEST(RelativePoseResidual, JacobianMatchesNumericDifferentiation) {
  const RobotParams nominal;
  std::vector<CountIncrement> increments;
  for (int i = 0; i < 60; ++i) {
    increments.push_back({400.0 - (i % 3) * 50.0, 300.0 + (i % 4) * 40.0});
  }
  std::unique_ptr<ceres::CostFunction> cost(RelativePoseResidual::Create(
      increments, nominal, {0.8, 0.3, 0.4}, 0.02, 0.01));
  std::vector<const ceres::Manifold*>* manifolds = nullptr;  // 2.1: typed null.
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-6;
  ceres::GradientChecker checker(cost.get(), manifolds, numeric_options);
  // As for EndPoseResidual: Ridders' differences agree to ~1e-9 relative.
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
