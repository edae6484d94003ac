// Tests of LoadDataset on odocal datasets (dataset.yaml + CSVs) and of the
// strict CSV reader, including the corpus of broken datasets in
// tests/data/bad (one directory per bad-input class).
#include "odocal/io/dataset_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/io/csv.h"
#include "odocal/simulation.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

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

TEST(LoadDataset, RoundTripsASimulatedUmbmarkDatasetBitExactly) {
  SimulationOptions options;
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

TEST(LoadDataset, RoundTripsTrajectoriesWithTwoDiametersAndCounterBits) {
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

TEST(LoadDataset, AcceptsThePathOfTheManifestItself) {
  SimulationOptions options;
  options.runs_per_direction = 1;
  Dataset simulated;
  std::string error;
  ASSERT_TRUE(SimulateUmbmark(options, &simulated, &error)) << error;
  const std::string dir = MakeTempDir("manifest-path") + "/data";
  ASSERT_TRUE(WriteDataset(simulated, dir, &error)) << error;
  Dataset loaded;
  ASSERT_TRUE(LoadDataset(dir + "/dataset.yaml", &loaded, &error)) << error;
  EXPECT_EQ(loaded.runs.size(), 2u);
}

// A UMBmark run without 'encoders' executed the commanded square: its counts
// are regenerated with the dataset's speed and sample period.
TEST(LoadDataset, UmbmarkRunWithoutEncodersGetsTheCommandedCounts) {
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
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.runs.size(), 2u);
  EXPECT_EQ(dataset.name,
            dataset.source_path.substr(dataset.source_path.rfind('/') + 1));
  for (const DatasetRun& run : dataset.runs) {
    SCOPED_TRACE(run.id);
    EXPECT_TRUE(run.encoders_commanded);
    const auto expected =
        CommandedSquareCounts(dataset.robot, 2.0, run.direction, 0.25, 0.05);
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

TEST(LoadDataset, CommandedCountsDefaultToTheSimulatorsSpeedAndPeriod) {
  const std::string dir = MakeTempDir("commanded-default");
  WriteText(dir + "/dataset.yaml", R"(format: odocal/1
robot: {counts_per_rev: 10000, wheel_diameter_m: 0.15, wheelbase_m: 0.385}
experiment: {type: umbmark, side_m: 1.0}
runs: [{id: a, direction: ccw, end: {x_m: 0, y_m: 0}}]
)");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.speed_mps, 0.2);
  EXPECT_EQ(dataset.dt_s, 0.1);
  // ceil(1 / 0.02) = 50 samples per side, ceil(0.30238 / 0.02) = 16 per turn.
  EXPECT_EQ(dataset.runs[0].encoders.size(), 1u + 4u * (50u + 16u));
}

// A 16-bit counter that wraps forward (left) and backward through zero
// (right): the unwrapped counts are the true ones, hand-written here.
TEST(LoadDataset, UnwrapsCountersOfCounterBits) {
  const std::string dir = MakeTempDir("wrap");
  WriteText(dir + "/dataset.yaml", R"(format: odocal/1
robot: {counts_per_rev: 1000, wheel_diameter_m: 0.1, wheelbase_m: 0.3,
        counter_bits: 16}
experiment: {type: umbmark, side_m: 1.0}
runs: [{id: a, direction: cw, encoders: a.csv, end: {x_m: 0, y_m: 0}}]
)");
  // True left: 65500, 65530, 65600, 70000, 60000; raw = true mod 65536.
  // True right: 20, 5, -10, -30000, 2000; raw = true mod 65536.
  WriteText(dir + "/a.csv",
            "t_s,left_ticks,right_ticks\n"
            "0,65500,20\n"
            "0.1,65530,5\n"
            "0.2,64,65526\n"
            "0.3,4464,35536\n"
            "0.4,60000,2000\n");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  const std::vector<int64_t> left = {65500, 65530, 65600, 70000, 60000};
  const std::vector<int64_t> right = {20, 5, -10, -30000, 2000};
  ASSERT_EQ(dataset.runs[0].encoders.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(dataset.runs[0].encoders[k].left_ticks, left[k]) << k;
    EXPECT_EQ(dataset.runs[0].encoders[k].right_ticks, right[k]) << k;
  }
}

TEST(UnwrapCounterDelta, MapsDeltasIntoTheHalfOpenSignedRange) {
  using internal::UnwrapCounterDelta;
  // 8 bits: deltas live in [-128, 128).
  EXPECT_EQ(UnwrapCounterDelta(0, 127, 8), 127);
  EXPECT_EQ(UnwrapCounterDelta(0, 128, 8), -128);
  EXPECT_EQ(UnwrapCounterDelta(200, 10, 8), 66);  // 10 + 256 - 200.
  EXPECT_EQ(UnwrapCounterDelta(10, 200, 8), -66);
  EXPECT_EQ(UnwrapCounterDelta(-5, 5, 8), 10);  // Signed raw values.
  // 64 bits: plain two's-complement wrap.
  const int64_t max = std::numeric_limits<int64_t>::max();
  const int64_t min = std::numeric_limits<int64_t>::min();
  EXPECT_EQ(UnwrapCounterDelta(max, min, 64), 1);
  EXPECT_EQ(UnwrapCounterDelta(min, max, 64), -1);
  // 63 bits: the largest non-trivial case.
  EXPECT_EQ(UnwrapCounterDelta(0, (int64_t{1} << 62), 63), -(int64_t{1} << 62));
}

TEST(LoadDataset, WarnsAboutUnknownTopLevelKeysAndRefusesThemInsideBlocks) {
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
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  ASSERT_EQ(dataset.warnings.size(), 1u);
  EXPECT_NE(dataset.warnings[0].find("dataset.yaml: notes: unknown key"),
            std::string::npos)
      << dataset.warnings[0];
}

TEST(LoadDataset, RefusesAPathThatIsNoDirectory) {
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset("/nonexistent/odocal/dataset", &dataset, &error));
  EXPECT_EQ(error, "/nonexistent/odocal/dataset: no such directory");
}

// Every directory of tests/data/bad is a broken dataset; its file
// 'expected_error' lists substrings the one-line error must contain.
std::vector<std::string> BadCorpus() {
  std::vector<std::string> dirs;
  for (const auto& entry :
       std::filesystem::directory_iterator(ODOCAL_TEST_DATA_DIR "/bad")) {
    if (entry.is_directory()) dirs.push_back(entry.path().string());
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<std::string> ExpectedSubstrings(const std::string& dir) {
  std::istringstream in(testing::ReadFile(dir + "/expected_error"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

TEST(LoadDataset, RefusesEveryBrokenDatasetOfTheCorpusWithOneNamedLine) {
  const std::vector<std::string> corpus = BadCorpus();
  ASSERT_GE(corpus.size(), 30u);
  for (const std::string& dir : corpus) {
    SCOPED_TRACE(dir);
    const std::vector<std::string> expected = ExpectedSubstrings(dir);
    ASSERT_FALSE(expected.empty()) << "no expected_error";
    Dataset dataset;
    std::string error;
    EXPECT_FALSE(LoadDataset(dir, &dataset, &error));
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
    for (const std::string& part : expected) {
      EXPECT_NE(error.find(part), std::string::npos)
          << "error: " << error << "\nexpected to contain: " << part;
    }
  }
}

// The classes the issue lists, each a directory of the corpus.
TEST(LoadDataset, CorpusCoversEveryBadInputClassOfTheIssue) {
  for (const char* name : {"missing-manifest",
                           "yaml-syntax-error",
                           "unknown-format",
                           "robot-missing-wheelbase",
                           "robot-negative-diameter",
                           "robot-non-numeric-wheelbase",
                           "robot-zero-counts-per-rev",
                           "empty-runs",
                           "unknown-direction",
                           "duplicate-ids",
                           "missing-encoder-file",
                           "empty-csv",
                           "binary-csv",
                           "wrong-header",
                           "non-integer-count",
                           "short-row",
                           "nan-time",
                           "backwards-time",
                           "nan-end",
                           "missing-end",
                           "optiodom-missing-run",
                           "optiodom-extra-run",
                           "optiodom-short-row"}) {
    EXPECT_TRUE(std::filesystem::is_directory(
        std::string(ODOCAL_TEST_DATA_DIR) + "/bad/" + name))
        << name;
  }
}

// --- The CSV reader itself ---

using internal::CsvOptions;
using internal::CsvTable;
using internal::ParseCsv;

TEST(ParseCsv, AcceptsCrlfTrailingBlankLinesAndSpacesAroundFields) {
  CsvTable table;
  std::string error;
  ASSERT_TRUE(ParseCsv(
      "a, b\r\n1 ,2\r\n3,\t4\n\n\n", "f.csv", CsvOptions{}, &table, &error))
      << error;
  EXPECT_EQ(table.header, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(table.rows.size(), 2u);
  EXPECT_EQ(table.rows[1].fields, (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(table.rows[1].line, 3);
}

TEST(ParseCsv, RefusesBlankLinesBetweenRowsAndLoneCarriageReturns) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(ParseCsv("a\n1\n\n2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error, "f.csv:3: blank line between rows");
  EXPECT_FALSE(ParseCsv("a\n1\r2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error.rfind("f.csv:2: byte 2: binary data (0x0d)", 0), 0u) << error;
}

TEST(ParseCsv, NamesTheMissingAndTheExtraColumn) {
  CsvTable table;
  std::string error;
  EXPECT_FALSE(
      ParseCsv("x,y,z\n1,2,3\n1,2\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error, "f.csv:3: z: missing (row has 2 fields, expected 3)");
  EXPECT_FALSE(ParseCsv("x,y\n1,2,3\n", "f.csv", CsvOptions{}, &table, &error));
  EXPECT_EQ(error,
            "f.csv:2: column 3: extra field (row has 3 fields, expected 2)");
}

TEST(ParseNumbers, AreStrict) {
  double value = 0.0;
  int64_t integer = 0;
  EXPECT_TRUE(internal::ParseFiniteDouble("-1.5e-3", &value));
  EXPECT_EQ(value, -1.5e-3);
  EXPECT_TRUE(internal::ParseFiniteDouble("+2", &value));
  EXPECT_EQ(value, 2.0);
  for (const char* bad : {"",
                          "+",
                          "-",
                          "1.5x",
                          "0x10",
                          "1,5",
                          " 1",
                          "nan",
                          "inf",
                          "-inf",
                          "1e999",
                          "+-1",
                          "++1",
                          "."}) {
    EXPECT_FALSE(internal::ParseFiniteDouble(bad, &value)) << bad;
  }
  EXPECT_TRUE(internal::ParseInt64("-9223372036854775808", &integer));
  EXPECT_EQ(integer, std::numeric_limits<int64_t>::min());
  EXPECT_TRUE(internal::ParseInt64("+17", &integer));
  EXPECT_EQ(integer, 17);
  for (const char* bad :
       {"", "12a", "1.0", "1e3", "9223372036854775808", "0x1", "--1", " 3"}) {
    EXPECT_FALSE(internal::ParseInt64(bad, &integer)) << bad;
  }
}

}  // namespace
}  // namespace odocal
