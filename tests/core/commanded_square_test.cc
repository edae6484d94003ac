#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/odometry.h"

namespace odocal {
namespace {

// The segment end counts of the commanded square are tested in
// tests/sim/simulation_test.cc (hand-derived from CONVENTIONS §7); here the
// refusals of the error contract.
TEST(CommandedSquareCounts, RefusesWhatCannotBeDrivenWithOneNamedLine) {
  const RobotParams robot;
  std::vector<EncoderSample> counts;
  std::string error;
  EXPECT_FALSE(CommandedSquareCounts(
      robot, 1.0, Direction::kNone, 0.2, 0.1, &counts, &error));
  EXPECT_EQ(error, "commanded square: the direction must be cw or ccw");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(CommandedSquareCounts(
        robot, bad, Direction::kCw, 0.2, 0.1, &counts, nullptr));
    EXPECT_FALSE(CommandedSquareCounts(
        robot, 1.0, Direction::kCw, bad, 0.1, &counts, nullptr));
    EXPECT_FALSE(CommandedSquareCounts(
        robot, 1.0, Direction::kCw, 0.2, bad, &counts, nullptr));
  }
  RobotParams broken = robot;
  broken.counts_per_rev = 0.0;
  EXPECT_FALSE(CommandedSquareCounts(
      broken, 1.0, Direction::kCw, 0.2, 0.1, &counts, nullptr));
  EXPECT_TRUE(counts.empty());
}

// A 300 km side at 0.2 m/s and 0.1 s is 6e7 samples on the straights alone:
// refused before anything is allocated, not a bad_alloc.
TEST(CommandedSquareCounts, RefusesASquareBeyondTheSampleBound) {
  std::vector<EncoderSample> counts;
  std::string error;
  EXPECT_FALSE(CommandedSquareCounts(
      RobotParams(), 3e5, Direction::kCcw, 0.2, 0.1, &counts, &error));
  EXPECT_NE(error.find("more than 50000000 samples"), std::string::npos)
      << error;
  EXPECT_FALSE(CommandedSquareCounts(
      RobotParams(), 1e300, Direction::kCcw, 0.2, 1e-300, &counts, nullptr));
  // Just below the bound it is driven: 4 x 1e6 samples per straight.
  ASSERT_TRUE(CommandedSquareCounts(
      RobotParams(), 2e4, Direction::kCcw, 0.2, 0.1, &counts, nullptr));
  EXPECT_EQ(counts.size(), 1u + 4u * (1000000u + 16u));
}

}  // namespace
}  // namespace odocal
