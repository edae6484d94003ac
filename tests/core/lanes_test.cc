#include "odocal/core/lanes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <utility>

#include "gtest/gtest.h"
#include "odocal/core/diff_drive_kinematics.h"

namespace odocal::internal {
namespace {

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

TEST(SincFromSinLanes, EqualsTheTemplatesSincInEveryLane) {
  // Both branches (the Taylor series below 1e-4, sin / u above), zero and
  // both signs, against SincFromSin lane by lane, to the bit.
  const double values[] = {0.0,
                           -0.0,
                           1e-300,
                           -3e-5,
                           9.99e-5,
                           1e-4,
                           -1e-4,
                           0.3,
                           -2.0,
                           1e3,
                           5e-5,
                           -0.7};
  for (size_t first = 0; first + 4 <= std::size(values); first += 4) {
    Lanes4 u, s;
    for (int i = 0; i < 4; ++i) {
      u.v[i] = values[first + i];
      s.v[i] = std::sin(u[i]);
    }
    const Lanes4 sinc = SincFromSinLanes(u, s, kSincTaylorThreshold);
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(sinc[i], SincFromSin(u[i], s[i])) << u[i];
    }
  }
}

TEST(LoadTransposed, PutsFieldFOfRowIInLaneIOfOutputF) {
  alignas(32) const double rows4[4][4] = {
      {0, 1, 2, 3}, {10, 11, 12, 13}, {20, 21, 22, 23}, {30, 31, 32, 33}};
  const double* at4[4] = {rows4[0], rows4[1], rows4[2], rows4[3]};
  Lanes4 out4[4];
  LoadTransposed(at4, out4);
  for (int f = 0; f < 4; ++f) {
    for (int i = 0; i < 4; ++i) EXPECT_EQ(out4[f][i], 10 * i + f);
  }
  alignas(16) const double rows2[2][2] = {{0, 1}, {10, 11}};
  const double* at2[2] = {rows2[0], rows2[1]};
  Lanes2 out2[2];
  LoadTransposed(at2, out2);
  for (int f = 0; f < 2; ++f) {
    for (int i = 0; i < 2; ++i) EXPECT_EQ(out2[f][i], 10 * i + f);
  }
}

}  // namespace
}  // namespace odocal::internal
