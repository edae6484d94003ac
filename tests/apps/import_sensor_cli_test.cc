// The ground truth as a robot records it, through the real binary and no
// flags: two recordings of one drive (the wheels' float32 travel in a
// rosbag2 sqlite3 recording, the motion capture in an MCAP file whose header
// clock runs 1.383 s ahead), the tracked body's x axis pointing backwards
// (a mount yaw of pi), read as trajectories with the mount and the clock
// left to the refinement (docs/refinement.md, "Sensor mount and clock").
// Every bag is written by others' code (tests/bag/fixtures/) from
// tests/ros/fixtures/session_spec.py, which computes the true poses with
// its own kinematics.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "test_util/cli.h"

namespace odocal::testing {
namespace {

const std::string kBagFixtures = ODOCAL_BAG_FIXTURES_DIR;
const std::string kRosFixtures = ODOCAL_ROS_FIXTURES_DIR;
const std::string kNode = ODOCAL_NODE;
const std::string kPython = "/usr/bin/python3";

TEST(ImportSensorCli, ABackwardsBodyOnItsOwnClockIsEstimatedNotRefused) {
  const std::string dir = MakeTempDir("bag_sensor");
  const std::string dataset = dir + "/simulated";
  ASSERT_EQ(RunOdocal("simulate --out=" + ShellQuote(dataset) +
                      " --side_m=2 --runs_per_direction=3 --e_b=0.99 "
                      "--e_d=1.006 --slip_std=0.002")
                .exit_code,
            0);
  const std::string fix = ShellQuote(kBagFixtures);
  const std::string command =
      kPython + " " + ShellQuote(kRosFixtures + "/session_spec.py") + " " +
      ShellQuote(dataset) + " " + ShellQuote(dir + "/wheels.json") +
      " --wheels=angle32 --mocap_fault=backwards --truth_out=" +
      ShellQuote(dir + "/mocap.json") + " --truth_clock_s=1.38 && " + kNode +
      " " + fix + "/write_cdr.js " + ShellQuote(dir + "/wheels.json") + " " +
      ShellQuote(dir + "/cdr.json") + " && " + kPython + " " + fix +
      "/write_ros2_sqlite.py " + ShellQuote(dir + "/cdr.json") + " " +
      ShellQuote(dir + "/robot_bag") + " --node=" + ShellQuote(kNode) +
      " --schema=jazzy && " + kNode + " " + fix + "/write_mcap.js " +
      ShellQuote(dir + "/mocap.json") + " " + ShellQuote(dir + "/mocap.mcap") +
      " >" + ShellQuote(dir + "/writer.log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadFile(dir + "/writer.log");
  const std::string config = dir + "/import.yaml";
  std::ofstream(config)
      << "bags: [robot_bag, mocap.mcap]\n"
         "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
         "experiment: {type: trajectories}\n"
         "wheels: {source: angle, topic: /vendor/driver_states, "
         "left_field: 'drivers[0].measured_travel', "
         "right_field: 'drivers[1].measured_travel'}\n"
         "ground_truth: {source: pose, topic: /mocap/robot/pose}\n";
  // Closed squares, one rest-to-rest segment each: the closed form sees the
  // yaw (179.9 deg) but no lever arm (a closed loop has t = 0, R = I), so
  // the mount the data need is not determined: refused, no parameter file.
  const std::string params = dir + "/params.yaml";
  const CliResult refused =
      RunOdocal("calibrate --config=" + ShellQuote(config) +
                " --methods=refined --ros_params=" + ShellQuote(params));
  EXPECT_EQ(refused.exit_code, 4) << refused.err;
  EXPECT_NE(refused.err.find("sensor mount is needed"), std::string::npos)
      << refused.err;
  EXPECT_TRUE(ReadFile(params).empty()) << "a parameter file was written";
  // Segments of 1 m cut each square at its corners' turns, which see the
  // lever arm: the mount and the clock are estimated, and the errors with
  // them.
  const CliResult cli =
      RunOdocal("calibrate --config=" + ShellQuote(config) +
                " --methods=refined --segment_distance_m=1 --json=-");
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  const nlohmann::json json = nlohmann::json::parse(cli.out, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << cli.out;
  const nlohmann::json& refined = json["estimates"]["refined"];
  ASSERT_TRUE(refined["usable"].get<bool>()) << refined;
  // Within 4 std (as the other CLI tests: a 1-in-15000 chance if the std
  // is right; seeded, so deterministic).
  EXPECT_NEAR(
      refined["E_b"].get<double>(), 0.99, 4 * refined["E_b_std"].get<double>());
  EXPECT_NEAR(refined["E_d"].get<double>(),
              1.006,
              4 * refined["E_d_std"].get<double>());
  ASSERT_TRUE(refined["sensor_mount"].is_object()) << refined;
  const double yaw = refined["sensor_mount"]["yaw_rad"].get<double>();
  EXPECT_NEAR(std::abs(std::remainder(yaw - M_PI, 2.0 * M_PI)),
              0.0,
              4 * refined["sensor_mount"]["yaw_rad_std"].get<double>())
      << yaw;
  // The clock: session_spec.py stamps the pose of wheel time t at
  // t + 3 ms + 1.38 s, so the offset of the same instant is 1.383 s.
  // Estimated with its std, or (where the fit hardly depends on it) the
  // yaw rates' coarse value on a 20 ms grid refined by a parabola: within
  // one grid step.
  const double offset_s = refined["clock_offset_s"].get<double>();
  const double tolerance_s =
      refined.contains("clock_offset_s_std")
          ? 4 * refined["clock_offset_s_std"].get<double>()
          : 0.02;
  EXPECT_NEAR(offset_s, 1.383, tolerance_s) << refined;
}

}  // namespace
}  // namespace odocal::testing
