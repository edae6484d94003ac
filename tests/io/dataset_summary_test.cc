// SummariseDataset against hand-derived sums: straight, turning and
// spinning encoder runs, and relative motions.
#include <cmath>

#include "gtest/gtest.h"
#include "odocal/dataset.h"

namespace odocal {
namespace {

// A few products and sums of numbers near 1: exact up to rounding.
constexpr double kRounding = 1e-12;

TEST(SummariseDataset, SumsEachEncoderRunsSamplesTimeAndPath) {
  Dataset dataset;
  dataset.robot = {0.1, 0.1, 0.5, 1000.0};  // D_L, D_R, b, counts/rev.
  DatasetRun straight;  // Two revolutions of both wheels: 2 pi D.
  straight.direction = Direction::kCw;
  straight.encoders = {{0.0, 0, 0}, {1.0, 1000, 1000}, {3.0, 2000, 2000}};
  DatasetRun spin;  // In place: no path.
  spin.direction = Direction::kCcw;
  spin.encoders = {{0.5, 0, 0}, {2.5, -500, 500}};
  DatasetRun curve;  // Left one revolution, right half: (pi D + pi D / 2) / 2.
  curve.encoders = {{0.0, 0, 0}, {0.25, 1000, 500}};
  DatasetRun empty;  // No log.
  dataset.runs = {straight, spin, curve, empty};
  const DatasetSummary summary = SummariseDataset(dataset);
  EXPECT_EQ(summary.num_cw, 1);
  EXPECT_EQ(summary.num_ccw, 1);
  ASSERT_EQ(summary.runs.size(), 4u);
  EXPECT_EQ(summary.runs[0].samples, 3u);
  EXPECT_EQ(summary.runs[0].duration_s, 3.0);
  EXPECT_NEAR(summary.runs[0].distance_m, 2.0 * M_PI * 0.1, kRounding);
  EXPECT_EQ(summary.runs[1].samples, 2u);
  EXPECT_EQ(summary.runs[1].duration_s, 2.0);
  EXPECT_NEAR(summary.runs[1].distance_m, 0.0, kRounding);
  EXPECT_NEAR(summary.runs[2].distance_m, 0.75 * M_PI * 0.1, kRounding);
  EXPECT_EQ(summary.runs[2].duration_s, 0.25);
  EXPECT_EQ(summary.runs[3].samples, 0u);
  EXPECT_EQ(summary.runs[3].duration_s, 0.0);
  EXPECT_EQ(summary.runs[3].distance_m, 0.0);
  // Encoder runs have no turn or sensor sums.
  EXPECT_EQ(summary.runs[0].turn_rad, 0.0);
  EXPECT_EQ(summary.runs[0].sensor_turn_rad, 0.0);
}

TEST(SummariseDataset, SumsTheIntervalsOfRelativeMotions) {
  Dataset dataset;
  dataset.type = ExperimentType::kRelativeMotions;
  dataset.robot = {0.2, 0.2, 0.4, 2.0 * M_PI};
  DatasetRun run;
  // Wheel rotations (rad) -> arcs 0.1 * theta: (0.2, 0.4) m travels 0.3 m
  // and turns 0.2 / 0.4 = 0.5 rad; (-0.1, -0.1) m travels 0.1 m backwards.
  RelativeMotion forward;
  forward.dt_s = 0.5;
  forward.left_rad = 2.0;
  forward.right_rad = 4.0;
  forward.sensor_motion = {0.3, 0.4, -0.2};  // |(0.3, 0.4)| = 0.5.
  RelativeMotion back;
  back.dt_s = 0.25;
  back.left_rad = -1.0;
  back.right_rad = -1.0;
  back.sensor_motion = {0.0, 0.0, 0.1};
  run.motions = {forward, back};
  dataset.runs = {run};
  const DatasetSummary summary = SummariseDataset(dataset);
  ASSERT_EQ(summary.runs.size(), 1u);
  const RunSummary& r = summary.runs[0];
  EXPECT_EQ(r.samples, 2u);
  EXPECT_NEAR(r.duration_s, 0.75, kRounding);
  EXPECT_NEAR(r.distance_m, 0.4, kRounding);
  EXPECT_NEAR(r.turn_rad, 0.5, kRounding);
  EXPECT_NEAR(r.sensor_distance_m, 0.5, kRounding);
  EXPECT_NEAR(r.sensor_turn_rad, 0.3, kRounding);
  EXPECT_EQ(summary.num_cw + summary.num_ccw, 0);
}

}  // namespace
}  // namespace odocal
