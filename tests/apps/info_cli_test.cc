// `odocal info` through the real binary: the summary JSON on simulated and
// bundled real data, and exit 3 with one line and no JSON on every broken
// dataset of tests/data/bad.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(ReadFile(path),
                               nullptr,
                               /*allow_exceptions=*/false);
}

TEST(InfoCli, HelpListsTheJsonFlag) {
  const CliResult result = RunOdocal("info --help");
  EXPECT_EQ(result.exit_code, 0);
  EXPECT_NE(result.out.find("--json"), std::string::npos) << result.out;
  EXPECT_NE(RunOdocal("help").out.find("info"), std::string::npos);
}

TEST(InfoCli, MissingDatasetArgumentOrUnknownFlagIsAUsageError) {
  EXPECT_EQ(RunOdocal("info").exit_code, 2);
  EXPECT_EQ(RunOdocal("info a b").exit_code, 2);
  EXPECT_EQ(
      RunOdocal("info --frobnicate " +
                ShellQuote(ODOCAL_DATASETS_DIR "/optiodom/free/020120212354"))
          .exit_code,
      2);
}

// info detects its input as calibrate does (LoadInput): a bag without
// --config gets that reason, an old ROS 1 bag the reason bag-info gives, a
// config given for a dataset is refused; none of them "not a dataset".
TEST(InfoCli, ABagGetsTheReasonCalibrateGives) {
  const std::string dir = MakeTempDir("info-bags");
  const std::string old_bag = dir + "/old";
  std::ofstream(old_bag, std::ios::binary) << "#ROSBAG V1.2\n\x01\x02\x03";
  const std::string bag = dir + "/recording";
  std::ofstream(bag, std::ios::binary) << "#ROSBAG V2.0\n\x01\x02\x03";
  const std::string config = dir + "/import.yaml";
  std::ofstream(config)
      << "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, "
         "counts_per_rev: 10000}\nexperiment: {type: umbmark, side_m: 2}\n"
         "wheels: {source: joint_state, topic: /joint_states, "
         "left_joint: l, right_joint: r}\n"
         "ground_truth: {source: pose, topic: /mocap}\n";
  const std::string dataset =
      ShellQuote(ODOCAL_DATASETS_DIR "/optiodom/free/020120212354");
  const struct {
    std::string args;
    std::string reason;
  } cases[] = {
      {ShellQuote(old_bag),
       old_bag + ": a ROS 1 bag of a version other than 2.0"},
      {ShellQuote(bag), bag + ": a ROS bag; give --config=FILE"},
      {dataset + " --config=" + ShellQuote(config),
       "--config applies to bags only"},
  };
  for (const auto& c : cases) {
    const CliResult info = RunOdocal("info " + c.args);
    const CliResult calibrate = RunOdocal("calibrate " + c.args);
    EXPECT_EQ(info.exit_code, 3) << c.args << "\n" << info.err;
    EXPECT_EQ(calibrate.exit_code, 3) << c.args << "\n" << calibrate.err;
    EXPECT_NE(info.err.find(c.reason), std::string::npos) << info.err;
    EXPECT_NE(calibrate.err.find(c.reason), std::string::npos) << calibrate.err;
    EXPECT_EQ(info.err.find("not a dataset"), std::string::npos) << info.err;
    EXPECT_EQ(info.out, "");
  }
}

// A simulated 2 m square at 0.2 m/s, 0.1 s: per run 1 + 4 * (100 + 16)
// samples (a side lasts ceil(2 / 0.02) = 100 samples, a quarter turn
// ceil(pi/4 * 0.385 / 0.02) = 16), 46.4 s, and a path of 8 m plus what the
// count rounding of the turns in place adds.
TEST(InfoCli, SummarisesASimulatedDataset) {
  const std::string dir = MakeTempDir("info-sim") + "/sim";
  ASSERT_EQ(
      RunOdocal("simulate --out=" + ShellQuote(dir) +
                " --side_m=2 --runs_per_direction=2 --e_b=0.99 --e_d=1.01")
          .exit_code,
      0);
  const std::string json_path = dir + "/info.json";
  const CliResult result =
      RunOdocal("info " + ShellQuote(dir) + " --json=" + ShellQuote(json_path));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("umbmark"), std::string::npos) << result.out;
  const nlohmann::json json = ReadJson(json_path);
  ASSERT_FALSE(json.is_discarded());
  EXPECT_EQ(json["type"], "umbmark");
  EXPECT_EQ(json["side_m"], 2.0);
  EXPECT_EQ(json["robot"]["wheel_diameter_left_m"], 0.15);
  EXPECT_EQ(json["robot"]["wheel_diameter_right_m"], 0.15);
  EXPECT_EQ(json["robot"]["wheelbase_m"], 0.385);
  EXPECT_EQ(json["robot"]["counts_per_rev"], 10000.0);
  EXPECT_EQ(json["runs_total"], 4);
  ASSERT_EQ(json["runs"].size(), 4u);
  // Rounding to whole counts leaves at most one count of forward motion per
  // turn sample: 64 samples * pi * 0.15 / 10000 m = 3e-3 m.
  constexpr double kTurnRoundingTolerance_m = 3e-3;
  const char* directions[] = {"cw", "cw", "ccw", "ccw"};
  for (size_t i = 0; i < 4; ++i) {
    const nlohmann::json& run = json["runs"][i];
    EXPECT_EQ(run["direction"], directions[i]);
    EXPECT_EQ(run["samples"], 465);
    EXPECT_NEAR(run["duration_s"].get<double>(), 46.4, 1e-9);
    EXPECT_NEAR(run["distance_m"].get<double>(), 8.0, kTurnRoundingTolerance_m);
  }
  EXPECT_EQ(json["runs"][0]["id"], "cw-01");
  EXPECT_EQ(json["runs"][3]["id"], "ccw-02");
}

// Rows of a raw OptiOdom run file and the length of its ground-truth path.
void RawRun(const std::string& path, size_t* rows, double* gt_path_m) {
  std::ifstream in(path);
  *rows = 0;
  *gt_path_m = 0.0;
  double x_prev = 0.0;
  double y_prev = 0.0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::stringstream fields(line);
    std::string t, x, y;
    std::getline(fields, t, ',');
    std::getline(fields, x, ',');
    std::getline(fields, y, ',');
    const double x_m = std::stod(x);
    const double y_m = std::stod(y);
    if (*rows > 0) *gt_path_m += std::hypot(x_m - x_prev, y_m - y_prev);
    x_prev = x_m;
    y_prev = y_m;
    ++*rows;
  }
}

// The bound on nominal odometry distance vs ground-truth path.
constexpr double kDistanceRelativeTolerance = 0.10;

TEST(InfoCli, SummarisesEveryBundledRealRecordingRight) {
  int recordings = 0;
  for (const char* kind : {"square", "circular", "free"}) {
    for (const auto& entry : std::filesystem::directory_iterator(
             std::string(ODOCAL_DATASETS_DIR) + "/optiodom/" + kind)) {
      const std::string dir = entry.path().string();
      SCOPED_TRACE(dir);
      ++recordings;
      const std::string json_path = MakeTempDir("info-real") + "/info.json";
      const CliResult result = RunOdocal("info " + ShellQuote(dir) +
                                         " --json=" + ShellQuote(json_path));
      ASSERT_EQ(result.exit_code, 0) << result.err;
      const nlohmann::json json = ReadJson(json_path);
      ASSERT_FALSE(json.is_discarded());
      const bool square = std::string(kind) == "square";
      EXPECT_EQ(json["type"], square ? "umbmark" : "trajectories");
      EXPECT_EQ(json.contains("side_m"), square);
      EXPECT_NEAR(json["robot"]["counts_per_rev"].get<double>(), 2796.8, 1e-9);
      std::vector<std::string> files;
      for (const auto& file : std::filesystem::directory_iterator(dir)) {
        if (file.path().filename().string().find("_run-") !=
            std::string::npos) {
          files.push_back(file.path().string());
        }
      }
      std::sort(files.begin(), files.end());
      ASSERT_EQ(json["runs_total"], files.size());
      ASSERT_EQ(json["runs"].size(), files.size());
      for (size_t i = 0; i < files.size(); ++i) {
        SCOPED_TRACE(files[i]);
        size_t rows = 0;
        double gt_path_m = 0.0;
        RawRun(files[i], &rows, &gt_path_m);
        const nlohmann::json& run = json["runs"][i];
        EXPECT_EQ(run["samples"], rows);
        EXPECT_NEAR(run["distance_m"].get<double>(),
                    gt_path_m,
                    kDistanceRelativeTolerance * gt_path_m);
        EXPECT_NEAR(
            run["duration_s"].get<double>(), 0.05 * double(rows - 1), 0.05);
        if (square) {
          EXPECT_EQ(run["direction"], i < files.size() / 2 ? "cw" : "ccw");
        } else {
          EXPECT_FALSE(run.contains("direction"));
        }
      }
    }
  }
  EXPECT_EQ(recordings, 6);
}

TEST(InfoCli, RefusesEveryBrokenDatasetWithExit3OneLineAndNoJson) {
  int cases = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(ODOCAL_TEST_DATA_DIR "/bad")) {
    if (!entry.is_directory()) continue;
    const std::string dir = entry.path().string();
    SCOPED_TRACE(dir);
    ++cases;
    const std::string json_path = MakeTempDir("info-bad") + "/info.json";
    const CliResult result = RunOdocal("info " + ShellQuote(dir) +
                                       " --json=" + ShellQuote(json_path));
    EXPECT_EQ(result.exit_code, 3) << result.err;
    EXPECT_FALSE(FileExists(json_path));
    EXPECT_TRUE(result.out.empty()) << result.out;
    ASSERT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    std::istringstream expected(ReadFile(dir + "/expected_error"));
    for (std::string part; std::getline(expected, part);) {
      if (part.empty()) continue;
      EXPECT_NE(result.err.find(part), std::string::npos)
          << result.err << "\nexpected to contain: " << part;
    }
  }
  EXPECT_GE(cases, 30);
}

TEST(InfoCli, AnUnwritableJsonPathIsAnInputErrorAndLeavesNoFile) {
  const std::string json_path =
      MakeTempDir("info-unwritable") + "/no/such/dir.json";
  const CliResult result = RunOdocal(
      "info " + ShellQuote(ODOCAL_DATASETS_DIR "/optiodom/free/020120212354") +
      " --json=" + ShellQuote(json_path));
  EXPECT_EQ(result.exit_code, 3);
  EXPECT_FALSE(FileExists(json_path));
}

// The bundled simulated datasets are regenerated by the commands
// datasets/README.md gives: the same files, the same encoder logs byte for
// byte (integer counts), and the same end poses up to floating-point
// reassociation in the simulator (a refactor of the kinematics may move the
// last few ulps of a ~1 m value, ~1e-15 m; 1e-12 m leaves room for that and
// nothing else).
constexpr double kRegeneratedEndTolerance_m = 1e-12;

TEST(BundledSimulatedDatasets, AreRegeneratedByTheirDocumentedCommands) {
  const struct {
    const char* name;
    const char* flags;
  } datasets[] = {
      {"sim-paper-4m",
       "--side_m=4 --runs_per_direction=5 --e_b=0.99 --e_d=0.99 --seed=1"},
      {"sim-noisy-2m",
       "--side_m=2 --runs_per_direction=5 --e_b=1.01 --e_d=0.995 "
       "--slip_std=0.002 --endpoint_std_m=0.122 --yaw_std_rad=0.01 --seed=7"},
  };
  for (const auto& dataset : datasets) {
    SCOPED_TRACE(dataset.name);
    const std::string bundled =
        std::string(ODOCAL_DATASETS_DIR) + "/" + dataset.name;
    const std::string out = MakeTempDir("regenerate") + "/" + dataset.name;
    ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(out) +
                        " --name=" + dataset.name + " " + dataset.flags)
                  .exit_code,
              0);
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(out)) {
      const std::string name = entry.path().filename().string();
      ++files;
      EXPECT_TRUE(FileExists(bundled + "/" + name)) << name;
      if (name != "dataset.yaml") {
        EXPECT_EQ(ReadFile(bundled + "/" + name), ReadFile(out + "/" + name))
            << name;
      }
    }
    EXPECT_EQ(files, 11);  // dataset.yaml and 10 encoder logs.
    const std::string json_bundled = out + "-bundled.json";
    const std::string json_out = out + "-regenerated.json";
    ASSERT_EQ(RunOdocal("info " + ShellQuote(bundled) +
                        " --json=" + ShellQuote(json_bundled))
                  .exit_code,
              0);
    ASSERT_EQ(
        RunOdocal("info " + ShellQuote(out) + " --json=" + ShellQuote(json_out))
            .exit_code,
        0);
    const nlohmann::json a = ReadJson(json_bundled);
    const nlohmann::json b = ReadJson(json_out);
    EXPECT_EQ(a["robot"], b["robot"]);
    EXPECT_EQ(a["truth"], b["truth"]);
    EXPECT_EQ(a["side_m"], b["side_m"]);
    ASSERT_EQ(a["runs"].size(), b["runs"].size());
    for (size_t i = 0; i < a["runs"].size(); ++i) {
      const nlohmann::json& run_a = a["runs"][i];
      const nlohmann::json& run_b = b["runs"][i];
      EXPECT_EQ(run_a["id"], run_b["id"]);
      EXPECT_EQ(run_a["samples"], run_b["samples"]);
      for (const char* axis : {"x_m", "y_m", "yaw_rad"}) {
        EXPECT_EQ(run_a["end"].contains(axis), run_b["end"].contains(axis));
        if (!run_a["end"].contains(axis)) continue;
        EXPECT_NEAR(run_a["end"][axis].get<double>(),
                    run_b["end"][axis].get<double>(),
                    kRegeneratedEndTolerance_m)
            << run_a["id"] << " " << axis;
      }
    }
  }
}

}  // namespace
}  // namespace odocal::testing
