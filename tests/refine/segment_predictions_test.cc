#include "odocal/refine/segment_predictions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "test_util/increment_logs.h"

namespace odocal::internal {
namespace {

using Jet = SegmentPrediction::Jet;
using testing::JitteredLog;
using testing::RandomLog;

TEST(SegmentPredictions, ScreenPointsInLanesEqualOnePointAtATime) {
  // Five points: four in the lanes of two registers, the fifth alone.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(6);
  std::vector<IncrementsPtr> logs;
  for (int j = 0; j < 3; ++j) {
    logs.push_back(
        std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng)));
  }
  double params[kNumErrorParams] = {1.0, 1.0, 1.0};
  SegmentPredictions predictions(logs, nominal, params);
  const double at[5][kNumErrorParams] = {{0.8, 0.9, 1.0},
                                         {0.95, 1.02, 1.0},
                                         {1.1, 1.05, 1.0},
                                         {1.25, 1.1, 1.0},
                                         {1.01, 0.99, 1.0}};
  std::vector<const double*> points;
  for (const auto& point : at) points.push_back(point);
  std::vector<Pose2T<double>> poses;
  std::vector<double> bounds;
  predictions.IntegrateScreenLogs(points, &poses, &bounds);
  ASSERT_EQ(poses.size(), 15u);
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<Pose2T<double>> alone;
    std::vector<double> alone_bounds;
    predictions.IntegrateScreenLogs({points[p]}, &alone, &alone_bounds);
    for (size_t j = 0; j < logs.size(); ++j) {
      EXPECT_EQ(poses[p * 3 + j].x_m, alone[j].x_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].y_m, alone[j].y_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].yaw_rad, alone[j].yaw_rad) << p << " " << j;
      EXPECT_EQ(bounds[p * 3 + j], alone_bounds[j]) << p << " " << j;
    }
  }
}

TEST(SegmentPredictions, IntegratesEveryLogOncePerPointWithItsJacobian) {
  const RobotParams nominal = PaperRobot();
  const auto log = std::make_shared<const std::vector<CountIncrement>>(
      std::vector<CountIncrement>{{1000, 1200}, {800, 700}});
  double errors[kNumErrorParams] = {1.02, 0.99, 1.01};
  SegmentPredictions predictions({log, log}, nominal, errors);
  const Pose2T<Jet> expected = IntegrateWithJacobian(*log, nominal, errors);
  // A cost-only evaluation already carries the Jacobian...
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/false, true);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.a, expected.x_m.a);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.v[kDiameterRatio],
            expected.x_m.v[kDiameterRatio]);
  // ...so the Jacobian at the same point costs no second pass.
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/true, false);
  EXPECT_EQ(predictions.num_passes(), 1);
  EXPECT_EQ(predictions.prediction(0)->T_b0_b1.yaw_rad.v[kWheelbaseRatio],
            expected.yaw_rad.v[kWheelbaseRatio]);
  // A new point is picked up from the parameter block.
  errors[kWheelbaseRatio] = 0.9;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 2);
  EXPECT_NE(predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad.a);
  // Back to the point before (a solve's answer after a rejected step): kept.
  errors[kWheelbaseRatio] = 1.02;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 2);
  EXPECT_EQ(predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad.a);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.v[kDiameterRatio],
            expected.x_m.v[kDiameterRatio]);
  // A third point is integrated.
  errors[kDiameterRatio] = 1.05;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 3);
}

TEST(SegmentPredictions, CheapPassEqualsTheDoubleIntegrationOfEveryLog) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(3);
  const auto a =
      std::make_shared<const std::vector<CountIncrement>>(RandomLog(300, &rng));
  const auto b =
      std::make_shared<const std::vector<CountIncrement>>(RandomLog(40, &rng));
  double errors[kNumErrorParams] = {1.0, 1.0, 1.0};
  SegmentPredictions predictions({a, b}, nominal, errors);
  const double at[kNumErrorParams] = {0.93, 1.04, 1.1};
  std::vector<Pose2T<double>> poses;
  predictions.IntegrateValues(at, &poses);
  ASSERT_EQ(poses.size(), 2u);
  const auto scales = WheelScalesFromErrors(nominal, 0.93, 1.04, 1.1);
  EXPECT_EQ(poses[0].x_m, IntegrateIncrements(*a, scales).x_m);
  EXPECT_EQ(poses[1].yaw_rad, IntegrateIncrements(*b, scales).yaw_rad);
  EXPECT_EQ(predictions.num_passes(), 0);
}

// Increments of readings with an independent -1, 0 or +1 count of jitter
// per wheel and sample: drive(add) calls add(left, right) with each
// sample's commanded increments.
template <typename Drive>
std::vector<CountIncrement> Jittered(std::mt19937* rng, Drive drive) {
  std::uniform_int_distribution<int> jitter(-1, 1);
  std::vector<CountIncrement> log;
  int previous_left = 0, previous_right = 0;
  drive([&](double left, double right) {
    const int jl = jitter(*rng), jr = jitter(*rng);
    log.push_back({left + jl - previous_left, right + jr - previous_right});
    previous_left = jl;
    previous_right = jr;
  });
  return log;
}

// A drive with bounded reading jitter: straights, arcs of changing
// curvature, turns in place and a reversal, 424 counts per sample.
std::vector<CountIncrement> JitteredDrive(std::mt19937* rng) {
  return Jittered(rng, [](const auto& add) {
    for (int i = 0; i < 200; ++i) add(424, 424);
    for (int i = 0; i < 16; ++i) add(-300, 300);
    for (int i = 0; i < 150; ++i) add(424 - i, 424 + i);  // Curvature grows.
    for (int i = 0; i < 50; ++i) add(-424, -400);         // Backwards.
  });
}

// Turns in place, jittered as JitteredDrive: both ways, one at a rate that
// changes along the turn (the merged arc's constant ds / dtheta departs most).
std::vector<CountIncrement> JitteredTurns(std::mt19937* rng) {
  return Jittered(rng, [](const auto& add) {
    for (int i = 0; i < 60; ++i) add(-300, 300);
    for (int i = 0; i < 40; ++i) add(-300 + 3 * i, 300 + i);
    for (int i = 0; i < 30; ++i) add(200, -220);
  });
}

// CompressForScreen at the nominal factor for 1 mm per arc, as
// SegmentPredictions uses it.
ScreenLog CompressAtOneMillimetre(const std::vector<CountIncrement>& log,
                                  const RobotParams& nominal) {
  const double unit[kNumErrorParams] = {1.0, 1.0, 1.0};
  return CompressForScreen(log, 1e-3 / ScreenBoundScale(nominal, unit));
}

// The merged end position against the exact one at 50 random points of the
// box: within the bound at each (expected), the heading exact up to rounding
// (~100 sums of ~0.3 rad steps); the least and largest error / bound.
std::pair<double, double> ErrorOverBound(const std::vector<CountIncrement>& log,
                                         const ScreenLog& screen,
                                         const RobotParams& nominal,
                                         std::mt19937* rng) {
  std::uniform_real_distribution<double> e_b(0.8, 1.25), e_d(0.9, 1.1),
      e_s(0.8, 1.25);
  double least = std::numeric_limits<double>::infinity(), most = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const double errors[kNumErrorParams] = {e_b(*rng), e_d(*rng), e_s(*rng)};
    const auto scales =
        WheelScalesFromErrors(nominal, errors[0], errors[1], errors[2]);
    const Pose2T<double> exact = IntegrateIncrements(log, scales);
    const Pose2T<double> merged = IntegrateIncrements(screen.arcs, scales);
    const double bound_m =
        ScreenBoundScale(nominal, errors) * screen.bound_counts2;
    const double error_m =
        std::hypot(exact.x_m - merged.x_m, exact.y_m - merged.y_m);
    EXPECT_LE(error_m, bound_m) << trial;
    EXPECT_NEAR(exact.yaw_rad, merged.yaw_rad, 1e-12) << trial;
    least = std::min(least, error_m / bound_m);
    most = std::max(most, error_m / bound_m);
  }
  return {least, most};
}

TEST(CompressForScreen, BoundsThePositionErrorOfTheMergedArcs) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(11);
  const std::vector<CountIncrement> log = JitteredDrive(&rng);
  const ScreenLog screen = CompressAtOneMillimetre(log, nominal);
  // Straights and backwards runs merge up to 256 samples at a time.
  EXPECT_LT(screen.arcs.size(), log.size() / 4);
  // A bound, not an estimate: above the error, but not by orders of
  // magnitude anywhere (the error is a signed sum the bound takes in
  // absolute).
  EXPECT_GT(ErrorOverBound(log, screen, nominal, &rng).first, 1e-3);
}

TEST(CompressForScreen, BoundsThePositionErrorOfMergedTurns) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(12);
  const std::vector<CountIncrement> log = JitteredTurns(&rng);
  const ScreenLog screen = CompressAtOneMillimetre(log, nominal);
  // 130 samples of turns merge into a few arcs.
  EXPECT_LT(screen.arcs.size(), log.size() / 8);
  // Not vacuous: somewhere in the box the merged end moves by a visible
  // part of the bound (which takes every sample's departure in absolute).
  EXPECT_GT(ErrorOverBound(log, screen, nominal, &rng).second, 1e-2);
}

}  // namespace
}  // namespace odocal::internal
