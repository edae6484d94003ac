// The encoder-step checks of CheckPlausibility
// (methods/plausibility_steps.h).
#include <cstdint>
#include <string>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "methods/plausibility_datasets.h"
#include "odocal/dataset.h"
#include "odocal/methods/plausibility.h"

namespace odocal::internal {
namespace {

using plausibility_test::ExpectCalibrateRefuses;
using plausibility_test::NoisySquare;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::SizeIs;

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

// A log that two runs share (as the fleet's runs of one direction do) is
// checked for each: the same finding, each under its own run's name.
TEST(CheckPlausibility, RunsWithTheSameLogAreEachNamed) {
  Dataset dataset = NoisySquare(2.0);
  for (EncoderSample& sample : dataset.runs[0].encoders) {
    sample.left_ticks = Wrap16(sample.left_ticks);
    sample.right_ticks = Wrap16(sample.right_ticks);
  }
  dataset.runs[1].encoders = dataset.runs[0].encoders;
  PlausibilityFindings findings = CheckPlausibility(dataset);
  ASSERT_THAT(findings.fatal, SizeIs(2));
  ASSERT_THAT(findings.fatal[0], ::testing::StartsWith("run cw-01: sample "));
  EXPECT_EQ(
      findings.fatal[1],
      "run cw-02" + findings.fatal[0].substr(std::string("run cw-01").size()));

  dataset = NoisySquare(2.0);
  std::vector<EncoderSample>& log = dataset.runs[3].encoders;
  for (size_t i = 40; i < log.size(); ++i) log[i].left_ticks += 5000;
  dataset.runs[5].encoders = log;
  findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(findings.warnings,
              ElementsAre(HasSubstr("run ccw-01: sample 40 "),
                          HasSubstr("run ccw-03: sample 40 ")));

  // Clean shared logs, and a side 1.3 x too long: every run's path (the
  // shared ones too) is 0.77 x 4 x side_m.
  dataset = NoisySquare(2.0);
  dataset.runs[1].encoders = dataset.runs[2].encoders =
      dataset.runs[0].encoders;
  dataset.side_m = 2.6;
  findings = CheckPlausibility(dataset);
  EXPECT_THAT(findings.fatal, IsEmpty());
  EXPECT_THAT(findings.warnings,
              ElementsAre(HasSubstr("every run's path is outside the E_s box "
                                    "[0.8, 1.25] x 4 x side_m (run cw-01: its "
                                    "encoders drive 8 m, 0.769 x")));
}

}  // namespace
}  // namespace odocal::internal
