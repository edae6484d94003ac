#include "odocal/methods/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "odocal/calibration.h"
#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/simulation.h"

namespace odocal::internal {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

constexpr double kPi = 3.14159265358979323846;

// The paper's robot on a square with slip and endpoint noise (as
// datasets/sim-noisy-2m): clean data, nothing may be found.
Dataset NoisySquare(double side_m = 4.0,
                    double e_b = 1.01,
                    double e_d = 0.995) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = side_m;
  options.errors = {e_b, e_d, 1.0};
  options.slip_std = 0.002;
  options.endpoint_std_m = 0.05;
  options.runs_per_direction = 3;
  options.seed = 11;
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

// A trajectory dataset: the simulated squares' counts without labels, and
// as ground truth the actual robot's noise-free path from the same counts
// (the simulator's own true robot, ApplyErrors), on the encoders' clock.
Dataset TrajectoriesWithGroundTruth() {
  Dataset dataset = NoisySquare(2.0);
  dataset.type = ExperimentType::kTrajectories;
  const RobotParams actual =
      ApplyErrors(dataset.robot, dataset.truth, dataset.truth_model);
  for (DatasetRun& run : dataset.runs) {
    run.direction = Direction::kNone;
    run.has_end = false;
    const std::vector<Pose2> path = OdometryTrajectory(actual, run.encoders);
    run.ground_truth.clear();
    for (size_t i = 0; i < path.size(); ++i) {
      run.ground_truth.push_back({run.encoders[i].t_s, path[i]});
    }
  }
  return dataset;
}

// Every method is refused with 'finding' in its reason, so `odocal
// calibrate` exits 4 (CalibrationResult::IsUsable).
void ExpectCalibrateRefuses(const Dataset& dataset,
                            const std::string& finding) {
  CalibrationResult result;
  std::string error;
  ASSERT_TRUE(Calibrate(dataset, CalibrationOptions(), &result, &error))
      << error;
  ASSERT_THAT(result.estimates, ::testing::Not(IsEmpty()));
  for (const MethodEstimate& estimate : result.estimates) {
    EXPECT_FALSE(estimate.usable) << estimate.method;
    EXPECT_THAT(estimate.reason, HasSubstr("implausible input: "));
    EXPECT_THAT(estimate.reason, HasSubstr(finding)) << estimate.method;
  }
  std::string reason;
  EXPECT_FALSE(result.IsUsable(&reason));
  EXPECT_THAT(reason, HasSubstr(finding));
}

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

// ---- Encoder steps ----------------------------------------------------------

// What a 16-bit counter reports for 'ticks' (unsigned, wraps at 2^16).
int64_t Wrap16(int64_t ticks) { return ticks & 0xFFFF; }

TEST(CheckPlausibility, CounterWrapWithoutCounterBitsIsFatalAndNamesTheWidth) {
  // 4 m straights of the paper's robot: 85 000 counts per side, so every
  // run wraps a 16-bit counter at least once.
  Dataset dataset = NoisySquare(4.0);
  for (EncoderSample& sample : dataset.runs[0].encoders) {
    sample.left_ticks = Wrap16(sample.left_ticks);
    sample.right_ticks = Wrap16(sample.right_ticks);
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0], HasSubstr("run cw-01: sample "));
  EXPECT_THAT(findings.fatal[0], HasSubstr("faster than 5 m/s"));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("a 16-bit counter wrap; set robot.counter_bits: 16"));
  ExpectCalibrateRefuses(dataset, "16-bit counter wrap");
}

TEST(CheckPlausibility, ImpossibleStepWithCounterBitsSaysTheCounterIsWider) {
  Dataset dataset = NoisySquare(2.0);
  dataset.counter_bits = 32;
  // One row 10^6 counts (47 m) ahead, as a 32-bit unwrap of a wider
  // counter's jump would leave it.
  std::vector<EncoderSample>& log = dataset.runs[1].encoders;
  for (size_t i = log.size() / 2; i < log.size(); ++i) {
    log[i].right_ticks += 1'000'000;
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0], HasSubstr("run cw-02: sample "));
  EXPECT_THAT(findings.fatal[0], HasSubstr("the right wheel steps 1e+06"));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("with robot.counter_bits: 32 the unwrapped step is "
                        "still too large"));
}

TEST(CheckPlausibility, RawCountBeyondCounterBitsWarns) {
  // The counts of a wider counter, declared as 16 bits: the steps are still
  // right (each well below 2^15), so only a warning.
  Dataset dataset = NoisySquare(2.0);
  dataset.counter_bits = 16;
  for (EncoderSample& sample : dataset.runs[2].encoders) {
    sample.left_ticks += 100'000;
    sample.right_ticks += 100'000;
  }
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  ASSERT_THAT(findings.warnings, SizeIs(1));
  EXPECT_THAT(findings.warnings[0],
              HasSubstr("run cw-03: the first count 100000 lies outside the "
                        "range of a 16-bit counter"));
}

TEST(CheckPlausibility, StepFarBeyondTheMedianSpeedWarns) {
  // The paper's robot drives 0.2 m/s (424 counts of 4.7e-5 m per 0.1 s
  // sample); 5000 extra counts in one sample make it 2.6 m/s: below 5 m/s,
  // but 12.8 x the median speed.
  Dataset dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[3].encoders;
  for (size_t i = 40; i < log.size(); ++i) log[i].left_ticks += 5000;
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  ASSERT_THAT(findings.warnings, SizeIs(1));
  EXPECT_THAT(findings.warnings[0], HasSubstr("run ccw-01: sample 40 "));
  EXPECT_THAT(findings.warnings[0], HasSubstr("x the log's median 0.2 m/s"));
}

TEST(CheckPlausibility, TimeThatDoesNotIncreaseIsFatal) {
  // A dataset built in memory (the readers refuse such a log on load).
  Dataset dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[0].encoders;
  log[7].t_s = log[6].t_s;
  EXPECT_THAT(CheckPlausibility(dataset).fatal,
              ElementsAre("run cw-01: sample 7: t_s does not increase; fix "
                          "the log"));
}

TEST(CheckPlausibility, CorruptRowIsFatalWithEveryStepCounted) {
  // One row 10^6 counts (47 m) ahead on the right wheel: the step there
  // and the one back are both far beyond 5 m/s x 0.1 s (10 613 counts),
  // and no power of two explains 10^6 within that: 2^20 = 1 048 576 is
  // 48 576 off.
  Dataset dataset = NoisySquare(2.0);
  dataset.runs[4].encoders[30].right_ticks += 1'000'000;
  const PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(1));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("run ccw-02: sample 30 (t = 3 s): the right wheel "
                        "steps 1e+06 counts (47.1 m) in 0.1 s"));
  EXPECT_THAT(findings.fatal[0],
              HasSubstr("; a counter wrap (set robot.counter_bits) or a "
                        "corrupt row (2 such steps)"));
}

TEST(CheckPlausibility, LongSampleIsAllowedItsOwnPeriod) {
  // Two rows dropped: sample 50 lasts 0.3 s (the median period is 0.1 s).
  // 5 m/s over 0.3 s is 31 833 counts of pi 0.15 / 10^4 m (10 613 over
  // 0.1 s), so a step of 20 000 counts on both wheels (3.1 m/s) is only
  // the median-speed warning, and one of 36 000 (5.7 m/s) is fatal.
  for (const int64_t step_ticks : {20'000, 36'000}) {
    Dataset dataset = NoisySquare(2.0);
    std::vector<EncoderSample>& log = dataset.runs[0].encoders;
    log.erase(log.begin() + 50, log.begin() + 52);
    const int64_t extra_left =
        step_ticks - (log[50].left_ticks - log[49].left_ticks);
    const int64_t extra_right =
        step_ticks - (log[50].right_ticks - log[49].right_ticks);
    for (size_t i = 50; i < log.size(); ++i) {
      log[i].left_ticks += extra_left;
      log[i].right_ticks += extra_right;
    }
    const PlausibilityFindings findings = CheckPlausibility(dataset);
    if (step_ticks == 20'000) {
      EXPECT_THAT(findings.fatal, IsEmpty());
      EXPECT_THAT(findings.warnings,
                  ElementsAre(HasSubstr("run cw-01: sample 50 ")));
    } else {
      ASSERT_THAT(findings.fatal, SizeIs(1));
      EXPECT_THAT(findings.fatal[0],
                  HasSubstr("run cw-01: sample 50 (t = 5.2 s): the left "
                            "wheel steps 3.6e+04 counts (1.7 m) in 0.3 s, "
                            "faster than 5 m/s"));
      EXPECT_THAT(findings.fatal[0], HasSubstr(" (2 such steps)"));
    }
  }
}

TEST(CheckPlausibility, SlowLogWarnsOnlyBeyondTenTimesItsMedianPlusSlack) {
  // A trajectory run creeping one count per wheel per 0.1 s sample but for
  // one sample: the warning's bound is 10 x the median speed (1 count per
  // sample) plus the slack of 2 counts per median period, 12 counts per
  // sample. 11 counts stay within it, 13 do not.
  for (const int64_t jump_ticks : {11, 13}) {
    Dataset dataset;
    dataset.type = ExperimentType::kTrajectories;
    dataset.robot = PaperRobot();
    DatasetRun run;
    run.id = "slow";
    int64_t ticks = 0;
    for (int i = 0; i <= 100; ++i) {
      if (i > 0) ticks += i == 50 ? jump_ticks : 1;
      run.encoders.push_back({0.1 * i, ticks, ticks});
    }
    dataset.runs.push_back(run);
    const PlausibilityFindings findings = CheckPlausibility(dataset);
    EXPECT_THAT(findings.fatal, IsEmpty());
    if (jump_ticks == 11) {
      EXPECT_THAT(findings.warnings, IsEmpty());
    } else {
      EXPECT_THAT(findings.warnings,
                  ElementsAre(HasSubstr("run slow: sample 50 (t = 5 s): a "
                                        "wheel moves at 0.00613 m/s, 13 x "
                                        "the log's median 0.000471 m/s")));
    }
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
