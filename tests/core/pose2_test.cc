// The pose operations of core/pose2.h against hand-derived poses, against
// each other (Between = Compose(Inverse(a), b) in exact arithmetic), and on
// Jets against double.
#include "odocal/core/pose2.h"

#include <cmath>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// A handful of products and sums of values below 10: a few ulp.
constexpr double kRoundingTol = 1e-14;

void ExpectPoseNear(const Pose2T<double>& got, const Pose2T<double>& want) {
  EXPECT_NEAR(got.x_m, want.x_m, kRoundingTol);
  EXPECT_NEAR(got.y_m, want.y_m, kRoundingTol);
  EXPECT_NEAR(got.yaw_rad, want.yaw_rad, kRoundingTol);
}

TEST(Pose2, HandDerivedComposeAndInverse) {
  // b at (1, 2) heading +y; c one metre ahead of b and turned by pi/2: c is
  // at (1, 3) heading -x.
  const Pose2T<double> T_a_b{1.0, 2.0, M_PI / 2};
  ExpectPoseNear(Compose(T_a_b, Pose2T<double>{1.0, 0.0, M_PI / 2}),
                 {1.0, 3.0, M_PI});
  // a seen from b: R(pi/2)^T (0 - 1, 0 - 2) = (-2, 1), turned by -pi/2.
  ExpectPoseNear(Inverse(T_a_b), {-2.0, 1.0, -M_PI / 2});
}

TEST(Pose2, BetweenIsComposeOfTheInverse) {
  const Pose2T<double> poses[] = {{0.0, 0.0, 0.0},
                                  {1.0, 2.0, M_PI / 2},
                                  {-3.5, 0.25, -2.9},
                                  {7.0, -4.0, 3.1},
                                  {0.3, 0.1, 9.0}};  // Yaw beyond 2 pi.
  for (const Pose2T<double>& a : poses) {
    for (const Pose2T<double>& b : poses) {
      ExpectPoseNear(Between(a, b), Compose(Inverse(a), b));
      // b = a * (a^-1 b), and a^-1 a is the identity.
      ExpectPoseNear(Compose(a, Between(a, b)), b);
      ExpectPoseNear(Between(a, a), {0.0, 0.0, 0.0});
    }
  }
}

TEST(Pose2, RelativePoseExpressesTheMotionInTheStartFrame) {
  // b0 at (1, 2) heading +y; b1 at (1, 3) heading -x: one metre forward,
  // then a left turn of pi/2.
  const Pose2 motion = RelativePose({1.0, 2.0, M_PI / 2}, {1.0, 3.0, M_PI});
  EXPECT_NEAR(motion.x_m, 1.0, kRoundingTol);
  EXPECT_NEAR(motion.y_m, 0.0, kRoundingTol);
  EXPECT_NEAR(motion.yaw_rad, M_PI / 2, kRoundingTol);
  // Wrapping: from yaw 3 to yaw -3 is a turn of 2 pi - 6; Between keeps -6.
  EXPECT_NEAR(RelativePose({0, 0, 3.0}, {0, 0, -3.0}).yaw_rad,
              2 * M_PI - 6.0,
              kRoundingTol);
  EXPECT_EQ(
      Between(Pose2T<double>{0, 0, 3.0}, Pose2T<double>{0, 0, -3.0}).yaw_rad,
      -6.0);
}

TEST(Pose2, JetValuesEqualDouble) {
  using Jet = ceres::Jet<double, 3>;
  const Pose2T<double> a{0.4, -1.2, 2.2}, b{-0.3, 0.8, -0.7};
  const Pose2T<Jet> a_j{Jet(0.4, 0), Jet(-1.2, 1), Jet(2.2, 2)};
  const Pose2T<Jet> b_j{Jet(-0.3), Jet(0.8), Jet(-0.7)};
  const Pose2T<double> want[] = {Compose(a, b), Inverse(a), Between(a, b)};
  const Pose2T<Jet> got[] = {
      Compose(a_j, b_j), Inverse(a_j), Between(a_j, b_j)};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(got[i].x_m.a, want[i].x_m);
    EXPECT_EQ(got[i].y_m.a, want[i].y_m);
    EXPECT_EQ(got[i].yaw_rad.a, want[i].yaw_rad);
  }
  // d(Between(a, b).yaw) / d(a.yaw) = -1; d(Inverse(a).x) / d(a.x) = -cos.
  EXPECT_EQ(got[2].yaw_rad.v[2], -1.0);
  EXPECT_NEAR(got[1].x_m.v[0], -std::cos(2.2), kRoundingTol);
}

}  // namespace
}  // namespace odocal::internal
