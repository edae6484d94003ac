// Tests of the track-design study (include/odocal/track_design.h).
#include "odocal/track_design.h"

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

// The paper's robot (CONTRACT defaults).
RobotParams PaperRobot() { return RobotParams(); }

// Fisher information of (E_b, E_d) by central finite differences of the
// odometry (IntegrateOdometry, not the Jet residual the library uses):
// F = runs * sum over CW, CCW of J^T J / sigma^2, J = d(x, y)/d(E_b, E_d) with
// E_s held at 'e_s'.
std::array<double, 4> FiniteDifferenceFisher(const RobotParams& nominal,
                                             double e_b,
                                             double e_d,
                                             double e_s,
                                             double side_m,
                                             int runs_per_direction,
                                             double sigma_m) {
  // Central differences: truncation ~ h^2 |f'''| ~ 1e-12 m, round-off
  // ~ 1e-16 * 4 m / h ~ 4e-10 m, against derivatives of 0.1 to 100 m.
  constexpr double kStep = 1e-6;
  std::array<double, 4> fisher = {0, 0, 0, 0};
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    const std::vector<EncoderSample> log =
        CommandedSquareCounts(nominal, side_m, direction, 0.2, 0.1);
    const auto end = [&](double b, double d) {
      return IntegrateOdometry(
          ApplyErrors(nominal, {b, d, e_s}, DiameterModel::kAvg), log);
    };
    const Pose2 b_plus = end(e_b + kStep, e_d);
    const Pose2 b_minus = end(e_b - kStep, e_d);
    const Pose2 d_plus = end(e_b, e_d + kStep);
    const Pose2 d_minus = end(e_b, e_d - kStep);
    const double jx_b = (b_plus.x_m - b_minus.x_m) / (2 * kStep);
    const double jy_b = (b_plus.y_m - b_minus.y_m) / (2 * kStep);
    const double jx_d = (d_plus.x_m - d_minus.x_m) / (2 * kStep);
    const double jy_d = (d_plus.y_m - d_minus.y_m) / (2 * kStep);
    const double w = runs_per_direction / (sigma_m * sigma_m);
    fisher[0] += w * (jx_b * jx_b + jy_b * jy_b);
    fisher[1] += w * (jx_b * jx_d + jy_b * jy_d);
    fisher[3] += w * (jx_d * jx_d + jy_d * jy_d);
  }
  fisher[2] = fisher[1];
  return fisher;
}

TEST(ComputeCramerRaoBound, FisherMatchesFiniteDifferencesOfTheOdometry) {
  // Relative agreement of the autodiff Fisher matrix with central
  // differences: the differences are accurate to ~1e-8 relative (see
  // FiniteDifferenceFisher), so 1e-6 leaves a wide margin and still catches
  // any wrong derivative, wrong run count or wrong whitening.
  constexpr double kRelativeTolerance = 1e-6;
  const RobotParams nominal = PaperRobot();
  for (double side_m : {0.5, 2.0, 4.0}) {
    const double sigma_m = 0.05 * side_m;
    CramerRaoBound bound;
    std::string error;
    ASSERT_TRUE(ComputeCramerRaoBound(nominal,
                                      {0.96, 0.98, 1.0},
                                      DiameterModel::kAvg,
                                      side_m,
                                      5,
                                      0.2,
                                      0.1,
                                      sigma_m,
                                      &bound,
                                      &error))
        << error;
    const std::array<double, 4> expected =
        FiniteDifferenceFisher(nominal, 0.96, 0.98, 1.0, side_m, 5, sigma_m);
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(bound.fisher[i],
                  expected[i],
                  kRelativeTolerance * std::abs(expected[i]))
          << "side " << side_m << " entry " << i;
    }
    // The bound is the square root of the diagonal of F^-1.
    const double det = expected[0] * expected[3] - expected[1] * expected[2];
    EXPECT_NEAR(bound.e_b_std,
                std::sqrt(expected[3] / det),
                kRelativeTolerance * bound.e_b_std);
    EXPECT_NEAR(bound.e_d_std,
                std::sqrt(expected[0] / det),
                kRelativeTolerance * bound.e_d_std);
  }
}

TEST(ComputeCramerRaoBound, EvaluatesTheRightModelAtItsTrueMeanScale) {
  // Under the "right" model D_R = D_n, D_L = D_n / E_d, so the true mean
  // scale is E_s = (1 + 1/E_d) / 2 and the truth in the avg
  // parameterisation is (E_b, E_d, E_s). Same tolerance as above.
  constexpr double kRelativeTolerance = 1e-6;
  const double e_d = 0.99;
  const double e_s = 0.5 * (1.0 + 1.0 / e_d);
  CramerRaoBound bound;
  std::string error;
  ASSERT_TRUE(ComputeCramerRaoBound(PaperRobot(),
                                    {0.99, e_d, 1.0},
                                    DiameterModel::kRight,
                                    2.0,
                                    3,
                                    0.2,
                                    0.1,
                                    0.1,
                                    &bound,
                                    &error))
      << error;
  const std::array<double, 4> expected =
      FiniteDifferenceFisher(PaperRobot(), 0.99, e_d, e_s, 2.0, 3, 0.1);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(bound.fisher[i],
                expected[i],
                kRelativeTolerance * std::abs(expected[i]));
  }
}

TEST(ComputeCramerRaoBound, IsZeroWithoutNoise) {
  CramerRaoBound bound;
  std::string error;
  ASSERT_TRUE(ComputeCramerRaoBound(PaperRobot(),
                                    {0.96, 0.98, 1.0},
                                    DiameterModel::kAvg,
                                    1.0,
                                    5,
                                    0.2,
                                    0.1,
                                    0.0,
                                    &bound,
                                    &error));
  EXPECT_EQ(bound.e_b_std, 0.0);
  EXPECT_EQ(bound.e_d_std, 0.0);
}

TEST(DesignTrack, RefinementRmseIsWithinFifteenPercentOfTheCramerRaoBound) {
  // 200 seeded trials per side. The sample RMSE of N Gaussian errors has a
  // relative standard deviation of about 1/sqrt(2N) = 5 %, so 15 % is a
  // three-sigma band around an efficient estimator (the refinement is the
  // maximum-likelihood estimator of this model, CONVENTIONS §8).
  constexpr double kEfficiencyTolerance = 0.15;
  DesignOptions options;
  options.sides_m = {1.0, 4.0};
  options.trials = 200;
  options.seed = 7;
  options.methods = {"refined"};
  options.jobs = 2;
  DesignResult result;
  std::string error;
  ASSERT_TRUE(DesignTrack(options, &result, &error)) << error;
  ASSERT_EQ(result.sides.size(), 2u);
  for (const SideResult& side : result.sides) {
    ASSERT_EQ(side.methods.size(), 1u);
    const MethodStats& refined = side.methods[0];
    EXPECT_EQ(refined.failures, 0) << refined.first_failure;
    EXPECT_NEAR(refined.e_b_rmse / side.crlb.e_b_std, 1.0, kEfficiencyTolerance)
        << "side " << side.side_m;
    EXPECT_NEAR(refined.e_d_rmse / side.crlb.e_d_std, 1.0, kEfficiencyTolerance)
        << "side " << side.side_m;
  }
}

TEST(DesignTrack, ReproducesTheNoiseFreeClosedFormErrorsOfConventions) {
  // CONVENTIONS §8 (measured with an independent implementation): E_b =
  // E_d = 0.99, L = 0.2 m, no noise, avg model: E_b error 2.1e-4 for
  // UMBmark x and 5.1e-3 for coupled; the refinement is exact (< 1e-12).
  // The published values have two significant digits: +-0.05e-4 and
  // +-0.05e-3.
  DesignOptions options;
  options.sides_m = {0.2};
  options.errors = {0.99, 0.99, 1.0};
  ASSERT_TRUE(ParseNoiseModel("linear:0", &options.noise, nullptr));
  options.trials = 1;
  options.methods = {"umbmark", "coupled", "refined"};
  DesignResult result;
  std::string error;
  ASSERT_TRUE(DesignTrack(options, &result, &error)) << error;
  const std::vector<MethodStats>& m = result.sides[0].methods;
  EXPECT_NEAR(std::abs(m[0].e_b_bias), 2.1e-4, 0.05e-4);
  EXPECT_NEAR(std::abs(m[1].e_b_bias), 5.1e-3, 0.05e-3);
  EXPECT_LT(std::abs(m[2].e_b_bias), 1e-12);
  EXPECT_LT(std::abs(m[2].e_d_bias), 1e-12);
  // An exact estimate leaves only the count rounding on the validation
  // square: about one count (pi 0.15 m / 10000 = 4.7e-5 m) per segment,
  // i.e. ~1e-4 rad of heading over a 4 m lever; 2 mm bounds it.
  constexpr double kCountRoundingTolerance_m = 2e-3;
  EXPECT_LT(m[2].validation_error_m, kCountRoundingTolerance_m);
}

TEST(DesignTrack, OutputDoesNotDependOnTheNumberOfJobs) {
  DesignOptions options;
  options.sides_m = {1.0, 3.0};
  options.trials = 12;
  options.slip_std = 0.002;
  options.seed = 11;
  std::string json[3];
  for (int jobs : {1, 2, 5}) {
    options.jobs = jobs;
    DesignResult result;
    std::string error;
    ASSERT_TRUE(DesignTrack(options, &result, &error)) << error;
    json[jobs == 1   ? 0
         : jobs == 2 ? 1
                     : 2] = DesignResultToJson(result, options);
  }
  EXPECT_EQ(json[0], json[1]);
  EXPECT_EQ(json[0], json[2]);
  // The seed does matter.
  options.seed = 12;
  DesignResult other;
  ASSERT_TRUE(DesignTrack(options, &other, nullptr));
  EXPECT_NE(DesignResultToJson(other, options), json[0]);
}

TEST(DesignTrack, ReportsProgressUpToTheTotal) {
  DesignOptions options;
  options.sides_m = {0.5};
  options.trials = 4;
  options.methods = {"umbmark"};
  options.jobs = 2;
  int last_done = -1;
  int calls = 0;
  DesignResult result;
  ASSERT_TRUE(DesignTrack(options, &result, nullptr, [&](int done, int total) {
    EXPECT_EQ(total, 4);
    EXPECT_GE(done, last_done);
    last_done = done;
    ++calls;
  }));
  EXPECT_EQ(last_done, 4);
  EXPECT_GE(calls, 1);
}

SideResult MakeSide(double side_m,
                    const std::vector<double>& validation_m,
                    const std::vector<int>& failures) {
  SideResult side;
  side.side_m = side_m;
  for (size_t i = 0; i < validation_m.size(); ++i) {
    MethodStats stats;
    stats.method = "m" + std::to_string(i);
    stats.validation_error_m = validation_m[i];
    stats.failures = failures[i];
    side.methods.push_back(stats);
  }
  return side;
}

TEST(RecommendSides, PicksTheSmallestValidationErrorPerMethod) {
  const std::vector<std::string> methods = {"m0", "m1", "m2", "m3"};
  constexpr int kTrials = 10;
  // m0: best at 2 m. m1: tie between 1 m and 3 m -> the smaller side.
  // m2: best-looking side 1 m failed in every trial -> next best, 3 m.
  // m3: failed everywhere -> no recommendation.
  const std::vector<SideResult> sides = {
      MakeSide(3.0, {0.30, 0.10, 0.20, 0.0}, {0, 0, 9, kTrials}),
      MakeSide(1.0, {0.50, 0.10, 0.01, 0.0}, {0, 0, kTrials, kTrials}),
      MakeSide(2.0, {0.20, 0.40, 0.25, 0.0}, {0, 0, 0, kTrials}),
  };
  const auto recommended = RecommendSides(methods, sides, kTrials);
  ASSERT_EQ(recommended.size(), 3u);
  EXPECT_EQ(recommended[0], std::make_pair(std::string("m0"), 2.0));
  EXPECT_EQ(recommended[1], std::make_pair(std::string("m1"), 1.0));
  EXPECT_EQ(recommended[2], std::make_pair(std::string("m2"), 3.0));
}

TEST(ComputeValidationError,
     NominalControllerReproducesTheSimulatedReturnError) {
  // Driving with the nominal parameters is exactly what SimulateUmbmark does
  // without noise: the validation error is the distance of its true end
  // from the origin. Both integrate the same counts with the same robot.
  constexpr double kSameComputationTolerance_m = 1e-12;
  SimulationOptions sim;
  sim.errors = {0.97, 1.01, 1.0};
  sim.side_m = 3.0;
  sim.runs_per_direction = 1;
  Dataset dataset;
  ASSERT_TRUE(SimulateUmbmark(sim, &dataset, nullptr));
  const ValidationError v = ComputeValidationError(sim.nominal,
                                                   sim.errors,
                                                   DiameterModel::kAvg,
                                                   sim.nominal,
                                                   3.0,
                                                   sim.speed_mps,
                                                   sim.dt_s);
  EXPECT_NEAR(v.cw_m,
              std::hypot(dataset.runs[0].end.x_m, dataset.runs[0].end.y_m),
              kSameComputationTolerance_m);
  EXPECT_NEAR(v.ccw_m,
              std::hypot(dataset.runs[1].end.x_m, dataset.runs[1].end.y_m),
              kSameComputationTolerance_m);
  EXPECT_GT(v.cw_m, 0.1);  // A real systematic error is visible.
}

TEST(NoiseModel, PaperInterpolatesTableOneAndScalesOutside) {
  const NoiseModel paper = PaperNoiseModel();
  constexpr double kExact = 1e-15;  // Table values and a linear blend.
  EXPECT_NEAR(paper.EndpointStdM(1.0), 0.057, kExact);
  EXPECT_NEAR(paper.EndpointStdM(3.0), 0.229, kExact);
  EXPECT_NEAR(paper.EndpointStdM(1.5), 0.5 * (0.057 + 0.122), kExact);
  EXPECT_NEAR(paper.EndpointStdM(3.25), 0.229 + 0.25 * (0.293 - 0.229), kExact);
  EXPECT_NEAR(paper.EndpointStdM(0.5), 0.0285, kExact);
  EXPECT_NEAR(paper.EndpointStdM(16.0), 0.293 * 4.0, 1e-14);
}

TEST(NoiseModel, ParsesLinearAndTableSpecs) {
  NoiseModel model;
  std::string error;
  ASSERT_TRUE(ParseNoiseModel("linear:0.03", &model, &error)) << error;
  EXPECT_DOUBLE_EQ(model.EndpointStdM(2.0), 0.06);
  EXPECT_FALSE(ParseNoiseModel("linear:-1", &model, &error));
  EXPECT_FALSE(ParseNoiseModel("linear:abc", &model, &error));
  EXPECT_FALSE(ParseNoiseModel("gauss", &model, &error));
  EXPECT_THAT(error, HasSubstr("gauss"));

  const std::string dir = testing::MakeTempDir("noise_table");
  const std::string path = dir + "/noise.csv";
  std::ofstream(path) << "# my robot\nside_m,std_m\n1,0.01\n\n3,0.05\n";
  ASSERT_TRUE(ParseNoiseModel("table:" + path, &model, &error)) << error;
  EXPECT_DOUBLE_EQ(model.EndpointStdM(2.0), 0.03);
  EXPECT_DOUBLE_EQ(model.EndpointStdM(0.5), 0.005);
  EXPECT_DOUBLE_EQ(model.EndpointStdM(6.0), 0.1);

  std::ofstream(path) << "side_m,std_m\n1,0.01\n2,x\n";
  EXPECT_FALSE(ParseNoiseModel("table:" + path, &model, &error));
  EXPECT_THAT(error, HasSubstr(path + ":3: std_m"));
  std::ofstream(path) << "side_m,std_m\n2,0.01\n1,0.02\n";
  EXPECT_FALSE(ParseNoiseModel("table:" + path, &model, &error));
  EXPECT_THAT(error, HasSubstr(path + ":3: side_m"));
  EXPECT_FALSE(
      ParseNoiseModel("table:" + dir + "/missing.csv", &model, &error));
  EXPECT_THAT(error, HasSubstr("missing.csv"));
}

TEST(DesignOptions, RejectsInvalidStudies) {
  std::string error;
  DesignOptions options;
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.sides_m = {1.0, 1.0};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("sides_m"));
  options = DesignOptions();
  options.trials = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options = DesignOptions();
  options.methods = {"umbmark", "magic"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("magic"));
  options = DesignOptions();
  options.jobs = 0;
  EXPECT_FALSE(options.IsValid(&error));
}

}  // namespace
}  // namespace odocal
