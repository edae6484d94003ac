#include "odocal/methods/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "methods/plausibility_datasets.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace odocal::internal {
namespace {

using plausibility_test::ExpectCalibrateRefuses;
using plausibility_test::NoisySquare;
using plausibility_test::TrajectoriesWithGroundTruth;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

constexpr double kPi = 3.14159265358979323846;

// ---- Clean data -------------------------------------------------------------

TEST(CheckPlausibility, CleanSimulatedSquaresGiveNoFinding) {
  for (double side_m : {0.5, 2.0, 4.0}) {
    for (double e_b : {0.95, 1.0, 1.05}) {
      const PlausibilityFindings findings =
          CheckPlausibility(NoisySquare(side_m, e_b));
      EXPECT_THAT(findings.fatal, IsEmpty()) << side_m << " " << e_b;
      EXPECT_THAT(findings.warnings, IsEmpty()) << side_m << " " << e_b;
    }
  }
  const PlausibilityFindings findings =
      CheckPlausibility(TrajectoriesWithGroundTruth());
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(findings.warnings, IsEmpty());
}

TEST(CheckPlausibility, BundledDatasetsGiveNoFinding) {
  const std::string root = ODOCAL_DATASETS_DIR;
  for (const char* name : {"sim-paper-4m",
                           "sim-noisy-2m",
                           "optiodom/square/230620202042",
                           "optiodom/square/230620202317",
                           "optiodom/square/231220200040",
                           "optiodom/circular/231220200121",
                           "optiodom/circular/250620202104",
                           "optiodom/free/020120212354"}) {
    Dataset dataset;
    std::string error;
    ASSERT_TRUE(LoadDataset(root + "/" + name, &dataset, &error)) << error;
    const PlausibilityFindings findings = CheckPlausibility(dataset);
    EXPECT_THAT(findings.fatal, IsEmpty()) << name;
    EXPECT_THAT(findings.warnings, IsEmpty()) << name;
  }
}

// ---- Directions -------------------------------------------------------------

TEST(CheckPlausibility, FlippedLabelIsFatalForThatRun) {
  Dataset dataset = NoisySquare(2.0);
  dataset.runs[1].direction = Direction::kCcw;  // cw-02 drove clockwise.
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("run cw-02 (ccw): its encoders turn -6.28 rad (cw)"));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("against its label: fix its "
                        "direction"));
  ExpectCalibrateRefuses(dataset, "fix its direction");
}

TEST(CheckPlausibility, SwappedColumnsAreNamedOnce) {
  Dataset dataset = NoisySquare(2.0);
  for (DatasetRun& run : dataset.runs) {
    for (EncoderSample& sample : run.encoders) {
      std::swap(sample.left_ticks, sample.right_ticks);
    }
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("every run turns against its direction label"));
  EXPECT_THAT(findings.fatal[0], HasSubstr("columns look swapped"));
  ExpectCalibrateRefuses(dataset, "columns look swapped");
}

TEST(CheckPlausibility, SwappedColumnsAgainstGroundTruthAreFatal) {
  Dataset dataset = TrajectoriesWithGroundTruth();
  for (DatasetRun& run : dataset.runs) {
    for (EncoderSample& sample : run.encoders) {
      std::swap(sample.left_ticks, sample.right_ticks);
    }
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("every run turns against its ground truth"));
  ExpectCalibrateRefuses(dataset, "ground truth is mirrored");
}

// ---- side_m -----------------------------------------------------------------

TEST(CheckPlausibility, SideInTheWrongUnitIsFatal) {
  Dataset dataset = NoisySquare(2.0);
  dataset.side_m = 200.0;  // Centimetres.
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0], HasSubstr("every run contradicts side_m"));
  EXPECT_THAT(findings.fatal[0], HasSubstr("0.01 x the square's 4 x side_m"));
  ExpectCalibrateRefuses(dataset, "check side_m (metres)");
}

TEST(CheckPlausibility, SideSlightlyOffWarnsOnceForAllRunsElsePerRun) {
  Dataset dataset = NoisySquare(2.0);
  dataset.side_m = 2.6;  // The logs drive 8 m: 0.77 x 4 x 2.6 m.
  PlausibilityFindings findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(findings.warnings,
              ElementsAre(HasSubstr("every run's path is outside the E_s box "
                                    "[0.8, 1.25] x 4 x side_m (run cw-01: its "
                                    "encoders drive 8 m, 0.769 x")));
  // One run drives on 2.4 m straight after its square (120 samples of 424
  // counts, 0.02 m): 10.4 m of path, 1.3 x 4 x 2 m.
  dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[0].encoders;
  for (int i = 0; i < 120; ++i) {
    EncoderSample next = log.back();
    next.t_s += 0.1;
    next.left_ticks += 424;
    next.right_ticks += 424;
    log.push_back(next);
  }
  findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(
      findings.warnings,
      ElementsAre(HasSubstr("run cw-01: its encoders drive 10.4 m, 1.3 x")));
}

TEST(CheckPlausibility, AbortedRunIsFatal) {
  Dataset dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[0].encoders;
  // A third of the samples (100 per 2 m side, 15 per turn): the first
  // side, the first turn and part of the second side, a quarter of the
  // turning.
  log.resize(log.size() / 3);
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("run cw-01 (cw): its encoders turn"));
  EXPECT_THAT(findings.fatal[0], HasSubstr("or the run is no square"));
}

TEST(CheckPlausibility, TurningOutsideTheWheelbaseBoxWarnsPerRun) {
  // A nominal wheelbase 1.4 x too short: the encoders turn 1.4 x 2 pi,
  // inside [0.5, 2] but outside the E_b box [0.8, 1.25].
  Dataset dataset = NoisySquare(2.0);
  dataset.robot.wheelbase_m /= 1.4;
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  ASSERT_THAT(findings.warnings, SizeIs(6));
  EXPECT_THAT(findings.warnings[0],
              HasSubstr("run cw-01 (cw): its encoders turn -"));
  for (const std::string& warning : findings.warnings) {
    EXPECT_THAT(warning,
                HasSubstr(" x the 2 pi of a square, outside the E_b box "
                          "[0.8, 1.25]: check robot.wheelbase_m"));
  }
}

TEST(CheckPlausibility, OneRunFarTooLongIsFatalForThatRun) {
  // cw-01 drives 250 samples of 424 counts (0.02 m) straight on and as
  // many back at its end: its heading is unchanged, its path 8 m +
  // 2 x 250 x 424 x 4.71e-5 m = 18 m, 2.25 x 4 x 2 m.
  Dataset dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[0].encoders;
  for (int i = 0; i < 500; ++i) {
    EncoderSample next = log.back();
    next.t_s += 0.1;
    next.left_ticks += i < 250 ? 424 : -424;
    next.right_ticks += i < 250 ? 424 : -424;
    log.push_back(next);
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("run cw-01: its encoders drive 18 m, 2.25 x the "
                        "square's 4 x side_m = 8 m: an aborted run or the "
                        "wrong file"));
}

// ---- Motion and samples -----------------------------------------------------

TEST(CheckPlausibility, FrozenAndTruncatedRunsAreFatal) {
  Dataset frozen = NoisySquare(2.0);
  for (EncoderSample& sample : frozen.runs[1].encoders) {
    sample.left_ticks = sample.right_ticks = 7;
  }
  EXPECT_THAT(CheckPlausibility(frozen).fatal,
              ElementsAre(HasSubstr("run cw-02: neither encoder moves")));
  ExpectCalibrateRefuses(frozen, "a frozen log or the wrong file");

  Dataset one_wheel = NoisySquare(2.0);
  for (EncoderSample& sample : one_wheel.runs[1].encoders) {
    sample.right_ticks = 0;
  }
  EXPECT_THAT(CheckPlausibility(one_wheel).fatal,
              ElementsAre(HasSubstr("the right encoder does not move")));

  Dataset two_samples = NoisySquare(2.0);
  std::vector<EncoderSample>& log = two_samples.runs[2].encoders;
  log = {log.front(), log.back()};
  EXPECT_THAT(CheckPlausibility(two_samples).fatal,
              ElementsAre(HasSubstr("run cw-03: its encoder log has 2 "
                                    "samples; a square")));
}

TEST(CheckPlausibility, TrajectoryRunsWithoutMotionOrWithTwoSamples) {
  Dataset still = TrajectoriesWithGroundTruth();
  DatasetRun& run = still.runs[0];
  for (EncoderSample& sample : run.encoders) sample.left_ticks = 0;
  for (EncoderSample& sample : run.encoders) sample.right_ticks = 0;
  // The ground truth moves: the encoders are wrong.
  EXPECT_THAT(CheckPlausibility(still).fatal,
              ElementsAre(HasSubstr("while its ground truth moves")));
  // Neither moves: a run that adds nothing.
  for (TrajectorySample& sample : run.ground_truth) sample.T_w_b = Pose2();
  const PlausibilityFindings findings = CheckPlausibility(still);
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(findings.warnings,
              ElementsAre(HasSubstr("(nor its ground truth): the run adds "
                                    "nothing")));

  Dataset one_wheel = TrajectoriesWithGroundTruth();
  for (EncoderSample& sample : one_wheel.runs[1].encoders) {
    sample.left_ticks = 3;
  }
  const PlausibilityFindings pivot = CheckPlausibility(one_wheel);
  EXPECT_THAT(pivot.warnings,
              ::testing::Contains(
                  "run cw-02: the left encoder does not move while the other "
                  "counts: a dead encoder, unless the robot pivoted on that "
                  "wheel"));

  Dataset one_sample = TrajectoriesWithGroundTruth();
  one_sample.runs[0].encoders.resize(1);
  EXPECT_THAT(CheckPlausibility(one_sample).fatal,
              ElementsAre("run cw-01: its encoder log has 1 sample; a run "
                          "needs at least 2"));

  Dataset two_samples = TrajectoriesWithGroundTruth();
  std::vector<EncoderSample>& log = two_samples.runs[0].encoders;
  log = {log.front(), log.back()};
  EXPECT_THAT(
      CheckPlausibility(two_samples).warnings,
      ::testing::Contains(HasSubstr("2 samples, so the run is one arc")));
}

// ---- Ground-truth time span -------------------------------------------------

void ShiftGroundTruth(Dataset* dataset, double fraction_of_span) {
  for (DatasetRun& run : dataset->runs) {
    const double span_s =
        run.ground_truth.back().t_s - run.ground_truth.front().t_s;
    for (TrajectorySample& sample : run.ground_truth) {
      sample.t_s += fraction_of_span * span_s;
    }
  }
}

TEST(CheckPlausibility, GroundTruthOnAnotherClockIsFatal) {
  Dataset dataset = TrajectoriesWithGroundTruth();
  ShiftGroundTruth(&dataset, 0.7);  // 30 % overlap.
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(dataset.runs.size()));
  EXPECT_THAT(findings.fatal[0], HasSubstr("covers 30 % of its ground truth"));
  ExpectCalibrateRefuses(dataset, "on different clocks");
}

TEST(CheckPlausibility, GroundTruthPartlyWithoutCountsWarns) {
  Dataset dataset = TrajectoriesWithGroundTruth();
  ShiftGroundTruth(&dataset, 0.2);  // 80 % overlap.
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  ASSERT_THAT(findings.warnings, SizeIs(dataset.runs.size()));
  EXPECT_THAT(findings.warnings[0], HasSubstr("covers 80 %"));
}

// ---- Calibrate and the JSON -------------------------------------------------

TEST(Calibrate, WarningsReachTheResultAndItsJson) {
  Dataset dataset = NoisySquare(2.0);
  dataset.side_m = 2.6;
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  EXPECT_TRUE(result.IsUsable(&error)) << error;
  ASSERT_THAT(result.warnings, SizeIs(1));
  const nlohmann::json json = nlohmann::json::parse(ResultToJson(result));
  ASSERT_TRUE(json.contains("warnings"));
  EXPECT_EQ(json["warnings"].get<std::vector<std::string>>(), result.warnings);

  CalibrationResult clean;
  ASSERT_TRUE(
      Calibrate(NoisySquare(2.0), CalibrationOptions(), &clean, &error));
  EXPECT_FALSE(nlohmann::json::parse(ResultToJson(clean)).contains("warnings"));
}

// ---- The E_b alias of a square (docs/methods.md) ----------------------------

double LargestReturnErrorM(double e_b) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = 2.0;
  options.errors.e_b = e_b;
  options.runs_per_direction = 1;
  Dataset dataset;
  ReturnErrors errors;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  EXPECT_TRUE(ComputeReturnErrors(dataset, &errors, &error)) << error;
  double largest_m = 0.0;
  for (const RunReturnError& run : errors.runs) {
    largest_m = std::max(largest_m, std::hypot(run.x_m, run.y_m));
  }
  return largest_m;
}

TEST(SquareAlias, ARobotTurningTwiceAsFarClosesTheSquareToo) {
  // E_b = 0.5: every commanded 90-degree turn is a 180-degree turn, the
  // robot drives out and back twice and ends where it started, exactly as
  // the perfect robot does; E_b = 0.75 (120-degree turns) does not close.
  // The 1e-3 m bound is the rounding of the commanded counts to integers
  // (half a count of heading per turn, 2.4e-5 m x 4 turns x 2 m).
  constexpr double kClosedTolerance_m = 1e-3;
  EXPECT_LT(LargestReturnErrorM(1.0), kClosedTolerance_m);
  EXPECT_LT(LargestReturnErrorM(0.5), kClosedTolerance_m);
  EXPECT_GT(LargestReturnErrorM(0.75), 1.0);
}

TEST(EncoderHeadingChangeRad, IsTheArcDifferenceOverTheWheelbase) {
  RobotParams robot =
      PaperRobot();  // D = 0.15 m, b = 0.385 m, 10000 counts/rev.
  // The right wheel one revolution ahead: pi 0.15 / 0.385 rad.
  const std::vector<EncoderSample> log = {{0.0, 5, 5}, {1.0, 5, 10005}};
  EXPECT_NEAR(EncoderHeadingChangeRad(robot, log), kPi * 0.15 / 0.385, 1e-12);
}

}  // namespace
}  // namespace odocal::internal
