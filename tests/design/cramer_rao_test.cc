// Tests of the Cramer-Rao bound (src/odocal/design/cramer_rao.cc), against
// central finite differences of the odometry (IntegrateOdometry, not the Jet
// integration the library uses) and hand-derived values.
#include "odocal/design/cramer_rao.h"

#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "Eigen/LU"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/core/count_increments.h"
#include "odocal/odometry.h"
#include "odocal/track_design.h"
#include "test_util/commanded.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

// Central differences with step kStep: truncation ~ h^2 |f'''| ~ 1e-12 m,
// round-off ~ 1e-16 * 4 m / h ~ 4e-10 m, against derivatives of 0.1 to
// 100 m, so they are accurate to ~1e-8 relative; 1e-6 leaves a wide margin
// and still catches any wrong derivative, run count or whitening.
constexpr double kStep = 1e-6;
constexpr double kRelativeTolerance = 1e-6;

// d(x, y)/d(E_b, E_d) of the final position of one commanded square, by
// central differences of IntegrateOdometry with E_s held at 'e_s'.
Eigen::Matrix2d FiniteDifferenceJacobian(const RobotParams& nominal,
                                         const ErrorParams& at,
                                         double side_m,
                                         Direction direction) {
  const std::vector<EncoderSample> log =
      testing::CommandedCounts(nominal, side_m, direction, 0.2, 0.1);
  const auto end = [&](double e_b, double e_d) {
    return IntegrateOdometry(
        ApplyErrors(nominal, {e_b, e_d, at.e_s}, DiameterModel::kAvg), log);
  };
  const Pose2 b_plus = end(at.e_b + kStep, at.e_d);
  const Pose2 b_minus = end(at.e_b - kStep, at.e_d);
  const Pose2 d_plus = end(at.e_b, at.e_d + kStep);
  const Pose2 d_minus = end(at.e_b, at.e_d - kStep);
  Eigen::Matrix2d jacobian;
  jacobian << (b_plus.x_m - b_minus.x_m) / (2 * kStep),
      (d_plus.x_m - d_minus.x_m) / (2 * kStep),
      (b_plus.y_m - b_minus.y_m) / (2 * kStep),
      (d_plus.y_m - d_minus.y_m) / (2 * kStep);
  return jacobian;
}

// F = runs * sum over CW, CCW of J^T J / sigma^2.
Eigen::Matrix2d FiniteDifferenceFisher(const RobotParams& nominal,
                                       const ErrorParams& at,
                                       double side_m,
                                       int runs_per_direction,
                                       double sigma_m) {
  Eigen::Matrix2d fisher = Eigen::Matrix2d::Zero();
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const Eigen::Matrix2d j =
        FiniteDifferenceJacobian(nominal, at, side_m, direction);
    fisher += runs_per_direction * j.transpose() * j / (sigma_m * sigma_m);
  }
  return fisher;
}

void ExpectRelativelyNear(const Eigen::Matrix2d& actual,
                          const Eigen::Matrix2d& expected,
                          const std::string& context) {
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(actual(i, j),
                  expected(i, j),
                  kRelativeTolerance * std::abs(expected(i, j)))
          << context << " entry (" << i << ", " << j << ")";
    }
  }
}

TEST(EndPositionJacobian, MatchesFiniteDifferencesOfTheOdometry) {
  const RobotParams nominal = PaperRobot();
  const ErrorParams at = {0.97, 1.02, 1.01};
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const Eigen::Matrix2d jacobian = internal::EndPositionJacobian(
        nominal,
        at,
        internal::IncrementsFromLog(
            testing::CommandedCounts(nominal, 3.0, direction, 0.2, 0.1)));
    ExpectRelativelyNear(jacobian,
                         FiniteDifferenceJacobian(nominal, at, 3.0, direction),
                         direction == Direction::kCw ? "CW" : "CCW");
  }
}

TEST(EndPositionJacobian, StraightRunMovesOnlyAlongItsLengthWithEd) {
  // A straight of n counts on both wheels with E_b = E_d = E_s = 1 (hand
  // derivation): D_L = 2 D / (E_d + 1), D_R = 2 D E_d / (E_d + 1), so
  // x = (D_L + D_R) / 2 * pi n / cpr = pi D n / cpr (independent of E_d and
  // E_b), and y = -x * (dtheta / 2) to first order with dtheta = pi n
  // (D_R - D_L) / (cpr b): dy/dE_d = -x^2 / (2 b) at E_d = 1, since
  // d(D_R - D_L)/dE_d = D there. E_b does not move a straight at all.
  constexpr double kTolerance = 1e-12;
  const RobotParams nominal = PaperRobot();
  constexpr double kCounts = 10000.0;
  const double x_m =
      M_PI * nominal.MeanDiameterM() * kCounts / nominal.counts_per_rev;
  const Eigen::Matrix2d jacobian = internal::EndPositionJacobian(
      nominal, {1.0, 1.0, 1.0}, {{kCounts, kCounts}});
  EXPECT_NEAR(jacobian(0, 0), 0.0, kTolerance);  // dx/dE_b
  EXPECT_NEAR(jacobian(0, 1), 0.0, kTolerance);  // dx/dE_d
  EXPECT_NEAR(jacobian(1, 0), 0.0, kTolerance);  // dy/dE_b
  EXPECT_NEAR(
      jacobian(1, 1), x_m * x_m / (2 * nominal.wheelbase_m), kTolerance);
}

TEST(AvgParameterisation, RightModelHasTheTrueMeanScale) {
  // Under the "right" model D_R = D_n, D_L = D_n / E_d, so E_s = (1 + 1/E_d)
  // / 2 and E_d, E_b are unchanged.
  constexpr double kTolerance = 1e-15;
  const ErrorParams avg = internal::AvgParameterisation(
      PaperRobot(), {0.99, 0.98, 1.0}, DiameterModel::kRight);
  EXPECT_NEAR(avg.e_b, 0.99, kTolerance);
  EXPECT_NEAR(avg.e_d, 0.98, kTolerance);
  EXPECT_NEAR(avg.e_s, 0.5 * (1.0 + 1.0 / 0.98), kTolerance);
}

TEST(ComputeCramerRaoBound, FisherMatchesFiniteDifferencesOfTheOdometry) {
  const RobotParams nominal = PaperRobot();
  for (double side_m : {0.5, 2.0, 4.0}) {
    const double sigma_m = 0.05 * side_m;
    CramerRaoBound bound;
    std::string error;
    ASSERT_TRUE(ComputeCramerRaoBound(nominal,
                                      {0.96, 0.98, 1.0},
                                      DiameterModel::kAvg,
                                      side_m,
                                      5,
                                      0.2,
                                      0.1,
                                      sigma_m,
                                      &bound,
                                      &error))
        << error;
    const Eigen::Matrix2d expected =
        FiniteDifferenceFisher(nominal, {0.96, 0.98, 1.0}, side_m, 5, sigma_m);
    ExpectRelativelyNear(
        bound.fisher, expected, "side " + std::to_string(side_m));
    // The bound is the square root of the diagonal of F^-1.
    const Eigen::Matrix2d covariance = expected.inverse();
    ExpectRelativelyNear(
        bound.covariance, covariance, "side " + std::to_string(side_m));
    EXPECT_NEAR(bound.e_b_std,
                std::sqrt(covariance(0, 0)),
                kRelativeTolerance * bound.e_b_std);
    EXPECT_NEAR(bound.e_d_std,
                std::sqrt(covariance(1, 1)),
                kRelativeTolerance * bound.e_d_std);
  }
}

TEST(ComputeCramerRaoBound, EvaluatesTheRightModelAtItsTrueMeanScale) {
  const double e_d = 0.99;
  const double e_s = 0.5 * (1.0 + 1.0 / e_d);
  CramerRaoBound bound;
  std::string error;
  ASSERT_TRUE(ComputeCramerRaoBound(PaperRobot(),
                                    {0.99, e_d, 1.0},
                                    DiameterModel::kRight,
                                    2.0,
                                    3,
                                    0.2,
                                    0.1,
                                    0.1,
                                    &bound,
                                    &error))
      << error;
  ExpectRelativelyNear(
      bound.fisher,
      FiniteDifferenceFisher(PaperRobot(), {0.99, e_d, e_s}, 2.0, 3, 0.1),
      "right model");
}

TEST(ComputeCramerRaoBound, IsZeroWithoutNoise) {
  CramerRaoBound bound;
  ASSERT_TRUE(ComputeCramerRaoBound(PaperRobot(),
                                    {0.96, 0.98, 1.0},
                                    DiameterModel::kAvg,
                                    1.0,
                                    5,
                                    0.2,
                                    0.1,
                                    0.0,
                                    &bound,
                                    nullptr));
  EXPECT_EQ(bound.e_b_std, 0.0);
  EXPECT_EQ(bound.e_d_std, 0.0);
  EXPECT_TRUE(bound.fisher.isZero(0.0));
}

TEST(ComputeCramerRaoBound, RejectsInvalidInputsWithAMessage) {
  const auto bound_of = [](const RobotParams& robot,
                           const ErrorParams& truth,
                           double side_m,
                           int runs,
                           double speed_mps,
                           double endpoint_std_m,
                           std::string* error) {
    CramerRaoBound bound;
    return ComputeCramerRaoBound(robot,
                                 truth,
                                 DiameterModel::kAvg,
                                 side_m,
                                 runs,
                                 speed_mps,
                                 0.1,
                                 endpoint_std_m,
                                 &bound,
                                 error);
  };
  const RobotParams robot = PaperRobot();
  const ErrorParams truth = {0.96, 0.98, 1.0};
  std::string error;
  RobotParams no_wheelbase = PaperRobot();
  no_wheelbase.wheelbase_m = 0.0;
  EXPECT_FALSE(bound_of(no_wheelbase, truth, 1.0, 5, 0.2, 0.1, &error));
  EXPECT_THAT(error, HasSubstr("wheelbase_m"));
  EXPECT_FALSE(bound_of(robot, {0.96, -1.0, 1.0}, 1.0, 5, 0.2, 0.1, &error));
  EXPECT_THAT(error, HasSubstr("E_d"));
  EXPECT_FALSE(bound_of(robot, truth, -1.0, 5, 0.2, 0.1, &error));
  EXPECT_THAT(error, HasSubstr("side"));
  EXPECT_FALSE(bound_of(robot, truth, 1.0, 0, 0.2, 0.1, &error));
  EXPECT_THAT(error, HasSubstr("runs"));
  EXPECT_FALSE(bound_of(robot, truth, 1.0, 5, 0.0, 0.1, &error));
  EXPECT_FALSE(bound_of(robot, truth, 1.0, 5, 0.2, NAN, &error));
  EXPECT_THAT(error, HasSubstr("std"));
  // The error may be null.
  EXPECT_FALSE(bound_of(robot, truth, 1.0, 0, 0.2, 0.1, nullptr));
}

}  // namespace
}  // namespace odocal
