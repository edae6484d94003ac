// Tests of the track-design study (src/odocal/design/track_design.cc):
// DesignOptions, RecommendSides and DesignTrack.
#include "odocal/track_design.h"

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

TEST(DesignTrack, RefinementRmseIsWithinFifteenPercentOfTheCramerRaoBound) {
  // 200 seeded trials per side. The sample RMSE of N Gaussian errors has a
  // relative standard deviation of about 1/sqrt(2N) = 5 %, so 15 % is a
  // three-sigma band around an efficient estimator (the refinement is the
  // maximum-likelihood estimator of this model, CONVENTIONS §8).
  constexpr double kEfficiencyTolerance = 0.15;
  DesignOptions options;
  options.robot = PaperRobot();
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
  options.robot = PaperRobot();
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
  options.robot = PaperRobot();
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
  options.robot = PaperRobot();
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

TEST(RecommendSides, SkipsSidesWithoutStatsForAMethod) {
  // The 1 m side has stats for m0 only: m1 can only be recommended 2 m.
  const std::vector<SideResult> sides = {
      MakeSide(1.0, {0.1}, {0}),
      MakeSide(2.0, {0.2, 0.3}, {0, 0}),
  };
  const auto recommended = RecommendSides({"m0", "m1"}, sides, 1);
  ASSERT_EQ(recommended.size(), 2u);
  EXPECT_EQ(recommended[0], std::make_pair(std::string("m0"), 1.0));
  EXPECT_EQ(recommended[1], std::make_pair(std::string("m1"), 2.0));
}

TEST(DesignOptions, RefusesARobotThatWasNeverSet) {
  std::string error;
  EXPECT_FALSE(DesignOptions().IsValid(&error));
  EXPECT_THAT(error, HasSubstr("robot: never set"));
}

TEST(DesignOptions, RejectsInvalidStudies) {
  std::string error;
  DesignOptions options;
  options.robot = PaperRobot();
  EXPECT_TRUE(options.IsValid(&error)) << error;
  options.sides_m = {1.0, 1.0};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("sides_m"));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.trials = 0;
  EXPECT_FALSE(options.IsValid(&error));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.methods = {"umbmark", "magic"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("magic"));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.jobs = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("jobs"));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.sides_m = {1.0, -2.0};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("sides_m"));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.noise.type = NoiseModel::Type::kTable;  // Without points.
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("noise"));
}

TEST(DesignOptions, AcceptsANullErrorOnEveryCheck) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.validation_side_m = 1e9;  // Too many samples to simulate.
  EXPECT_FALSE(options.IsValid(nullptr));
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("validation square"));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.methods = {"magic"};
  EXPECT_FALSE(options.IsValid(nullptr));
  options = DesignOptions();
  options.robot = PaperRobot();
  options.robot.wheelbase_m = -1.0;
  EXPECT_FALSE(options.IsValid(nullptr));
}

TEST(DesignTrack, RejectsInvalidOptionsWithoutCrashing) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.methods = {"umbmark", "magic"};
  options.sides_m = {};
  DesignResult result;
  std::string error;
  EXPECT_FALSE(DesignTrack(options, &result, &error));
  EXPECT_THAT(error, HasSubstr("sides_m"));
  options.sides_m = {1.0};
  EXPECT_FALSE(DesignTrack(options, &result, nullptr));
}

}  // namespace
}  // namespace odocal
