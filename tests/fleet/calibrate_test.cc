#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"

namespace odocal {
namespace {

using testing::ClosedFormMethods;
using testing::DefaultMethods;
using testing::SimulateSquare;

// ---- Method lists and options ------------------------------------------

TEST(CalibrationOptions, RosMethodMustBeKnownAndAmongTheMethods) {
  CalibrationOptions options;
  std::string error;
  EXPECT_TRUE(options.IsValid(&error));
  options.ros_method = "coupled";
  EXPECT_TRUE(options.IsValid(&error));  // Default list: all supported.
  options.methods = {"umbmark"};
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("coupled"), std::string::npos);
  options.ros_method = "nonsense";
  options.methods.clear();
  EXPECT_FALSE(options.IsValid(&error));
  options.ros_method.clear();
  options.methods = {"umbmark", "fancy"};
  EXPECT_FALSE(options.IsValid(&error));
}

TEST(SupportedMethods, ClosedFormsNeedBothDirections) {
  EXPECT_EQ(SupportedMethods(SimulateSquare(1.0, 1.0, 1.0)), DefaultMethods());
  Dataset only_cw = SimulateSquare(1.0, 1.0, 1.0);
  only_cw.runs.resize(2);  // The two CW runs.
  EXPECT_TRUE(SupportedMethods(only_cw).empty());
  Dataset trajectories;
  trajectories.type = ExperimentType::kTrajectories;
  trajectories.runs.resize(1);
  EXPECT_TRUE(SupportedMethods(trajectories).empty());
}

// ---- Calibrate --------------------------------------------------------------

TEST(Calibrate, DefaultRunsEveryClosedFormInReportOrder) {
  const Dataset dataset = SimulateSquare(1.0, 1.01, 1.005);
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  ASSERT_EQ(result.estimates.size(), DefaultMethods().size());
  EXPECT_EQ(result.estimates.back().method, "refined");
  EXPECT_TRUE(result.estimates.back().usable);
  for (size_t i = 0; i < ClosedFormMethods().size(); ++i) {
    EXPECT_EQ(result.estimates[i].method, ClosedFormMethods()[i]);
    EXPECT_TRUE(result.estimates[i].usable);
    EXPECT_TRUE(result.estimates[i].closed_form.has_value());
    EXPECT_TRUE(result.estimates[i].after.has_value());
  }
  EXPECT_EQ(result.num_cw, 2);
  EXPECT_EQ(result.num_ccw, 2);
  EXPECT_EQ(result.num_trajectories, 0);
  EXPECT_EQ(result.ros_method, "refined");
  EXPECT_TRUE(result.has_truth);
  EXPECT_EQ(result.truth.e_b, 1.01);
  // E_b and E_d are near the truth: the second-order bias at L = 1 m is
  // ~(alpha + beta)^2 ~ 1e-3 (CONVENTIONS §8; closed_form_test checks it
  // exactly).
  constexpr double kSecondOrderBias = 2e-3;
  for (const MethodEstimate& estimate : result.estimates) {
    EXPECT_NEAR(estimate.e_d, 1.005, kSecondOrderBias) << estimate.method;
  }
  EXPECT_NEAR(result.Find("umbmark")->e_b, 1.01, kSecondOrderBias);
  // The refinement has no model bias: exact without noise (1e-9, as in
  // refinement_test).
  ASSERT_NE(result.Find("refined"), nullptr);
  EXPECT_NEAR(result.Find("refined")->e_b, 1.01, 1e-9);
}

TEST(Calibrate, RunsOnlyTheRequestedMethodsInTheirOrder) {
  CalibrationOptions options;
  options.methods = {"coupled_xy", "umbmark_y"};
  options.ros_method = "umbmark_y";
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(
      Calibrate(SimulateSquare(2.0, 0.99, 1.01), options, &result, &error))
      << error;
  ASSERT_EQ(result.estimates.size(), 2u);
  EXPECT_EQ(result.estimates[0].method, "coupled_xy");
  EXPECT_EQ(result.estimates[1].method, "umbmark_y");
  EXPECT_EQ(result.ros_method, "umbmark_y");
  EXPECT_EQ(result.Find("umbmark"), nullptr);
}

// First-order return errors of a robot whose odometry under-turns each
// 90-degree turn by alpha and curves each straight by beta (CONVENTIONS §4):
// r_cw = |(-2L(a+b), -2L(a+b))| = 2 sqrt(2) L |a + b|, r_ccw = 2 sqrt(2) L
// |a - b|.
double FirstOrderEmax(double side_m, double alpha_rad, double beta_rad) {
  return 2.0 * std::sqrt(2.0) * side_m *
         std::max(std::abs(alpha_rad + beta_rad),
                  std::abs(alpha_rad - beta_rad));
}

TEST(Calibrate, BorensteinMeasureBeforeAndAfterFollowsFirstOrderTheory) {
  const double side_m = 1.0, e_b = 1.01, e_d = 1.005, b_n = 0.385;
  const Dataset dataset = SimulateSquare(side_m, e_b, e_d);
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  ASSERT_TRUE(result.before.has_value());
  // True under-turn and curvature (see closed_form_test TrueAnglesOf).
  const double alpha = 0.5 * M_PI * (1.0 - 1.0 / e_b);
  const double beta = 2.0 * side_m * (e_d - 1.0) / ((e_d + 1.0) * e_b * b_n);
  const double order = std::abs(alpha) + std::abs(beta);
  // The first-order formula leaves a second-order remainder ~ L order^2:
  // tests/independent/closed_form_remainder.py (an independent simulation)
  // measures at most 1.52 L order^2 over L in {0.2 ... 4} m, E_b, E_d in
  // {0.99, 0.995, 1.005, 1.01}; we allow twice that.
  constexpr double kBeforeRemainderFactor = 3.0;
  EXPECT_NEAR(result.before->e_max_syst_m,
              FirstOrderEmax(side_m, alpha, beta),
              kBeforeRemainderFactor * side_m * order * order);
  EXPECT_EQ(result.before->cw.x_m, result.return_errors->x_cw_m);
  EXPECT_EQ(result.before->ccw.y_m, result.return_errors->y_ccw_m);

  for (const MethodEstimate& estimate : result.estimates) {
    SCOPED_TRACE(estimate.method);
    ASSERT_TRUE(estimate.after.has_value());
    // After correction the odometry believes E_b^, E_d^: what is left is
    // the return error of the true robot relative to the corrected one,
    // alpha' = (pi/2)(1/E_b^ - 1/E_b) and beta' = beta - beta^, to first
    // order; the remainder is ~ L order (|alpha'| + |beta'|) (cross terms
    // with the first correction). The same script measures at most 3.33
    // times that (all six forms, same grid); we allow about twice that.
    constexpr double kAfterRemainderFactor = 7.0;
    const double alpha_after = 0.5 * M_PI * (1.0 / estimate.e_b - 1.0 / e_b);
    const double beta_believed = 2.0 * side_m * (estimate.e_d - 1.0) /
                                 ((estimate.e_d + 1.0) * estimate.e_b * b_n);
    const double beta_after = beta - beta_believed;
    const double order_after = std::abs(alpha_after) + std::abs(beta_after);
    EXPECT_NEAR(estimate.after->e_max_syst_m,
                FirstOrderEmax(side_m, alpha_after, beta_after),
                kAfterRemainderFactor * side_m * order * order_after + 1e-9);
    EXPECT_EQ(
        estimate.after->e_max_syst_m,
        std::max(estimate.after->cw.RadiusM(), estimate.after->ccw.RadiusM()));
  }
  // UMBmark removes most of the systematic error at L = 1 m.
  EXPECT_LT(result.Find("umbmark")->after->e_max_syst_m,
            0.2 * result.before->e_max_syst_m);
}

TEST(Calibrate, TheTrueRobotLeavesNoSystematicError) {
  // Consistency of "after": with E_b = E_d = 1 in truth, every closed form
  // returns 1 (zero return errors, nothing to correct) and the predicted
  // measure after correction is zero, to rounding: the simulator steps each
  // sample, the odometry one arc per run of same-curvature samples
  // (core/count_increments.h), the same arcs in another grouping: ~1e-16 x
  // 2 m of rounding per step over the ~470 samples of a 2 m square, at most
  // 1e-13 m if every rounding adds up (measured 2.4e-14). kRounding_m =
  // 1e-12 m, and 1e-12 on the ratios (return errors over 4 L = 8 m).
  constexpr double kRounding_m = 1e-12;
  constexpr double kRatioRounding = 1e-12;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 1.0, 1.0), CalibrationOptions(), &result, &error));
  EXPECT_NEAR(result.before->e_max_syst_m, 0.0, kRounding_m);
  for (const MethodEstimate& estimate : result.estimates) {
    EXPECT_NEAR(estimate.e_b, 1.0, kRatioRounding) << estimate.method;
    EXPECT_NEAR(estimate.e_d, 1.0, kRatioRounding) << estimate.method;
    EXPECT_NEAR(estimate.after->e_max_syst_m, 0.0, kRounding_m);
  }
}

TEST(Calibrate, FailsWithoutCcwRunsAndNamesTheMethod) {
  Dataset dataset = SimulateSquare(1.0, 1.0, 1.0);
  dataset.runs.resize(2);  // CW only.
  CalibrationResult result;
  std::string error;
  // No method supports the dataset: invalid input.
  EXPECT_FALSE(Calibrate(dataset, CalibrationOptions(), &result, &error));
  EXPECT_NE(error.find("no CCW runs"), std::string::npos) << error;
  EXPECT_FALSE(Calibrate(dataset, CalibrationOptions(), &result, nullptr));
  // A requested method that cannot estimate from this data: the call
  // succeeds, the method's record says why.
  CalibrationOptions options;
  options.methods = {"coupled"};
  EXPECT_TRUE(Calibrate(dataset, options, &result, &error)) << error;
  ASSERT_EQ(result.estimates.size(), 1u);
  EXPECT_FALSE(result.estimates[0].usable);
  EXPECT_NE(result.estimates[0].reason.find("no CCW runs"), std::string::npos);
  std::string reason;
  EXPECT_FALSE(result.IsUsable(&reason));
  EXPECT_EQ(reason.rfind("coupled: ", 0), 0u) << reason;
  EXPECT_NE(reason.find("no CCW runs"), std::string::npos) << reason;
  EXPECT_FALSE(result.IsUsable(nullptr));
}

TEST(Calibrate, InvalidInputIsFalseWithAMessageEvenWithoutAnErrorString) {
  const Dataset dataset = SimulateSquare(1.0, 1.0, 1.0);
  std::string error;
  CalibrationOptions options;
  options.methods = {"nonsense"};
  CalibrationResult result;
  EXPECT_FALSE(Calibrate(dataset, options, &result, nullptr));
  EXPECT_FALSE(Calibrate(dataset, options, &result, &error));
  EXPECT_NE(error.find("nonsense"), std::string::npos) << error;
  Dataset bad_robot = dataset;
  bad_robot.robot.wheelbase_m = -0.385;
  EXPECT_FALSE(Calibrate(bad_robot, CalibrationOptions(), &result, &error));
  EXPECT_EQ(error.rfind("robot: ", 0), 0u) << error;
}

TEST(Calibrate, DegenerateEstimateIsNotUsableAndNeverYieldsNan) {
  // Measured ends 20 m behind the start on a 2 m square: alpha =
  // (x_cw + x_ccw)/(-4L) = (-20 - 20)/(-8) = 5 rad >= pi/2.
  Dataset dataset = SimulateSquare(2.0, 1.0, 1.0, 1);
  for (DatasetRun& run : dataset.runs) run.end = {-20.0, 0.0, 0.0};
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  std::string reason;
  EXPECT_FALSE(result.IsUsable(&reason));
  EXPECT_NE(reason.find("umbmark: |alpha|"), std::string::npos) << reason;
  // The x forms (and the means, alpha_xy = (5 + ~0)/2) fail; the y forms see
  // y errors of ~0 and stay usable. The refinement cannot explain ends 20 m
  // off within the parameter box and says so (not usable).
  for (const MethodEstimate& estimate : result.estimates) {
    SCOPED_TRACE(estimate.method);
    const bool y_form =
        estimate.method == "umbmark_y" || estimate.method == "coupled_y";
    EXPECT_EQ(estimate.usable, y_form);
    EXPECT_EQ(estimate.after.has_value(), y_form);
    EXPECT_FALSE(std::isnan(estimate.e_b));
    EXPECT_FALSE(std::isnan(estimate.e_d));
  }
}

}  // namespace
}  // namespace odocal
