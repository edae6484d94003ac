#include "odocal/util/lagged_sums.h"

#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// a at grid indices 10..12, b at 11..14; the pairs of each lag by hand.
TEST(LaggedPairSums, PairsAAtKWithBAtKPlusLagOverTheirOverlap) {
  const GridSeries a{10, {1.0, 2.0, 3.0}};
  const GridSeries b{11, {4.0, 5.0, 6.0, 7.0}};
  const std::vector<PairSums> sums = LaggedPairSums(a, b, 2);
  ASSERT_EQ(sums.size(), 5u);
  EXPECT_EQ(sums[0].n, 0);  // Lag -2: b at 8..10, none.
  EXPECT_EQ(sums[1].n, 1);  // Lag -1: (3, 4).
  EXPECT_EQ(sums[1].ab, 12.0);
  EXPECT_EQ(sums[2].n, 2);  // Lag 0: (2, 4), (3, 5).
  EXPECT_EQ(sums[2].a, 5.0);
  EXPECT_EQ(sums[2].b, 9.0);
  EXPECT_EQ(sums[2].aa, 13.0);
  EXPECT_EQ(sums[2].bb, 41.0);
  EXPECT_EQ(sums[2].ab, 23.0);
  EXPECT_EQ(sums[3].n, 3);  // Lag 1: (1, 4), (2, 5), (3, 6).
  EXPECT_EQ(sums[3].ab, 32.0);
  EXPECT_EQ(sums[4].n, 3);  // Lag 2: (1, 5), (2, 6), (3, 7).
  EXPECT_EQ(sums[4].ab, 38.0);
}

// Lags far past both ends pair nothing (and read nothing out of range).
TEST(LaggedPairSums, LagsBeyondTheSeriesAreEmpty) {
  const GridSeries a{0, {1.0, 2.0}};
  const GridSeries b{100, {3.0}};
  const std::vector<PairSums> sums = LaggedPairSums(a, b, 200);
  for (long i = 0; i < long(sums.size()); ++i) {
    const long lag = i - 200;
    EXPECT_EQ(sums[i].n, lag == 99 || lag == 100 ? 1 : 0) << "lag " << lag;
  }
}

TEST(PairSums, PearsonOfALinearPairIsOneAndNeedsMinNAndVariance) {
  PairSums line, constant;
  for (double x : {1.0, 2.0, 3.0}) {
    line.Add(x, 4.0 - 2.0 * x);  // b = 4 - 2 a: correlation -1.
    constant.Add(x, 5.0);
  }
  // Tolerance: a few rounding errors of sums of small integers.
  EXPECT_NEAR(line.Correlation(3), -1.0, 1e-15);
  EXPECT_EQ(line.Correlation(4), 0.0);      // Fewer pairs than asked for.
  EXPECT_EQ(constant.Correlation(3), 0.0);  // b without variance.
}

}  // namespace
}  // namespace odocal::internal
