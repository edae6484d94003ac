#include "odocal/refine/passes/screen.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "test_util/increment_logs.h"

namespace odocal::internal {
namespace {

using testing::JitteredLog;

// The worst error of PolynomialSinCos against libm (within 1 ulp: the
// truth) over 2e5 random points of [-limit, limit] and the ends, four per
// call: relative for the sine, absolute for the cosine.
std::pair<double, double> WorstPolynomialError(double limit, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> range(-limit, limit);
  double worst_sin = 0.0, worst_cos = 0.0;
  for (int trial = 0; trial < 50000; ++trial) {
    Lanes4 u;
    for (int i = 0; i < 4; ++i) u.v[i] = range(rng);
    if (trial == 0) u = Lanes4(limit);
    if (trial == 1) u = Lanes4(1e-300);
    if (trial == 2) u.v[0] = -limit;
    Lanes4 s, c;
    PolynomialSinCos(u, &s, &c);
    for (int i = 0; i < 4; ++i) {
      const double want_sin = std::sin(u[i]);
      worst_sin =
          std::max(worst_sin, std::abs(s[i] - want_sin) / std::abs(want_sin));
      worst_cos = std::max(worst_cos, std::abs(c[i] - std::cos(u[i])));
    }
  }
  return {worst_sin, worst_cos};
}

TEST(PolynomialSinCos, IsWithinItsStatedErrorOfLibmOnTheQuarterTurn) {
  // Every lane inside: the polynomials alone.
  const auto [worst_sin, worst_cos] = WorstPolynomialError(M_PI / 4.0, 1);
  EXPECT_LE(worst_sin, kPolynomialSinCosError);
  EXPECT_LE(worst_cos, kPolynomialSinCosError);
}

TEST(PolynomialSinCos, IsWithinItsStatedErrorOfLibmOnTheHalfTurn) {
  // Most calls have a lane beyond pi/4: the double angle there (the lanes
  // inside keep their values: KeepsTheQuarterTurnLanesOfAMixedCall).
  const auto [worst_sin, worst_cos] = WorstPolynomialError(M_PI / 2.0, 2);
  EXPECT_LE(worst_sin, kPolynomialSinCosError);
  EXPECT_LE(worst_cos, kPolynomialSinCosError);
}

TEST(PolynomialSinCos, KeepsTheQuarterTurnLanesOfAMixedCall) {
  // A lane inside pi/4 gets the polynomials' value whether or not another
  // lane of its call needs the double angle or libm, in any lane.
  const double inside[4] = {0.3, -0.7, 1e-300, M_PI / 4.0};
  const double outside[2] = {1.2, 2.5};
  for (int lane = 0; lane < 4; ++lane) {
    for (double other : outside) {
      Lanes4 alone(inside[lane]), mixed(inside[lane]);
      mixed.v[(lane + 1) % 4] = other;
      Lanes4 s_alone, c_alone, s_mixed, c_mixed;
      PolynomialSinCos(alone, &s_alone, &c_alone);
      PolynomialSinCos(mixed, &s_mixed, &c_mixed);
      EXPECT_EQ(s_mixed[lane], s_alone[lane]) << inside[lane] << " " << other;
      EXPECT_EQ(c_mixed[lane], c_alone[lane]) << inside[lane] << " " << other;
    }
  }
}

TEST(PolynomialSinCos, TakesLibmOutsideTheHalfTurn) {
  // Beyond pi/2, infinite or NaN, beside a lane inside pi/4 and one that
  // takes the double angle.
  Lanes4 u;
  u.v[0] = 2.0;
  u.v[1] = -100.0;
  u.v[2] = 0.5;
  u.v[3] = 1.3;
  Lanes4 s, c;
  PolynomialSinCos(u, &s, &c);
  EXPECT_EQ(s[0], std::sin(2.0));
  EXPECT_EQ(c[0], std::cos(2.0));
  EXPECT_EQ(s[1], std::sin(-100.0));
  EXPECT_EQ(c[1], std::cos(-100.0));
  // The other two lanes within the stated error (not libm's bits).
  EXPECT_NEAR(s[2], std::sin(0.5), kPolynomialSinCosError);
  EXPECT_NEAR(c[3], std::cos(1.3), kPolynomialSinCosError);
  Lanes2 bad;
  bad.v[0] = std::numeric_limits<double>::infinity();
  bad.v[1] = std::numeric_limits<double>::quiet_NaN();
  Lanes2 s_bad, c_bad;
  PolynomialSinCos(bad, &s_bad, &c_bad);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(std::isnan(s_bad[i]));
    EXPECT_TRUE(std::isnan(c_bad[i]));
  }
}

TEST(ScreenLogs, PointsInLanesEqualOnePointAtATime) {
  // Five points: four in the lanes of two registers, the fifth alone.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(6);
  std::vector<IncrementsPtr> logs;
  for (int j = 0; j < 3; ++j) {
    logs.push_back(
        std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng)));
  }
  ScreenLogs screen(logs, nominal);
  const double at[5][kNumErrorParams] = {{0.8, 0.9, 1.0},
                                         {0.95, 1.02, 1.0},
                                         {1.1, 1.05, 1.0},
                                         {1.25, 1.1, 1.0},
                                         {1.01, 0.99, 1.0}};
  std::vector<const double*> points;
  for (const auto& point : at) points.push_back(point);
  std::vector<Pose2T<double>> poses;
  std::vector<double> bounds;
  screen.Integrate(points, &poses, &bounds);
  ASSERT_EQ(poses.size(), 15u);
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<Pose2T<double>> alone;
    std::vector<double> alone_bounds;
    screen.Integrate({points[p]}, &alone, &alone_bounds);
    for (size_t j = 0; j < logs.size(); ++j) {
      EXPECT_EQ(poses[p * 3 + j].x_m, alone[j].x_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].y_m, alone[j].y_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].yaw_rad, alone[j].yaw_rad) << p << " " << j;
      EXPECT_EQ(bounds[p * 3 + j], alone_bounds[j]) << p << " " << j;
    }
  }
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

// CompressForScreen at the nominal factor for 1 mm per arc, as ScreenLogs
// uses it.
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
