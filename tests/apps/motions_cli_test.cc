// Relative motions through the real binary: `odocal info` on a hand-made
// session against hand-derived sums, `odocal simulate --type=
// relative_motions` (every flag seen in what it writes, the flags of the
// other type refused), and `odocal validate` against the simulator's truth
// and noise.
#include <cmath>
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
  return nlohmann::json::parse(ReadFile(path), nullptr, false);
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Three intervals of a robot with wheels of radius 0.1 m and a 0.5 m axle:
// a straight of 2 rad on both wheels (0.2 m), a spin of -pi / +pi rad
// (0.1 pi m each way: a turn of 0.2 pi / 0.5 = 0.4 pi), an arc of 1 / 3 rad
// (0.1 / 0.3 m: ds = 0.2 m, dtheta = 0.4 rad).
TEST(MotionsCli, InfoSumsTheIntervalsAsDerivedByHand) {
  const std::string dir = MakeTempDir("motions-info");
  Write(dir + "/m.csv",
        "dt_s,left_rad,right_rad,dx_m,dy_m,dyaw_rad\n"
        "0.8,2,2,0.2,0,0\n"
        "0.7,-3.141592653589793,3.141592653589793,0.03,0.04,-1.3\n"
        "0.5,1,3,0.19,0.03,0.41\n");
  Write(dir + "/dataset.yaml",
        "format: odocal/1\nname: by-hand\nrobot: {wheel_diameter_m: 0.2, "
        "wheelbase_m: 0.5}\nexperiment: {type: relative_motions}\nruns:\n"
        "  - {id: drive, motions: m.csv}\n"
        "truth: {E_b: 1, E_d: 1, sensor_mount: {x_m: 0.1, y_m: 0, yaw_rad: 0}}"
        "\n");
  const CliResult result = RunOdocal(
      "info " + ShellQuote(dir) + " --json=" + ShellQuote(dir + "/info.json"));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("relative_motions, sensor motions with position"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("wheel rotations in rad"), std::string::npos);
  const nlohmann::json json = ReadJson(dir + "/info.json");
  ASSERT_FALSE(json.is_discarded());
  EXPECT_EQ(json["type"], "relative_motions");
  EXPECT_EQ(json["motions_yaw_only"], false);
  EXPECT_DOUBLE_EQ(json["robot"]["counts_per_rev"].get<double>(), 2.0 * M_PI);
  EXPECT_EQ(json["truth"]["sensor_mount"]["x_m"], 0.1);
  ASSERT_EQ(json["runs"].size(), 1u);
  const nlohmann::json& run = json["runs"][0];
  constexpr double kSumTolerance = 1e-12;  // Rounding of three terms.
  EXPECT_EQ(run["intervals"], 3);
  EXPECT_NEAR(run["duration_s"].get<double>(), 2.0, kSumTolerance);
  EXPECT_NEAR(run["distance_m"].get<double>(), 0.4, kSumTolerance);
  EXPECT_NEAR(run["turn_rad"].get<double>(), 0.4 * M_PI + 0.4, kSumTolerance);
  EXPECT_NEAR(run["sensor_distance_m"].get<double>(),
              0.2 + 0.05 + std::hypot(0.19, 0.03),
              kSumTolerance);
  EXPECT_NEAR(run["sensor_turn_rad"].get<double>(), 1.71, kSumTolerance);
}

// `simulate --type=relative_motions` with every flag away from its
// default; what `info` reads back shows each.
TEST(MotionsCli, SimulateWritesTheSessionTheFlagsDescribe) {
  const std::string dir = MakeTempDir("motions-sim") + "/gyro";
  const CliResult sim = RunOdocal(
      "simulate --type=relative_motions --out=" + ShellQuote(dir) +
      " --name=gyro-turns --runs=2 --intervals=50 --interval_s=0.5"
      " --path=turns --max_speed_mps=0.2 --max_yaw_rate_rad_s=0.6"
      " --mount_x_m=0.1 --mount_y_m=-0.05 --mount_yaw_rad=2.5"
      " --motion_yaw_std_rad=0.001 --outlier_fraction=0.1 --yaw_only"
      " --gyro_bias_rad_s=0.004 --e_b=1.02 --e_d=0.99 --e_s=1.01"
      " --wheel_diameter_m=0.2 --wheelbase_m=0.5 --slip_std=0.001 --seed=5");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const CliResult info = RunOdocal("info " + ShellQuote(dir) + " --json=-");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const nlohmann::json json = nlohmann::json::parse(info.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << info.out;
  EXPECT_EQ(json["name"], "gyro-turns");
  EXPECT_EQ(json["motions_yaw_only"], true);
  EXPECT_EQ(json["robot"]["wheel_diameter_left_m"], 0.2);
  EXPECT_EQ(json["robot"]["wheelbase_m"], 0.5);
  const nlohmann::json& truth = json["truth"];
  EXPECT_EQ(truth["E_b"], 1.02);
  EXPECT_EQ(truth["E_s"], 1.01);
  EXPECT_EQ(truth["sensor_mount"]["yaw_rad"], 2.5);
  EXPECT_EQ(truth["gyro_bias_rad_s"], 0.004);
  ASSERT_EQ(json["runs"].size(), 2u);
  for (const nlohmann::json& run : json["runs"]) {
    EXPECT_EQ(run["intervals"], 50);
    EXPECT_NEAR(run["duration_s"].get<double>(), 25.0, 1e-9);
    // Turns on the spot: the wheels' rotations cancel (no travel) ...
    EXPECT_NEAR(run["distance_m"].get<double>(), 0.0, 1e-12);
    // ... and each turns by 0.3-1 of 0.6 rad/s for 0.5 s.
    EXPECT_GT(run["turn_rad"].get<double>(), 50 * 0.3 * 0.6 * 0.5 - 1e-9);
    EXPECT_LT(run["turn_rad"].get<double>(), 50 * 0.6 * 0.5 + 1e-9);
    EXPECT_EQ(run.count("sensor_distance_m"), 0u);
  }
  const std::string yaml = ReadFile(dir + "/dataset.yaml");
  EXPECT_EQ(yaml.find("counts_per_rev"), std::string::npos) << yaml;
  EXPECT_EQ(ReadFile(dir + "/run-01.csv")
                .rfind("t_s,dt_s,left_rad,"
                       "right_rad,dyaw_rad\n",
                       0),
            0u);
}

TEST(MotionsCli, SimulateRefusesTheFlagsOfTheOtherType) {
  const std::string out = " --out=" + ShellQuote(MakeTempDir("motions-bad"));
  for (const char* flags : {"--type=squares",
                            "--type=relative_motions --side_m=2",
                            "--type=relative_motions --counts_per_rev=4096",
                            "--type=relative_motions --diameter_model=left",
                            "--type=relative_motions --path=zigzag",
                            "--type=relative_motions --gyro_bias_rad_s=0.01",
                            "--type=relative_motions --outlier_fraction=1",
                            "--type=relative_motions --intervals=0",
                            "--yaw_only",
                            "--mount_yaw_rad=1"}) {
    SCOPED_TRACE(flags);
    const CliResult result = RunOdocal("simulate " + std::string(flags) + out);
    EXPECT_EQ(result.exit_code, 2) << result.err;
    EXPECT_EQ(result.err.rfind("odocal: ", 0), 0u) << result.err;
    EXPECT_NE(result.err.find("usage: odocal simulate"), std::string::npos);
  }
}

// One row of validate's relative-motions table.
struct MotionRow {
  std::string dataset;
  int intervals = 0, outliers = 0;
  // nominal, calibrated, inliers nominal, inliers calibrated: position mm
  // (NAN for "-"), yaw mrad.
  double cells[8] = {};
};

std::vector<MotionRow> ParseMotionTable(const std::string& out) {
  std::vector<MotionRow> rows;
  std::istringstream in(out);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.rfind("dataset\tintervals\toutliers", 0) == 0) {
      header = true;
      continue;
    }
    if (!header || line.empty()) continue;
    std::istringstream cells(line);
    MotionRow row;
    cells >> row.dataset >> row.intervals >> row.outliers;
    for (double& cell : row.cells) {
      std::string text;
      cells >> text;
      cell = text == "-" ? NAN : std::atof(text.c_str());
    }
    if (cells) rows.push_back(row);
  }
  return rows;
}

std::string Calibration(double e_b,
                        double e_d,
                        double e_s,
                        const std::string& extra) {
  std::ostringstream json;
  json.precision(17);
  json << "{\"format\": \"odocal-result/1\", \"estimates\": {\"refined\": "
          "{\"E_b\": "
       << e_b << ", \"E_d\": " << e_d << ", \"E_s\": " << e_s << extra << "}}}";
  return json.str();
}

// 2000 intervals of a lidar at (0.12, -0.05, -1.6) with 2 mm / 1 mrad noise
// and 5 % gross outliers: the simulator's truth leaves the noise on the
// inliers; 2 % off in E_b leaves more.
TEST(MotionsCli, ValidateGivesTheNoiseStdForTheTruthAndMoreForAWrongOne) {
  const std::string dir = MakeTempDir("motions-validate");
  const std::string data = dir + "/lidar";
  ASSERT_EQ(
      RunOdocal("simulate --type=relative_motions --out=" + ShellQuote(data) +
                " --intervals=2000 --mount_x_m=0.12 --mount_y_m=-0.05"
                " --mount_yaw_rad=-1.6 --motion_position_std_m=0.002"
                " --motion_yaw_std_rad=0.001 --outlier_fraction=0.05"
                " --e_b=1.02 --e_d=0.99 --e_s=1.01 --seed=11")
          .exit_code,
      0);
  const std::string mount =
      ", \"sensor_mount\": {\"x_m\": 0.12, \"y_m\": -0.05, \"yaw_rad\": -1.6}";
  Write(dir + "/truth.json", Calibration(1.02, 0.99, 1.01, mount));
  Write(dir + "/wrong.json", Calibration(1.0, 0.99, 1.01, mount));
  const CliResult truth = RunOdocal(
      "validate " + ShellQuote(dir + "/truth.json") + " " + ShellQuote(data));
  ASSERT_EQ(truth.exit_code, 0) << truth.err;
  const std::vector<MotionRow> rows = ParseMotionTable(truth.out);
  ASSERT_EQ(rows.size(), 1u) << truth.out;
  const MotionRow& row = rows[0];
  EXPECT_EQ(row.intervals, 2000);
  // Binomial(2000, 0.05): 100 +- 10; the simulator's gross errors are
  // uniform over +-0.24 m and +-0.64 rad, all but ~1 % beyond 5 stds.
  EXPECT_GE(row.outliers, 65);
  EXPECT_LE(row.outliers, 135);
  // RMS of ~1900 x 2 (position) and ~1900 (yaw) Gaussian samples: relative
  // std 1.1 % and 1.6 %; 6 % is nearly 4 of them, and the table rounds to
  // 0.01 mm / mrad.
  constexpr double kRmsTolerance = 0.06;
  EXPECT_NEAR(row.cells[6], 2.0, 2.0 * kRmsTolerance) << truth.out;
  EXPECT_NEAR(row.cells[7], 1.0, 1.0 * kRmsTolerance) << truth.out;
  EXPECT_GT(row.cells[2], 10.0) << "the outliers count in all intervals";
  // The nominal robot (E = 1) is off by 2 % in the axle and 1 % in scale.
  EXPECT_GT(row.cells[5], 3.0) << truth.out;
  const CliResult wrong = RunOdocal(
      "validate " + ShellQuote(dir + "/wrong.json") + " " + ShellQuote(data));
  ASSERT_EQ(wrong.exit_code, 0) << wrong.err;
  const std::vector<MotionRow> wrong_rows = ParseMotionTable(wrong.out);
  ASSERT_EQ(wrong_rows.size(), 1u) << wrong.out;
  EXPECT_GT(wrong_rows[0].cells[7], 3.0) << wrong.out;
}

// A gyro with a bias of 5 mrad/s: validated with the bias of the
// calibration the noise remains; the position columns are "-".
TEST(MotionsCli, ValidateAppliesTheGyroBiasOfTheCalibration) {
  const std::string dir = MakeTempDir("motions-validate-gyro");
  const std::string data = dir + "/gyro";
  ASSERT_EQ(
      RunOdocal("simulate --type=relative_motions --out=" + ShellQuote(data) +
                " --intervals=1000 --yaw_only --gyro_bias_rad_s=0.005"
                " --motion_yaw_std_rad=0.001 --seed=12")
          .exit_code,
      0);
  Write(dir + "/with.json",
        Calibration(1.0, 1.0, 1.0, ", \"gyro_bias_rad_s\": 0.005"));
  Write(dir + "/bad.json",
        Calibration(1.0, 1.0, 1.0, ", \"gyro_bias_rad_s\": \"fast\""));
  const CliResult result = RunOdocal(
      "validate " + ShellQuote(dir + "/with.json") + " " + ShellQuote(data));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::vector<MotionRow> rows = ParseMotionTable(result.out);
  ASSERT_EQ(rows.size(), 1u) << result.out;
  EXPECT_TRUE(std::isnan(rows[0].cells[2]));
  // 1000 yaw samples: relative std 2.2 %; 10 % is 4.5 of them.
  EXPECT_NEAR(rows[0].cells[3], 1.0, 0.1) << result.out;
  // Without the bias (the nominal column has it too): the calibration's
  // bias is used for both; a calibration without one leaves 0.8 s x 5
  // mrad/s = 4 mrad per interval.
  Write(dir + "/without.json", Calibration(1.0, 1.0, 1.0, ""));
  const CliResult without = RunOdocal(
      "validate " + ShellQuote(dir + "/without.json") + " " + ShellQuote(data));
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const std::vector<MotionRow> without_rows = ParseMotionTable(without.out);
  ASSERT_EQ(without_rows.size(), 1u);
  EXPECT_NEAR(without_rows[0].cells[3], std::sqrt(4.0 * 4.0 + 1.0 * 1.0), 0.15)
      << without.out;
  const CliResult bad = RunOdocal("validate " + ShellQuote(dir + "/bad.json") +
                                  " " + ShellQuote(data));
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(
      bad.err.find("estimates.refined.gyro_bias_rad_s: expected a finite"),
      std::string::npos)
      << bad.err;
}

// Arcs observe E_b and E_d: the table names the run (and no counts per
// revolution: the wheels turn in radians) and the ros2_control file is
// written. Turns on the spot observe b / r but not E_d: calibrate exits 4
// and writes no file, where a held E_d = 1 would be a guess.
TEST(MotionsCli, RosParametersOnlyWhereEbAndEdAreObserved) {
  const std::string dir = MakeTempDir("motions-ros");
  for (const std::string path : {"mixed", "turns"}) {
    const std::string data = dir + "/" + path;
    ASSERT_EQ(RunOdocal("simulate --type=relative_motions --out=" +
                        ShellQuote(data) + " --path=" + path +
                        " --intervals=300 --e_b=1.03 --e_d=0.985"
                        " --e_s=1.02 --mount_yaw_rad=2.0 --seed=5")
                  .exit_code,
              0);
    const std::string ros = dir + "/" + path + ".yaml";
    const CliResult result = RunOdocal("calibrate " + ShellQuote(data) +
                                       " --ros_params=" + ShellQuote(ros));
    const bool written = std::ifstream(ros).good();
    if (path == "mixed") {
      EXPECT_EQ(result.exit_code, 0) << result.err;
      EXPECT_NE(result.out.find(": 1 relative-motions run\n"),
                std::string::npos)
          << result.out;
      EXPECT_EQ(result.out.find("counts/rev"), std::string::npos);
      EXPECT_TRUE(written);
    } else {
      EXPECT_EQ(result.exit_code, 4) << result.out << result.err;
      EXPECT_FALSE(written);
    }
  }
}

}  // namespace
}  // namespace odocal::testing
