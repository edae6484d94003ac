#include "odocal/refine/noise_groups.h"

#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

TEST(NoRedundancyReason, AsksForTheMissingStd) {
  Weights weights;
  weights.present[kEndPosition] = true;
  weights.present[kEndYaw] = true;
  weights.known[kEndPosition] = true;
  NoiseGroupRedundancy redundancy;
  redundancy.estimated = true;
  redundancy.of_group[kEndPosition] = 5.0;
  redundancy.of_group[kEndYaw] = 0.2;
  const std::string reason = NoRedundancyReason(weights, redundancy);
  EXPECT_NE(reason.find("end yaw"), std::string::npos) << reason;
  EXPECT_NE(reason.find("yaw_std_rad"), std::string::npos) << reason;
  redundancy.of_group[kEndYaw] = 3.0;
  EXPECT_EQ(NoRedundancyReason(weights, redundancy), "");
}

}  // namespace
}  // namespace odocal::internal
