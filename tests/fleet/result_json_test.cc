#include <fstream>
#include <string>

#include "Eigen/Core"
#include "fleet/simulated_dataset.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using testing::ClosedFormMethods;
using testing::DefaultMethods;
using testing::MakeTempDir;
using testing::SimulateSquare;

// Writes 'text' to 'dir'/'name' and returns its path.
std::string WriteJson(const std::string& dir,
                      const std::string& name,
                      const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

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

// ReadResultEstimate on files written by hand: the values are the literals
// of the text, whatever odocal's writer does.
TEST(ReadResultEstimate, ReadsAHandWrittenResult) {
  const std::string dir = MakeTempDir("result-read");
  // A relative-motions estimate: mount, gyro bias, clock offset; keys in
  // another order than ResultToJson's, unknown keys ignored.
  const std::string path = WriteJson(dir, "motions.json", R"({
    "estimates": {
      "umbmark": {"E_d": 0.998, "E_b": 1.02},
      "refined": {"usable": true, "E_s": 1.0015, "E_d": 1.0021,
                  "E_b": 0.9874, "clock_offset_s": -0.035,
                  "gyro_bias_rad_s": 0.0012,
                  "sensor_mount": {"yaw_rad": -1.5, "x_m": 0.12,
                                   "y_m": -0.04, "x_m_std": 0.001}}},
    "ros_method": "refined",
    "format": "odocal-result/1"})");
  ResultEstimate estimate;
  std::string error;
  ASSERT_TRUE(ReadResultEstimate(path, "", &estimate, &error)) << error;
  EXPECT_EQ(estimate.method, "refined");  // The file's ros_method.
  EXPECT_EQ(estimate.calibration.errors.e_b, 0.9874);
  EXPECT_EQ(estimate.calibration.errors.e_d, 1.0021);
  EXPECT_EQ(estimate.calibration.errors.e_s, 1.0015);
  EXPECT_EQ(estimate.calibration.sensor_mount.x_m, 0.12);
  EXPECT_EQ(estimate.calibration.sensor_mount.y_m, -0.04);
  EXPECT_EQ(estimate.calibration.sensor_mount.yaw_rad, -1.5);
  EXPECT_EQ(estimate.calibration.gyro_bias_rad_s, 0.0012);
  EXPECT_EQ(estimate.clock_offset_s, -0.035);
  // Another estimate of the same file: no mount, bias or offset (identity,
  // 0, 0) and no E_s (1).
  ASSERT_TRUE(ReadResultEstimate(path, "umbmark", &estimate, &error)) << error;
  EXPECT_EQ(estimate.method, "umbmark");
  EXPECT_EQ(estimate.calibration.errors.e_b, 1.02);
  EXPECT_EQ(estimate.calibration.errors.e_d, 0.998);
  EXPECT_EQ(estimate.calibration.errors.e_s, 1.0);
  EXPECT_EQ(estimate.calibration.sensor_mount.x_m, 0.0);
  EXPECT_EQ(estimate.calibration.sensor_mount.yaw_rad, 0.0);
  EXPECT_EQ(estimate.calibration.gyro_bias_rad_s, 0.0);
  EXPECT_EQ(estimate.clock_offset_s, 0.0);
  // Without ros_method the default is "refined"; null E_s, mount and bias
  // are the defaults too.
  const std::string bare = WriteJson(dir, "bare.json", R"({
    "format": "odocal-result/1", "estimates": {"refined": {"E_b": 1.25,
    "E_d": 0.75, "E_s": null, "sensor_mount": null,
    "gyro_bias_rad_s": null}}})");
  ASSERT_TRUE(ReadResultEstimate(bare, "", &estimate, &error)) << error;
  EXPECT_EQ(estimate.method, "refined");
  EXPECT_EQ(estimate.calibration.errors.e_b, 1.25);
  EXPECT_EQ(estimate.calibration.errors.e_d, 0.75);
  EXPECT_EQ(estimate.calibration.errors.e_s, 1.0);
  EXPECT_EQ(estimate.calibration.sensor_mount.y_m, 0.0);
}

// What ResultToJson writes reads back bit for bit, the alignment keys
// included (an estimate as the refinement fills it on relative motions).
TEST(ReadResultEstimate, ReadsBackWhatResultToJsonWrites) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(
      SimulateSquare(2.0, 0.99, 1.01), CalibrationOptions(), &result, &error));
  const std::string dir = MakeTempDir("result-round-trip");
  const std::string square =
      WriteJson(dir, "square.json", ResultToJson(result));
  for (const char* method : {"", "umbmark", "refined"}) {
    SCOPED_TRACE(method);
    ResultEstimate estimate;
    ASSERT_TRUE(ReadResultEstimate(square, method, &estimate, &error)) << error;
    const MethodEstimate* record = result.Find(estimate.method);
    ASSERT_NE(record, nullptr);
    EXPECT_EQ(estimate.method, *method ? method : result.ros_method);
    EXPECT_EQ(estimate.calibration.errors.e_b, record->e_b);
    EXPECT_EQ(estimate.calibration.errors.e_d, record->e_d);
    EXPECT_EQ(estimate.calibration.errors.e_s,
              record->EstimatedScale().value_or(1.0));
  }
  MethodEstimate* found = nullptr;
  for (MethodEstimate& estimate : result.estimates) {
    if (estimate.method == "refined") found = &estimate;
  }
  ASSERT_NE(found, nullptr);
  MethodEstimate& refined = *found;
  ASSERT_TRUE(refined.refinement.has_value());
  RefinementResult& r = refined.refinement->result;
  result.type = ExperimentType::kRelativeMotions;
  r.e_b_observable = r.e_d_observable = true;
  r.sensor_mount_estimated = true;
  r.sensor_mount = Pose2{0.3, -0.1, 0.7};
  r.clock_offset_estimated = true;
  r.clock_offset_s = 0.021;
  r.gyro_bias_estimated = true;
  r.gyro_bias_rad_s = -0.004;
  const std::string motions =
      WriteJson(dir, "motions.json", ResultToJson(result));
  ResultEstimate estimate;
  ASSERT_TRUE(ReadResultEstimate(motions, "refined", &estimate, &error))
      << error;
  EXPECT_EQ(estimate.calibration.errors.e_b, refined.e_b);
  EXPECT_EQ(estimate.calibration.sensor_mount.x_m, 0.3);
  EXPECT_EQ(estimate.calibration.sensor_mount.y_m, -0.1);
  EXPECT_EQ(estimate.calibration.sensor_mount.yaw_rad, 0.7);
  EXPECT_EQ(estimate.clock_offset_s, 0.021);
  EXPECT_EQ(estimate.calibration.gyro_bias_rad_s, -0.004);
}

// Each malformed file: false, one line naming the file and the key.
TEST(ReadResultEstimate, RefusesMalformedFilesNamingTheKey) {
  const std::string dir = MakeTempDir("result-bad");
  const struct {
    const char* text;
    const char* message;  // After "<path>: ".
  } cases[] = {
      {"[1, 2]", "not a JSON object"},
      {R"({"format": "odocal-result/2", "estimates": {}})",
       "format: expected \"odocal-result/1\" (the output of calibrate "
       "--json)"},
      {R"({"format": "odocal-result/1", "estimates": []})",
       "estimates: missing"},
      {R"({"format": "odocal-result/1", "ros_method": "umbmark",
          "estimates": {"refined": {"E_b": 1, "E_d": 1}}})",
       "estimates.umbmark: missing"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_d": 1}}})",
       "estimates.refined.E_b: expected a number in [0.2, 5]"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 5.5}}})",
       "estimates.refined.E_d: 5.5 is outside [0.2, 5] (a ratio of actual "
       "to nominal; no real robot is that far off)"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "sensor_mount": {"x_m": 0, "y_m": "0",
          "yaw_rad": 0}}}})",
       "estimates.refined.sensor_mount.y_m: expected a finite number"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "sensor_mount": [0, 0, 0]}}})",
       "estimates.refined.sensor_mount.x_m: expected a finite number"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "gyro_bias_rad_s": true}}})",
       "estimates.refined.gyro_bias_rad_s: expected a finite number"},
      {R"({"format": "odocal-result/1", "estimates": {"refined":
          {"E_b": 1, "E_d": 1, "clock_offset_s": null}}})",
       "estimates.refined.clock_offset_s: expected a finite number"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const std::string path =
        WriteJson(dir, "c" + std::to_string(k++) + ".json", c.text);
    ResultEstimate estimate;
    std::string error;
    EXPECT_FALSE(ReadResultEstimate(path, "", &estimate, &error)) << c.text;
    EXPECT_EQ(error, path + ": " + c.message);
    EXPECT_FALSE(ReadResultEstimate(path, "", &estimate, nullptr));
  }
  ResultEstimate estimate;
  std::string error;
  EXPECT_FALSE(ReadResultEstimate(dir + "/none.json", "", &estimate, &error));
  EXPECT_NE(error.find(dir + "/none.json"), std::string::npos) << error;
}

}  // namespace
}  // namespace odocal
