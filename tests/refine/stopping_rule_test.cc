#include "odocal/refine/stopping_rule.h"

#include <cmath>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// |x| of a start near E_b = E_d = 1 and Ceres' parameter tolerance
// (SolverOptions).
constexpr double kXNorm = 1.4;
constexpr double kParameterTolerance = 1e-12;

ceres::IterationSummary Accepted(int iteration,
                                 double step,
                                 double cost_change,
                                 double cost = 8.0) {
  ceres::IterationSummary summary;
  summary.iteration = iteration;
  summary.step_is_successful = true;
  summary.step_is_valid = true;
  summary.step_norm = step;
  summary.cost_change = cost_change;
  summary.cost = cost;
  summary.relative_decrease = 0.95;
  return summary;
}

// Feeds steps s_k = 1e-3 q^(k-1) with decreases d0 q^(2(k-1)) (a linearly
// converging solve) until the rule stops; the iteration it stopped at, or
// -1 within 'max_iterations'.
int StopIteration(StoppingRule* rule,
                  double q,
                  double d0,
                  int max_iterations = 30) {
  ceres::IterationSummary start;
  EXPECT_EQ((*rule)(start), ceres::SOLVER_CONTINUE);
  for (int k = 1; k <= max_iterations; ++k) {
    const double step = 1e-3 * std::pow(q, k - 1);
    const double decrease = d0 * std::pow(q, 2 * (k - 1));
    if ((*rule)(Accepted(k, step, decrease)) ==
        ceres::SOLVER_TERMINATE_SUCCESSFULLY) {
      return k;
    }
  }
  return -1;
}

TEST(StoppingRule, StopsWhenTheNextStepIsBelowTheCostsRounding) {
  // q = 0.05, cost 8, d_k = 0.1 q^(2(k-1)). By hand: after step 4
  // (1.25e-7) the distance q s / (1 - q) = 6.58e-9 exceeds 1e-9 |x| =
  // 1.4e-9; after step 5 (6.25e-9) it is 3.29e-10, and the next decrease
  // q^2 d_5 = 9.8e-15 is below 1e-13 x 8.
  StoppingRule rule(kXNorm, kParameterTolerance);
  EXPECT_EQ(StopIteration(&rule, 0.05, 0.1), 5);
  EXPECT_TRUE(rule.stopped());
  EXPECT_NEAR(rule.estimated_distance(), 0.05 * 6.25e-9 / 0.95, 1e-20);
  EXPECT_NE(rule.message().find("below the cost's rounding"),
            std::string::npos);
}

TEST(StoppingRule, WithVisibleDecreasesStopsOnlyAtTheParameterTolerance) {
  // Decreases of 1e9 q^(2(k-1)) stay above the rounding through step 7
  // (q^2 d_7 = 6.1e-10 > 8e-13); distances: step 6 (3.125e-10) 1.6e-11,
  // step 7 (1.5625e-11) 8.2e-13 <= 1e-12 (1.4 + 1e-12).
  StoppingRule rule(kXNorm, kParameterTolerance);
  EXPECT_EQ(StopIteration(&rule, 0.05, 1e9), 7);
  EXPECT_NE(rule.message().find("within the parameter tolerance"),
            std::string::npos);
}

TEST(StoppingRule, NeverStopsASlowlyContractingSolve) {
  // q = 0.6 > kMaxContraction: the distance estimate is not trusted.
  StoppingRule rule(kXNorm, kParameterTolerance);
  EXPECT_EQ(StopIteration(&rule, 0.6, 1e-20), -1);
  EXPECT_FALSE(rule.stopped());
  EXPECT_TRUE(rule.message().empty());
}

TEST(StoppingRule, ARejectedOrPoorStepRestartsTheEstimate) {
  StoppingRule rule(kXNorm, kParameterTolerance);
  ceres::IterationSummary start;
  rule(start);
  EXPECT_EQ(rule(Accepted(1, 1e-6, 1e-14)), ceres::SOLVER_CONTINUE);
  ceres::IterationSummary rejected = Accepted(2, 5e-8, -3e-13);
  rejected.step_is_successful = false;
  EXPECT_EQ(rule(rejected), ceres::SOLVER_CONTINUE);
  // s_1 / s_3 would say q = 1e-5; the step between was rejected.
  EXPECT_EQ(rule(Accepted(3, 1e-11, 1e-24)), ceres::SOLVER_CONTINUE);
  // A model that predicts its decrease poorly is no evidence either.
  ceres::IterationSummary poor = Accepted(4, 1e-13, 1e-28);
  poor.relative_decrease = 0.3;
  EXPECT_EQ(rule(poor), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(rule(Accepted(5, 1e-14, 1e-30)), ceres::SOLVER_CONTINUE);
  // Two accepted model steps in a row: q = 0.1, distance 1.1e-16.
  EXPECT_EQ(rule(Accepted(6, 1e-15, 1e-32)),
            ceres::SOLVER_TERMINATE_SUCCESSFULLY);
}

}  // namespace
}  // namespace odocal::internal
