#include "odocal/refine/problem.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/simulation.h"
#include "test_util/jitter.h"

namespace odocal::internal {
namespace {

Dataset NoisySquare() {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {0.98, 1.01, 1.0};
  options.endpoint_std_m = 0.02;
  options.seed = 7;
  Dataset dataset;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, nullptr));
  return dataset;
}

TEST(RefinementProblem, RawResidualsAreTheWhitenedOnesTimesTheirStd) {
  const Dataset dataset = NoisySquare();
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  Weights weights = InitialWeights(dataset, terms);
  weights.end_position_std_m = 0.5;
  double params[kNumErrorParams] = {0.99, 1.0, 1.0};
  RefinementProblem problem(terms,
                            SolveMode(),
                            weights,
                            LossSpec(),
                            dataset.robot,
                            ParameterBox(),
                            params);
  std::vector<double> raw, whitened;
  ASSERT_TRUE(problem.EvaluateRawResiduals(&raw));
  double cost = 0.0;
  ASSERT_TRUE(problem.problem()->Evaluate(
      ceres::Problem::EvaluateOptions(), &cost, &whitened, nullptr, nullptr));
  ASSERT_EQ(raw.size(), whitened.size());
  double expected_cost = 0.0;
  for (size_t i = 0; i < raw.size(); ++i) {
    EXPECT_NEAR(raw[i] / 0.5, whitened[i], 1e-12 * (1 + std::abs(raw[i])));
    expected_cost += 0.5 * whitened[i] * whitened[i];
  }
  double evaluated_cost = 0.0;
  ASSERT_TRUE(problem.EvaluateCost(&evaluated_cost));
  EXPECT_NEAR(evaluated_cost, expected_cost, 1e-12 * expected_cost);
}

TEST(RefinementProblem, JacobianMatchesCentralDifferencesOfTheCost) {
  const Dataset dataset = NoisySquare();
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  double params[kNumErrorParams] = {0.99, 1.0, 1.0};
  RefinementProblem problem(terms,
                            SolveMode(),
                            InitialWeights(dataset, terms),
                            LossSpec(),
                            dataset.robot,
                            ParameterBox(),
                            params);
  Eigen::MatrixXd jacobian;
  ASSERT_TRUE(problem.EvaluateJacobian(&jacobian));
  ASSERT_EQ(jacobian.cols(), 2);  // E_s held constant: tangent space 2.
  const double std_m = InitialWeights(dataset, terms).end_position_std_m;
  const double h = 1e-7;
  for (int col = 0; col < 2; ++col) {
    std::vector<double> plus, minus;
    params[col] += h;
    ASSERT_TRUE(problem.EvaluateRawResiduals(&plus));
    params[col] -= 2 * h;
    ASSERT_TRUE(problem.EvaluateRawResiduals(&minus));
    params[col] += h;
    for (size_t row = 0; row < plus.size(); ++row) {
      // Whitened by the dataset's measured std; central differences with
      // h = 1e-7: ~1e-7 relative.
      EXPECT_NEAR(jacobian(row, col),
                  (plus[row] - minus[row]) / (2 * h * std_m),
                  1e-5 * (1 + std::abs(jacobian(row, col))));
    }
  }
}

TEST(RefinementProblem, ScreenCostEqualsTheCeresCostWithAndWithoutLoss) {
  const Dataset dataset = NoisySquare();
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  LossSpec huber;
  huber.type = LossType::kHuber;
  huber.end_scale = 0.5;  // Whitened: some residuals beyond it.
  for (const LossSpec& loss : {LossSpec(), huber}) {
    double params[kNumErrorParams] = {1.0, 1.0, 1.0};
    RefinementProblem problem(terms,
                              SolveMode(),
                              InitialWeights(dataset, terms),
                              loss,
                              dataset.robot,
                              ParameterBox(),
                              params);
    for (const auto& at : {std::vector<double>{0.99, 1.0, 1.0},
                           std::vector<double>{1.2, 0.91, 1.0}}) {
      double screen = 0.0, ceres_cost = 0.0;
      ASSERT_TRUE(problem.ScreenCost(at.data(), &screen));
      std::copy(at.begin(), at.end(), params);
      ASSERT_TRUE(problem.EvaluateCost(&ceres_cost));
      // The same residuals (equal to the bit), summed in another order.
      EXPECT_NEAR(screen, ceres_cost, 1e-13 * ceres_cost);
    }
  }
}

TEST(RefinementProblem, JacobianFailsWhereTheHeadingsOverflow) {
  const Dataset dataset = NoisySquare();
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  double params[kNumErrorParams] = {1e-200, 1.0, 1.0};
  ParameterBox box;
  box.e_b_min = 1e-300;
  RefinementProblem problem(terms,
                            SolveMode(),
                            InitialWeights(dataset, terms),
                            LossSpec(),
                            dataset.robot,
                            box,
                            params);
  // A wheelbase of 1e-200 m: d yaw / d E_b ~ 1e400 overflows.
  Eigen::MatrixXd jacobian;
  EXPECT_FALSE(problem.EvaluateJacobian(&jacobian));
}

TEST(SolveFrom, StopsWithinTheDocumentedDistanceOfCeresOwnOptimum) {
  Dataset dataset = NoisySquare();
  testing::JitterReadings(18, &dataset);  // Real logs: nothing merges.
  Terms terms;
  ASSERT_TRUE(BuildTerms(dataset, SegmentationOptions(), {}, &terms, nullptr));
  const ceres::Solver::Options solver = SolverOptions(RefinementOptions());
  const double start[kNumErrorParams] = {1.0, 1.0, 1.0};
  double params[kNumErrorParams];
  RefinementProblem problem(terms,
                            SolveMode(),
                            InitialWeights(dataset, terms),
                            LossSpec(),
                            dataset.robot,
                            ParameterBox(),
                            params);
  // The reference: Ceres alone, to its own tolerances (parameter 1e-12).
  std::copy(start, start + kNumErrorParams, params);
  ceres::Solver::Summary reference;
  ceres::Solve(solver, problem.problem(), &reference);
  ASSERT_EQ(reference.termination_type, ceres::CONVERGENCE);
  const std::vector<double> optimum(params, params + kNumErrorParams);
  const Minimum minimum = SolveFrom(start, solver, 0, &problem);
  EXPECT_EQ(minimum.termination, ceres::CONVERGENCE) << minimum.message;
  // The rule, not Ceres, stopped it (Ceres went on rejecting steps).
  EXPECT_NE(minimum.message.find("estimated distance"), std::string::npos)
      << minimum.message;
  // The rule stops within 1e-9 |x| of the optimum (|x| = sqrt(3) here);
  // Ceres' own answer is within ~1e-11 of it (its rejected rounding-level
  // steps), hence 2e-9 in all.
  for (int i = 0; i < kNumErrorParams; ++i) {
    EXPECT_NEAR(minimum.params[i], optimum[size_t(i)], 2e-9) << i;
  }
  EXPECT_LE(minimum.cost, reference.final_cost * (1.0 + 1e-13));
  EXPECT_LE(minimum.iterations, int(reference.iterations.size()) - 1);
}

}  // namespace
}  // namespace odocal::internal
