// Relative motions through the real binary (docs/ros.md, "Relative
// motions"): `odocal import --dry_run` on a drive with a lidar odometry
// (geometry_msgs/PoseStamped of the sensor on a clock 0.7 s ahead) and two
// gyros (100 Hz and 10 Hz), and each config mistake refused in one line
// with exit 3. The bag is written by others' code: tests/ros/fixtures/
// motions_spec.py lays out the drive and tests/bag/fixtures/write_mcap.js
// (@mcap/core, @foxglove/rosmsg2-serialization) writes it.
#include <algorithm>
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

constexpr char kHead[] =
    "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
    "wheels: {source: joint_state, topic: /joint_states, "
    "left_joint: left_wheel_joint, right_joint: right_wheel_joint}\n";

TEST(ImportMotionsCli, DryRunAndEveryConfigMistake) {
  const std::string dir = MakeTempDir("bag_motions");
  // 20 s of changing turns (wheel rad/s, rad/s, s).
  const std::string drive =
      "4,4,2;3,5,1.5;-2,2,2;5,2,1;2,2,2.5;2.5,-2.5,1.2;4,3,2;1,4,1.6;"
      "5,5,1.4;-1.5,1.5,2.2;3,1,1.8;2,4.5,1";
  const std::string command =
      "/usr/bin/python3 " + ShellQuote(kRosFixtures + "/motions_spec.py") +
      " " + ShellQuote(dir + "/spec.json") +
      " --segments=" + ShellQuote(drive) +
      " --mount=0.1,0.05,-2.5 --lidar=/lidar/pose,pose,10,0.013,0.7"
      " --imu=/imu,100,0.005,0.02,0 --imu=/imu_slow,10,0.005,0,0 && " +
      kNode + " " + ShellQuote(kBagFixtures + "/write_mcap.js") + " " +
      ShellQuote(dir + "/spec.json") + " " + ShellQuote(dir + "/d.mcap") +
      " >" + ShellQuote(dir + "/writer.log") + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadFile(dir + "/writer.log");
  const auto run = [&](const std::string& config) {
    std::ofstream(dir + "/import.yaml") << kHead << config;
    return RunOdocal("import " + ShellQuote(dir + "/d.mcap") + " --config=" +
                     ShellQuote(dir + "/import.yaml") + " --dry_run");
  };
  const CliResult lidar =
      run("experiment: {type: relative_motions}\n"
          "ground_truth: {source: pose, topic: /lidar/pose, drifts: true}\n");
  ASSERT_EQ(lidar.exit_code, 0) << lidar.err;
  EXPECT_THAT(lidar.out, HasSubstr("drifting odometry: /lidar/pose"));
  EXPECT_THAT(lidar.out, HasSubstr("clock offset 0.700"));  // 0.7 +- 1e-4.
  EXPECT_THAT(lidar.out, HasSubstr("(estimated"));
  const CliResult gyro =
      run("experiment: {type: relative_motions, interval_s: 0.5}\n"
          "gyro: {topic: /imu, clock_offset_s: 0}\n");
  ASSERT_EQ(gyro.exit_code, 0) << gyro.err;
  EXPECT_THAT(gyro.out, HasSubstr("gyro: /imu"));
  EXPECT_THAT(gyro.out, HasSubstr("(fixed by the config)"));
  // Each mistake: exit 3, one line naming the key.
  const struct {
    const char* config;
    const char* message;
  } kMistakes[] = {
      {"experiment: {type: relative_motions}\n"
       "ground_truth: {drifts: true}\n",
       "ground_truth.topic: missing"},
      {"experiment: {type: relative_motions}\n"
       "ground_truth: {source: pose, topic: /lidar/pose}\n",
       "ground_truth.drifts: missing"},
      {"experiment: {type: trajectories}\n"
       "ground_truth: {source: pose, topic: /lidar/pose, drifts: true}\n",
       "ground_truth.drifts: only with experiment type relative_motions"},
      {"experiment: {type: relative_motions}\n", "relative_motions needs"},
      {"experiment: {type: relative_motions}\n"
       "ground_truth: {source: pose, topic: /lidar/pose, drifts: true}\n"
       "gyro: {topic: /imu}\n",
       "gyro: give ground_truth (drifts: true) or gyro, not both"},
      {"experiment: {type: relative_motions}\ngyro: {topic: /lidar/pose}\n",
       "gyro.topic: /lidar/pose is geometry_msgs/msg/PoseStamped, not "
       "sensor_msgs/Imu; Imu topics in this bag: /imu, /imu_slow"},
      {"experiment: {type: relative_motions}\ngyro: {topic: /imu_slow}\n",
       "gyro.topic: /imu_slow: a reading every 0.1 s (the median step) is "
       "too slow for intervals of 0.8 s"},
      {"experiment: {type: relative_motions}\n"
       "ground_truth: {source: pose, topic: /lidar/pose, drifts: true}\n"
       "runs: {rest_s: 2}\n",
       "runs: not used by type relative_motions"},
      {"experiment: {type: relative_motions, interval_s: 20}\n"
       "gyro: {topic: /imu}\n",
       "experiment.interval_s: at most 10 s"},
      {"experiment: {type: umbmark, side_m: 2, interval_s: 1}\n"
       "gyro: {topic: /imu}\n",
       "experiment.interval_s: only for type relative_motions"},
      {"experiment: {type: relative_motions}\n"
       "gyro: {topic: /imu, clock_offset_s: soon}\n",
       "gyro.clock_offset_s"},
  };
  for (const auto& mistake : kMistakes) {
    const CliResult refused = run(mistake.config);
    EXPECT_EQ(refused.exit_code, 3) << mistake.config << refused.err;
    EXPECT_THAT(refused.err, HasSubstr(mistake.message)) << mistake.config;
    EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1)
        << refused.err;
    EXPECT_TRUE(refused.out.empty()) << refused.out;
  }
}

}  // namespace
}  // namespace odocal::testing
