// Tests of WriteDataset: what it writes loads back bit for bit, texts of any
// shape included.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;

// Bit-exact comparison of everything WriteDataset writes.
void ExpectSameDataset(const Dataset& expected, const Dataset& actual) {
  EXPECT_EQ(actual.format, "odocal/1");
  EXPECT_EQ(actual.name, expected.name);
  EXPECT_EQ(actual.robot.wheel_diameter_left_m,
            expected.robot.wheel_diameter_left_m);
  EXPECT_EQ(actual.robot.wheel_diameter_right_m,
            expected.robot.wheel_diameter_right_m);
  EXPECT_EQ(actual.robot.wheelbase_m, expected.robot.wheelbase_m);
  EXPECT_EQ(actual.robot.counts_per_rev, expected.robot.counts_per_rev);
  EXPECT_EQ(actual.counter_bits, expected.counter_bits);
  EXPECT_EQ(actual.type, expected.type);
  if (expected.type == ExperimentType::kUmbmark) {
    EXPECT_EQ(actual.side_m, expected.side_m);
    EXPECT_EQ(actual.speed_mps, expected.speed_mps);
    EXPECT_EQ(actual.dt_s, expected.dt_s);
  }
  EXPECT_EQ(actual.has_measurement, expected.has_measurement);
  EXPECT_EQ(actual.measurement.position_std_m,
            expected.measurement.position_std_m);
  EXPECT_EQ(actual.measurement.yaw_std_rad, expected.measurement.yaw_std_rad);
  EXPECT_EQ(actual.has_truth, expected.has_truth);
  if (expected.has_truth) {
    EXPECT_EQ(actual.truth.e_b, expected.truth.e_b);
    EXPECT_EQ(actual.truth.e_d, expected.truth.e_d);
    EXPECT_EQ(actual.truth.e_s, expected.truth.e_s);
    EXPECT_EQ(actual.truth_model, expected.truth_model);
  }
  ASSERT_EQ(actual.runs.size(), expected.runs.size());
  for (size_t i = 0; i < expected.runs.size(); ++i) {
    const DatasetRun& want = expected.runs[i];
    const DatasetRun& got = actual.runs[i];
    SCOPED_TRACE(want.id);
    EXPECT_EQ(got.id, want.id);
    EXPECT_EQ(got.direction, want.direction);
    EXPECT_EQ(got.encoders_commanded, want.encoders_commanded);
    ASSERT_EQ(got.encoders.size(), want.encoders.size());
    for (size_t k = 0; k < want.encoders.size(); ++k) {
      ASSERT_EQ(got.encoders[k].t_s, want.encoders[k].t_s) << k;
      ASSERT_EQ(got.encoders[k].left_ticks, want.encoders[k].left_ticks) << k;
      ASSERT_EQ(got.encoders[k].right_ticks, want.encoders[k].right_ticks) << k;
    }
    ASSERT_EQ(got.ground_truth.size(), want.ground_truth.size());
    for (size_t k = 0; k < want.ground_truth.size(); ++k) {
      ASSERT_EQ(got.ground_truth[k].t_s, want.ground_truth[k].t_s);
      ASSERT_EQ(got.ground_truth[k].T_o_b.x_m, want.ground_truth[k].T_o_b.x_m);
      ASSERT_EQ(got.ground_truth[k].T_o_b.y_m, want.ground_truth[k].T_o_b.y_m);
      ASSERT_EQ(got.ground_truth[k].T_o_b.yaw_rad,
                want.ground_truth[k].T_o_b.yaw_rad);
    }
    EXPECT_EQ(got.has_end, want.has_end);
    EXPECT_EQ(got.has_end_yaw, want.has_end_yaw);
    EXPECT_EQ(got.end.x_m, want.end.x_m);
    EXPECT_EQ(got.end.y_m, want.end.y_m);
    if (want.has_end_yaw) {
      EXPECT_EQ(got.end.yaw_rad, want.end.yaw_rad);
    }
  }
}

TEST(WriteDataset, RoundTripsASimulatedUmbmarkDatasetBitExactly) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 1.5;
  options.runs_per_direction = 2;
  options.errors = {0.993, 1.004, 1.002};
  options.diameter_model = DiameterModel::kRight;
  options.slip_std = 0.01;
  options.endpoint_std_m = 0.02;
  options.yaw_std_rad = 0.003;
  options.seed = 42;
  options.name = "round-trip";
  Dataset simulated;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &simulated, &error)) << error;
  const std::string dir = MakeTempDir("roundtrip") + "/data";
  ASSERT_TRUE(WriteDataset(simulated, dir, &error)) << error;

  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
  ExpectSameDataset(simulated, loaded);
  EXPECT_EQ(loaded.source_path, dir);
  EXPECT_TRUE(loaded.warnings.empty());
}

TEST(WriteDataset, RoundTripsTrajectoriesWithTwoDiametersAndCounterBits) {
  Dataset dataset;
  dataset.name = "loops";
  dataset.type = ExperimentType::kTrajectories;
  dataset.robot = {0.0841, 0.0839, 0.2013, 2796.8};
  dataset.counter_bits = 32;
  dataset.has_measurement = true;
  dataset.measurement = {0.004, 0.002};
  for (int r = 0; r < 2; ++r) {
    DatasetRun run;
    run.id = "loop-0" + std::to_string(r + 1);
    for (int k = 0; k < 50; ++k) {
      const double t_s = 0.05 * k + 1e-3 * r;
      run.encoders.push_back({t_s, 37 * k * k - 5 * k, 41 * k * k + 3 * r});
      run.ground_truth.push_back(
          {t_s, {0.1 * std::sin(0.3 * k), -0.2 * k / 3.0, 0.01 * k * k}});
    }
    dataset.runs.push_back(run);
  }
  const std::string dir = MakeTempDir("roundtrip-traj") + "/data";
  std::string error;
  ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
  ExpectSameDataset(dataset, loaded);
}

// skid_steer and a fixed ground-truth sensor (mount, clock offset) are
// written to dataset.yaml and read back bit for bit; what is not fixed stays
// estimated (no key written).
TEST(WriteDataset, RoundTripsSkidSteerAndTheGroundTruthSensor) {
  Dataset dataset;
  dataset.name = "husky";
  dataset.type = ExperimentType::kTrajectories;
  dataset.robot = {0.33, 0.33, 0.555, 1048576.0};
  dataset.skid_steer = true;
  DatasetRun run;
  run.id = "figure-8";
  run.encoders = {{0.0, 0, 0}, {0.1, 50, 70}, {0.2, 100, 150}};
  run.ground_truth = {{0.0, {0, 0, 0}}, {0.2, {0.01, 0.0, 0.001}}};
  dataset.runs.push_back(run);
  // Mount yaw 142 degrees: a motion-capture body set up at an angle.
  const GroundTruthSensor cases[] = {
      {true, {-0.1, 0.0311, 142.0 * M_PI / 180.0}, true, 1.38},
      {true, {0.2, -0.3, -M_PI}, false, 0.0},
      {false, {}, true, -0.025},
  };
  for (const GroundTruthSensor& sensor : cases) {
    dataset.ground_truth_sensor = sensor;
    const std::string dir = MakeTempDir("roundtrip-sensor") + "/data";
    std::string error;
    ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
    Dataset loaded;
    ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
    EXPECT_TRUE(loaded.skid_steer);
    const GroundTruthSensor& got = loaded.ground_truth_sensor;
    EXPECT_EQ(got.mount_fixed, sensor.mount_fixed);
    EXPECT_EQ(got.mount.x_m, sensor.mount.x_m);
    EXPECT_EQ(got.mount.y_m, sensor.mount.y_m);
    EXPECT_EQ(got.mount.yaw_rad, sensor.mount.yaw_rad);
    EXPECT_EQ(got.clock_offset_fixed, sensor.clock_offset_fixed);
    EXPECT_EQ(got.clock_offset_s, sensor.clock_offset_s);
    const std::string yaml = testing::ReadFile(dir + "/dataset.yaml");
    EXPECT_EQ(yaml.find("mount:") != std::string::npos, sensor.mount_fixed);
    EXPECT_EQ(yaml.find("clock_offset_s:") != std::string::npos,
              sensor.clock_offset_fixed);
  }
  dataset.skid_steer = false;
  dataset.ground_truth_sensor = {};
  const std::string dir = MakeTempDir("roundtrip-sensor") + "/plain";
  std::string error;
  ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  const std::string yaml = testing::ReadFile(dir + "/dataset.yaml");
  EXPECT_EQ(yaml.find("skid_steer"), std::string::npos);
  EXPECT_EQ(yaml.find("ground_truth_sensor"), std::string::npos);
}

// Names and ids are texts whatever they look like: YAML null, a number, a
// quote, a colon, a backslash. Ids that are no plain file name get CSVs named
// run-<index>.
TEST(WriteDataset, WritesTextsThatLookLikeOtherYamlAsTheSameText) {
  Dataset dataset;
  dataset.name = "null";
  dataset.type = ExperimentType::kUmbmark;
  dataset.side_m = 1.0;
  dataset.robot = {0.15, 0.15, 0.385, 10000.0};
  const std::vector<std::string> ids = {
      "~", "123", "a \"b\": c", "back\\slash"};
  for (const std::string& id : ids) {
    DatasetRun run;
    run.id = id;
    run.direction = Direction::kCw;
    run.encoders = {{0.0, 0, 0}, {0.1, 5, 7}};
    run.has_end = true;
    dataset.runs.push_back(run);
  }
  const std::string dir = MakeTempDir("texts") + "/data";
  std::string error;
  ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
  EXPECT_EQ(loaded.name, "null");
  ASSERT_EQ(loaded.runs.size(), ids.size());
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(loaded.runs[i].id, ids[i]);
    EXPECT_EQ(loaded.runs[i].encoders.back().right_ticks, 7);
  }
  EXPECT_TRUE(std::filesystem::exists(dir + "/123.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/run-3.csv"));
}

// A dataset whose directory cannot be made: false, one line naming it, and
// the same with a null error pointer.
TEST(WriteDataset, RefusesADirectoryThatCannotBeMade) {
  const std::string base = MakeTempDir("unmakeable");
  Dataset dataset;
  dataset.runs.push_back({});
  std::string error;
  EXPECT_FALSE(WriteDataset(dataset, base + "/missing/data", &error));
  EXPECT_EQ(error,
            base +
                "/missing/data: cannot create directory: No such file or "
                "directory");
  EXPECT_FALSE(WriteDataset(dataset, base + "/missing/data", nullptr));
  EXPECT_FALSE(std::filesystem::exists(base + "/missing"));
}

TEST(ExperimentTypeName, NamesBothTypesAsTheManifestSpellsThem) {
  EXPECT_STREQ(ExperimentTypeName(ExperimentType::kUmbmark), "umbmark");
  EXPECT_STREQ(ExperimentTypeName(ExperimentType::kTrajectories),
               "trajectories");
}

// A control character in a name would be refused on loading (and could
// forge lines in outputs): WriteDataset refuses it and writes nothing.
TEST(WriteDataset, RefusesControlCharactersInNamesAndIds) {
  Dataset dataset;
  dataset.name = "ok";
  dataset.side_m = 1.0;
  DatasetRun run;
  run.id = "new\nline";
  run.direction = Direction::kCw;
  run.has_end = true;
  dataset.runs.push_back(run);
  const std::string dir = MakeTempDir("control") + "/data";
  std::string error;
  EXPECT_FALSE(WriteDataset(dataset, dir, &error));
  EXPECT_EQ(error,
            dir +
                ": run 0 id contains a control character; names must be "
                "printable");
  EXPECT_FALSE(std::filesystem::exists(dir));
}

}  // namespace
}  // namespace odocal
