#include "odocal/core/diff_drive_kinematics.h"

#include <cmath>
#include <memory>
#include <vector>

#include "ceres/ceres.h"
#include "ceres/gradient_checker.h"
#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// Sums of a few hundred double operations: a few ulps of metres.
constexpr double kExactTolerance_m = 1e-12;
constexpr double kExactTolerance_rad = 1e-12;

TEST(StepExactArc, EqualArcsDriveStraightAlongTheHeading) {
  Pose2T<double> pose;
  pose.yaw_rad = 0.3;
  StepExactArc(0.5, 0.5, 0.4, &pose);
  EXPECT_NEAR(pose.x_m, 0.5 * std::cos(0.3), kExactTolerance_m);
  EXPECT_NEAR(pose.y_m, 0.5 * std::sin(0.3), kExactTolerance_m);
  EXPECT_NEAR(pose.yaw_rad, 0.3, kExactTolerance_rad);
}

TEST(StepExactArc, OppositeArcsTurnInPlaceRightWheelForwardIsLeftTurn) {
  Pose2T<double> pose;
  StepExactArc(-0.1, 0.1, 0.4, &pose);  // dtheta = 0.2 / 0.4.
  EXPECT_NEAR(pose.x_m, 0.0, kExactTolerance_m);
  EXPECT_NEAR(pose.y_m, 0.0, kExactTolerance_m);
  EXPECT_NEAR(pose.yaw_rad, 0.5, kExactTolerance_rad);
}

// The inverse kinematics: wheel arcs of a body motion (ds, dtheta), b = 0.4.
TEST(WheelArcsOf, HandDerivedArcs) {
  // ds = 1 m with a 0.5 rad turn: each wheel is dtheta b / 2 = 0.1 m off.
  const WheelArcs<double> arcs = WheelArcsOf(1.0, 0.5, 0.4);
  EXPECT_NEAR(arcs.left_m, 0.9, kExactTolerance_m);
  EXPECT_NEAR(arcs.right_m, 1.1, kExactTolerance_m);
  // A pure left turn of pi/2: the wheels roll -+ a quarter of the circle of
  // diameter b, pi b / 4.
  const WheelArcs<double> turn = WheelArcsOf(0.0, M_PI / 2, 0.4);
  EXPECT_NEAR(turn.left_m, -0.1 * M_PI, kExactTolerance_m);
  EXPECT_NEAR(turn.right_m, 0.1 * M_PI, kExactTolerance_m);
}

TEST(WheelArcsOf, ForwardOfInverseIsTheMotion) {
  struct Motion {
    double ds_m, dtheta_rad, wheelbase_m;
  };
  const Motion cases[] = {
      {2.0, 0.0, 0.385},     // Straight.
      {-0.7, 0.0, 0.5},      // Straight back.
      {0.0, M_PI / 2, 0.4},  // Pure left turn.
      {0.0, -3.0, 0.385},    // Pure right turn.
      {1.5, 0.3, 0.385},     // Left arc.
      {0.2, -2.5, 0.25},     // Tight right arc.
      {-0.4, 1.1, 0.6},      // Backwards while turning left.
  };
  for (const Motion& m : cases) {
    const WheelArcs<double> arcs =
        WheelArcsOf(m.ds_m, m.dtheta_rad, m.wheelbase_m);
    const ArcIncrement<double> inc =
        MakeArcIncrement(arcs.left_m, arcs.right_m, m.wheelbase_m);
    EXPECT_NEAR(inc.ds_m, m.ds_m, kExactTolerance_m);
    EXPECT_NEAR(inc.dtheta_rad, m.dtheta_rad, kExactTolerance_rad);
  }
}

// pi D / cpr and 2 pi / cpr, by hand: a 0.2 m wheel at 1000 counts rolls
// 0.2 pi / 1000 m per count; 4096 counts per turn are 2 pi / 4096 rad each.
TEST(MetresPerCount, HandDerived) {
  // A few ulp of values near 1e-3 (one ulp there is 2e-19).
  constexpr double kRoundingTol = 1e-18;
  EXPECT_NEAR(MetresPerCount(0.2, 1000.0), 6.283185307179586e-4, kRoundingTol);
  EXPECT_NEAR(RadiansPerCount(4096.0), 1.5339807878856412e-3, kRoundingTol);
  RobotParams robot;
  robot.wheel_diameter_left_m = 0.15;
  robot.wheel_diameter_right_m = 0.16;
  robot.counts_per_rev = 2000.0;
  const WheelScales<double> scales = WheelScalesOf<double>(robot);
  EXPECT_NEAR(scales.left_m_per_count, 0.15 * M_PI / 2000.0, kRoundingTol);
  EXPECT_NEAR(scales.right_m_per_count, 0.16 * M_PI / 2000.0, kRoundingTol);
}

TEST(IntegrateIncrements, ConstantRatioFollowsTheAnalyticCircle) {
  // d_R / d_L constant: a circle of radius R = (b/2)(d_R + d_L)/(d_R - d_L)
  // centred at (0, R). After turning theta the pose is
  // (R sin theta, R (1 - cos theta), theta).
  const double wheelbase_m = 0.4;
  const double left = 90.0, right = 110.0;  // Counts per sample.
  const WheelScales<double> scales{1e-3, 1e-3, wheelbase_m};
  const double radius_m = 0.5 * wheelbase_m * (right + left) / (right - left);
  const double dtheta_rad = (right - left) * 1e-3 / wheelbase_m;
  for (int n : {1, 7, 100, 314}) {
    const std::vector<CountIncrement> increments(n, {left, right});
    const Pose2T<double> pose = IntegrateIncrements(increments, scales);
    const double theta = n * dtheta_rad;
    EXPECT_NEAR(pose.x_m, radius_m * std::sin(theta), 1e-11) << n;
    EXPECT_NEAR(pose.y_m, radius_m * (1.0 - std::cos(theta)), 1e-11) << n;
    EXPECT_NEAR(pose.yaw_rad, theta, 1e-11) << n;
  }
  // One full turn comes back to the start.
  const int full_turn = 40;
  const WheelScales<double> closing{
      2.0 * M_PI * wheelbase_m / (full_turn * (right - left)),
      2.0 * M_PI * wheelbase_m / (full_turn * (right - left)),
      wheelbase_m};
  const Pose2T<double> pose = IntegrateIncrements(
      std::vector<CountIncrement>(full_turn, {left, right}), closing);
  EXPECT_NEAR(pose.x_m, 0.0, 1e-12);
  EXPECT_NEAR(pose.y_m, 0.0, 1e-12);
  EXPECT_NEAR(pose.yaw_rad, 2.0 * M_PI, 1e-12);
}

TEST(Sinc, TaylorBranchIsContinuousInValueAndDerivative) {
  using Jet = ceres::Jet<double, 1>;
  const double below = kSincTaylorThreshold * (1.0 - 1e-9);
  const double above = kSincTaylorThreshold * (1.0 + 1e-9);
  const Jet f_below = Sinc(Jet(below, 0));
  const Jet f_above = Sinc(Jet(above, 0));
  // Exact: sinc'(u) = (u cos u - sin u)/u^2 ~ -u/3.
  const double u = kSincTaylorThreshold;
  const double exact_derivative = (u * std::cos(u) - std::sin(u)) / (u * u);
  EXPECT_NEAR(f_below.a, f_above.a, 1e-15);
  EXPECT_NEAR(f_below.a, std::sin(u) / u, 1e-15);
  // The direct form loses digits near 0 (cancellation in u cos u - sin u):
  // about 1e-16 / u^2 * u = 1e-12 absolute.
  EXPECT_NEAR(f_above.v[0], exact_derivative, 1e-11);
  // The series of sinc'(u): -u/3 + u^3/30 - u^5/840.
  EXPECT_NEAR(f_below.v[0], -below / 3.0 + below * below * below / 30.0, 1e-19);
  EXPECT_NEAR(Sinc(0.0), 1.0, 0.0);
  EXPECT_NEAR(Sinc(Jet(0.0, 0)).v[0], 0.0, 0.0);
}

TEST(StepExactArc, JetValueEqualsDouble) {
  using Jet = ceres::Jet<double, 3>;
  Pose2T<double> pose_d;
  pose_d.yaw_rad = -1.2;
  Pose2T<Jet> pose_j;
  pose_j.yaw_rad = Jet(-1.2);
  for (int i = 0; i < 50; ++i) {
    const double d_left = 0.01 * i, d_right = 0.013 * i - 0.1;
    StepExactArc(d_left, d_right, 0.385, &pose_d);
    StepExactArc(Jet(d_left, 0), Jet(d_right, 1), Jet(0.385, 2), &pose_j);
  }
  EXPECT_EQ(pose_j.x_m.a, pose_d.x_m);
  EXPECT_EQ(pose_j.y_m.a, pose_d.y_m);
  EXPECT_EQ(pose_j.yaw_rad.a, pose_d.yaw_rad);
}

// The pose step as a cost function of (d_L, d_R), b and (x, y, yaw).
struct PoseStepFunctor {
  template <typename T>
  bool operator()(const T* const arcs,
                  const T* const wheelbase,
                  const T* const start,
                  T* residuals) const {
    Pose2T<T> pose;
    pose.x_m = start[0];
    pose.y_m = start[1];
    pose.yaw_rad = start[2];
    StepExactArc(arcs[0], arcs[1], wheelbase[0], &pose);
    residuals[0] = pose.x_m;
    residuals[1] = pose.y_m;
    residuals[2] = pose.yaw_rad;
    return true;
  }
};

TEST(StepExactArc, AutodiffJacobianMatchesNumericDifferentiation) {
  std::unique_ptr<ceres::CostFunction> cost(
      new ceres::AutoDiffCostFunction<PoseStepFunctor,
                                      3 /* pose */,
                                      2 /* arcs */,
                                      1 /* b */,
                                      3 /* pose */>(new PoseStepFunctor));
  // Ceres 2.1 takes a typed null manifold vector.
  std::vector<const ceres::Manifold*>* manifolds = nullptr;
  // GradientChecker differentiates with Ridders' method; from its default
  // initial step (1e-2 relative) it misses d/db of 1/b by 1 % here, so start
  // from a small step.
  ceres::NumericDiffOptions numeric_options;
  numeric_options.ridders_relative_initial_step_size = 1e-6;
  ceres::GradientChecker checker(cost.get(), manifolds, numeric_options);
  // A curved step, a straight one, and one inside the Taylor branch.
  const double cases[][6] = {{0.10, 0.13, 0.385, 1.0, -2.0, 0.7},
                             {0.20, 0.20, 0.385, 0.0, 0.0, -2.5},
                             {0.20, 0.20 + 1e-6, 0.385, 0.3, 0.1, 3.0}};
  // Ridders' differences agree to ~1e-9 relative on O(1) entries; in the
  // Taylor-branch case d/db is ~1e-7 and the differences carry ~3e-13 of
  // rounding noise (relative 3e-6), so the bound is 1e-5.
  constexpr double kRelativePrecision = 1e-5;
  for (const auto& c : cases) {
    double params[6];
    std::copy(c, c + 6, params);
    const double* blocks[] = {params, params + 2, params + 3};
    ceres::GradientChecker::ProbeResults results;
    EXPECT_TRUE(checker.Probe(blocks, kRelativePrecision, &results))
        << results.error_log;
  }
}

// CONVENTIONS §2 written out directly (heading trigonometry every step): the
// reference for the rotated-heading integrator.
template <typename T>
Pose2T<T> DirectIntegration(const std::vector<CountIncrement>& increments,
                            const WheelScales<T>& scales) {
  using std::cos;
  using std::sin;
  Pose2T<T> pose;
  for (const CountIncrement& inc : increments) {
    const T d_left = scales.left_m_per_count * inc.left;
    const T d_right = scales.right_m_per_count * inc.right;
    const T ds = T(0.5) * (d_right + d_left);
    const T dtheta = (d_right - d_left) / scales.wheelbase_m;
    const T half = T(0.5) * dtheta;
    const T sinc =
        abs(half) < T(1e-4) ? T(1.0) - half * half / T(6.0) : sin(half) / half;
    pose.x_m += ds * sinc * cos(pose.yaw_rad + half);
    pose.y_m += ds * sinc * sin(pose.yaw_rad + half);
    pose.yaw_rad += dtheta;
  }
  return pose;
}

std::vector<CountIncrement> WigglyLog(int n) {
  std::vector<CountIncrement> increments;
  for (int i = 0; i < n; ++i) {
    increments.push_back({400.0 + 90.0 * std::sin(0.013 * i),
                          400.0 + 90.0 * std::cos(0.007 * i) + (i % 3)});
  }
  return increments;
}

TEST(IntegrateIncrements, RotatedHeadingMatchesTheDirectFormulaOverLongLogs) {
  // 20000 steps of ~2 cm (400 m, ~40 turns): the rotated (cos, sin) drift by
  // ~1e-16 per step between resyncs every 256 steps; the direct formula
  // carries its own ~1e-16 per step. Both sum to < 1e-11 m over 400 m.
  const auto increments = WigglyLog(20000);
  const WheelScales<double> scales{4.7e-5, 4.8e-5, 0.385};
  const Pose2T<double> fast = IntegrateIncrements(increments, scales);
  const Pose2T<double> direct = DirectIntegration(increments, scales);
  ASSERT_GT(std::abs(direct.yaw_rad), 10.0);  // It does turn a lot.
  EXPECT_NEAR(fast.x_m, direct.x_m, 1e-11);
  EXPECT_NEAR(fast.y_m, direct.y_m, 1e-11);
  EXPECT_NEAR(fast.yaw_rad, direct.yaw_rad, 1e-11);
}

TEST(IntegrateIncrements, JetDerivativesMatchTheDirectFormula) {
  using Jet = ceres::Jet<double, 3>;
  const auto increments = WigglyLog(2000);
  const WheelScales<Jet> scales{Jet(4.7e-5, 0), Jet(4.8e-5, 1), Jet(0.385, 2)};
  const Pose2T<Jet> fast = IntegrateIncrements(increments, scales);
  const Pose2T<Jet> direct = DirectIntegration(increments, scales);
  // Derivatives are O(1e3..1e5) (metres per metre-per-count); relative 1e-11.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(fast.x_m.v[k],
                direct.x_m.v[k],
                1e-11 * std::abs(direct.x_m.v[k]) + 1e-9);
    EXPECT_NEAR(fast.y_m.v[k],
                direct.y_m.v[k],
                1e-11 * std::abs(direct.y_m.v[k]) + 1e-9);
    EXPECT_NEAR(fast.yaw_rad.v[k],
                direct.yaw_rad.v[k],
                1e-11 * std::abs(direct.yaw_rad.v[k]) + 1e-9);
  }
}

TEST(SinCos, JetOverloadEqualsCeresSinAndCos) {
  using Jet = ceres::Jet<double, 2>;
  Jet u(0.7, 0);
  u.v[1] = -2.5;
  Jet s, c;
  SinCos(u, &s, &c);
  const Jet s_ref = ceres::sin(u), c_ref = ceres::cos(u);
  EXPECT_EQ(s.a, s_ref.a);
  EXPECT_EQ(c.a, c_ref.a);
  for (int k = 0; k < 2; ++k) {
    EXPECT_DOUBLE_EQ(s.v[k], s_ref.v[k]);
    EXPECT_DOUBLE_EQ(c.v[k], c_ref.v[k]);
  }
}

}  // namespace
}  // namespace odocal::internal
