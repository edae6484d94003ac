#include "odocal/refine/passes/lanes.h"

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

TEST(LanesSincFromSin, EqualsTheTemplatesSincInEveryLane) {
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
    const Lanes4 sinc = SincFromSin(u, s);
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
