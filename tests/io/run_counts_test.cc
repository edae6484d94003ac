// Tests of RunCounts: a run's own log, or the commanded square of a
// log-less UMBmark run (CONVENTIONS §7), or a one-line error.
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"

namespace odocal {
namespace {

Dataset SquareDataset() {
  Dataset dataset;
  dataset.type = ExperimentType::kUmbmark;
  dataset.robot = {0.15, 0.15, 0.385, 10000.0};
  dataset.side_m = 2.0;
  dataset.speed_mps = 0.25;
  dataset.dt_s = 0.05;
  return dataset;
}

TEST(RunCounts, ReturnsTheRunsOwnLog) {
  const Dataset dataset = SquareDataset();
  DatasetRun run;
  run.encoders = {{0.0, 0, 0}, {0.1, 3, 4}};
  std::vector<EncoderSample> storage;
  std::string error;
  EXPECT_EQ(RunCounts(dataset, run, &storage, &error), &run.encoders);
  EXPECT_TRUE(storage.empty());
}

// Hand count (CONVENTIONS §7): a straight of 2 m at 0.25 m/s sampled every
// 0.05 s takes ceil(2 / 0.0125) = 160 samples, a quarter turn in place
// ceil((pi/4 * 0.385) / 0.0125) = ceil(24.19) = 25; plus the sample at t = 0.
// The counts of the whole square: 4 sides and 4 quarter turns at
// 10000 / (pi 0.15) counts per metre; a CW square turns right, so in the
// turns the left wheel goes forward and the right one back.
TEST(RunCounts, GivesALoglessUmbmarkRunTheCommandedSquare) {
  const Dataset dataset = SquareDataset();
  DatasetRun run;
  run.id = "cw-01";
  run.direction = Direction::kCw;
  std::vector<EncoderSample> storage;
  std::string error;
  const std::vector<EncoderSample>* counts =
      RunCounts(dataset, run, &storage, &error);
  ASSERT_EQ(counts, &storage) << error;
  EXPECT_EQ(counts->size(), 1u + 4u * (160u + 25u));
  const double counts_per_m = 10000.0 / (M_PI * 0.15);
  const double turns_m = 4.0 * (M_PI / 4.0) * 0.385;
  EXPECT_EQ(counts->front().left_ticks, 0);
  EXPECT_EQ(counts->front().right_ticks, 0);
  EXPECT_EQ(counts->back().left_ticks,
            std::llround((4.0 * 2.0 + turns_m) * counts_per_m));
  EXPECT_EQ(counts->back().right_ticks,
            std::llround((4.0 * 2.0 - turns_m) * counts_per_m));
}

TEST(RunCounts, RefusesARunWithoutLogOrDirection) {
  const Dataset dataset = SquareDataset();
  DatasetRun run;
  run.id = "loop";
  std::vector<EncoderSample> storage;
  std::string error;
  EXPECT_EQ(RunCounts(dataset, run, &storage, &error), nullptr);
  EXPECT_EQ(error, "run loop: no encoder log");
  EXPECT_EQ(RunCounts(dataset, run, &storage, nullptr), nullptr);
}

TEST(RunCounts, RefusesASquareThatCannotBeGenerated) {
  Dataset dataset = SquareDataset();
  dataset.dt_s = std::nan("");
  DatasetRun run;
  run.id = "ccw-01";
  run.direction = Direction::kCcw;
  std::vector<EncoderSample> storage;
  std::string error;
  EXPECT_EQ(RunCounts(dataset, run, &storage, &error), nullptr);
  EXPECT_EQ(error,
            "run ccw-01: no encoder log, and side_m, speed_mps and dt_s are "
            "needed to generate the commanded counts");
  dataset = SquareDataset();
  dataset.side_m = 0.0;
  EXPECT_EQ(RunCounts(dataset, run, &storage, nullptr), nullptr);
}

}  // namespace
}  // namespace odocal
