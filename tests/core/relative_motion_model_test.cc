// PredictSensorMotion (written out with two sin/cos pairs) against the
// conjugation it stands for, S^-1 * o * S, composed from Compose and
// Inverse (core/pose2.h), and against a hand-derived spin on the spot.
#include "odocal/core/relative_motion_model.h"

#include <cmath>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// Both are a handful of products of values below 10: they agree to a few
// ulp.
constexpr double kRoundingTol = 1e-14;

TEST(PredictSensorMotion, EqualsTheConjugateOfTheBaseArc) {
  const WheelScales<double> radii{0.074, 0.076, 0.39};
  for (double yaw : {-3.0, -1.87, 0.0, 0.4, 2.9}) {
    for (double left : {-3.0, 0.0, 1.5, 4.0}) {
      for (double right : {-2.0, 0.0, 1.5, 3.5}) {
        const Pose2T<double> mount{0.13, -0.07, yaw};
        const Pose2T<double> base =
            BaseArcMotion(radii.left_m_per_count * left,
                          radii.right_m_per_count * right,
                          radii.wheelbase_m);
        const Pose2T<double> expected =
            Compose(Inverse(mount), Compose(base, mount));
        const Pose2T<double> s = PredictSensorMotion(radii, left, right, mount);
        EXPECT_NEAR(s.x_m, expected.x_m, kRoundingTol);
        EXPECT_NEAR(s.y_m, expected.y_m, kRoundingTol);
        EXPECT_NEAR(s.yaw_rad, expected.yaw_rad, kRoundingTol);
      }
    }
  }
}

// A spin by theta with the sensor at (0, 0.2) looking backwards (yaw pi):
// it moves to R(theta) (0, 0.2) = (-0.2 sin, 0.2 cos); the displacement
// (-0.2 sin, 0.2 (cos - 1)) in its own axes (rotated by -pi) is
// (0.2 sin, 0.2 (1 - cos)).
TEST(PredictSensorMotion, SpinSeenByASensorLookingBack) {
  const WheelScales<double> radii{0.075, 0.075, 0.4};
  const double theta = 2.0 * 0.075 * 1.3 / 0.4;
  const Pose2T<double> s =
      PredictSensorMotion(radii, -1.3, 1.3, Pose2T<double>{0.0, 0.2, M_PI});
  EXPECT_NEAR(s.x_m, 0.2 * std::sin(theta), kRoundingTol);
  EXPECT_NEAR(s.y_m, 0.2 * (1.0 - std::cos(theta)), kRoundingTol);
  EXPECT_NEAR(s.yaw_rad, theta, kRoundingTol);
}

}  // namespace
}  // namespace odocal::internal
