// Tests of the shared input checks (src/odocal/design/input_checks.cc).
#include "odocal/design/input_checks.h"

#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

using ::testing::HasSubstr;

TEST(Fail, FillsTheErrorWhenGivenOne) {
  std::string error;
  EXPECT_FALSE(Fail(&error, "broken"));
  EXPECT_EQ(error, "broken");
  EXPECT_FALSE(Fail(nullptr, "broken"));
}

TEST(IsPositiveFinite, RejectsZeroNegativeAndNonFinite) {
  EXPECT_TRUE(IsPositiveFinite(1e-300));
  EXPECT_FALSE(IsPositiveFinite(0.0));
  EXPECT_FALSE(IsPositiveFinite(-1.0));
  EXPECT_FALSE(IsPositiveFinite(INFINITY));
  EXPECT_FALSE(IsPositiveFinite(NAN));
}

TEST(CheckSquareInputs, NamesTheCallerAndTheBadInput) {
  const RobotParams robot = PaperRobot();
  const ErrorParams truth = {1.0, 1.0, 1.0};
  std::string error;
  EXPECT_TRUE(CheckSquareInputs("x", robot, truth, 1.0, 0.2, 0.1, &error));
  EXPECT_FALSE(CheckSquareInputs("crlb", robot, truth, 1.0, 0.2, NAN, &error));
  EXPECT_THAT(error, HasSubstr("crlb: "));
  EXPECT_THAT(error, HasSubstr("dt"));
  EXPECT_FALSE(
      CheckSquareInputs("crlb", robot, {1.0, 1.0, 0.0}, 1.0, 0.2, 0.1, &error));
  EXPECT_THAT(error, HasSubstr("E_s"));
  RobotParams broken = robot;
  broken.counts_per_rev = 0.0;
  EXPECT_FALSE(
      CheckSquareInputs("crlb", broken, truth, 1.0, 0.2, 0.1, nullptr));
}

}  // namespace
}  // namespace odocal::internal
