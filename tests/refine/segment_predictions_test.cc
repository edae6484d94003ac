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

}  // namespace
}  // namespace odocal::internal
