#include "odocal/methods.h"

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

Dataset SimulatedSquare(double e_b, double e_d) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {e_b, e_d, 1.0};
  options.side_m = 2.0;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

TEST(MethodsTest, NamesRoundTripInReportOrder) {
  const std::vector<std::string> expected = {"umbmark",
                                             "umbmark_y",
                                             "umbmark_xy",
                                             "coupled",
                                             "coupled_y",
                                             "coupled_xy",
                                             "refined"};
  EXPECT_EQ(KnownMethodNames(), expected);
  for (Method method : AllMethods()) {
    Method parsed;
    ASSERT_TRUE(ParseMethod(MethodName(method), &parsed));
    EXPECT_EQ(parsed, method);
  }
  EXPECT_FALSE(ParseMethod("Umbmark", nullptr));
}

TEST(MethodsTest, ParseMethodListRejectsUnknownRepeatedAndEmpty) {
  std::vector<std::string> methods;
  std::string error;
  ASSERT_TRUE(ParseMethodList(" umbmark, refined", &methods, &error));
  EXPECT_EQ(methods, (std::vector<std::string>{"umbmark", "refined"}));
  EXPECT_FALSE(ParseMethodList("umbmark,umbmark", &methods, &error));
  EXPECT_EQ(error, "method \"umbmark\" given twice");
  EXPECT_FALSE(ParseMethodList("", &methods, nullptr));
  EXPECT_FALSE(ParseMethodList("umbmark,,coupled", &methods, nullptr));
  EXPECT_FALSE(ParseMethodList("magic", &methods, nullptr));
}

TEST(MethodsTest, OnlyTheRefinementSupportsATrajectoryDataset) {
  Dataset trajectories;
  trajectories.type = ExperimentType::kTrajectories;
  trajectories.runs.resize(1);
  EXPECT_TRUE(SupportedMethods(trajectories).empty());
  trajectories.runs[0].ground_truth.resize(2);
  EXPECT_EQ(SupportedMethods(trajectories),
            std::vector<std::string>{"refined"});
  EXPECT_EQ(SupportedMethods(SimulatedSquare(1.0, 1.0)), KnownMethodNames());
}

// Estimate is wiring: a closed form's estimate is exactly what its closed
// form gives on the dataset's return errors (the closed forms' accuracy is
// tested in tests/closed/), and the refinement, which integrates the same
// kinematics as the simulator, recovers noise-free simulated errors up to
// the solver's tolerance (1e-8).
TEST(MethodsTest, EstimateIsTheClosedFormOrTheRefinementOfTheDataset) {
  const Dataset dataset = SimulatedSquare(0.99, 1.01);
  const MethodInputs inputs = PrepareMethodInputs(dataset);
  ASSERT_TRUE(inputs.return_errors.has_value());
  for (Method method : AllMethods()) {
    const MethodEstimate estimate =
        Estimate(method, inputs, RefinementOptions());
    ASSERT_TRUE(estimate.usable) << MethodName(method) << estimate.reason;
    EXPECT_EQ(estimate.method, MethodName(method));
    EXPECT_FALSE(estimate.after.has_value());
    ClosedFormMethod closed_form;
    if (ParseClosedFormMethod(MethodName(method), &closed_form)) {
      ClosedFormEstimate direct;
      ASSERT_TRUE(EstimateClosedForm(closed_form,
                                     *inputs.return_errors,
                                     dataset.side_m,
                                     dataset.robot,
                                     &direct,
                                     nullptr));
      EXPECT_EQ(estimate.e_b, direct.e_b) << MethodName(method);
      EXPECT_EQ(estimate.e_d, direct.e_d) << MethodName(method);
      EXPECT_EQ(estimate.corrected.wheelbase_m, direct.corrected.wheelbase_m);
      ASSERT_TRUE(estimate.closed_form.has_value());
      EXPECT_FALSE(estimate.refinement.has_value());
    } else {
      EXPECT_NEAR(estimate.e_b, 0.99, 1e-8);
      EXPECT_NEAR(estimate.e_d, 1.01, 1e-8);
      ASSERT_TRUE(estimate.refinement.has_value());
      EXPECT_FALSE(estimate.closed_form.has_value());
    }
  }
}

TEST(MethodsTest, ClosedFormsWithoutReturnErrorsAreNotUsableWithTheReason) {
  Dataset only_cw = SimulatedSquare(1.0, 1.0);
  std::vector<DatasetRun> runs;
  for (const DatasetRun& run : only_cw.runs) {
    if (run.direction == Direction::kCw) runs.push_back(run);
  }
  only_cw.runs = runs;
  const MethodInputs inputs = PrepareMethodInputs(only_cw);
  ASSERT_FALSE(inputs.return_errors.has_value());
  ASSERT_FALSE(inputs.no_return_errors_reason.empty());
  const MethodEstimate estimate =
      Estimate(Method::kUmbmark, inputs, RefinementOptions());
  EXPECT_FALSE(estimate.usable);
  EXPECT_EQ(estimate.reason, inputs.no_return_errors_reason);
  // The refinement cannot separate E_b and E_d from one direction either.
  EXPECT_FALSE(Estimate(Method::kRefined, inputs, RefinementOptions()).usable);
}

TEST(MethodsTest, DefaultRefinementStartIsUmbmarkXyOrTheNominalRobot) {
  const Dataset dataset = SimulatedSquare(0.99, 1.01);
  const MethodInputs inputs = PrepareMethodInputs(dataset);
  const MethodEstimate xy =
      Estimate(Method::kUmbmarkXy, inputs, RefinementOptions());
  ErrorParams start;
  ASSERT_TRUE(DefaultRefinementStart(dataset, &start, nullptr));
  EXPECT_EQ(start.e_b, xy.e_b);
  EXPECT_EQ(start.e_d, xy.e_d);
  Dataset trajectories;
  trajectories.type = ExperimentType::kTrajectories;
  ASSERT_TRUE(DefaultRefinementStart(trajectories, &start, nullptr));
  EXPECT_EQ(start.e_b, 1.0);
  EXPECT_DEATH(DefaultRefinementStart(dataset, nullptr, nullptr), "null start");
}

}  // namespace
}  // namespace odocal
