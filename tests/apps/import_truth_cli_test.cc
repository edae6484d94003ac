// Semantic garbage in a bag must not be calibrated (docs/ros.md, "Ground
// truth checks"): swapped wheel joints, a frozen tracker, a tracker that
// jumps 10 m or loses the body (exactly (0, 0, 0)) during rests, the up axis
// given wrong either way, and a denormal wheelbase. Each is a session that
// `odocal simulate` + tests/ros/fixtures/session_spec.py lay out and
// @mcap/core writes (tests/bag/fixtures/write_mcap.js); odocal must refuse
// it with exit 3 naming the key or the topic, for `import` and `calibrate
// BAG --config` alike, and write nothing.
#include <cstdlib>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

using ::testing::HasSubstr;

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;
const std::string kPython = "/usr/bin/python3";

constexpr char kJoints[] =
    "wheels: {source: joint_state, topic: /joint_states, "
    "left_joint: left_wheel_joint, right_joint: right_wheel_joint}\n";
constexpr char kSwappedJoints[] =
    "wheels: {source: joint_state, topic: /joint_states, "
    "left_joint: right_wheel_joint, right_joint: left_wheel_joint}\n";
constexpr char kMocap[] =
    "ground_truth: {source: pose, topic: /mocap/robot/pose}\n";
constexpr char kMocapYUp[] =
    "ground_truth: {source: pose, topic: /mocap/robot/pose, up_axis: y}\n";
constexpr char kRobot[] =
    "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385, "
    "counts_per_rev: 10000}\n";

// A session of four 2 m squares with E_b = 0.99, E_d = 1.006, written to
// DIR/session.mcap by others' code with 'spec_flags' for session_spec.py.
std::string WriteSession(const std::string& name,
                         const std::string& spec_flags) {
  const std::string dir = MakeTempDir("truth_" + name);
  const std::string dataset = dir + "/simulated";
  EXPECT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=2 --e_b=0.99 "
                      "--e_d=1.006")
                .exit_code,
            0);
  const std::string log = dir + "/writer.log";
  const std::string command =
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
      ShellQuote(dataset) + " " + ShellQuote(dir + "/spec.json") + " " +
      spec_flags + " && " + kNode + " " +
      ShellQuote(kBagFixtures + "/write_mcap.js") + " " +
      ShellQuote(dir + "/spec.json") + " " + ShellQuote(dir + "/session.mcap") +
      " >" + ShellQuote(log) + " 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << command << "\n"
                                             << ReadFile(log);
  return dir;
}

struct Garbage {
  const char* name;
  const char* spec_flags;
  std::string config;     // After experiment:.
  const char* message;    // In the one error line.
  const char* also = "";  // And this.
};

// import --out and calibrate BAG --config both refuse, exit 3, no output.
void ExpectRefused(const Garbage& g, const std::string& robot = kRobot) {
  SCOPED_TRACE(g.name);
  const std::string dir = WriteSession(g.name, g.spec_flags);
  const std::string config = dir + "/import.yaml";
  std::ofstream(config) << robot << "experiment: {type: umbmark, side_m: 2}\n"
                        << g.config;
  const std::string bag =
      ShellQuote(dir + "/session.mcap") + " --config=" + ShellQuote(config);
  const CliResult import =
      RunOdocal("import " + bag + " --out=" + ShellQuote(dir + "/out"));
  EXPECT_EQ(import.exit_code, 3) << import.err;
  EXPECT_THAT(import.err, HasSubstr(g.message));
  EXPECT_THAT(import.err, HasSubstr(g.also));
  EXPECT_FALSE(FileExists(dir + "/out"));
  const CliResult calibrate = RunOdocal(
      "calibrate " + bag + " --json=" + ShellQuote(dir + "/result.json"));
  EXPECT_EQ(calibrate.exit_code, 3) << calibrate.err;
  EXPECT_THAT(calibrate.err, HasSubstr(g.message));
  EXPECT_FALSE(FileExists(dir + "/result.json"));
}

TEST(ImportTruthCli, TheCleanSessionImports) {
  // The checks below must not refuse the session they start from.
  const std::string dir = WriteSession("clean", "");
  const std::string config = dir + "/import.yaml";
  std::ofstream(config) << kRobot << "experiment: {type: umbmark, side_m: 2}\n"
                        << kJoints << kMocap;
  const CliResult import =
      RunOdocal("import " + ShellQuote(dir + "/session.mcap") + " --config=" +
                ShellQuote(config) + " --out=" + ShellQuote(dir + "/out"));
  EXPECT_EQ(import.exit_code, 0) << import.err;
}

TEST(ImportTruthCli, SwappedWheelJointsAreRefused) {
  // Left and right exchanged: the nominal odometry turns each square the
  // other way (the direction then follows it), the mocap does not.
  ExpectRefused({"swapped",
                 "",
                 std::string(kSwappedJoints) + kMocap,
                 "they turn opposite ways; wheels.left_joint and right_joint"});
}

TEST(ImportTruthCli, FrozenMocapIsRefused) {
  ExpectRefused({"frozen",
                 "--mocap_fault=frozen",
                 std::string(kJoints) + kMocap,
                 "the truth is frozen or stale"});
}

TEST(ImportTruthCli, MocapJumpingDuringRestsIsRefused) {
  ExpectRefused({"jump",
                 "--mocap_fault=jump_rests",
                 std::string(kJoints) + kMocap,
                 "ground_truth.topic /mocap/robot/pose: the pose jumps 10."});
}

TEST(ImportTruthCli, MocapLosingTrackIsRefused) {
  // The robot rests near the origin, so the lost poses are only a few cm
  // off: no jump, but exactly (0, 0, 0).
  ExpectRefused({"lost",
                 "--mocap_fault=lost",
                 std::string(kJoints) + kMocap,
                 "is exactly (0, 0, 0) after"});
}

TEST(ImportTruthCli, ABackwardsBodyFrameIsRefused) {
  // The body's x axis points backwards (yaw + pi): turns and distances
  // agree with the wheels, but every straight drives against the heading,
  // and each run's end would be taken in a frame turned by pi.
  ExpectRefused({"backwards",
                 "--mocap_fault=backwards",
                 std::string(kJoints) + kMocap,
                 "the wheels drive against or across the truth's heading "
                 "(cosine -1.00)"});
}

TEST(ImportTruthCli, ZUpDataReadAsYUpIsRefused) {
  ExpectRefused({"z_as_y",
                 "--up=z",
                 std::string(kJoints) + kMocapYUp,
                 "ground_truth.up_axis: y: the pose's y (the up axis) spans"});
}

TEST(ImportTruthCli, YUpDataReadAsZUpIsRefused) {
  ExpectRefused({"y_as_z",
                 "--up=y",
                 std::string(kJoints) + kMocap,
                 "ground_truth.up_axis: z: the pose's z (the up axis) spans"});
}

TEST(ImportTruthCli, DenormalWheelbaseIsRefused) {
  ExpectRefused({"denormal",
                 "",
                 std::string(kJoints) + kMocap,
                 "import.yaml: robot.wheelbase_m: ",
                 "is outside [0.001, 100] m"},
                "robot: {wheel_diameter_m: 0.15, wheelbase_m: 1e-320, "
                "counts_per_rev: 10000}\n");
}

}  // namespace
}  // namespace odocal::testing
