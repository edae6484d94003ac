// `odocal calibrate` through its real binary, and the OptiOdom published
// UMBmark results through the library.
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "test_util/cli.h"
#include "yaml-cpp/yaml.h"

namespace odocal::testing {
namespace {

std::string SimulateDataset(const std::string& tag, const std::string& flags) {
  const std::string dir = MakeTempDir(tag) + "/dataset";
  const CliResult result =
      RunOdocal("simulate --out=" + ShellQuote(dir) + " " + flags);
  EXPECT_EQ(result.exit_code, 0) << result.err;
  return dir;
}

// A hand-written dataset of runs without encoder logs (they drove the
// commanded square, CONTRACT) with the given run entries.
std::string HandDataset(const std::string& tag,
                        const std::string& runs,
                        double side_m = 2.0) {
  const std::string dir = MakeTempDir(tag);
  std::ofstream(dir + "/dataset.yaml") << "format: odocal/1\n"
                                          "name: hand\n"
                                          "robot:\n"
                                          "  counts_per_rev: 10000\n"
                                          "  wheel_diameter_m: 0.150\n"
                                          "  wheelbase_m: 0.385\n"
                                          "experiment:\n"
                                          "  type: umbmark\n"
                                       << "  side_m: " << side_m << "\n"
                                       << "runs:\n"
                                       << runs;
  return dir;
}

TEST(CalibrateCli, IsListedAndItsHelpNamesEveryFlag) {
  EXPECT_NE(RunOdocal("help").out.find("calibrate"), std::string::npos);
  const CliResult result = RunOdocal("calibrate --help");
  EXPECT_EQ(result.exit_code, 0);
  for (const char* flag :
       {"--methods", "--json", "--ros_params", "--ros_method"}) {
    EXPECT_NE(result.out.find(flag), std::string::npos) << flag;
  }
}

TEST(CalibrateCli, PrintsTheTableAndWritesJsonAndRosParams) {
  const std::string dataset = SimulateDataset(
      "cal-ok", "--side_m=1 --runs_per_direction=2 --e_b=1.01 --e_d=0.995");
  const std::string out = MakeTempDir("cal-ok-out");
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dataset) +
                " --json=" + ShellQuote(out + "/r.json") + " --ros_params=" +
                ShellQuote(out + "/ros.yaml") + " --ros_method=coupled");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  for (const char* method : {"umbmark",
                             "umbmark_y",
                             "umbmark_xy",
                             "coupled",
                             "coupled_y",
                             "coupled_xy",
                             "truth"}) {
    EXPECT_NE(result.out.find(std::string("\n") + method + " "),
              std::string::npos)
        << method << "\n"
        << result.out;
  }
  const nlohmann::json json = nlohmann::json::parse(ReadFile(out + "/r.json"));
  EXPECT_EQ(json["format"], "odocal-result/1");
  EXPECT_EQ(json["estimates"].size(), 7u);  // Six closed forms + refined.
  EXPECT_EQ(json["truth"]["E_b"], 1.01);
  // At L = 1 m the second-order bias is ~1e-3 (CONVENTIONS §8).
  EXPECT_NEAR(json["estimates"]["umbmark"]["E_b"].get<double>(), 1.01, 2e-3);
  EXPECT_NEAR(json["estimates"]["umbmark"]["E_d"].get<double>(), 0.995, 2e-3);
  EXPECT_EQ(json["run_return_errors"].size(), 4u);
  EXPECT_GT(json["e_max_syst_before_m"].get<double>(),
            json["estimates"]["umbmark"]["e_max_syst_after_m"].get<double>());

  // The ros file carries the coupled estimate (asked for), not umbmark's.
  const YAML::Node params = YAML::LoadFile(
      out + "/ros.yaml")["diff_drive_controller"]["ros__parameters"];
  const double e_b = json["estimates"]["coupled"]["E_b"].get<double>();
  const double e_d = json["estimates"]["coupled"]["E_d"].get<double>();
  ASSERT_NE(e_b, json["estimates"]["umbmark"]["E_b"].get<double>());
  // Avg model: D_L/D_a = 2/(E_d + 1), D_R/D_a = 2 E_d/(E_d + 1); a closed
  // form's multipliers have 9 significant digits: half a unit of the 9th.
  constexpr double kTextTolerance = 5e-9;
  EXPECT_NEAR(
      params["wheel_separation_multiplier"].as<double>(), e_b, kTextTolerance);
  EXPECT_NEAR(params["left_wheel_radius_multiplier"].as<double>(),
              2.0 / (e_d + 1.0),
              kTextTolerance);
  EXPECT_NEAR(params["right_wheel_radius_multiplier"].as<double>(),
              2.0 * e_d / (e_d + 1.0),
              kTextTolerance);
  EXPECT_EQ(params["wheel_separation"].as<double>(), 0.385);
  EXPECT_EQ(params["wheel_radius"].as<double>(), 0.075);
}

TEST(CalibrateCli, RosParamsDefaultToRefined) {
  const std::string dataset =
      SimulateDataset("cal-ros", "--side_m=2 --e_b=0.99 --e_d=1.01");
  const std::string out = MakeTempDir("cal-ros-out");
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dataset) +
                " --json=" + ShellQuote(out + "/r.json") +
                " --ros_params=" + ShellQuote(out + "/ros.yaml"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(out + "/r.json"));
  const YAML::Node params = YAML::LoadFile(
      out + "/ros.yaml")["diff_drive_controller"]["ros__parameters"];
  // The refinement's multipliers have 6 to 9 significant digits (its std
  // decides): at most half a unit of the 6th.
  EXPECT_NEAR(params["wheel_separation_multiplier"].as<double>(),
              json["estimates"]["refined"]["E_b"].get<double>(),
              5e-6);
}

TEST(CalibrateCli, MethodsFlagSelectsAndRejectsUnknownNames) {
  const std::string dataset = SimulateDataset("cal-methods", "--side_m=1");
  const std::string out = MakeTempDir("cal-methods-out");
  const std::string json_path = out + "/r.json";
  CliResult result =
      RunOdocal("calibrate " + ShellQuote(dataset) +
                " --methods=coupled_y,umbmark --json=" + ShellQuote(json_path));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(json_path));
  EXPECT_EQ(json["estimates"].size(), 2u);
  EXPECT_TRUE(json["estimates"].contains("coupled_y"));
  EXPECT_EQ(result.out.find("\ncoupled "), std::string::npos);

  const std::string bad_json = out + "/bad.json";
  result = RunOdocal("calibrate " + ShellQuote(dataset) +
                     " --methods=umbmark,magic --json=" + ShellQuote(bad_json));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("magic"), std::string::npos) << result.err;
  EXPECT_FALSE(FileExists(bad_json));
}

TEST(CalibrateCli, UsageErrorsExitTwo) {
  const std::string dataset = SimulateDataset("cal-usage", "--side_m=1");
  EXPECT_EQ(RunOdocal("calibrate").exit_code, 2);
  EXPECT_EQ(RunOdocal("calibrate " + ShellQuote(dataset) + " extra").exit_code,
            2);
  EXPECT_EQ(
      RunOdocal("calibrate " + ShellQuote(dataset) + " --bogus=1").exit_code,
      2);
  // --ros_method without --ros_params, or not among --methods.
  EXPECT_EQ(
      RunOdocal("calibrate " + ShellQuote(dataset) + " --ros_method=coupled")
          .exit_code,
      2);
  const std::string out = MakeTempDir("cal-usage-out");
  EXPECT_EQ(RunOdocal("calibrate " + ShellQuote(dataset) +
                      " --methods=umbmark --ros_method=coupled --ros_params=" +
                      ShellQuote(out + "/a.yaml"))
                .exit_code,
            2);
  EXPECT_EQ(RunOdocal("calibrate " + ShellQuote(dataset) +
                      " --methods=coupled --ros_params=" +
                      ShellQuote(out + "/b.yaml"))
                .exit_code,
            2);
  EXPECT_EQ(RunOdocal("calibrate " + ShellQuote(dataset) +
                      " --ros_method=nonsense --ros_params=" +
                      ShellQuote(out + "/c.yaml"))
                .exit_code,
            2);
  EXPECT_FALSE(FileExists(out + "/a.yaml"));
  EXPECT_FALSE(FileExists(out + "/b.yaml"));
  EXPECT_FALSE(FileExists(out + "/c.yaml"));
}

TEST(CalibrateCli, BadInputExitsThreeWithoutOutput) {
  const std::string out = MakeTempDir("cal-bad-out");
  CliResult result = RunOdocal("calibrate " + ShellQuote(out + "/missing") +
                               " --json=" + ShellQuote(out + "/r.json"));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_NE(result.err.find("missing"), std::string::npos) << result.err;
  EXPECT_FALSE(FileExists(out + "/r.json"));

  const std::string broken = HandDataset("cal-broken", "  - id: [\n");
  result = RunOdocal("calibrate " + ShellQuote(broken) +
                     " --json=" + ShellQuote(out + "/r.json"));
  EXPECT_EQ(result.exit_code, 3) << result.err;
  EXPECT_FALSE(FileExists(out + "/r.json"));
}

TEST(CalibrateCli, AnOldRosBagGetsTheReasonBagInfoGives) {
  // A ROS 1 bag of format 1.2 (first line "#ROSBAG V1.2"), named without an
  // extension: calibrate reads its contents and says what bag-info says,
  // not "not a dataset directory".
  const std::string dir = MakeTempDir("cal-rosbag-v12");
  const std::string bag = dir + "/recording";
  std::ofstream(bag, std::ios::binary) << "#ROSBAG V1.2\n\x01\x02\x03";
  const std::string reason = "a ROS 1 bag of a version other than 2.0";
  const CliResult calibrate =
      RunOdocal("calibrate " + ShellQuote(bag) +
                " --json=" + ShellQuote(dir + "/r.json"));
  EXPECT_EQ(calibrate.exit_code, 3) << calibrate.err;
  EXPECT_NE(calibrate.err.find(bag + ": " + reason), std::string::npos)
      << calibrate.err;
  EXPECT_EQ(calibrate.err.find("not a dataset"), std::string::npos)
      << calibrate.err;
  EXPECT_FALSE(FileExists(dir + "/r.json"));
  const CliResult info = RunOdocal("bag-info " + ShellQuote(bag));
  EXPECT_EQ(info.exit_code, 3) << info.err;
  EXPECT_NE(info.err.find(reason), std::string::npos) << info.err;
}

TEST(CalibrateCli, DegenerateEstimatesExitFourAndLeaveOldOutputAlone) {
  const std::string out = MakeTempDir("cal-degenerate-out");
  const std::string json_path = out + "/r.json";
  const std::string ros_path = out + "/ros.yaml";
  std::ofstream(json_path) << "old";
  const std::string flags = " --json=" + ShellQuote(json_path) +
                            " --ros_params=" + ShellQuote(ros_path);

  // No CCW run.
  const std::string cw_only = HandDataset(
      "cal-cw-only",
      "  - {id: cw-01, direction: cw, end: {x_m: 0.01, y_m: 0.02}}\n"
      "  - {id: cw-02, direction: cw, end: {x_m: 0.01, y_m: 0.02}}\n");
  CliResult result = RunOdocal("calibrate " + ShellQuote(cw_only) + flags);
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_NE(result.err.find("no CCW runs"), std::string::npos) << result.err;

  // Ends 20 m behind the start of a 2 m square: alpha = 40/8 = 5 rad.
  const std::string far = HandDataset(
      "cal-far",
      "  - {id: cw-01, direction: cw, end: {x_m: -20.0, y_m: 0.0}}\n"
      "  - {id: ccw-01, direction: ccw, end: {x_m: -20.0, y_m: 0.0}}\n");
  result = RunOdocal("calibrate " + ShellQuote(far) + flags);
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_NE(result.err.find("pi/2"), std::string::npos) << result.err;
  EXPECT_EQ(result.err.find("nan"), std::string::npos) << result.err;

  // Curvature radius inside the wheelbase on a 0.2 m square: x_cw = -0.45,
  // x_ccw = 0.45 m give beta = -0.9/-0.8 = 1.125 rad and R = 0.1/sin(0.5625)
  // = 0.188 m <= b/2 = 0.1925 m.
  const std::string tight = HandDataset(
      "cal-tight",
      "  - {id: cw-01, direction: cw, end: {x_m: -0.45, y_m: 0.0}}\n"
      "  - {id: ccw-01, direction: ccw, end: {x_m: 0.45, y_m: 0.0}}\n",
      0.2);
  result = RunOdocal("calibrate " + ShellQuote(tight) + flags);
  EXPECT_EQ(result.exit_code, 4) << result.err;
  EXPECT_NE(result.err.find("b/2"), std::string::npos) << result.err;

  EXPECT_EQ(ReadFile(json_path), "old");
  EXPECT_FALSE(FileExists(ros_path));
}

// ---- OptiOdom published UMBmark results ---------------------------------

struct Published {
  double b_m, d_r_m, d_l_m;
};

// The authors' UMBmark rows for square recordings, keyed by recording id.
std::map<std::string, Published> ReadPublishedUmbmark(const std::string& path) {
  std::map<std::string, Published> rows;
  std::ifstream file(path);
  std::string line;
  std::getline(file, line);
  // Columns: method,recording,path,runs,size_m,b0_m,Dr0_m,Dl0_m,
  // max_pos_err0_m,max_yaw_err0_deg,max_final_pos_err0_m,
  // max_final_yaw_err0_deg,b_m,Dr_m,Dl_m,...
  EXPECT_EQ(line.rfind("method,recording,path,runs,size_m,b0_m,Dr0_m,Dl0_m,"
                       "max_pos_err0_m,max_yaw_err0_deg,max_final_pos_err0_m,"
                       "max_final_yaw_err0_deg,b_m,Dr_m,Dl_m,",
                       0),
            0u)
      << line;
  while (std::getline(file, line)) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    std::string cell;
    while (std::getline(stream, cell, ',')) cells.push_back(cell);
    if (cells.size() < 15 || cells[0] != "umbmark" || cells[2] != "square") {
      continue;
    }
    rows[cells[1]] = {
        std::stod(cells[12]), std::stod(cells[13]), std::stod(cells[14])};
  }
  return rows;
}

// The OptiOdom recordings and published results are bundled in the repo.
std::string OptiOdomSquareDir(const std::string& id) {
  return std::string(ODOCAL_DATASETS_DIR) + "/optiodom/square/" + id;
}

// The published figures have 6 decimals (a rounding of up to 5e-7 m); the
// issue asks for agreement to 1e-6 m.
constexpr double kPublishedTolerance_m = 1e-6;

TEST(OptiOdom, UmbmarkReproducesThePublishedCalibratedParameters) {
  const auto published = ReadPublishedUmbmark(
      std::string(ODOCAL_DATASETS_DIR) + "/optiodom/published-results.csv");
  ASSERT_EQ(published.size(), 3u);
  for (const auto& [id, expected] : published) {
    SCOPED_TRACE(id);
    Dataset dataset;
    std::string error;
    ASSERT_TRUE(LoadDataset(OptiOdomSquareDir(id), &dataset, &error)) << error;
    CalibrationOptions options;
    options.methods = {"umbmark"};
    CalibrationResult result;
    ASSERT_TRUE(Calibrate(dataset, options, &result, &error)) << error;
    const MethodEstimate& umbmark = *result.Find("umbmark");
    EXPECT_NEAR(
        umbmark.corrected.wheelbase_m, expected.b_m, kPublishedTolerance_m);
    EXPECT_NEAR(umbmark.corrected.wheel_diameter_right_m,
                expected.d_r_m,
                kPublishedTolerance_m);
    EXPECT_NEAR(umbmark.corrected.wheel_diameter_left_m,
                expected.d_l_m,
                kPublishedTolerance_m);
  }
}

TEST(OptiOdom, CalibrateCommandWritesThePublishedUmbmarkParameters) {
  const std::string id = "230620202317";  // The 10-run recording.
  const std::string out = MakeTempDir("cal-optiodom");
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(OptiOdomSquareDir(id)) +
                " --json=" + ShellQuote(out + "/r.json"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(ReadFile(out + "/r.json"));
  EXPECT_EQ(json["runs"]["cw"], 5);
  EXPECT_EQ(json["runs"]["ccw"], 5);
  // Published: b = 0.201223, D_R = 0.08395, D_L = 0.08405 m.
  const nlohmann::json& umbmark = json["estimates"]["umbmark"];
  EXPECT_NEAR(
      umbmark["wheelbase_m"].get<double>(), 0.201223, kPublishedTolerance_m);
  EXPECT_NEAR(umbmark["wheel_diameter_right_m"].get<double>(),
              0.08395,
              kPublishedTolerance_m);
  EXPECT_NEAR(umbmark["wheel_diameter_left_m"].get<double>(),
              0.08405,
              kPublishedTolerance_m);
  EXPECT_FALSE(json.contains("truth"));
}

}  // namespace
}  // namespace odocal::testing
