// Tests of the OptiOdom recording reader: hand-made recordings with known
// counts and poses, and every bundled real recording against truths computed
// here from the raw files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "io/test_files.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "test_util/cli.h"

namespace odocal {
namespace {

using ::odocal::testing::MakeTempDir;
using ::odocal::testing::WriteText;

std::string Metadata(const std::string& n,
                     const std::string& l,
                     const std::string& di = "0.085,0.083") {
  return "type,diff,,\nngear,43.7,,\nencRes,64,,\nLi,0.2,,\nDi," + di +
         ",\nThi,,,\nN," + n + ",,\nL," + l +
         ",,\nimarkers,4,3,\n"
         "gt_ti,1,2,\n";
}

// A tiny square (side 1 m) as ground truth, clockwise or counter-clockwise,
// with per-row right/left count increments.
std::string SquareRun(bool clockwise) {
  const double s = clockwise ? -1.0 : 1.0;
  std::ostringstream run;
  run << "0,0,0,0,0,0\n"
      << "0.05,1,0,0,30,10\n"
      << "0.1,1," << s << "," << s * 1.57 << ",-7,25\n"
      << "0.15,0," << s << "," << s * 3.14 << ",12,12\n"
      << "0.2,0.01," << 0.02 * s << "," << s * 6.2 << ",3,-4\n";
  return run.str();
}

// Builds <root>/<parent>/<id>/ with N runs: the first half CW.
std::string MakeRecording(const std::string& parent,
                          const std::string& n,
                          const std::string& l) {
  const std::string dir = MakeTempDir("optiodom") + "/" + parent + "/7777";
  std::filesystem::create_directories(dir);
  WriteText(dir + "/7777_metadata.csv", Metadata(n, l));
  const int runs = std::stoi(n);
  for (int i = 1; i <= runs; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/7777_run-%02d.csv", i);
    WriteText(dir + name, SquareRun(i <= runs / 2));
  }
  return dir;
}

TEST(LoadOptiOdom, ReadsRightBeforeLeftAndMakesIncrementsCumulative) {
  const std::string dir = MakeRecording("square", "2", "1.0");
  Dataset dataset;
  std::string error;
  ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
  EXPECT_EQ(dataset.format, "optiodom");
  EXPECT_EQ(dataset.name, "7777");
  EXPECT_EQ(dataset.type, ExperimentType::kUmbmark);
  EXPECT_EQ(dataset.side_m, 1.0);
  // Di lists D_R first.
  EXPECT_EQ(dataset.robot.wheel_diameter_right_m, 0.085);
  EXPECT_EQ(dataset.robot.wheel_diameter_left_m, 0.083);
  EXPECT_EQ(dataset.robot.wheelbase_m, 0.2);
  EXPECT_DOUBLE_EQ(dataset.robot.counts_per_rev, 2796.8);  // 43.7 * 64.
  ASSERT_EQ(dataset.runs.size(), 2u);
  const DatasetRun& cw = dataset.runs[0];
  EXPECT_EQ(cw.id, "run-01");
  EXPECT_EQ(cw.direction, Direction::kCw);
  EXPECT_EQ(dataset.runs[1].direction, Direction::kCcw);
  // Right increments 0, 30, -7, 12, 3; left 0, 10, 25, 12, -4.
  const std::vector<int64_t> right = {0, 30, 23, 35, 38};
  const std::vector<int64_t> left = {0, 10, 35, 47, 43};
  const std::vector<double> times_s = {0, 0.05, 0.1, 0.15, 0.2};
  ASSERT_EQ(cw.encoders.size(), 5u);
  for (size_t k = 0; k < 5; ++k) {
    EXPECT_EQ(cw.encoders[k].right_ticks, right[k]) << k;
    EXPECT_EQ(cw.encoders[k].left_ticks, left[k]) << k;
    EXPECT_EQ(cw.encoders[k].t_s, times_s[k]) << k;
  }
  ASSERT_EQ(cw.ground_truth.size(), 5u);
  EXPECT_EQ(cw.ground_truth[2].T_w_b.y_m, -1.0);
  EXPECT_TRUE(cw.has_end);
  EXPECT_TRUE(cw.has_end_yaw);
  EXPECT_EQ(cw.end.x_m, 0.01);
  EXPECT_EQ(cw.end.y_m, -0.02);
  EXPECT_EQ(cw.end.yaw_rad, -6.2);
}

TEST(LoadOptiOdom, ClassifiesByParentDirectoryThenBySideAndEvenRunCount) {
  struct Case {
    const char* parent;
    const char* n;
    const char* l;
    ExperimentType type;
  } cases[] = {
      {"square", "4", "0.75", ExperimentType::kUmbmark},
      {"circular", "4", "0.85", ExperimentType::kTrajectories},
      {"free", "2", "1", ExperimentType::kTrajectories},
      {"elsewhere", "4", "0.75", ExperimentType::kUmbmark},
      {"elsewhere", "4", "", ExperimentType::kTrajectories},
      {"elsewhere", "3", "0.75", ExperimentType::kTrajectories},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(c.parent) + " N=" + c.n + " L=" + c.l);
    const std::string dir = MakeRecording(c.parent, c.n, c.l);
    Dataset dataset;
    std::string error;
    ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
    EXPECT_EQ(dataset.type, c.type);
    for (const DatasetRun& run : dataset.runs) {
      EXPECT_EQ(run.ground_truth.size(), 5u);
      EXPECT_EQ(run.has_end, c.type == ExperimentType::kUmbmark);
      if (c.type == ExperimentType::kTrajectories) {
        EXPECT_EQ(run.direction, Direction::kNone);
      }
    }
  }
}

TEST(LoadOptiOdom, RefusesASquareRecordingWithoutItsSide) {
  const std::string dir = MakeRecording("square", "2", "");
  Dataset dataset;
  std::string error;
  EXPECT_FALSE(LoadDataset(dir, &dataset, &error));
  EXPECT_NE(error.find("7777_metadata.csv: L: missing"), std::string::npos)
      << error;
}

// --- Every bundled real recording, against truths read here from the raw
// files: samples = rows, distance within 10 % of the ground-truth path. ---

struct RawRun {
  size_t rows = 0;
  double gt_path_m = 0.0;
  double last_t_s = 0.0;
};

RawRun ReadRawRun(const std::string& path) {
  RawRun raw;
  std::ifstream in(path);
  double x_prev = 0.0;
  double y_prev = 0.0;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::vector<double> values;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, ',');) {
      values.push_back(std::stod(field));
    }
    if (values.size() != 6) ADD_FAILURE() << path << ": " << line;
    if (raw.rows > 0) {
      raw.gt_path_m += std::hypot(values[1] - x_prev, values[2] - y_prev);
    }
    x_prev = values[1];
    y_prev = values[2];
    raw.last_t_s = values[0];
    ++raw.rows;
  }
  return raw;
}

std::vector<std::string> BundledRecordings() {
  std::vector<std::string> dirs;
  for (const char* kind : {"square", "circular", "free"}) {
    for (const auto& entry : std::filesystem::directory_iterator(
             std::string(ODOCAL_DATASETS_DIR) + "/optiodom/" + kind)) {
      dirs.push_back(entry.path().string());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

std::vector<std::string> RunFiles(const std::string& dir) {
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find("_run-") != std::string::npos) {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The nominal odometry distance differs from the mocap path length by the
// (unknown, few-percent) wheel scale error and by mocap jitter; the issue
// bounds the difference at 10 %.
constexpr double kDistanceRelativeTolerance = 0.10;

TEST(LoadOptiOdom, SummarisesEveryBundledRecordingRight) {
  const std::vector<std::string> recordings = BundledRecordings();
  ASSERT_EQ(recordings.size(), 6u);
  for (const std::string& dir : recordings) {
    SCOPED_TRACE(dir);
    Dataset dataset;
    std::string error;
    ASSERT_TRUE(LoadDataset(dir, &dataset, &error)) << error;
    const bool square = dir.find("/square/") != std::string::npos;
    EXPECT_EQ(
        dataset.type,
        square ? ExperimentType::kUmbmark : ExperimentType::kTrajectories);
    EXPECT_DOUBLE_EQ(dataset.robot.counts_per_rev, 43.7 * 64.0);
    EXPECT_EQ(dataset.robot.wheelbase_m, 0.2);
    EXPECT_EQ(dataset.robot.wheel_diameter_left_m, 0.084);
    const std::vector<std::string> files = RunFiles(dir);
    ASSERT_EQ(dataset.runs.size(), files.size());
    for (size_t i = 0; i < files.size(); ++i) {
      SCOPED_TRACE(files[i]);
      const RawRun raw = ReadRawRun(files[i]);
      const DatasetRun& run = dataset.runs[i];
      EXPECT_EQ(run.encoders.size(), raw.rows);
      EXPECT_EQ(run.ground_truth.size(), raw.rows);
      EXPECT_EQ(run.encoders.back().t_s, raw.last_t_s);
      const double distance_m =
          OdometryPathLengthM(dataset.robot, run.encoders);
      EXPECT_NEAR(distance_m,
                  raw.gt_path_m,
                  kDistanceRelativeTolerance * raw.gt_path_m);
      if (square) {
        EXPECT_EQ(run.direction,
                  i < files.size() / 2 ? Direction::kCw : Direction::kCcw);
      }
    }
  }
}

}  // namespace
}  // namespace odocal
