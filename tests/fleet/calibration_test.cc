#include "odocal/calibration.h"

#include <cmath>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

const std::vector<std::string> kClosedForms = {
    "umbmark", "umbmark_y", "umbmark_xy", "coupled", "coupled_y", "coupled_xy"};
// The default of a UMBmark dataset: the closed forms, then the refinement.
const std::vector<std::string> kDefaultMethods = {"umbmark",
                                                  "umbmark_y",
                                                  "umbmark_xy",
                                                  "coupled",
                                                  "coupled_y",
                                                  "coupled_xy",
                                                  "refined"};

Dataset Simulate(double side_m, double e_b, double e_d, int runs = 2) {
  SimulationOptions options;
  options.side_m = side_m;
  options.errors.e_b = e_b;
  options.errors.e_d = e_d;
  options.runs_per_direction = runs;
  options.name = "sim";
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

// ---- Method lists and options ------------------------------------------

TEST(ParseMethodList, AcceptsKnownNamesInTheGivenOrder) {
  std::vector<std::string> methods;
  std::string error;
  ASSERT_TRUE(ParseMethodList("coupled,umbmark, umbmark_xy", &methods, &error))
      << error;
  EXPECT_EQ(methods,
            (std::vector<std::string>{"coupled", "umbmark", "umbmark_xy"}));
}

TEST(ParseMethodList, RejectsUnknownRepeatedAndEmptyNames) {
  std::vector<std::string> methods = {"untouched"};
  std::string error;
  EXPECT_FALSE(ParseMethodList("umbmark,bogus", &methods, &error));
  EXPECT_NE(error.find("bogus"), std::string::npos) << error;
  EXPECT_FALSE(ParseMethodList("umbmark,umbmark", &methods, &error));
  EXPECT_NE(error.find("twice"), std::string::npos) << error;
  EXPECT_FALSE(ParseMethodList("", &methods, &error));
  EXPECT_FALSE(ParseMethodList("umbmark,,coupled", &methods, &error));
  EXPECT_FALSE(ParseMethodList("UMBMARK", &methods, &error));
  EXPECT_EQ(methods, std::vector<std::string>{"untouched"});
}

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
  EXPECT_EQ(SupportedMethods(Simulate(1.0, 1.0, 1.0)), kDefaultMethods);
  Dataset only_cw = Simulate(1.0, 1.0, 1.0);
  only_cw.runs.resize(2);  // The two CW runs.
  EXPECT_TRUE(SupportedMethods(only_cw).empty());
  Dataset trajectories;
  trajectories.type = ExperimentType::kTrajectories;
  trajectories.runs.resize(1);
  EXPECT_TRUE(SupportedMethods(trajectories).empty());
}

// ---- Calibrate --------------------------------------------------------------

TEST(Calibrate, DefaultRunsEveryClosedFormInReportOrder) {
  const Dataset dataset = Simulate(1.0, 1.01, 1.005);
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  ASSERT_EQ(result.estimates.size(), kDefaultMethods.size());
  EXPECT_EQ(result.estimates.back().method, "refined");
  EXPECT_TRUE(result.estimates.back().usable);
  for (size_t i = 0; i < kClosedForms.size(); ++i) {
    EXPECT_EQ(result.estimates[i].method, kClosedForms[i]);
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
  ASSERT_TRUE(Calibrate(Simulate(2.0, 0.99, 1.01), options, &result, &error))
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
  const Dataset dataset = Simulate(side_m, e_b, e_d);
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
  // measure after correction is exactly zero.
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      Simulate(2.0, 1.0, 1.0), CalibrationOptions(), &result, &error));
  EXPECT_EQ(result.before->e_max_syst_m, 0.0);
  for (const MethodEstimate& estimate : result.estimates) {
    EXPECT_EQ(estimate.e_b, 1.0);
    EXPECT_EQ(estimate.e_d, 1.0);
    EXPECT_EQ(estimate.after->e_max_syst_m, 0.0);
  }
}

TEST(Calibrate, FailsWithoutCcwRunsAndNamesTheMethod) {
  Dataset dataset = Simulate(1.0, 1.0, 1.0);
  dataset.runs.resize(2);  // CW only.
  CalibrationResult result;
  std::string error;
  EXPECT_FALSE(Calibrate(dataset, CalibrationOptions(), &result, &error));
  EXPECT_NE(error.find("no CCW runs"), std::string::npos) << error;
  CalibrationOptions options;
  options.methods = {"coupled"};
  EXPECT_FALSE(Calibrate(dataset, options, &result, &error));
  EXPECT_NE(error.find("coupled"), std::string::npos) << error;
  EXPECT_NE(error.find("no CCW runs"), std::string::npos) << error;
  ASSERT_EQ(result.estimates.size(), 1u);
  EXPECT_FALSE(result.estimates[0].usable);
}

TEST(Calibrate, DegenerateEstimateFailsAndNeverYieldsNan) {
  // Measured ends 20 m behind the start on a 2 m square: alpha =
  // (x_cw + x_ccw)/(-4L) = (-20 - 20)/(-8) = 5 rad >= pi/2.
  Dataset dataset = Simulate(2.0, 1.0, 1.0, 1);
  for (DatasetRun& run : dataset.runs) run.end = {-20.0, 0.0, 0.0};
  CalibrationResult result;
  std::string error;
  EXPECT_FALSE(Calibrate(dataset, CalibrationOptions(), &result, &error));
  EXPECT_NE(error.find("umbmark: |alpha|"), std::string::npos) << error;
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

// ---- JSON -------------------------------------------------------------------

TEST(ResultToJson, FollowsTheContractSchema) {
  const Dataset dataset = Simulate(2.0, 0.99, 1.01);
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error));
  const nlohmann::json json = nlohmann::json::parse(ResultToJson(result));
  EXPECT_EQ(json["format"], "odocal-result/1");
  EXPECT_EQ(json["dataset"], "sim");
  EXPECT_EQ(json["nominal"]["wheel_diameter_left_m"], 0.15);
  EXPECT_EQ(json["nominal"]["wheel_diameter_right_m"], 0.15);
  EXPECT_EQ(json["nominal"]["wheelbase_m"], 0.385);
  EXPECT_EQ(json["nominal"]["counts_per_rev"], 10000.0);
  EXPECT_EQ(json["side_m"], 2.0);
  EXPECT_EQ(json["runs"]["cw"], 2);
  EXPECT_EQ(json["runs"]["ccw"], 2);
  EXPECT_EQ(json["runs"]["trajectories"], 0);
  EXPECT_EQ(json["return_errors"]["cw"]["x_m"], result.return_errors->x_cw_m);
  EXPECT_EQ(json["return_errors"]["ccw"]["y_m"], result.return_errors->y_ccw_m);
  ASSERT_EQ(json["run_return_errors"].size(), 4u);
  EXPECT_EQ(json["run_return_errors"][3]["id"], "ccw-02");
  EXPECT_EQ(json["run_return_errors"][3]["direction"], "ccw");
  EXPECT_EQ(json["e_max_syst_before_m"], result.before->e_max_syst_m);
  ASSERT_EQ(json["estimates"].size(), kDefaultMethods.size());
  for (const std::string& method : kClosedForms) {
    SCOPED_TRACE(method);
    const nlohmann::json& estimate = json["estimates"][method];
    const MethodEstimate& record = *result.Find(method);
    for (const char* key : {"E_b",
                            "E_d",
                            "wheelbase_m",
                            "wheel_diameter_left_m",
                            "wheel_diameter_right_m",
                            "alpha_rad",
                            "beta_rad",
                            "radius_m",
                            "e_max_syst_after_m"}) {
      EXPECT_TRUE(estimate.contains(key)) << key;
    }
    // Doubles survive the round trip exactly.
    EXPECT_EQ(estimate["E_b"].get<double>(), record.e_b);
    EXPECT_EQ(estimate["E_d"].get<double>(), record.e_d);
    EXPECT_EQ(estimate["wheel_diameter_left_m"].get<double>(),
              record.corrected.wheel_diameter_left_m);
    EXPECT_EQ(estimate["e_max_syst_after_m"].get<double>(),
              record.after->e_max_syst_m);
    EXPECT_EQ(estimate["error"]["E_b"].get<double>(), record.e_b - 0.99);
    EXPECT_FALSE(estimate.contains("E_b_std"));  // Closed forms have none.
  }
  EXPECT_EQ(json["truth"]["E_b"], 0.99);
  EXPECT_EQ(json["truth"]["E_d"], 1.01);
  EXPECT_EQ(json["truth"]["diameter_model"], "avg");
  EXPECT_EQ(json["ros_method"], "refined");
}

TEST(ResultToJson, InfiniteRadiusIsNullAndOptionalFieldsAppearWhenSet) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      Simulate(1.0, 1.0, 1.0), CalibrationOptions(), &result, &error));
  // A record as an iterative method would fill it.
  MethodEstimate extra;
  extra.method = "umbmark_y";
  RefinementRecord record;
  record.result.usable = true;
  record.result.e_b_std = 1e-3;
  record.result.e_d_std = 2e-3;
  record.result.covariance = Eigen::Matrix2d{{1e-6, 0.0}, {0.0, 4e-6}};
  record.result.final_cost = 0.5;
  record.result.iterations = 7;
  record.result.ambiguous = false;
  extra.refinement = record;
  result.estimates[1] = extra;
  const nlohmann::json json = nlohmann::json::parse(ResultToJson(result));
  EXPECT_TRUE(json["estimates"]["umbmark"]["radius_m"].is_null());
  const nlohmann::json& y = json["estimates"]["umbmark_y"];
  EXPECT_EQ(y["E_b_std"], 1e-3);
  EXPECT_EQ(y["covariance"][1][1], 4e-6);
  EXPECT_EQ(y["final_cost"], 0.5);
  EXPECT_EQ(y["start"]["E_b"], 1.0);
  EXPECT_EQ(y["iterations"], 7);
  EXPECT_EQ(y["ambiguous"], false);
  EXPECT_EQ(y["usable"], true);
  EXPECT_FALSE(y.contains("alpha_rad"));
}

// ---- ros2_control parameters --------------------------------------------

TEST(RosParamsYaml, CarriesTheAskedMethodsMultipliers) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      Simulate(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  for (const std::string method : {"umbmark", "coupled", "umbmark_xy"}) {
    SCOPED_TRACE(method);
    std::string warning = "stale";
    const std::string text = RosParamsYaml(result, method, &warning);
    EXPECT_EQ(warning, "");
    const YAML::Node node = YAML::Load(text);
    const YAML::Node params = node["diff_drive_controller"]["ros__parameters"];
    ASSERT_TRUE(params.IsMap()) << text;
    const MethodEstimate& estimate = *result.Find(method);
    // Avg model: D_L/D_a = 2/(E_d + 1), D_R/D_a = 2 E_d/(E_d + 1); the text
    // holds the shortest round-trip decimal, so only the last bit may move.
    constexpr double kTextTolerance = 1e-15;
    EXPECT_NEAR(params["wheel_separation_multiplier"].as<double>(),
                estimate.e_b,
                kTextTolerance);
    EXPECT_NEAR(params["left_wheel_radius_multiplier"].as<double>(),
                2.0 / (estimate.e_d + 1.0),
                kTextTolerance);
    EXPECT_NEAR(params["right_wheel_radius_multiplier"].as<double>(),
                2.0 * estimate.e_d / (estimate.e_d + 1.0),
                kTextTolerance);
    EXPECT_EQ(params["wheel_separation"].as<double>(), 0.385);
    EXPECT_EQ(params["wheel_radius"].as<double>(), 0.075);
  }
  // Different methods, different files.
  EXPECT_NE(RosParamsYaml(result, "umbmark", nullptr),
            RosParamsYaml(result, "coupled", nullptr));
}

TEST(RosParamsYaml, WarnsWhenAMultiplierLeavesHalfToOneAndAHalf) {
  CalibrationResult result;
  result.dataset_name = "hand";
  result.nominal.wheel_diameter_left_m = 0.1;
  result.nominal.wheel_diameter_right_m = 0.2;  // D_a = 0.15.
  result.nominal.wheelbase_m = 0.5;
  MethodEstimate estimate;
  estimate.method = "umbmark";
  estimate.e_b = 1.6;
  estimate.e_d = 1.0;
  estimate.corrected = result.nominal;
  estimate.corrected.wheelbase_m = 0.8;
  estimate.corrected.wheel_diameter_left_m = 0.15;
  estimate.corrected.wheel_diameter_right_m = 0.15;
  result.estimates.push_back(estimate);
  std::string warning;
  const YAML::Node params = YAML::Load(RosParamsYaml(
      result, "umbmark", &warning))["diff_drive_controller"]["ros__parameters"];
  EXPECT_NE(warning.find("wheel_separation_multiplier = 1.6"),
            std::string::npos)
      << warning;
  // wheel_radius = D_a/2 = 0.075; multipliers D_w/D_a = 1 (D_a = (0.1 +
  // 0.2)/2 is 0.15 only to the last bit).
  EXPECT_DOUBLE_EQ(params["wheel_radius"].as<double>(), 0.075);
  EXPECT_DOUBLE_EQ(params["left_wheel_radius_multiplier"].as<double>(), 1.0);
  EXPECT_EQ(params["wheel_separation_multiplier"].as<double>(), 1.6);

  result.estimates[0].e_b = 1.5;  // On the boundary: inside.
  result.estimates[0].corrected.wheel_diameter_left_m = 0.06;  // 0.4 D_a.
  RosParamsYaml(result, "umbmark", &warning);
  EXPECT_EQ(warning.find("wheel_separation_multiplier"), std::string::npos);
  EXPECT_NE(warning.find("left_wheel_radius_multiplier = 0.39999"),
            std::string::npos)
      << warning;
  EXPECT_EQ(RosParamsYaml(result, "coupled", &warning), "");
  EXPECT_NE(warning.find("coupled"), std::string::npos);
}

// ---- Table ------------------------------------------------------------------

TEST(FormatResultTable, ListsEveryMethodAndTheTruth) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      Simulate(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  const std::string table = FormatResultTable(result);
  for (const std::string& method : kClosedForms) {
    EXPECT_NE(table.find("\n" + method + " "), std::string::npos) << table;
  }
  EXPECT_NE(table.find("\ntruth "), std::string::npos) << table;
  EXPECT_NE(table.find("E_b-truth"), std::string::npos) << table;
  EXPECT_NE(table.find("E_max,syst before correction"), std::string::npos);
  // The truth row carries the true wheelbase 0.99 x 0.385 = 0.38115 m.
  EXPECT_NE(table.find("0.3811500"), std::string::npos) << table;
}

}  // namespace
}  // namespace odocal
