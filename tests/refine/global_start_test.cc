#include "odocal/refine/global_start.h"

#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

Minimum At(double e_b, double e_d, double cost) {
  Minimum m;
  m.params[kWheelbaseRatio] = e_b;
  m.params[kDiameterRatio] = e_d;
  m.cost = cost;
  return m;
}

TEST(DistinctMinima, SortsByCostAndMergesSolutionsWithin1e6) {
  const std::vector<Minimum> distinct = DistinctMinima(
      {At(1.0, 1.0, 5.0), At(1.1, 1.0, 2.0), At(1.0 + 1e-7, 1.0, 4.0)});
  ASSERT_EQ(distinct.size(), 2u);
  EXPECT_EQ(distinct[0].cost, 2.0);
  EXPECT_EQ(distinct[1].cost, 4.0);  // The lower of the two merged.
}

}  // namespace
}  // namespace odocal::internal
