#include <string>

#include "Eigen/Core"
#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"

namespace odocal {
namespace {

using testing::ClosedFormMethods;
using testing::DefaultMethods;
using testing::SimulateSquare;

TEST(ResultToJson, FollowsTheContractSchema) {
  const Dataset dataset = SimulateSquare(2.0, 0.99, 1.01);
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
  ASSERT_EQ(json["estimates"].size(), DefaultMethods().size());
  for (const std::string& method : ClosedFormMethods()) {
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
      SimulateSquare(1.0, 1.0, 1.0), CalibrationOptions(), &result, &error));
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

TEST(ResultToJson, InvalidUtf8InNamesBecomesReplacementCharacters) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  result.dataset_name = "a\xff\x1b";
  result.return_errors->runs[0].id = "r\xc3(";
  // Parsing back (nlohmann validates UTF-8) gives U+FFFD for each bad byte
  // and the control character escaped, not raw, in the text.
  const std::string text = ResultToJson(result);
  EXPECT_EQ(text.find('\x1b'), std::string::npos);
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["dataset"], "a\xef\xbf\xbd\x1b");
  EXPECT_EQ(json["run_return_errors"][0]["id"], "r\xef\xbf\xbd(");
}

}  // namespace
}  // namespace odocal
