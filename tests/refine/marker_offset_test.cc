// The ground-truth marker offset (docs/refinement.md, "Marker offset"): the
// conjugation T_b_m * M * T_b_m^-1 against an independent SE(2) composition,
// the decorated residual's Jacobian against numeric differentiation, and the
// refinement on simulated recordings with a known offset.
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "ceres/ceres.h"
#include "ceres/gradient_checker.h"
#include "gtest/gtest.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/dataset.h"
#include "odocal/refine/residuals/marker_offset_residual.h"
#include "odocal/refine/residuals/segment_pose_residual.h"
#include "odocal/refinement.h"

namespace odocal::internal {
namespace {

// A few dozen double operations on numbers of order 1: a few ulps.
constexpr double kExactTolerance = 1e-12;

Eigen::Matrix3d Homogeneous(double x_m, double y_m, double yaw_rad) {
  Eigen::Matrix3d t;
  t << std::cos(yaw_rad), -std::sin(yaw_rad), x_m, std::sin(yaw_rad),
      std::cos(yaw_rad), y_m, 0.0, 0.0, 1.0;
  return t;
}

Pose2 FromHomogeneous(const Eigen::Matrix3d& t) {
  return {t(0, 2), t(1, 2), std::atan2(t(1, 0), t(0, 0))};
}

// T_a_b * T_b_c by 3 x 3 matrices: independent of the code under test.
Pose2 Compose(const Pose2& a, const Pose2& b) {
  return FromHomogeneous(Homogeneous(a.x_m, a.y_m, a.yaw_rad) *
                         Homogeneous(b.x_m, b.y_m, b.yaw_rad));
}

Pose2 Inverse(const Pose2& a) {
  return FromHomogeneous(Homogeneous(a.x_m, a.y_m, a.yaw_rad).inverse());
}

TEST(BaseMotionFromMarkerMotion, IsTheConjugateOfTheMarkerMotion) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Pose2 T_m0_m1{2.0 * u(rng), 2.0 * u(rng), M_PI * u(rng)};
    const double T_b_m[3] = {0.2 * u(rng), 0.2 * u(rng), 0.5 * u(rng)};
    const Pose2 offset{T_b_m[0], T_b_m[1], T_b_m[2]};
    const Pose2 expected = Compose(Compose(offset, T_m0_m1), Inverse(offset));
    const Pose2T<double> base = BaseMotionFromMarkerMotion(T_m0_m1, T_b_m);
    EXPECT_NEAR(base.x_m, expected.x_m, kExactTolerance);
    EXPECT_NEAR(base.y_m, expected.y_m, kExactTolerance);
    EXPECT_NEAR(
        NormalizeAngle(base.yaw_rad - expected.yaw_rad), 0.0, kExactTolerance);
  }
}

TEST(BaseMotionFromMarkerMotion, GoldenValues) {
  // A quarter turn left with the marker 0.1 m ahead of the axle: the marker
  // moves (1, 0) in its start frame; the axle starts 0.1 m behind it and
  // ends 0.1 m behind the marker's end, along the new heading +y:
  // base start (-0.1, 0), end (1, -0.1) in the marker's start frame, so in
  // the base start frame t = (1.1, -0.1) = (1, 0) + (I - R(pi/2)) (0.1, 0).
  const double ahead[3] = {0.1, 0.0, 0.0};
  const Pose2T<double> a =
      BaseMotionFromMarkerMotion(Pose2{1.0, 0.0, M_PI / 2}, ahead);
  EXPECT_NEAR(a.x_m, 1.1, kExactTolerance);
  EXPECT_NEAR(a.y_m, -0.1, kExactTolerance);
  EXPECT_NEAR(a.yaw_rad, M_PI / 2, kExactTolerance);
  // A marker frame turned +pi/2 against the base: its forward motion of 1 m
  // is the base's motion of 1 m to the left; no rotation, no lever arm.
  const double turned[3] = {0.3, -0.2, M_PI / 2};
  const Pose2T<double> b =
      BaseMotionFromMarkerMotion(Pose2{1.0, 0.0, 0.0}, turned);
  EXPECT_NEAR(b.x_m, 0.0, kExactTolerance);
  EXPECT_NEAR(b.y_m, 1.0, kExactTolerance);
  EXPECT_NEAR(b.yaw_rad, 0.0, kExactTolerance);
}

std::shared_ptr<const std::vector<CountIncrement>> ArcLog() {
  std::vector<CountIncrement> increments;
  for (int k = 0; k < 40; ++k) increments.push_back({424.0, 424.0});
  for (int k = 0; k < 60; ++k) increments.push_back({300.0, 548.0});
  for (int k = 0; k < 15; ++k) increments.push_back({-300.0, 300.0});
  return std::make_shared<const std::vector<CountIncrement>>(increments);
}

TEST(MarkerOffsetSegmentCostFunction, IsZeroAtTheTrueErrorsAndOffset) {
  const RobotParams nominal = PaperRobot();
  const ErrorParams truth{1.012, 0.9985, 1.0};
  const auto log = ArcLog();
  const Pose2T<double> base = IntegrateIncrements(
      *log, WheelScalesFromErrors(nominal, truth.e_b, truth.e_d, truth.e_s));
  const Pose2 offset{0.05, -0.02, 0.5 * M_PI / 180.0};
  // The marker motion, composed independently: T_b_m^-1 T_b0_b1 T_b_m.
  const Pose2 marker =
      Compose(Compose(Inverse(offset), Pose2{base.x_m, base.y_m, base.yaw_rad}),
              offset);
  MarkerOffsetSegmentCostFunction cost(
      SegmentPoseResidual::Create(log, nominal, marker, true, 0.01, 0.01),
      marker,
      1.0 / 0.01);
  const double errors[3] = {truth.e_b, truth.e_d, truth.e_s};
  const double T_b_m[3] = {offset.x_m, offset.y_m, offset.yaw_rad};
  const double* blocks[] = {errors, T_b_m};
  double residuals[3];
  ASSERT_TRUE(cost.Evaluate(blocks, residuals, nullptr));
  // Whitened by 1/0.01: 1e-12 becomes 1e-10.
  for (double r : residuals) EXPECT_NEAR(r, 0.0, 100 * kExactTolerance);
  // Without the offset the same residual is not zero: the marker's motion is
  // not the base's (0.05 m of lever arm through a 1.8 rad turn).
  const double zero[3] = {0.0, 0.0, 0.0};
  const double* at_zero[] = {errors, zero};
  ASSERT_TRUE(cost.Evaluate(at_zero, residuals, nullptr));
  EXPECT_GT(std::hypot(residuals[0], residuals[1]), 1.0);
}

TEST(MarkerOffsetSegmentCostFunction, JacobianMatchesNumericDifferentiation) {
  const RobotParams nominal = PaperRobot();
  const Pose2 marker{2.1, 0.9, 1.7};
  for (bool use_yaw : {true, false}) {
    MarkerOffsetSegmentCostFunction cost(
        SegmentPoseResidual::Create(
            ArcLog(), nominal, marker, use_yaw, 0.02, 0.005),
        marker,
        1.0 / 0.02);
    EXPECT_EQ(cost.num_residuals(), use_yaw ? 3 : 2);
    const double errors[3] = {1.01, 0.998, 1.003};
    const double T_b_m[3] = {0.05, -0.02, 0.0087};
    const double* blocks[] = {errors, T_b_m};
    std::vector<const ceres::Manifold*>* manifolds = nullptr;
    ceres::GradientChecker checker(
        &cost, manifolds, ceres::NumericDiffOptions());
    ceres::GradientChecker::ProbeResults results;
    // Relative precision of a central difference on smooth functions.
    constexpr double kRelativePrecision = 1e-7;
    EXPECT_TRUE(checker.Probe(blocks, kRelativePrecision, &results))
        << results.error_log;
  }
}

}  // namespace
}  // namespace odocal::internal
