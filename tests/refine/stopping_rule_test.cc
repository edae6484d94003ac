#include "odocal/refine/stopping_rule.h"

#include <cmath>
#include <string>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

// |x| of a start near E_b = E_d = 1.
constexpr double kXNorm = 1.4;

ceres::IterationSummary Step(int iteration,
                             bool accepted,
                             double step,
                             double cost_change,
                             double relative_decrease) {
  ceres::IterationSummary summary;
  summary.iteration = iteration;
  summary.step_is_successful = accepted;
  summary.step_is_valid = true;
  summary.step_norm = step;
  summary.cost_change = cost_change;
  summary.relative_decrease = relative_decrease;
  summary.cost = 8.0;
  return summary;
}

// Feeds accepted steps s_k = 1e-3 q^(k-1), k = 1..n, with decreases
// 1e3 q^(2(k-1)) and actual/predicted 0.95; the iteration the rule stopped
// at, or -1.
int FeedAccepted(StoppingRule* rule, double q, int n) {
  EXPECT_EQ((*rule)(ceres::IterationSummary()), ceres::SOLVER_CONTINUE);
  for (int k = 1; k <= n; ++k) {
    const ceres::IterationSummary summary = Step(k,
                                                 true,
                                                 1e-3 * std::pow(q, k - 1),
                                                 1e3 * std::pow(q, 2 * (k - 1)),
                                                 0.95);
    if ((*rule)(summary) == ceres::SOLVER_TERMINATE_SUCCESSFULLY) return k;
  }
  return -1;
}

TEST(StoppingRule, AcceptedStepsStopAtHalfTheStatedDistance) {
  // q = 0.05: distances q s_k / (1 - q) = s_k / 19; twice that against
  // 1e-9 |x| = 1.4e-9: step 4 (1.25e-7) 1.3e-8 above it, step 5 (6.25e-9)
  // 6.6e-10 below it.
  StoppingRule rule(kXNorm);
  EXPECT_EQ(FeedAccepted(&rule, 0.05, 30), 5);
  EXPECT_NEAR(rule.estimated_distance(), 0.05 * 6.25e-9 / 0.95, 1e-22);
  EXPECT_NE(rule.message().find("extrapolation"), std::string::npos);
}

TEST(StoppingRule, TwoAcceptedStepsAreNoEstimate) {
  // A fleet square: 4.0e-3 then 9.7e-7 (q = 2.4e-4, which would put the
  // optimum 2.3e-10 away) while the next step measured 2.0e-9: the first
  // ratio of a solve is not yet its rate. Two steps never stop it.
  StoppingRule rule(kXNorm);
  rule(ceres::IterationSummary());
  EXPECT_EQ(rule(Step(1, true, 4.0e-3, 44.8, 0.999)), ceres::SOLVER_CONTINUE);
  EXPECT_EQ(rule(Step(2, true, 9.7e-7, 4.1e-6, 1.0)), ceres::SOLVER_CONTINUE);
  EXPECT_FALSE(rule.stopped());
}

TEST(StoppingRule, NeverStopsASlowlyContractingSolve) {
  // q = 0.6 > kMaxContraction: the distance estimate is not trusted.
  StoppingRule rule(kXNorm);
  EXPECT_EQ(FeedAccepted(&rule, 0.6, 60), -1);
  EXPECT_FALSE(rule.stopped());
  EXPECT_TRUE(rule.message().empty());
}

// The jittered benchmark square's iterations (Ceres' log): accepted steps
// contracting by ~0.045. After the fifth the extrapolated distance is
// 0.045 x 5.36e-9 / 0.955 = 2.5e-10, twice that within 1.4e-9: the rule
// stops there (before, Ceres tried a sixth step, rejected at the cost's
// rounding).
TEST(StoppingRule, StopsTheBenchmarkSquareAfterItsFifthAcceptedStep) {
  StoppingRule rule(kXNorm);
  rule(ceres::IterationSummary());
  const double steps[] = {1.57e-3, 5.97e-5, 2.82e-6, 1.19e-7, 5.36e-9};
  const double decreases[] = {6.09e-2, 1.12e-4, 2.16e-7, 4.17e-10, 7.89e-13};
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(rule(Step(k + 1, true, steps[k], decreases[k], 0.95)),
              ceres::SOLVER_CONTINUE);
  }
  EXPECT_EQ(rule(Step(5, true, steps[4], decreases[4], 0.95)),
            ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  EXPECT_NEAR(rule.estimated_distance(),
              (5.36e-9 / 1.19e-7) * 5.36e-9 / (1.0 - 5.36e-9 / 1.19e-7),
              1e-22);
}

// Its first four accepted steps: the extrapolation (5.6e-9) does not stop.
void FeedFourAcceptedSteps(StoppingRule* rule) {
  (*rule)(ceres::IterationSummary());
  const double steps[] = {1.57e-3, 5.97e-5, 2.82e-6, 1.19e-7};
  const double decreases[] = {6.09e-2, 1.12e-4, 2.16e-7, 4.17e-10};
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ((*rule)(Step(k + 1, true, steps[k], decreases[k], 0.95)),
              ceres::SOLVER_CONTINUE);
  }
}

TEST(StoppingRule, StopsOnARoundingLevelRejectionAfterAcceptedSteps) {
  // A rejected step of 2.33e-10 with a cost change of -3.03e-13 at
  // actual/predicted -185 (predicted 1.6e-15, below 1e-13 of the cost).
  StoppingRule rule(kXNorm);
  FeedFourAcceptedSteps(&rule);
  EXPECT_EQ(rule(Step(5, false, 2.33e-10, -3.03e-13, -185.0)),
            ceres::SOLVER_TERMINATE_SUCCESSFULLY);
  // Twice the Gauss-Newton step from the current point.
  EXPECT_DOUBLE_EQ(rule.estimated_distance(), 4.66e-10);
  EXPECT_NE(rule.message().find("below the cost's rounding"),
            std::string::npos);
}

TEST(StoppingRule, ARejectionThatIsNotRoundingOrTooLongGoesOn) {
  {  // The model predicted a visible decrease (1e-4): a real rejection.
    StoppingRule rule(kXNorm);
    FeedFourAcceptedSteps(&rule);
    EXPECT_EQ(rule(Step(5, false, 2.33e-10, -1e-4, -1.0)),
              ceres::SOLVER_CONTINUE);
  }
  {  // 2 x 1e-9 > 1e-9 |x| = 1.4e-9: too far to stop at.
    StoppingRule rule(kXNorm);
    FeedFourAcceptedSteps(&rule);
    EXPECT_EQ(rule(Step(5, false, 1e-9, -3e-13, -185.0)),
              ceres::SOLVER_CONTINUE);
  }
  {  // A second rejection: the shrunk trust region's step is no measure.
    StoppingRule rule(kXNorm);
    FeedFourAcceptedSteps(&rule);
    EXPECT_EQ(rule(Step(5, false, 1e-9, -3e-13, -185.0)),
              ceres::SOLVER_CONTINUE);
    EXPECT_EQ(rule(Step(6, false, 2e-10, -3e-13, -185.0)),
              ceres::SOLVER_CONTINUE);
  }
}

}  // namespace
}  // namespace odocal::internal
