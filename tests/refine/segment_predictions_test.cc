#include "odocal/refine/segment_predictions.h"

#include <memory>
#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

TEST(SegmentPredictions, IntegratesEveryLogAtTheCurrentPoint) {
  const RobotParams nominal = PaperRobot();
  const auto log = std::make_shared<const std::vector<CountIncrement>>(
      std::vector<CountIncrement>{{1000, 1200}, {800, 700}});
  double errors[kNumErrorParams] = {1.02, 0.99, 1.01};
  SegmentPredictions predictions({log, log}, nominal, errors);
  const auto expected = IntegrateIncrements(
      *log, WheelScalesFromErrors(nominal, 1.02, 0.99, 1.01));
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/false, true);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.a, expected.x_m);
  EXPECT_FALSE(predictions.prediction(1)->has_jacobian);
  // Same point, now with Jacobians: integrated again with Jets.
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/true, false);
  EXPECT_TRUE(predictions.prediction(0)->has_jacobian);
  EXPECT_NEAR(
      predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad, 1e-15);
  // A new point is picked up from the parameter block.
  errors[kWheelbaseRatio] = 0.9;
  predictions.PrepareForEvaluation(false, true);
  EXPECT_NE(predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad);
}

}  // namespace
}  // namespace odocal::internal
