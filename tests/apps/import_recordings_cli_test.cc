// Recordings as robots make them, through the real binary: a drive split
// over two recordings (the wheels' rosbag2 sqlite3 recording, the motion
// capture's MCAP file) read as one through the config's bags:, float wheel
// travel in radians (wheels: source: angle), a mocap clock ahead of the
// wheels' (ground_truth: clock_offset_s), bag-info's header stamps, and the
// skid_steer flag carried by an imported dataset. Every bag is written by
// others' code (tests/bag/fixtures/) from tests/ros/fixtures/session_spec.py,
// which computes the true poses with its own kinematics.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

using ::testing::HasSubstr;

constexpr double kTrueEb = 0.99;  // Injected by odocal simulate.
constexpr double kTrueEd = 1.006;

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;
const std::string kPython = "/usr/bin/python3";

constexpr char kJointState[] =
    "wheels: {source: joint_state, topic: /joint_states, "
    "left_joint: left_wheel_joint, right_joint: right_wheel_joint}\n";
constexpr char kMocap[] =
    "ground_truth: {source: pose, topic: /mocap/robot/pose}\n";

bool RunShell(const std::string& command, std::string* log) {
  const int status = std::system((command + " >" + *log + " 2>&1").c_str());
  *log = command + "\n" + ReadFile(*log);
  return status == 0;
}

TEST(ImportRecordingsCli, SkidSteerDatasetKeepsAGivenWheelbaseBound) {
  // The imported skid-steer dataset (E_b = 1.8) calibrated with an explicit
  // --e_b_max=1.25: the user's bound holds, and the estimate on it is not
  // the truth.
  const std::string dir = MakeTempDir("bag_skid_bound");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=2 --e_b=1.8")
                .exit_code,
            0);
  std::string log = dir + "/writer.log";
  ASSERT_TRUE(RunShell(
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
          ShellQuote(dataset) + " " + ShellQuote(dir + "/spec.json") + " && " +
          kNode + " " + ShellQuote(kBagFixtures + "/write_mcap.js") + " " +
          ShellQuote(dir + "/spec.json") + " " + ShellQuote(dir + "/s.mcap"),
      &log))
      << log;
  std::ofstream(dir + "/import.yaml")
      << "bags: [s.mcap]\n"
         "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, "
         "counts_per_rev: 10000, skid_steer: true}\n"
         "experiment: {type: umbmark, side_m: 2}\n"
      << kJointState << kMocap;
  const std::string imported = dir + "/imported";
  ASSERT_EQ(RunOdocal("import --config=" + ShellQuote(dir + "/import.yaml") +
                      " --out=" + ShellQuote(imported))
                .exit_code,
            0);
  EXPECT_THAT(ReadFile(imported + "/dataset.yaml"),
              HasSubstr("skid_steer: true"));
  const CliResult bounded = RunOdocal("calibrate " + ShellQuote(imported) +
                                      " --methods=refined --json=- "
                                      "--e_b_max=1.25");
  const nlohmann::json json =
      nlohmann::json::parse(bounded.out, nullptr, false);
  if (bounded.exit_code == 0) {
    ASSERT_FALSE(json.is_discarded()) << bounded.out;
    EXPECT_LE(json["estimates"]["refined"]["E_b"].get<double>(), 1.25);
  } else {
    EXPECT_EQ(bounded.exit_code, 4) << bounded.err;
  }
}

// Two recordings of one drive, as a robot and a motion-capture PC record
// them: the wheels as a vendor message's float32 travel in radians in a
// rosbag2 sqlite3 recording (@foxglove/rosmsg2-serialization + Python's
// sqlite3), the mocap in an MCAP file (@mcap/core) whose header stamps run
// 1.38 s ahead. The config lists both (bags:), fixes the clock offset, and
// calibrate --config with no positional recovers the injected errors.
TEST(ImportRecordingsCli,
     TwoRecordingsOfOneDriveWithFloatTravelRecoverTheTruth) {
  const std::string dir = MakeTempDir("bag_two_recordings");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=2 --e_b=0.99 "
                      "--e_d=1.006")
                .exit_code,
            0);
  std::string log = dir + "/writer.log";
  const std::string fix = ShellQuote(kBagFixtures);
  ASSERT_TRUE(RunShell(
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
          ShellQuote(dataset) + " " + ShellQuote(dir + "/wheels.json") +
          " --wheels=angle32 --truth_out=" + ShellQuote(dir + "/mocap.json") +
          " --truth_clock_s=1.38 && " + kNode + " " + fix + "/write_cdr.js " +
          ShellQuote(dir + "/wheels.json") + " " +
          ShellQuote(dir + "/cdr.json") + " && " + kPython + " " + fix +
          "/write_ros2_sqlite.py " + ShellQuote(dir + "/cdr.json") + " " +
          ShellQuote(dir + "/robot_bag") + " --node=" + ShellQuote(kNode) +
          " --schema=jazzy && " + kNode + " " + fix + "/write_mcap.js " +
          ShellQuote(dir + "/mocap.json") + " " +
          ShellQuote(dir + "/mocap.mcap"),
      &log))
      << log;
  const std::string head =
      "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
      "wheels: {source: angle, topic: /vendor/driver_states, "
      "left_field: 'drivers[0].measured_travel', "
      "right_field: 'drivers[1].measured_travel'}\n"
      "ground_truth: {source: pose, topic: /mocap/robot/pose, "
      "clock_offset_s: 1.38, mount: {x_m: 0, y_m: 0, yaw_rad: 0}}\n"
      "bags: [robot_bag, mocap.mcap]\n";
  const std::string config = dir + "/import.yaml";
  std::ofstream(config) << head << "experiment: {type: umbmark, side_m: 2}\n";
  // float32 travel: each cumulative angle (at most 430 rad here) is rounded
  // by at most 2^-24 * 512 = 3e-5 rad, 2.3e-6 m of arc; the heading error
  // that makes, 1.2e-5 rad at most and not accumulating, moves E_b and E_d
  // by about 1.2e-5 / (2 pi) = 2e-6 at most over a square's turn.
  constexpr double kFloat32Tolerance = 1e-5;
  const CliResult calibrated =
      RunOdocal("calibrate --config=" + ShellQuote(config) +
                " --methods=refined "
                "--json=-");
  ASSERT_EQ(calibrated.exit_code, 0) << calibrated.err;
  EXPECT_THAT(calibrated.err, HasSubstr("4 runs (0 short motions dropped)"));
  const nlohmann::json json =
      nlohmann::json::parse(calibrated.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << calibrated.out;
  EXPECT_NEAR(json["estimates"]["refined"]["E_b"].get<double>(),
              kTrueEb,
              kFloat32Tolerance);
  EXPECT_NEAR(json["estimates"]["refined"]["E_d"].get<double>(),
              kTrueEd,
              kFloat32Tolerance);
  // import without a positional reads the bags too, and stores the fixed
  // mount and the offset it applied (the truth is now on the wheels' clock).
  const std::string imported = dir + "/imported";
  const CliResult import = RunOdocal("import --config=" + ShellQuote(config) +
                                     " --out=" + ShellQuote(imported));
  ASSERT_EQ(import.exit_code, 0) << import.err;
  const std::string yaml = ReadFile(imported + "/dataset.yaml");
  EXPECT_THAT(yaml, HasSubstr("counts_per_rev: 1048576\n"));
  EXPECT_THAT(yaml, HasSubstr("mount: {x_m: 0, y_m: 0, yaw_rad: 0}"));
  EXPECT_THAT(yaml, HasSubstr("clock_offset_s: 0\n"));
  // bag-info of the two recordings: the vendor message's header stamps in
  // the sqlite3 recording start at the writer's START_NS (exact: {sec,
  // nanosec} integers); the mocap's 3 ms + 1.38 s later.
  const auto first_stamp = [&](const std::string& bag) {
    const CliResult info =
        RunOdocal("bag-info " + ShellQuote(bag) + " --json=-");
    EXPECT_EQ(info.exit_code, 0) << info.err;
    const nlohmann::json topics =
        nlohmann::json::parse(info.out, nullptr, false)["topics"];
    for (const auto& topic : topics) {
      if (topic.value("has_header", false)) {
        return topic["first_stamp_ns"].get<int64_t>();
      }
    }
    return int64_t{0};
  };
  EXPECT_EQ(first_stamp(dir + "/robot_bag"), 1'700'000'000'000'000'000);
  EXPECT_EQ(first_stamp(dir + "/mocap.mcap"), 1'700'000'001'383'000'000);
  // The float travel read as ticks is refused, naming the field (docs/ros.md
  // once showed it as a ticks example).
  std::string ticks = head;
  ticks.replace(ticks.find("source: angle"), 13, "source: ticks");
  // ticks need counts_per_rev: the robot line with it.
  std::string robot = head.substr(0, head.find('\n'));
  robot.replace(robot.find('}'), 1, ", counts_per_rev: 1000}");
  std::ofstream(dir + "/ticks.yaml")
      << robot << "\n"
      << ticks.substr(ticks.find('\n') + 1)
      << "experiment: {type: umbmark, side_m: 2}\n";
  const CliResult as_ticks = RunOdocal(
      "import --config=" + ShellQuote(dir + "/ticks.yaml") + " --dry_run");
  EXPECT_EQ(as_ticks.exit_code, 3);
  EXPECT_THAT(as_ticks.err,
              HasSubstr("/vendor/driver_states message 1: "
                        "drivers[0].measured_travel: not an integer field"));
  // --out onto one of the config's bags is refused before anything is read.
  const CliResult onto = RunOdocal("import --config=" + ShellQuote(config) +
                                   " --out=" + ShellQuote(dir + "/robot_bag"));
  EXPECT_EQ(onto.exit_code, 2);
  EXPECT_THAT(onto.err, HasSubstr("would overwrite the input"));
  // A positional replaces the config's bags: the robot's bag alone has no
  // mocap.
  const CliResult alone =
      RunOdocal("import " + ShellQuote(dir + "/robot_bag") +
                " --config=" + ShellQuote(config) + " --dry_run");
  EXPECT_EQ(alone.exit_code, 3);
  EXPECT_THAT(alone.err, HasSubstr("0 messages on /mocap/robot/pose"));
  // validate with the config's bags as the dataset.
  std::ofstream(dir + "/calibration.json") << calibrated.out;
  const CliResult validated =
      RunOdocal("validate " + ShellQuote(dir + "/calibration.json") +
                " --config=" + ShellQuote(config));
  EXPECT_EQ(validated.exit_code, 0) << validated.err;
  // batch with the config's bags as its one input, named by the config.
  const std::string jsonl = dir + "/out.jsonl";
  const CliResult batch =
      RunOdocal("batch --methods=refined --jsonl=" + ShellQuote(jsonl) +
                " --config=" + ShellQuote(config));
  EXPECT_EQ(batch.exit_code, 0) << batch.err;
  const nlohmann::json line =
      nlohmann::json::parse(ReadFile(jsonl), nullptr, false);
  ASSERT_FALSE(line.is_discarded());
  EXPECT_EQ(line["input"], config);
  EXPECT_NEAR(line["estimates"]["refined"]["E_b"].get<double>(),
              kTrueEb,
              kFloat32Tolerance);
  // Trajectories: the truth's samples lie 3 ms after the wheels' (the
  // writer's mocap delay) once the 1.38 s are taken off; without the offset
  // they would lie 1.383 s after, 83 ms past a 100 ms sample.
  std::ofstream(config) << head << "experiment: {type: trajectories}\n";
  const std::string trajectories = dir + "/trajectories";
  ASSERT_EQ(RunOdocal("import --config=" + ShellQuote(config) +
                      " --out=" + ShellQuote(trajectories))
                .exit_code,
            0);
  const std::string encoders = ReadFile(trajectories + "/run-01.csv");
  const std::string truth = ReadFile(trajectories + "/run-01-gt.csv");
  const auto first_time = [](const std::string& csv) {
    const size_t row = csv.find('\n') + 1;
    return std::stod(csv.substr(row, csv.find(',', row) - row));
  };
  const double lag_s = first_time(truth) - first_time(encoders);
  // 1e-9 s: the %.17g text of times near 200 s.
  EXPECT_NEAR(std::fmod(lag_s + 1.0, 0.1), 0.003, 1e-9) << lag_s;
}

// float64 travel in one MCAP file given as the BAG argument (the config has
// no bags:): the angles are exact to the 2^20 counts per revolution they are
// stored at (6e-6 rad, a relative 1e-9 of a square's travel), so the
// refinement is exact as for JointState angles (1e-6, import_bag_cli_test).
TEST(ImportRecordingsCli, Float64TravelInOneBagRecoversTheTruth) {
  const std::string dir = MakeTempDir("bag_float64");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=2 --e_b=0.99 "
                      "--e_d=1.006")
                .exit_code,
            0);
  std::string log = dir + "/writer.log";
  ASSERT_TRUE(
      RunShell(kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") +
                   " " + ShellQuote(dataset) + " " +
                   ShellQuote(dir + "/spec.json") + " --wheels=angle64 && " +
                   kNode + " " + ShellQuote(kBagFixtures + "/write_mcap.js") +
                   " " + ShellQuote(dir + "/spec.json") + " " +
                   ShellQuote(dir + "/s.mcap") + " --compression=zstd",
               &log))
      << log;
  std::ofstream(dir + "/import.yaml")
      << "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
         "experiment: {type: umbmark, side_m: 2}\n"
         "wheels: {source: angle, topic: /vendor/driver_states, "
         "left_field: 'drivers[0].measured_travel', "
         "right_field: 'drivers[1].measured_travel'}\n"
      << kMocap;
  const CliResult result =
      RunOdocal("calibrate " + ShellQuote(dir + "/s.mcap") +
                " --config=" + ShellQuote(dir + "/import.yaml") +
                " --methods=refined --json=-");
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << result.out;
  constexpr double kExact = 1e-6;
  EXPECT_NEAR(
      json["estimates"]["refined"]["E_b"].get<double>(), kTrueEb, kExact);
  EXPECT_NEAR(
      json["estimates"]["refined"]["E_d"].get<double>(), kTrueEd, kExact);
}

void ExpectStampsInJson(const CliResult& result, const std::string& path);

TEST(ImportRecordingsCli, BagInfoShowsHeaderStampsBesideLogTimes) {
  // The writer's constants: wheels stamped at START_NS + k 0.1 s and logged
  // 1 ms later; the mocap stamped 3 ms after the wheels on a clock 1.38 s
  // ahead, logged 3 ms after the wheels' log time.
  const std::string dir = MakeTempDir("bag_info_stamps");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=1 --runs_per_direction=1")
                .exit_code,
            0);
  std::string log = dir + "/writer.log";
  ASSERT_TRUE(RunShell(
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
          ShellQuote(dataset) + " " + ShellQuote(dir + "/spec.json") +
          " --truth_clock_s=1.38 && " + kNode + " " +
          ShellQuote(kBagFixtures + "/write_mcap.js") + " " +
          ShellQuote(dir + "/spec.json") + " " + ShellQuote(dir + "/s.mcap") +
          " && " + kPython + " " +
          ShellQuote(kRosFixtures + "/session_spec.py") + " " +
          ShellQuote(dataset) + " " + ShellQuote(dir + "/spec1.json") +
          " --ros1 --truth_clock_s=1.38 && " + kPython + " " +
          ShellQuote(kBagFixtures + "/write_ros1.py") + " " +
          ShellQuote(dir + "/spec1.json") + " " + ShellQuote(dir + "/s.bag"),
      &log))
      << log;
  const CliResult text = RunOdocal("bag-info " + ShellQuote(dir + "/s.mcap"));
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_THAT(text.out,
              HasSubstr("/joint_states\tsensor_msgs/msg/JointState\t"));
  EXPECT_THAT(text.out, HasSubstr("\t1700000000.001\t"));  // Wheel log.
  EXPECT_THAT(text.out, HasSubstr("\t1700000001.383\t"));  // Mocap stamp.
  // std_msgs/String has no header.
  EXPECT_THAT(text.out, HasSubstr("\t-\t-\t-\n"));
  // The same stamps from an MCAP file (CDR) and a ROS 1 bag (Debian's
  // python3-rosbag; a header with seq before the stamp).
  for (const char* bag : {"/s.mcap", "/s.bag"}) {
    SCOPED_TRACE(bag);
    ExpectStampsInJson(RunOdocal("bag-info " + ShellQuote(dir + bag) +
                                 " --json=" + ShellQuote(dir + "/info.json")),
                       dir + "/info.json");
  }
}

// The bag-info JSON of a session_spec.py recording with --truth_clock_s=1.38.
void ExpectStampsInJson(const CliResult& result, const std::string& path) {
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // --json=FILE: the table is printed as well (as calibrate does).
  EXPECT_THAT(result.out, HasSubstr("\nheader stamps: "));
  CliResult json_out;
  json_out.out = ReadFile(path);
  const nlohmann::json json =
      nlohmann::json::parse(json_out.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << json_out.out;
  constexpr int64_t kStart = 1'700'000'000'000'000'000;
  // The writers carry log times as JavaScript numbers (doubles): near
  // 1.7e18 ns they are multiples of 256 ns, so a log time is exact to 128 ns.
  // Header stamps travel as {sec, nanosec} integers and are exact.
  constexpr double kJsLogTimeNs = 128.0;
  bool wheels = false, mocap = false, rosout = false;
  for (const auto& topic : json["topics"]) {
    const std::string name = topic["topic"];
    if (name == "/joint_states") {
      wheels = true;
      EXPECT_EQ(topic["first_stamp_ns"].get<int64_t>(), kStart);
      EXPECT_NEAR(topic["first_log_ns"].get<int64_t>() - kStart,
                  1'000'000,
                  kJsLogTimeNs);
      EXPECT_EQ(topic["stamped_messages"], topic["messages"]);
    } else if (name == "/mocap/robot/pose") {
      mocap = true;
      EXPECT_EQ(topic["first_stamp_ns"].get<int64_t>(),
                kStart + 3'000'000 + 1'380'000'000);
      EXPECT_NEAR(topic["first_log_ns"].get<int64_t>() - kStart,
                  4'000'000,
                  kJsLogTimeNs);
      EXPECT_NEAR(topic["last_stamp_ns"].get<int64_t>() -
                      topic["first_stamp_ns"].get<int64_t>(),
                  topic["last_log_ns"].get<int64_t>() -
                      topic["first_log_ns"].get<int64_t>(),
                  2 * kJsLogTimeNs);
    } else {
      rosout = true;
      EXPECT_FALSE(topic["has_header"].get<bool>());
      EXPECT_FALSE(topic.contains("first_stamp_ns"));
    }
  }
  EXPECT_TRUE(wheels && mocap && rosout) << json_out.out;
}

}  // namespace
}  // namespace odocal::testing
