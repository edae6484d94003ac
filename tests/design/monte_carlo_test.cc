// Tests of the Monte Carlo trials and their reduction
// (src/odocal/design/monte_carlo.cc).
#include "odocal/design/monte_carlo.h"

#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/methods.h"
#include "odocal/simulation.h"
#include "odocal/track_design.h"

namespace odocal::internal {
namespace {

MethodOutcome Success(double e_b, double e_d, double cw_m, double ccw_m) {
  MethodOutcome outcome;
  outcome.ok = true;
  outcome.e_b = e_b;
  outcome.e_d = e_d;
  outcome.validation = {cw_m, ccw_m};
  return outcome;
}

MethodOutcome Failure(const std::string& error) {
  MethodOutcome outcome;
  outcome.error = error;
  return outcome;
}

TEST(TrialSeed, DependsOnSeedSideValueAndTrialOnly) {
  EXPECT_EQ(TrialSeed(1, 2.0, 3), TrialSeed(1, 2.0, 3));
  EXPECT_NE(TrialSeed(1, 2.0, 3), TrialSeed(2, 2.0, 3));
  EXPECT_NE(TrialSeed(1, 2.0, 3), TrialSeed(1, 2.5, 3));
  EXPECT_NE(TrialSeed(1, 2.0, 3), TrialSeed(1, 2.0, 4));
  EXPECT_NE(TrialSeed(1, 2.0, 0), TrialSeed(1, 0.0, 2));
}

TEST(MethodStatsAccumulator, ReducesHandComputedOutcomes) {
  // Errors of E_b: +0.01, -0.03 -> bias -0.01, RMSE sqrt((1e-4 + 9e-4) / 2);
  // of E_d: -0.02, 0 -> bias -0.01, RMSE sqrt(4e-4 / 2). Validation: CW
  // (0.1 + 0.2) / 2, CCW (0.3 + 0.2) / 2, mean of the per-trial means 0.2.
  constexpr double kTolerance = 1e-15;
  MethodStatsAccumulator sums({1.0, 1.0, 1.0});
  sums.Add(Success(1.01, 0.98, 0.1, 0.3));
  sums.Add(Failure("first"));
  sums.Add(Success(0.97, 1.0, 0.2, 0.2));
  sums.Add(Failure("second"));
  const MethodStats stats = sums.Stats("umbmark");
  EXPECT_EQ(stats.method, "umbmark");
  EXPECT_EQ(stats.failures, 2);
  EXPECT_EQ(stats.first_failure, "first");
  EXPECT_TRUE(stats.HasStats(4));
  EXPECT_NEAR(stats.e_b_bias, -0.01, kTolerance);
  EXPECT_NEAR(stats.e_d_bias, -0.01, kTolerance);
  EXPECT_NEAR(stats.e_b_rmse, std::sqrt(5e-4), kTolerance);
  EXPECT_NEAR(stats.e_d_rmse, std::sqrt(2e-4), kTolerance);
  EXPECT_NEAR(stats.validation_error_cw_m, 0.15, kTolerance);
  EXPECT_NEAR(stats.validation_error_ccw_m, 0.25, kTolerance);
  EXPECT_NEAR(stats.validation_error_m, 0.2, kTolerance);
}

TEST(MethodStatsAccumulator, MethodFailingEverywhereHasNoStats) {
  MethodStatsAccumulator sums({1.0, 1.0, 1.0});
  sums.Add(Failure("degenerate"));
  const MethodStats stats = sums.Stats("coupled");
  EXPECT_FALSE(stats.HasStats(1));
  EXPECT_EQ(stats.first_failure, "degenerate");
  EXPECT_EQ(stats.e_b_rmse, 0.0);
  EXPECT_EQ(stats.validation_error_m, 0.0);
}

TEST(RunTrial, NoiseFreeRefinementRecoversTheTruthInMethodOrder) {
  // Without noise the refinement is the exact inverse of the simulator
  // (CONVENTIONS §8): it recovers E_b and E_d to solver precision.
  constexpr double kSolverTolerance = 1e-9;
  DesignOptions options;
  options.robot = PaperRobot();
  ASSERT_TRUE(ParseNoiseModel("linear:0", &options.noise, nullptr));
  ASSERT_TRUE(options.IsValid(nullptr));
  const TrialOutcome outcome =
      RunTrial(options, {Method::kUmbmark, Method::kRefined}, 2.0, 0);
  ASSERT_EQ(outcome.methods.size(), 2u);
  for (const MethodOutcome& method : outcome.methods) {
    EXPECT_TRUE(method.ok) << method.error;
  }
  EXPECT_NEAR(outcome.methods[1].e_b, options.errors.e_b, kSolverTolerance);
  EXPECT_NEAR(outcome.methods[1].e_d, options.errors.e_d, kSolverTolerance);
  // The closed form is biased (CONVENTIONS §8) and so differs.
  EXPECT_NE(outcome.methods[0].e_b, outcome.methods[1].e_b);
}

// The dataset of a trial from its side's shared noise-free simulation is
// SimulateUmbmark's with that trial's options, bit for bit (the truth here is
// the simulator itself, called directly with the trial's seed), on two
// sides with Table-1 end noise, and with slip (nothing shared) too.
TEST(SimulateTrial, IsSimulateUmbmarkOfTheTrialBitForBit) {
  for (double slip_std : {0.0, 0.002}) {
    DesignOptions options;
    options.robot = PaperRobot();
    options.slip_std = slip_std;
    options.runs_per_direction = 3;
    for (double side_m : {1.0, 4.0}) {
      const SideSimulation side = SimulateSide(options, side_m);
      EXPECT_EQ(side.shared, slip_std == 0.0);
      for (int trial : {0, 1, 7}) {
        SimulationOptions sim;
        sim.nominal = options.robot;
        sim.errors = options.errors;
        sim.diameter_model = options.diameter_model;
        sim.side_m = side_m;
        sim.runs_per_direction = options.runs_per_direction;
        sim.speed_mps = options.speed_mps;
        sim.dt_s = options.dt_s;
        sim.slip_std = slip_std;
        sim.endpoint_std_m = options.noise.EndpointStdM(side_m);
        sim.yaw_std_rad = -1.0;
        sim.seed = TrialSeed(options.seed, side_m, trial);
        Dataset expected;
        ASSERT_TRUE(SimulateUmbmark(sim, &expected, nullptr));
        Dataset actual;
        std::string error;
        ASSERT_TRUE(SimulateTrial(options, side, trial, &actual, &error))
            << error;
        EXPECT_EQ(actual.has_measurement, expected.has_measurement);
        EXPECT_EQ(actual.measurement.position_std_m,
                  expected.measurement.position_std_m);
        EXPECT_EQ(actual.measurement.yaw_std_rad,
                  expected.measurement.yaw_std_rad);
        ASSERT_EQ(actual.runs.size(), expected.runs.size());
        for (size_t r = 0; r < actual.runs.size(); ++r) {
          const DatasetRun& a = actual.runs[r];
          const DatasetRun& e = expected.runs[r];
          EXPECT_EQ(a.id, e.id);
          EXPECT_EQ(a.direction, e.direction);
          EXPECT_EQ(a.end.x_m, e.end.x_m) << side_m << " " << trial << " " << r;
          EXPECT_EQ(a.end.y_m, e.end.y_m);
          EXPECT_EQ(a.end.yaw_rad, e.end.yaw_rad);
          EXPECT_EQ(a.has_end_yaw, e.has_end_yaw);
          ASSERT_EQ(a.encoders.size(), e.encoders.size());
          for (size_t k = 0; k < a.encoders.size(); ++k) {
            EXPECT_EQ(a.encoders[k].left_ticks, e.encoders[k].left_ticks);
            EXPECT_EQ(a.encoders[k].right_ticks, e.encoders[k].right_ticks);
          }
        }
      }
    }
  }
}

TEST(RunMonteCarlo, ReducesInTrialOrderForAnyNumberOfJobs) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.sides_m = {1.0, 2.0};
  options.trials = 5;
  options.slip_std = 0.002;
  const std::vector<std::string> names = {"umbmark", "coupled"};
  const std::vector<Method> methods = {Method::kUmbmark, Method::kCoupled};
  std::vector<std::vector<MethodStats>> by_jobs[2];
  for (int jobs : {1, 3}) {
    options.jobs = jobs;
    std::vector<int> progress;
    by_jobs[jobs == 1 ? 0 : 1] =
        RunMonteCarlo(options, names, methods, [&](int done, int total) {
          EXPECT_EQ(total, 10);
          progress.push_back(done);
        });
    EXPECT_EQ(progress, std::vector<int>({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
  }
  ASSERT_EQ(by_jobs[0].size(), 2u);
  for (size_t s = 0; s < 2; ++s) {
    ASSERT_EQ(by_jobs[0][s].size(), 2u);
    ASSERT_EQ(by_jobs[1][s].size(), 2u);
    for (size_t m = 0; m < 2; ++m) {
      const MethodStats& one = by_jobs[0][s][m];
      const MethodStats& three = by_jobs[1][s][m];
      EXPECT_EQ(one.method, names[m]);
      EXPECT_EQ(one.e_b_rmse, three.e_b_rmse);
      EXPECT_EQ(one.e_d_bias, three.e_d_bias);
      EXPECT_EQ(one.validation_error_m, three.validation_error_m);
      EXPECT_GT(one.e_b_rmse, 0.0);
    }
  }
}

TEST(RunMonteCarlo, ToleratesANullProgress) {
  DesignOptions options;
  options.robot = PaperRobot();
  options.sides_m = {1.0};
  options.trials = 2;
  options.jobs = 2;
  const auto stats =
      RunMonteCarlo(options, {"umbmark"}, {Method::kUmbmark}, nullptr);
  ASSERT_EQ(stats.size(), 1u);
  EXPECT_EQ(stats[0][0].failures, 0);
}

}  // namespace
}  // namespace odocal::internal
