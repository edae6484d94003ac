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
       "wheels.source: expected joint_state | ticks | odometry, got "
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

TEST(LoadImportConfig, YamlSyntaxErrorNamesTheLine) {
  ImportConfig config;
  std::string error;
  EXPECT_FALSE(Load("robot: {wheelbase_m: 0.3\nwheels: [", &config, &error));
  EXPECT_THAT(error, HasSubstr("import.yaml:"));
  EXPECT_THAT(error, HasSubstr("YAML syntax error"));
}

}  // namespace
}  // namespace odocal
