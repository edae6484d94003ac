// Tests of WriteDataset: what it writes loads back bit for bit, texts of any
// shape included.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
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
      ASSERT_EQ(got.ground_truth[k].T_w_b.x_m, want.ground_truth[k].T_w_b.x_m);
      ASSERT_EQ(got.ground_truth[k].T_w_b.y_m, want.ground_truth[k].T_w_b.y_m);
      ASSERT_EQ(got.ground_truth[k].T_w_b.yaw_rad,
                want.ground_truth[k].T_w_b.yaw_rad);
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

// The numbers of a manifest, by key: "key: value" lines and the entries of
// "{x_m: a, y_m: b}" maps, in file order.
std::vector<std::pair<std::string, std::string>> ManifestNumbers(
    const std::string& yaml) {
  std::vector<std::pair<std::string, std::string>> numbers;
  std::string text = yaml;
  for (char& c : text) {
    if (c == '{' || c == '}' || c == ',') c = '\n';
  }
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(line.find_first_not_of(" -"),
                                        colon - line.find_first_not_of(" -"));
    const std::string value = line.substr(colon + 2);
    if (!value.empty() && (std::isdigit(static_cast<unsigned char>(value[0])) ||
                           value[0] == '-')) {
      numbers.emplace_back(key, value);
    }
  }
  return numbers;
}

// Issue 29: the numbers people read are the shortest that read back. The
// expected texts are the decimal literals the values were made from (the
// shortest text of a literal's double is the literal itself when it has at
// most 15 significant digits); "1.0e-07" keeps a point so that YAML 1.1
// readers (PyYAML) see a float.
TEST(WriteDataset, WritesTheShortestNumbersThatReadBack) {
  SimulationOptions options;
  options.nominal = {0.15, 0.15, 0.385, 10000.0};
  options.side_m = 4.0;
  options.speed_mps = 0.2;
  options.dt_s = 0.1;
  options.runs_per_direction = 1;
  options.errors = {0.99, 1.006, 1.0};
  options.endpoint_std_m = 1e-7;
  options.seed = 3;
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  dataset.measurement.position_std_m = 1e-7;
  const std::string dir = MakeTempDir("shortest") + "/data";
  ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
  const std::string yaml = testing::ReadFile(dir + "/dataset.yaml");
  for (const char* line : {"\n  counts_per_rev: 10000\n",
                           "\n  wheel_diameter_m: 0.15\n",
                           "\n  wheelbase_m: 0.385\n",
                           "\n  side_m: 4\n",
                           "\n  speed_mps: 0.2\n",
                           "\n  dt_s: 0.1\n",
                           "\n  position_std_m: 1.0e-07\n",
                           "{E_b: 0.99, E_d: 1.006, diameter_model: avg}"}) {
    EXPECT_NE(yaml.find(line), std::string::npos) << line << " in\n" << yaml;
  }
}

// Every number of simulated manifests with awkward values (0.1 + 0.2,
// thirds, 1e-9 offsets, tiny and huge stds) reads back to the same double,
// and no shorter decimal would: printf's rounding to one significant digit
// fewer reads back to another double (an independent check of "shortest").
TEST(WriteDataset, EveryManifestNumberIsTheShortestThatReadsBackBitForBit) {
  std::mt19937_64 random(29);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int numbers_checked = 0;
  for (int k = 0; k < 24; ++k) {
    SimulationOptions options;
    const double diameter_m =
        k % 3 == 0 ? 0.1 + 0.2 : 0.05 + 0.1 * unit(random);
    options.nominal = {diameter_m,
                       diameter_m,
                       0.2 + unit(random) / 3.0,
                       k % 2 == 0 ? 4096.0 : 2000.0 + k};
    options.side_m = k % 4 == 0 ? 2.1 : 1.0 + 3.0 * unit(random);
    options.speed_mps = k % 5 == 0 ? 0.35 : 0.1 + 0.3 * unit(random);
    options.dt_s = k % 2 == 0 ? 0.1 : 0.05 + 0.1 * unit(random);
    options.runs_per_direction = 1;
    options.errors = {1.0 + 1e-9 * k, 1.0 / 3.0 + 0.5, 1.0};
    options.diameter_model =
        k % 2 ? DiameterModel::kRight : DiameterModel::kAvg;
    options.endpoint_std_m = std::pow(10.0, -9.0 + k % 10);
    options.yaw_std_rad = k % 3 == 1 ? 1e-12 * (k + 1) : -1.0;
    options.seed = static_cast<uint64_t>(k + 1);
    Dataset dataset;
    std::string error;
    ASSERT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
    const std::string dir = MakeTempDir("shortest-sweep") + "/data";
    ASSERT_TRUE(WriteDataset(dataset, dir, &error)) << error;
    Dataset loaded;
    ASSERT_TRUE(LoadDataset(dir, &loaded, &error)) << error;
    ExpectSameDataset(dataset, loaded);
    for (const auto& [key, text] :
         ManifestNumbers(testing::ReadFile(dir + "/dataset.yaml"))) {
      SCOPED_TRACE(key + ": " + text);
      const double value = std::strtod(text.c_str(), nullptr);
      // The significant digits: leading and trailing zeros do not count
      // ("0.0120" and "1.0e-07" hold 2 and 1).
      std::string mantissa;
      for (char c : text.substr(0, text.find('e'))) {
        if (std::isdigit(static_cast<unsigned char>(c))) mantissa += c;
      }
      const size_t first = mantissa.find_first_not_of('0');
      mantissa = first == std::string::npos
                     ? ""
                     : mantissa.substr(
                           first, mantissa.find_last_not_of('0') + 1 - first);
      const int digits = static_cast<int>(mantissa.size());
      EXPECT_LE(digits, 17);
      if (digits > 1) {
        char shorter[512];  // %g of any double fits.
        std::snprintf(shorter, sizeof(shorter), "%.*g", digits - 1, value);
        EXPECT_NE(std::strtod(shorter, nullptr), value) << shorter;
      }
      ++numbers_checked;
    }
  }
  // Robot 3, experiment 3, ends 2 x 2 runs, truth 2, stds: well over 200.
  EXPECT_GT(numbers_checked, 200);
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
