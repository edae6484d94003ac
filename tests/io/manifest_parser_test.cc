// Tests of ParseManifest (io/manifest_parser.h), the dataset.yaml walk behind
// LoadDataset: commanded counts for log-less UMBmark runs, counter bits
// handed to the encoder logs, and unknown keys.
#include "odocal/io/manifest_parser.h"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "test_util/cli.h"
#include "test_util/commanded.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::WriteText;

// Parses the dataset.yaml in 'dir', as LoadDataset does.
bool ParseDatasetYaml(const std::string& dir,
                      Dataset* dataset,
                      std::string* error) {
  const std::string manifest = dir + "/dataset.yaml";
  return internal::ParseManifest(
      testing::ReadFile(manifest), dir, manifest, dataset, error);
}

// A UMBmark run without 'encoders' executed the commanded square: its counts
// are regenerated with the dataset's speed and sample period.
TEST(ParseManifest, UmbmarkRunWithoutEncodersGetsTheCommandedCounts) {
  const std::string dir = MakeTempDir("commanded");
  WriteText(dir + "/dataset.yaml", R"(format: odocal/1
robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 2.0, speed_mps: 0.25, dt_s: 0.05}
runs:
  - {id: cw-01, direction: cw, end: {x_m: 0.01, y_m: -0.02}}
  - {id: ccw-01, direction: ccw, end: {x_m: 0.03, y_m: 0.04, yaw_rad: 0.1}}
)");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDatasetYaml(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  EXPECT_EQ(dataset.name,
            dataset.source_path.substr(dataset.source_path.rfind('/') + 1));
  for (const DatasetRun& run : dataset.runs) {
    SCOPED_TRACE(run.id);
    EXPECT_TRUE(run.encoders_commanded);
    const auto expected =
        testing::CommandedCounts(dataset.robot, 2.0, run.direction, 0.25, 0.05);
    ASSERT_EQ(run.encoders.size(), expected.size());
    // Hand count (CONVENTIONS §7): a straight lasts ceil(2 / (0.25 * 0.05))
    // = 160 samples, a turn ceil((pi/4 * 0.385) / 0.0125) = 25; plus t = 0.
    EXPECT_EQ(run.encoders.size(), 1u + 4u * (160u + 25u));
    // Final counts: 4 sides and 4 quarter turns, in counts per metre
    // 10000 / (pi 0.15); a CW square turns right, so the left wheel goes
    // forward in the turns.
    const double counts_per_m = 10000.0 / (M_PI * 0.15);
    const double turns_m = 4.0 * M_PI / 4.0 * 0.385;
    const double sign = run.direction == Direction::kCw ? 1.0 : -1.0;
    EXPECT_EQ(run.encoders.back().left_ticks,
              std::llround((8.0 + sign * turns_m) * counts_per_m));
    EXPECT_EQ(run.encoders.back().right_ticks,
              std::llround((8.0 - sign * turns_m) * counts_per_m));
    for (size_t k = 0; k < expected.size(); ++k) {
      ASSERT_EQ(run.encoders[k].left_ticks, expected[k].left_ticks);
      ASSERT_EQ(run.encoders[k].right_ticks, expected[k].right_ticks);
      ASSERT_EQ(run.encoders[k].t_s, expected[k].t_s);
    }
  }
  EXPECT_FALSE(dataset.runs[0].has_end_yaw);
  EXPECT_TRUE(dataset.runs[1].has_end_yaw);
  EXPECT_EQ(dataset.runs[1].end.yaw_rad, 0.1);
}

TEST(ParseManifest, CommandedCountsDefaultToTheSimulatorsSpeedAndPeriod) {
  const std::string dir = MakeTempDir("commanded-default");
  WriteText(dir + "/dataset.yaml", R"(format: odocal/1
robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 1.0}
runs: [{id: a, direction: ccw, end: {x_m: 0, y_m: 0}}]
)");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDatasetYaml(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.speed_mps, 0.2);
  EXPECT_EQ(dataset.dt_s, 0.1);
  // ceil(1 / 0.02) = 50 samples per side, ceil(0.30238 / 0.02) = 16 per turn.
  EXPECT_EQ(dataset.runs[0].encoders.size(), 1u + 4u * (50u + 16u));
}

// The manifest's counter_bits reach the encoder log: a 16-bit left counter
// that wraps forward past 65535, a right one backward through zero.
TEST(ParseManifest, UnwrapsCountersOfCounterBits) {
  const std::string dir = MakeTempDir("wrap");
  WriteText(dir + "/dataset.yaml", R"(format: odocal/1
robot: {counts_per_rev: 1000, wheel_diameter_m: 0.1, wheelbase_m: 0.3,
        counter_bits: 16}
experiment: {type: umbmark, side_m: 1.0}
runs: [{id: a, direction: cw, encoders: a.csv, end: {x_m: 0, y_m: 0}}]
)");
  WriteText(dir + "/a.csv",
            "t_s,left_ticks,right_ticks\n0,65530,5\n0.1,4,65526\n");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDatasetYaml(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.counter_bits, 16);
  ASSERT_EQ(dataset.runs[0].encoders.size(), 2u);
  EXPECT_EQ(dataset.runs[0].encoders[1].left_ticks, 65540);  // 65530 + 10.
  EXPECT_EQ(dataset.runs[0].encoders[1].right_ticks, -10);   // 5 - 15.
}

TEST(ParseManifest, WarnsAboutUnknownTopLevelKeysAndRefusesThemInsideBlocks) {
  const std::string dir = MakeTempDir("unknown");
  const std::string body =
      R"(robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 1.0}
runs: [{id: a, direction: cw, end: {x_m: 0, y_m: 0}}]
)";
  WriteText(dir + "/dataset.yaml",
            "format: odocal/1\nnotes: taken on the lab floor\n" + body);
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(ParseDatasetYaml(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.warnings.size(), 1u);
  EXPECT_NE(dataset.warnings[0].find("dataset.yaml: notes: unknown key"),
            std::string::npos)
      << dataset.warnings[0];
}

TEST(ParseManifest, NamesTheFileTheKeyAndTheLine) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(internal::ParseManifest(
      "format: odocal/1\nrobot: {counts_per_rev: 10000, wheel_diameter_m: "
      "0.15,\n        wheelbase_m: -1}\n",
      "/data",
      "d.yaml",
      &dataset,
      &error));
  EXPECT_EQ(error,
            "d.yaml: robot.wheelbase_m: must be positive, got \"-1\" (line 3)");
  // Positive but no robot: a denormal wheelbase (a corrupt file).
  EXPECT_FALSE(internal::ParseManifest(
      "format: odocal/1\nrobot: {counts_per_rev: 10000, wheel_diameter_m: "
      "0.15,\n        wheelbase_m: 1e-320}\n",
      "/data",
      "d.yaml",
      &dataset,
      &error));
  EXPECT_EQ(error.rfind("d.yaml: robot.wheelbase_m: ", 0), 0u) << error;
  EXPECT_NE(error.find("is outside [0.001, 100] m"), std::string::npos)
      << error;
  EXPECT_NE(error.find("(line 3)"), std::string::npos) << error;
  EXPECT_FALSE(internal::ParseManifest(
      "format: [", "/data", "d.yaml", &dataset, &error));
  EXPECT_EQ(error.rfind("d.yaml:1: YAML syntax error: ", 0), 0u) << error;
}

// skid_steer and ground_truth_sensor: "estimate" is the default; a bad value
// is one line naming the key and its line.
TEST(ParseManifest, ReadsSkidSteerAndTheGroundTruthSensor) {
  const std::string head =
      "format: odocal/1\n"
      "robot: {counts_per_rev: 4096, wheel_diameter_m: 0.33, "
      "wheelbase_m: 0.555, skid_steer: true}\n"
      "experiment: {type: umbmark, side_m: 1}\n";
  const std::string runs =
      "runs: [{id: a, direction: cw, end: {x_m: 0, y_m: 0}}]\n";
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(internal::ParseManifest(
      head + "ground_truth_sensor: {mount: estimate, clock_offset_s: 2.5}\n" +
          runs,
      "/data",
      "d.yaml",
      &dataset,
      &error))
      << error;
  EXPECT_TRUE(dataset.skid_steer);
  EXPECT_FALSE(dataset.ground_truth_sensor.mount_fixed);
  EXPECT_TRUE(dataset.ground_truth_sensor.clock_offset_fixed);
  EXPECT_EQ(dataset.ground_truth_sensor.clock_offset_s, 2.5);
  // A yaw of 3 pi / 2 written as such is the mount at -pi / 2.
  ASSERT_TRUE(internal::ParseManifest(
      head +
          "ground_truth_sensor:\n  mount: {x_m: 0.1, y_m: 0, yaw_rad: "
          "4.71238898038469}\n" +
          runs,
      "/data",
      "d.yaml",
      &dataset,
      &error))
      << error;
  EXPECT_TRUE(dataset.ground_truth_sensor.mount_fixed);
  EXPECT_NEAR(dataset.ground_truth_sensor.mount.yaw_rad, -M_PI / 2, 1e-14);
  EXPECT_FALSE(dataset.ground_truth_sensor.clock_offset_fixed);
  const std::pair<std::string, std::string> bad[] = {
      {"ground_truth_sensor: {clock_offset_s: .nan}\n",
       "d.yaml: ground_truth_sensor.clock_offset_s: expected estimate or a "
       "finite number of seconds, got \".nan\" (line 4)"},
      {"ground_truth_sensor: {mount: {x_m: 0, y_m: 0}}\n",
       "d.yaml: ground_truth_sensor.mount.yaw_rad: missing (line 4)"},
      {"ground_truth_sensor: {offset_s: 1}\n",
       "d.yaml: ground_truth_sensor.offset_s: unknown key"},
      {"ground_truth_sensor: fixed\n",
       "d.yaml: ground_truth_sensor: expected a map, got \"fixed\" (line 4)"},
  };
  for (const auto& [text, message] : bad) {
    EXPECT_FALSE(internal::ParseManifest(
        head + text + runs, "/data", "d.yaml", &dataset, &error));
    EXPECT_EQ(error.substr(0, message.size()), message) << text;
  }
  EXPECT_FALSE(internal::ParseManifest(
      "format: odocal/1\n"
      "robot: {counts_per_rev: 4096, wheel_diameter_m: 0.33, "
      "wheelbase_m: 0.555, skid_steer: 1}\n",
      "/data",
      "d.yaml",
      &dataset,
      &error));
  EXPECT_EQ(error,
            "d.yaml: robot.skid_steer: expected true or false, got \"1\" "
            "(line 2)");
}

}  // namespace
}  // namespace odocal
