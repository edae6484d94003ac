#include "odocal/simulation.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "test_util/cli.h"
#include "test_util/commanded.h"

namespace odocal {
namespace {

struct ReturnErrors {
  double x_cw, y_cw, x_ccw, y_ccw;
};

ReturnErrors SimulateReturnErrors(double side_m, double e_b, double e_d) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = side_m;
  options.runs_per_direction = 1;
  options.errors.e_b = e_b;
  options.errors.e_d = e_d;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  ReturnErrors errors{};
  for (const DatasetRun& run : dataset.runs) {
    const Pose2 odometry = IntegrateOdometry(dataset.robot, run.encoders);
    const double ex = run.end.x_m - odometry.x_m;
    const double ey = run.end.y_m - odometry.y_m;
    if (run.direction == Direction::kCw) {
      errors.x_cw = ex;
      errors.y_cw = ey;
    } else {
      errors.x_ccw = ex;
      errors.y_ccw = ey;
    }
  }
  return errors;
}

// alpha: the under-turn of each 90-degree turn; beta: the heading change over
// one straight side (CONVENTIONS §4), both from the true parameters.
double TrueAlpha(double e_b) { return M_PI / 2 * (1.0 - 1.0 / e_b); }
double TrueBeta(double side_m, double e_b, double e_d) {
  const RobotParams nominal = PaperRobot();
  const RobotParams actual = ApplyErrors(nominal, {e_b, e_d, 1.0});
  return side_m *
         (actual.wheel_diameter_right_m - actual.wheel_diameter_left_m) /
         (nominal.MeanDiameterM() * actual.wheelbase_m);
}

TEST(SimulateUmbmark, OnlyAWheelbaseErrorMovesAlphaWithItsSign) {
  for (double e_b : {1.001, 0.999}) {
    const ReturnErrors r = SimulateReturnErrors(1.0, e_b, 1.0);
    const double alpha_x = (r.x_cw + r.x_ccw) / -4.0;
    const double beta_x = (r.x_cw - r.x_ccw) / -4.0;
    // E_b > 1 <=> under-turn <=> alpha > 0.
    EXPECT_EQ(alpha_x > 0, e_b > 1) << e_b;
    EXPECT_NEAR(alpha_x, TrueAlpha(e_b), 0.01 * std::abs(TrueAlpha(e_b)));
    // A pure wheelbase error leaves beta at second order only.
    EXPECT_LT(std::abs(beta_x), 0.01 * std::abs(alpha_x)) << e_b;
  }
}

TEST(SimulateUmbmark, OnlyADiameterErrorMovesBetaWithItsSign) {
  for (double e_d : {1.001, 0.999}) {
    const ReturnErrors r = SimulateReturnErrors(1.0, 1.0, e_d);
    const double alpha_x = (r.x_cw + r.x_ccw) / -4.0;
    const double beta_x = (r.x_cw - r.x_ccw) / -4.0;
    const double beta = TrueBeta(1.0, 1.0, e_d);
    // E_d > 1 <=> D_R > D_L <=> veers left <=> beta > 0.
    EXPECT_EQ(beta_x > 0, e_d > 1) << e_d;
    EXPECT_NEAR(beta_x, beta, 0.01 * std::abs(beta));
    EXPECT_LT(std::abs(alpha_x), 0.01 * std::abs(beta_x)) << e_d;
  }
}

TEST(SimulateUmbmark, ReturnErrorsFollowTheFirstOrderRelations) {
  // x_cw = y_cw = -2L(alpha+beta), x_ccw = -2L(alpha-beta),
  // y_ccw = +2L(alpha-beta). The neglected terms are second order, relative
  // size ~ alpha, beta ~ 1e-4 here, so 1e-3 relative is a real test.
  const double side_m = 1.0;
  const double e_b = 1.0 + 1.2e-4, e_d = 1.0 - 0.5e-4;
  const double alpha = TrueAlpha(e_b), beta = TrueBeta(side_m, e_b, e_d);
  const ReturnErrors r = SimulateReturnErrors(side_m, e_b, e_d);
  constexpr double kRelative = 1e-3;
  const double cw = -2 * side_m * (alpha + beta);
  const double ccw = -2 * side_m * (alpha - beta);
  EXPECT_NEAR(r.x_cw, cw, kRelative * std::abs(cw));
  EXPECT_NEAR(r.y_cw, cw, kRelative * std::abs(cw));
  EXPECT_NEAR(r.x_ccw, ccw, kRelative * std::abs(ccw));
  EXPECT_NEAR(r.y_ccw, -ccw, kRelative * std::abs(ccw));
}

TEST(SimulateUmbmark, NoiseFreeTruthEqualsTheTrueOdometryOfTheCounts) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {0.97, 1.02, 1.0};
  options.runs_per_direction = 2;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  ASSERT_EQ(dataset.runs.size(), 4u);
  const RobotParams actual = ApplyErrors(options.nominal, options.errors);
  EXPECT_NEAR(actual.wheel_diameter_right_m / actual.wheel_diameter_left_m,
              1.02,
              1e-15);
  EXPECT_NEAR(actual.MeanDiameterM(), 0.150, 1e-15);
  // The simulator steps each sample, IntegrateOdometry one arc per run of
  // same-curvature samples (core/count_increments.h): the same arcs in
  // another grouping: ~1e-16 x 4 m of rounding per step over the ~900
  // samples of a 4 m square, at most 4e-13 m if every rounding adds up
  // (typically 1e-14); kRounding_m = 1e-12 m is above that bound.
  constexpr double kRounding_m = 1e-12;
  for (const DatasetRun& run : dataset.runs) {
    const Pose2 truth = IntegrateOdometry(actual, run.encoders);
    EXPECT_NEAR(run.end.x_m, truth.x_m, kRounding_m);
    EXPECT_NEAR(run.end.y_m, truth.y_m, kRounding_m);
    EXPECT_FALSE(run.has_end_yaw);
  }
}

TEST(SimulateUmbmark, RefusesARobotThatWasNeverSet) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(SimulateUmbmark(SimulationOptions(), &dataset, &error));
  EXPECT_NE(error.find("robot: never set"), std::string::npos) << error;
}

TEST(SimulateUmbmark, RejectsInvalidOptions) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = -1.0;
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(SimulateUmbmark(options, &dataset, &error));
  EXPECT_NE(error.find("side_m"), std::string::npos) << error;
  options = SimulationOptions();
  options.nominal = PaperRobot();
  options.nominal.counts_per_rev = 0.0;
  EXPECT_FALSE(SimulateUmbmark(options, &dataset, &error));
  EXPECT_NE(error.find("counts_per_rev"), std::string::npos) << error;
}

std::string SimulateToFiles(uint64_t seed, const std::string& tag) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.seed = seed;
  options.side_m = 1.0;
  options.runs_per_direction = 2;
  options.slip_std = 0.01;
  options.endpoint_std_m = 0.05;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  const std::string dir = testing::MakeTempDir(tag);
  EXPECT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  return testing::ReadFile(dir + "/dataset.yaml") +
         testing::ReadFile(dir + "/cw-01.csv");
}

TEST(SimulateUmbmark, SameSeedGivesIdenticalFilesOtherSeedDiffers) {
  const std::string a = SimulateToFiles(7, "seed-a");
  const std::string b = SimulateToFiles(7, "seed-b");
  const std::string c = SimulateToFiles(8, "seed-c");
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace odocal
