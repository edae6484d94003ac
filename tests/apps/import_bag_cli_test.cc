// Bag in, truth out, through the real binary: `odocal simulate` injects
// E_b and E_d; tests/ros/fixtures/session_spec.py turns the simulated runs
// into one continuous recording (its own kinematics for the true poses);
// others' code writes the bag (@mcap/core, @foxglove/rosmsg2-serialization,
// Python's sqlite3, Debian's python3-rosbag; tests/bag/fixtures/); then
// `odocal import` and `odocal calibrate BAG --config` must recover the
// injected errors. Built only with the bag readers (tests/CMakeLists.txt).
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

constexpr double kTrueEb = 0.99;
constexpr double kTrueEd = 1.006;
// Noise-free runs, exact wheel angles (counts round-trip through radians at
// the simulator's 10000 counts/rev) and exact mocap poses: the refinement
// is exact (CONVENTIONS §8); what is left is Ceres' convergence and the
// %.17g text of the bag values.
constexpr double kRatioTolerance = 1e-6;

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;
const std::string kPython = "/usr/bin/python3";

struct Case {
  const char* name;
  const char* spec_flags;  // session_spec.py
  // Shell line writing $SPEC into $BAG ($DIR is the scratch directory).
  const char* writer;
  const char* config;    // After the common robot/experiment keys.
  double e_b = kTrueEb;  // Injected by odocal simulate.
  double e_d = kTrueEd;
  const char* robot_extra = "";  // More robot keys ("skid_steer: true").
};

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

// The refined E_b, E_d of a calibrate --json=- run.
void ExpectTruth(const CliResult& result,
                 const Case& c,
                 const std::string& what) {
  ASSERT_EQ(result.exit_code, 0) << what << "\n" << result.err;
  const nlohmann::json json = nlohmann::json::parse(result.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << what << "\n" << result.out;
  const auto& refined = json["estimates"]["refined"];
  EXPECT_NEAR(refined["E_b"].get<double>(), c.e_b, kRatioTolerance) << what;
  EXPECT_NEAR(refined["E_d"].get<double>(), c.e_d, kRatioTolerance) << what;
}

void RunCase(const Case& c) {
  SCOPED_TRACE(c.name);
  const std::string dir = MakeTempDir(std::string("bag_") + c.name);
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=2 --e_b=" +
                      std::to_string(c.e_b) + " --e_d=" + std::to_string(c.e_d))
                .exit_code,
            0);
  std::string log = dir + "/writer.log";
  const std::string env =
      "DIR=" + ShellQuote(dir) + " SPEC=" + ShellQuote(dir + "/spec.json") +
      " BAG=" + ShellQuote(dir + "/session") + " NODE=" + ShellQuote(kNode) +
      " PY=" + kPython + " FIX=" + ShellQuote(kBagFixtures) + "; ";
  ASSERT_TRUE(
      RunShell(env + "$PY " + ShellQuote(kRosFixtures + "/session_spec.py") +
                   " " + ShellQuote(dataset) +
                   " \"$SPEC\" --ends=" + ShellQuote(dir + "/ends.csv") + " " +
                   c.spec_flags + " && " + c.writer,
               &log))
      << log;
  const std::string config = dir + "/import.yaml";
  std::ofstream(config)
      << "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, "
         "counts_per_rev: 10000"
      << c.robot_extra << "}\nexperiment: {type: umbmark, side_m: 2}\n"
      << c.config;
  const std::string bag =
      ShellQuote(dir + "/session") + " --config=" + ShellQuote(config);
  const CliResult dry = RunOdocal("import " + bag + " --dry_run");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_THAT(dry.out, HasSubstr("4 runs (0 short motions dropped)"));
  EXPECT_THAT(dry.out, HasSubstr("run-01\tcw\t"));
  EXPECT_THAT(dry.out, HasSubstr("run-04\tccw\t"));
  const std::string imported = dir + "/imported";
  const CliResult import =
      RunOdocal("import " + bag + " --out=" + ShellQuote(imported));
  ASSERT_EQ(import.exit_code, 0) << import.err;
  // A skid-steer dataset carries robot.skid_steer: calibrate widens the
  // E_b bound for it as for the config, without --e_b_max.
  ExpectTruth(RunOdocal("calibrate " + ShellQuote(imported) +
                        " --methods=refined --json=-"),
              c,
              "import, then calibrate the dataset");
  ExpectTruth(RunOdocal("calibrate " + bag + " --methods=refined --json=-"),
              c,
              "calibrate BAG --config");
  // info reads the bag as calibrate does: the summary of the imported
  // dataset, but for the first line (the source path).
  const CliResult bag_info = RunOdocal("info " + bag);
  const CliResult dataset_info = RunOdocal("info " + ShellQuote(imported));
  ASSERT_EQ(bag_info.exit_code, 0) << bag_info.err;
  ASSERT_EQ(dataset_info.exit_code, 0) << dataset_info.err;
  EXPECT_THAT(bag_info.out, HasSubstr("runs     4 (2 cw, 2 ccw)\n"));
  EXPECT_EQ(bag_info.out.substr(bag_info.out.find('\n')),
            dataset_info.out.substr(dataset_info.out.find('\n')));
  EXPECT_THAT(bag_info.err, HasSubstr("run-04\tccw\t"));  // The runs found.
}

TEST(ImportBagCli, McapEachCompressionRecoversTheTruth) {
  for (const char* compression : {"none", "lz4", "zstd"}) {
    const std::string writer =
        std::string("$NODE \"$FIX/write_mcap.js\" ") +
        "\"$SPEC\" \"$BAG\" --compression=" + compression;
    const std::string config = std::string(kJointState) + kMocap;
    RunCase({compression, "", writer.c_str(), config.c_str()});
  }
}

TEST(ImportBagCli, Ros2SqliteBothSchemasAndZstdRecoverTheTruth) {
  const std::string config = std::string(kJointState) +
                             "ground_truth: {source: tf, parent_frame: world, "
                             "child_frame: robot}\n";
  for (const auto& [schema, compression] :
       {std::pair{"humble", "none"}, {"jazzy", "message"}, {"jazzy", "file"}}) {
    const std::string writer =
        std::string("$NODE \"$FIX/write_cdr.js\" \"$SPEC\" \"$DIR/cdr.json\"") +
        (std::string(compression) == "message" ? " --zstd-messages" : "") +
        " && $PY \"$FIX/write_ros2_sqlite.py\" \"$DIR/cdr.json\" \"$BAG\" "
        "--node=\"$NODE\" --schema=" +
        schema + " --compression=" + compression;
    RunCase({compression, "--truth=tf", writer.c_str(), config.c_str()});
  }
}

TEST(ImportBagCli, Ros1EachCompressionRecoversTheTruth) {
  const std::string config = std::string(kJointState) + kMocap;
  for (const char* compression : {"none", "bz2", "lz4"}) {
    const std::string writer =
        std::string("$PY \"$FIX/write_ros1.py\" \"$SPEC\" \"$BAG\" ") +
        "--compression=" + compression;
    RunCase({compression, "--ros1", writer.c_str(), config.c_str()});
  }
}

TEST(ImportBagCli, SixteenBitTicksWithMeasuredEndsRecoverTheTruth) {
  // A wrapping 16-bit counter without header (log time), tape-measured ends,
  // Y-up mocap published beside them (not used: the ends come from the file).
  const std::string config =
      "wheels: {source: ticks, topic: /wheel_ticks, left_field: left_ticks, "
      "right_field: right_ticks, counter_bits: 16, stamp: log}\n"
      "runs: {ends_file: ends.csv}\n";
  RunCase({"ticks16",
           "--wheels=ticks16 --up=y",
           "$NODE \"$FIX/write_mcap.js\" \"$SPEC\" \"$BAG\" --compression=lz4",
           config.c_str()});
}

TEST(ImportBagCli, YUpMocapRecoversTheTruth) {
  const std::string config =
      std::string(kJointState) +
      "ground_truth: {source: pose, topic: /mocap/robot/pose, up_axis: y}\n";
  RunCase({"yup",
           "--up=y",
           "$NODE \"$FIX/write_mcap.js\" \"$SPEC\" \"$BAG\"",
           config.c_str()});
}

TEST(ImportBagCli, SkidSteerConfigWidensTheWheelbaseBound) {
  // E_b = 1.8 lies outside the default box (<= 1.25); skid_steer: true in
  // the config lets calibrate BAG --config reach it.
  Case c{"skid",
         "",
         "$NODE \"$FIX/write_mcap.js\" \"$SPEC\" \"$BAG\"",
         nullptr,
         1.8,
         1.004,
         ", skid_steer: true"};
  const std::string config = std::string(kJointState) + kMocap;
  c.config = config.c_str();
  RunCase(c);
}

TEST(ImportBagCli, ErrorsNameWhatIsMissingAndWhatIsThere) {
  const std::string dir = MakeTempDir("bag_errors");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=1 --runs_per_direction=1")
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
  const std::string head =
      "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
      "experiment: {type: umbmark, side_m: 1}\n";
  struct Bad {
    std::string config, message;
  } cases[] = {
      {std::string(kJointState) + kMocap, ""},
      {std::string("wheels: {source: joint_state, topic: /robot/joint_states, "
                   "left_joint: left_wheel_joint, right_joint: "
                   "right_wheel_joint}\n") +
           kMocap,
       "0 messages on /robot/joint_states; JointState topics in this bag: "
       "/joint_states"},
      {std::string(
           "wheels: {source: joint_state, topic: /joint_states, "
           "left_joint: wheel_left, right_joint: right_wheel_joint}\n") +
           kMocap,
       "/joint_states message 1: no joint 'wheel_left'; joints in the "
       "message: caster, left_wheel_joint, right_wheel_joint"},
      {"wheels: {source: odometry, topic: /joint_states}\n" +
           std::string(kMocap),
       "wheels.topic: /joint_states is sensor_msgs/msg/JointState, not "
       "nav_msgs/Odometry; Odometry topics in this bag: none"},
      {std::string(kJointState) + "ground_truth: {source: tf, parent_frame: "
                                  "map, child_frame: robot}\n",
       "0 messages on /tf, none with map -> robot; transforms there: none"},
  };
  for (const Bad& bad : cases) {
    std::ofstream(dir + "/import.yaml") << head << bad.config;
    const CliResult result =
        RunOdocal("import " + ShellQuote(dir + "/s.mcap") +
                  " --config=" + ShellQuote(dir + "/import.yaml") +
                  " --out=" + ShellQuote(dir + "/out"));
    if (bad.message.empty()) {
      EXPECT_EQ(result.exit_code, 0) << result.err;
      std::system(("rm -r " + ShellQuote(dir + "/out")).c_str());
      continue;
    }
    EXPECT_EQ(result.exit_code, 3) << bad.config;
    EXPECT_THAT(result.err, HasSubstr(bad.message));
    EXPECT_FALSE(FileExists(dir + "/out"));
  }
  const CliResult info = RunOdocal("bag-info " + ShellQuote(dir + "/s.mcap"));
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_THAT(info.out,
              HasSubstr("/joint_states\tsensor_msgs/msg/JointState\t"));
  EXPECT_THAT(info.out, HasSubstr("\twheels (joint_state)\n"));
  EXPECT_THAT(info.out, HasSubstr("\tground truth (pose)\n"));
}

}  // namespace
}  // namespace odocal::testing
