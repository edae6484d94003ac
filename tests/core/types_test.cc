#include "odocal/types.h"

#include <cmath>
#include <limits>
#include <string>

#include "gtest/gtest.h"

namespace odocal {
namespace {

// Hand-derived from CONVENTIONS §3: under the avg model D_L and D_R solve
// D_R / D_L = E_d with (D_L + D_R) / 2 = D_a, so D_L = 2 D_a / (E_d + 1) and
// D_R = E_d D_L; E_s scales both; b = E_b b_n. For D_a = 0.150 m, E_d = 1.02:
// D_L = 0.3 / 2.02 = 0.148514851..., D_R = 0.151485148...
TEST(ApplyErrors, AvgModelKeepsTheMeanDiameterAndSetsTheRatio) {
  const RobotParams nominal = PaperRobot();  // 0.150 m wheels, b = 0.385 m.
  const RobotParams actual =
      ApplyErrors(nominal, {0.97, 1.02, 1.0}, DiameterModel::kAvg);
  EXPECT_NEAR(actual.wheel_diameter_left_m, 0.3 / 2.02, 1e-15);
  EXPECT_NEAR(actual.wheel_diameter_right_m, 1.02 * 0.3 / 2.02, 1e-15);
  EXPECT_NEAR(actual.MeanDiameterM(), 0.150, 1e-15);
  EXPECT_NEAR(actual.wheelbase_m, 0.97 * 0.385, 1e-15);
  EXPECT_EQ(actual.counts_per_rev, nominal.counts_per_rev);
}

TEST(ApplyErrors, LeftAndRightModelsKeepTheirWheelAndScaleMultiplies) {
  const RobotParams nominal = PaperRobot();
  const RobotParams left =
      ApplyErrors(nominal, {1.0, 1.02, 1.0}, DiameterModel::kLeft);
  EXPECT_EQ(left.wheel_diameter_left_m, 0.150);
  EXPECT_NEAR(left.wheel_diameter_right_m, 0.153, 1e-15);
  const RobotParams right =
      ApplyErrors(nominal, {1.0, 1.02, 1.0}, DiameterModel::kRight);
  EXPECT_EQ(right.wheel_diameter_right_m, 0.150);
  EXPECT_NEAR(right.wheel_diameter_left_m, 0.150 / 1.02, 1e-15);
  const RobotParams scaled =
      ApplyErrors(nominal, {1.0, 1.0, 1.01}, DiameterModel::kAvg);
  EXPECT_NEAR(scaled.wheel_diameter_left_m, 0.1515, 1e-15);
  EXPECT_NEAR(scaled.wheel_diameter_right_m, 0.1515, 1e-15);
}

TEST(RobotParams, ANeverSetRobotIsRefusedNotThePapersRobot) {
  std::string error;
  EXPECT_FALSE(RobotParams().IsValid(&error));
  EXPECT_EQ(error,
            "never set (wheel diameters, wheelbase_m and counts_per_rev are "
            "0)");
}

TEST(RobotParams, PaperRobotIsTheSeedPapersExperimentalRobot) {
  // Seed paper, experiments (Fig. 6): "wheel diameter is 150 mm, wheelbase
  // is 385 mm, encoder resolution is 10 000 pulses/rev".
  const RobotParams robot = PaperRobot();
  EXPECT_EQ(robot.wheel_diameter_left_m, 0.150);
  EXPECT_EQ(robot.wheel_diameter_right_m, 0.150);
  EXPECT_EQ(robot.wheelbase_m, 0.385);
  EXPECT_EQ(robot.counts_per_rev, 10000.0);
}

TEST(RobotParams, IsValidNamesTheFirstNonPositiveOrNonFiniteField) {
  EXPECT_TRUE(PaperRobot().IsValid(nullptr));
  RobotParams robot = PaperRobot();
  robot.wheel_diameter_right_m = -0.1;
  std::string error;
  EXPECT_FALSE(robot.IsValid(&error));
  EXPECT_NE(error.find("wheel_diameter_right_m"), std::string::npos) << error;
  robot = PaperRobot();
  robot.counts_per_rev = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(robot.IsValid(&error));
  EXPECT_NE(error.find("counts_per_rev"), std::string::npos) << error;
}

TEST(RobotParams, IsValidRefusesLengthsAndCountsNoRobotHas) {
  // A denormal wheelbase, a 0.1 mm wheel, a 1 km wheelbase, half a count.
  const struct {
    double RobotParams::*field;
    double value;
    const char* message;
  } cases[] = {
      {&RobotParams::wheelbase_m, 1e-320, "wheelbase_m: 9.99"},
      {&RobotParams::wheel_diameter_left_m, 1e-4, "wheel_diameter_left_m: "},
      {&RobotParams::wheelbase_m, 1000.0, "wheelbase_m: 1000 is outside"},
      {&RobotParams::counts_per_rev, 0.5, "counts_per_rev: 0.5 is outside"},
  };
  for (const auto& c : cases) {
    RobotParams robot = PaperRobot();
    robot.*c.field = c.value;
    std::string error;
    EXPECT_FALSE(robot.IsValid(&error)) << c.message;
    EXPECT_NE(error.find(c.message), std::string::npos) << error;
  }
  // The ends of the ranges are robots.
  RobotParams robot = PaperRobot();
  robot.wheel_diameter_left_m = kMinRobotLength_m;
  robot.wheelbase_m = kMaxRobotLength_m;
  robot.counts_per_rev = kMinCountsPerRev;
  EXPECT_TRUE(robot.IsValid(nullptr));
}

TEST(Names, DiameterModelsAndDirectionsRoundTrip) {
  for (DiameterModel model :
       {DiameterModel::kAvg, DiameterModel::kLeft, DiameterModel::kRight}) {
    DiameterModel parsed;
    ASSERT_TRUE(ParseDiameterModel(DiameterModelName(model), &parsed));
    EXPECT_EQ(parsed, model);
  }
  DiameterModel unchanged = DiameterModel::kLeft;
  EXPECT_FALSE(ParseDiameterModel("Avg", &unchanged));
  EXPECT_EQ(unchanged, DiameterModel::kLeft);
  EXPECT_STREQ(DirectionName(Direction::kCw), "cw");
  EXPECT_STREQ(DirectionName(Direction::kCcw), "ccw");
  EXPECT_STREQ(DirectionName(Direction::kNone), "none");
}

}  // namespace
}  // namespace odocal
