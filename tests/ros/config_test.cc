#include <cmath>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "odocal/ros_import.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::testing::HasSubstr;

constexpr char kJointStateConfig[] = R"(name: jackal-07
robot:
  wheel_diameter_m: 0.2
  wheelbase_m: 0.43
  skid_steer: true
experiment: {type: umbmark, side_m: 3.0}
measurement: {position_std_m: 0.01}
wheels:
  source: joint_state
  topic: /joint_states
  left_joint: front_left_wheel
  right_joint: front_right_wheel
ground_truth:
  source: tf
  parent_frame: world
  child_frame: jackal
  up_axis: y
  stamp: log
runs: {rest_s: 2.0, still_m: 0.001, min_distance_m: 1.0}
)";

bool Load(const std::string& text, ImportConfig* config, std::string* error) {
  const std::string dir = ::odocal::testing::MakeTempDir("ros_config");
  std::ofstream(dir + "/import.yaml") << text;
  return LoadImportConfig(dir + "/import.yaml", config, error);
}

TEST(LoadImportConfig, ReadsEveryKey) {
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(kJointStateConfig, &config, &error)) << error;
  EXPECT_EQ(config.name, "jackal-07");
  EXPECT_EQ(config.robot.wheel_diameter_left_m, 0.2);
  EXPECT_EQ(config.robot.wheel_diameter_right_m, 0.2);
  EXPECT_EQ(config.robot.wheelbase_m, 0.43);
  EXPECT_FALSE(config.has_counts_per_rev);
  EXPECT_EQ(config.robot.counts_per_rev, kDefaultAngleCountsPerRev);
  EXPECT_TRUE(config.skid_steer);
  EXPECT_EQ(config.side_m, 3.0);
  EXPECT_EQ(config.measurement.position_std_m, 0.01);
  EXPECT_EQ(config.wheels.left_joint, "front_left_wheel");
  EXPECT_EQ(config.truth.source, TruthSource::kTf);
  EXPECT_EQ(config.truth.topic, "/tf");  // The default TF topic.
  EXPECT_EQ(config.truth.child_frame, "jackal");
  EXPECT_EQ(config.truth.up_axis, UpAxis::kY);
  EXPECT_EQ(config.truth.stamp, StampSource::kLog);
  EXPECT_EQ(config.runs.rest_s, 2.0);
  EXPECT_EQ(config.runs.min_distance_m, 1.0);
  EXPECT_TRUE(config.IsValid(&error)) << error;
}

TEST(LoadImportConfig, ReadsATickSource) {
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(R"(robot: {wheel_diameter_m: 0.076, wheelbase_m: 0.23,
        counts_per_rev: 2578.33}
experiment: {type: umbmark, side_m: 2}
wheels: {source: ticks, topic: /sensors/core, left_field: left_encoder,
         right_field: right_encoder, counter_bits: 16, stamp: log}
runs: {ends_file: ends.csv}
)",
                   &config,
                   &error))
      << error;
  EXPECT_EQ(config.wheels.source, WheelSource::kTicks);
  EXPECT_EQ(config.wheels.counter_bits, 16);
  EXPECT_EQ(config.wheels.left_field, "left_encoder");
  EXPECT_EQ(config.runs.ends_file, "ends.csv");
  EXPECT_EQ(config.truth.source, TruthSource::kNone);
}

struct BadConfig {
  const char* what;
  std::string from;  // Replaced in kJointStateConfig ...
  std::string to;    // ... by this.
  const char* message;
};

TEST(LoadImportConfig, EachMistakeIsNamedWithItsKeyAndLine) {
  const BadConfig cases[] = {
      {"misspelt key",
       "wheelbase_m",
       "wheel_base_m",
       "robot.wheel_base_m: unknown key (expected one of:"},
      {"no diameter",
       "  wheel_diameter_m: 0.2\n",
       "",
       "robot.wheel_diameter_m: missing (or wheel_diameter_left_m"},
      {"a key the source does not use",
       "  left_joint: front_left_wheel\n",
       "  left_joint: front_left_wheel\n  counter_bits: 16\n",
       "wheels.counter_bits: only with source ticks (line 12)"},
      {"unknown source",
       "source: joint_state",
       "source: joints",
       "wheels.source: expected joint_state | ticks | odometry | angle, got "
       "\"joints\""},
      {"tf without child",
       "  child_frame: jackal\n",
       "",
       "ground_truth.child_frame: missing"},
      {"bad up axis",
       "up_axis: y",
       "up_axis: x",
       "ground_truth.up_axis: expected z | y"},
      {"side on trajectories",
       "type: umbmark",
       "type: trajectories",
       "experiment.side_m: only for type umbmark"},
      {"negative rest",
       "rest_s: 2.0",
       "rest_s: -2",
       "runs.rest_s: must be positive"},
      {"bad skid_steer",
       "skid_steer: true",
       "skid_steer: yes",
       "robot.skid_steer: expected false | true"},
      {"mount not a map",
       "  stamp: log\n",
       "  stamp: log\n  mount: fixed\n",
       "ground_truth.mount: expected estimate or a map {x_m, y_m, yaw_rad}, "
       "got \"fixed\""},
      {"mount without its yaw",
       "  stamp: log\n",
       "  stamp: log\n  mount: {x_m: 0.1, y_m: 0}\n",
       "ground_truth.mount.yaw_rad: missing"},
      {"mount yaw NaN",
       "  stamp: log\n",
       "  stamp: log\n  mount: {x_m: 0.1, y_m: 0, yaw_rad: .nan}\n",
       "ground_truth.mount.yaw_rad:"},
      {"mount yaw in degrees",
       "  stamp: log\n",
       "  stamp: log\n  mount: {x_m: 0.1, y_m: 0, yaw_rad: 142}\n",
       "ground_truth.mount.yaw_rad: expected radians within [-2 pi, 2 pi], "
       "got \"142\""},
      {"mount lever arm in millimetres",
       "  stamp: log\n",
       "  stamp: log\n  mount: {x_m: 100, y_m: 0, yaw_rad: 0}\n",
       "ground_truth.mount.x_m: a lever arm beyond 10 m"},
      {"mount unknown key",
       "  stamp: log\n",
       "  stamp: log\n  mount: {x_m: 0, y_m: 0, yaw_rad: 0, z_m: 1}\n",
       "ground_truth.mount.z_m: unknown key"},
      {"clock offset text",
       "  stamp: log\n",
       "  stamp: log\n  clock_offset_s: soon\n",
       "ground_truth.clock_offset_s: expected estimate or a finite number of "
       "seconds, got \"soon\""},
      {"clock offset infinite",
       "  stamp: log\n",
       "  stamp: log\n  clock_offset_s: .inf\n",
       "ground_truth.clock_offset_s: expected estimate or a finite number"},
      {"clock offset in nanoseconds",
       "  stamp: log\n",
       "  stamp: log\n  clock_offset_s: 1380000000\n",
       "ground_truth.clock_offset_s: beyond a day (86400 s)"},
      {"bags not a list",
       "name: jackal-07\n",
       "name: jackal-07\nbags: session.mcap\n",
       "bags: expected a list of bag paths, got \"session.mcap\""},
      {"bags empty",
       "name: jackal-07\n",
       "name: jackal-07\nbags: []\n",
       "bags: expected a list of bag paths, got an empty list"},
      {"bags with a map",
       "name: jackal-07\n",
       "name: jackal-07\nbags: [a.mcap, {path: b.mcap}]\n",
       "bags[1]: expected a path, got a map"},
      {"angle fields with joint_state",
       "  left_joint: front_left_wheel\n",
       "  left_joint: front_left_wheel\n  left_field: drivers[0].travel\n",
       "wheels.left_field: only with source ticks or angle"},
      {"umbmark without ends",
       "ground_truth:",
       "ground_truth_off:",
       "ground_truth_off: unknown key"},
  };
  for (const BadConfig& c : cases) {
    std::string text = kJointStateConfig;
    const size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.what;
    text.replace(at, c.from.size(), c.to);
    ImportConfig config;
    std::string error;
    EXPECT_FALSE(Load(text, &config, &error)) << c.what;
    EXPECT_THAT(error, HasSubstr(c.message)) << c.what;
    EXPECT_THAT(error, HasSubstr("import.yaml: ")) << c.what;
  }
}

TEST(LoadImportConfig, UmbmarkNeedsGroundTruthOrAnEndsFile) {
  ImportConfig config;
  std::string error;
  EXPECT_FALSE(Load(R"(robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 2}
wheels: {source: odometry, topic: /odom}
)",
                    &config,
                    &error));
  EXPECT_THAT(error, HasSubstr("runs.ends_file: missing: a umbmark session"));
}

TEST(LoadImportConfig, TicksNeedCountsPerRev) {
  ImportConfig config;
  std::string error;
  EXPECT_FALSE(Load(R"(robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 2}
wheels: {source: ticks, topic: /t, left_field: l, right_field: r}
runs: {ends_file: e.csv}
)",
                    &config,
                    &error));
  EXPECT_THAT(error,
              HasSubstr("robot.counts_per_rev: required with wheels.source "
                        "ticks"));
}

TEST(LoadImportConfig, MountAndClockOffsetDefaultToEstimate) {
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(kJointStateConfig, &config, &error)) << error;
  EXPECT_FALSE(config.truth.sensor.mount_fixed);
  EXPECT_FALSE(config.truth.sensor.clock_offset_fixed);
  std::string text = kJointStateConfig;
  text.replace(text.find("  stamp: log\n"),
               13,
               "  stamp: log\n  mount: estimate\n  clock_offset_s: estimate\n");
  ASSERT_TRUE(Load(text, &config, &error)) << error;
  EXPECT_FALSE(config.truth.sensor.mount_fixed);
  EXPECT_FALSE(config.truth.sensor.clock_offset_fixed);
}

TEST(LoadImportConfig, ReadsAFixedMountAndClockOffset) {
  std::string text = kJointStateConfig;
  // 142 degrees as a mocap body is often mounted; -3.5 rad is the same yaw
  // as 2 pi - 3.5 = 2.7832 rad, stored within [-pi, pi).
  text.replace(text.find("  stamp: log\n"),
               13,
               "  stamp: log\n  mount: {x_m: -0.12, y_m: 0.05, yaw_rad: -3.5}\n"
               "  clock_offset_s: -1.38\n");
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(text, &config, &error)) << error;
  const GroundTruthSensor& sensor = config.truth.sensor;
  EXPECT_TRUE(sensor.mount_fixed);
  EXPECT_EQ(sensor.mount.x_m, -0.12);
  EXPECT_EQ(sensor.mount.y_m, 0.05);
  EXPECT_NEAR(sensor.mount.yaw_rad, 2.0 * M_PI - 3.5, 1e-15);
  EXPECT_TRUE(sensor.clock_offset_fixed);
  EXPECT_EQ(sensor.clock_offset_s, -1.38);
}

TEST(LoadImportConfig, ReadsTheRelativeMotionsKeys) {
  const std::string head =
      "robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}\n"
      "wheels: {source: joint_state, topic: /j, left_joint: l, "
      "right_joint: r}\n";
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(head +
                       "experiment: {type: relative_motions}\n"
                       "ground_truth: {source: odometry, topic: /lidar/odom, "
                       "drifts: true, clock_offset_s: 0.7}\n",
                   &config,
                   &error))
      << error;
  EXPECT_EQ(config.type, ExperimentType::kRelativeMotions);
  EXPECT_EQ(config.interval_s, kDefaultMotionInterval_s);
  EXPECT_TRUE(config.truth.drifts);
  EXPECT_EQ(config.truth.source, TruthSource::kOdometry);
  EXPECT_EQ(config.truth.sensor.clock_offset_s, 0.7);
  EXPECT_TRUE(config.gyro.topic.empty());
  EXPECT_TRUE(config.IsValid(&error)) << error;
  ASSERT_TRUE(Load(head +
                       "experiment: {type: relative_motions, interval_s: 1.5}\n"
                       "gyro: {topic: /imu, stamp: log}\n",
                   &config,
                   &error))
      << error;
  EXPECT_EQ(config.interval_s, 1.5);
  EXPECT_EQ(config.gyro.topic, "/imu");
  EXPECT_EQ(config.gyro.stamp, StampSource::kLog);
  EXPECT_FALSE(config.gyro.clock_offset_fixed);
  EXPECT_EQ(config.truth.source, TruthSource::kNone);
  EXPECT_TRUE(config.IsValid(&error)) << error;
  // IsValid holds the same rules for a config built in code.
  config.truth.source = TruthSource::kPoseStamped;
  config.truth.topic = "/pose";
  config.truth.drifts = true;
  EXPECT_FALSE(config.IsValid(&error));
  EXPECT_THAT(error, HasSubstr("not both"));
}

TEST(LoadImportConfig, BagsAreRelativeToTheConfig) {
  const std::string dir = ::odocal::testing::MakeTempDir("ros_config_bags");
  std::string text = kJointStateConfig;
  text = "bags: [wheels/session_0.db3, /data/mocap.mcap]\n" + text;
  std::ofstream(dir + "/import.yaml") << text;
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(LoadImportConfig(dir + "/import.yaml", &config, &error)) << error;
  EXPECT_THAT(config.bags,
              ::testing::ElementsAre(dir + "/wheels/session_0.db3",
                                     "/data/mocap.mcap"));
}

TEST(LoadImportConfig, AngleSourceReadsFieldsWithoutCountsPerRev) {
  ImportConfig config;
  std::string error;
  ASSERT_TRUE(Load(R"(robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: trajectories}
wheels: {source: angle, topic: /drivers, left_field: "drivers[0].measured_travel",
         right_field: "drivers[1].measured_travel"}
ground_truth: {source: pose, topic: /mocap}
)",
                   &config,
                   &error))
      << error;
  EXPECT_EQ(config.wheels.source, WheelSource::kAngle);
  EXPECT_EQ(config.wheels.left_field, "drivers[0].measured_travel");
  EXPECT_EQ(config.wheels.right_field, "drivers[1].measured_travel");
  // The angles are stored at 2^20 counts per revolution.
  EXPECT_EQ(config.robot.counts_per_rev, 1048576.0);
  EXPECT_FALSE(Load(R"(robot: {wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: trajectories}
wheels: {source: angle, topic: /drivers, left_field: a, right_field: b,
         counter_bits: 16}
ground_truth: {source: pose, topic: /mocap}
)",
                    &config,
                    &error));
  EXPECT_THAT(error, HasSubstr("wheels.counter_bits: only with source ticks"));
}

TEST(LoadImportConfig, YamlSyntaxErrorNamesTheLine) {
  ImportConfig config;
  std::string error;
  EXPECT_FALSE(Load("robot: {wheelbase_m: 0.3\nwheels: [", &config, &error));
  EXPECT_THAT(error, HasSubstr("import.yaml:"));
  EXPECT_THAT(error, HasSubstr("YAML syntax error"));
}

// runs.ends_file relative to the config's directory, as docs/ros.md says.
TEST(ImportEndsFilePath, ResolvesARelativePathAgainstTheConfigsDirectory) {
  ImportConfig config;
  config.path = "robots/jackal/import.yaml";
  EXPECT_EQ(ImportEndsFilePath(config), "");  // No ends file.
  config.runs.ends_file = "ends.csv";
  EXPECT_EQ(ImportEndsFilePath(config), "robots/jackal/ends.csv");
  config.runs.ends_file = "../ends/7.csv";
  EXPECT_EQ(ImportEndsFilePath(config), "robots/jackal/../ends/7.csv");
  config.runs.ends_file = "/data/ends.csv";
  EXPECT_EQ(ImportEndsFilePath(config), "/data/ends.csv");
  config.path = "import.yaml";  // In the working directory.
  config.runs.ends_file = "ends.csv";
  EXPECT_EQ(ImportEndsFilePath(config), "ends.csv");
  config.path = "";  // Built in memory: as given.
  EXPECT_EQ(ImportEndsFilePath(config), "ends.csv");
}

}  // namespace
}  // namespace odocal
