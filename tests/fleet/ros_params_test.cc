#include <string>

#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "odocal/calibration.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using testing::ClosedFormMethods;
using testing::DefaultMethods;
using testing::SimulateSquare;

TEST(RosParamsYaml, CarriesTheAskedMethodsMultipliers) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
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

}  // namespace
}  // namespace odocal
