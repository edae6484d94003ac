// Tests of the validation square (src/odocal/design/validation.cc).
#include <cmath>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "odocal/track_design.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

TEST(ComputeValidationError,
     NominalControllerReproducesTheSimulatedReturnError) {
  // Driving with the nominal parameters is exactly what SimulateUmbmark does
  // without noise: the validation error is the distance of its true end
  // from the origin. Both integrate the same counts with the same robot.
  constexpr double kSameComputationTolerance_m = 1e-12;
  SimulationOptions sim;
  sim.nominal = PaperRobot();
  sim.errors = {0.97, 1.01, 1.0};
  sim.side_m = 3.0;
  sim.runs_per_direction = 1;
  Dataset dataset;
  ASSERT_TRUE(SimulateUmbmark(sim, &dataset, nullptr));
  ValidationError v;
  std::string error;
  ASSERT_TRUE(ComputeValidationError(sim.nominal,
                                     sim.errors,
                                     DiameterModel::kAvg,
                                     sim.nominal,
                                     3.0,
                                     sim.speed_mps,
                                     sim.dt_s,
                                     &v,
                                     &error))
      << error;
  EXPECT_NEAR(v.cw_m,
              std::hypot(dataset.runs[0].end.x_m, dataset.runs[0].end.y_m),
              kSameComputationTolerance_m);
  EXPECT_NEAR(v.ccw_m,
              std::hypot(dataset.runs[1].end.x_m, dataset.runs[1].end.y_m),
              kSameComputationTolerance_m);
  EXPECT_GT(v.cw_m, 0.1);  // A real systematic error is visible.
}

TEST(ComputeValidationError, PerfectCalibrationLeavesOnlyCountRounding) {
  // A controller that knows the actual robot commands the counts of its true
  // square: what is left is the rounding of each segment's counts, about one
  // count (pi 0.15 m / 10000 = 4.7e-5 m) per wheel and segment, i.e. ~1e-4
  // rad of heading over a 4 m lever: 2 mm bounds it.
  constexpr double kCountRoundingTolerance_m = 2e-3;
  const RobotParams nominal = PaperRobot();
  const ErrorParams truth = {0.96, 0.98, 1.0};
  const RobotParams actual = ApplyErrors(nominal, truth, DiameterModel::kAvg);
  ValidationError v;
  ASSERT_TRUE(ComputeValidationError(
      nominal, truth, DiameterModel::kAvg, actual, 4.0, 0.2, 0.1, &v, nullptr));
  EXPECT_LT(v.cw_m, kCountRoundingTolerance_m);
  EXPECT_LT(v.ccw_m, kCountRoundingTolerance_m);
  EXPECT_DOUBLE_EQ(v.MeanM(), 0.5 * (v.cw_m + v.ccw_m));
}

TEST(ComputeValidationError, RejectsInvalidInputsWithAMessage) {
  const RobotParams nominal = PaperRobot();
  ValidationError v;
  std::string error;
  RobotParams broken = nominal;
  broken.wheel_diameter_left_m = -0.1;
  EXPECT_FALSE(ComputeValidationError(nominal,
                                      {1.0, 1.0, 1.0},
                                      DiameterModel::kAvg,
                                      broken,
                                      4.0,
                                      0.2,
                                      0.1,
                                      &v,
                                      &error));
  EXPECT_THAT(error, HasSubstr("controller"));
  EXPECT_FALSE(ComputeValidationError(nominal,
                                      {1.0, 1.0, 1.0},
                                      DiameterModel::kAvg,
                                      nominal,
                                      4.0,
                                      -0.2,
                                      0.1,
                                      &v,
                                      &error));
  EXPECT_THAT(error, HasSubstr("speed"));
  EXPECT_FALSE(ComputeValidationError(nominal,
                                      {0.0, 1.0, 1.0},
                                      DiameterModel::kAvg,
                                      nominal,
                                      4.0,
                                      0.2,
                                      0.1,
                                      &v,
                                      nullptr));
}

}  // namespace
}  // namespace odocal
