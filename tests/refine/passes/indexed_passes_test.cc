#include "odocal/refine/passes/indexed_passes.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "test_util/increment_logs.h"

namespace odocal::internal {
namespace {

using Jet = ErrorJet;
using testing::JitteredLog;
using testing::RandomLog;

// The independent reference: the template integrated on Jet<3> (autodiff).
Pose2T<Jet> AutodiffPass(const std::vector<CountIncrement>& log,
                         const RobotParams& nominal,
                         const double* errors) {
  return IntegrateIncrements(
      log,
      WheelScalesFromErrors(nominal,
                            Jet(errors[kWheelbaseRatio], kWheelbaseRatio),
                            Jet(errors[kDiameterRatio], kDiameterRatio),
                            Jet(errors[kScale], kScale)));
}

TEST(IntegrateWithJacobian, MatchesTheJetTemplateOnRandomInputs) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> e_b(0.8, 1.25), e_d(0.9, 1.1),
      e_s(0.8, 1.25);
  for (int trial = 0; trial < 40; ++trial) {
    // Up to 2000 samples: past the 256-step (cos, sin) resynchronisation.
    const std::vector<CountIncrement> log = RandomLog(1 + 50 * trial, &rng);
    const double errors[kNumErrorParams] = {e_b(rng), e_d(rng), e_s(rng)};
    const Pose2T<Jet> analytic = IntegrateWithJacobian(log, nominal, errors);
    const Pose2T<Jet> autodiff = AutodiffPass(log, nominal, errors);
    const Pose2T<double> value =
        IntegrateIncrements(log,
                            WheelScalesFromErrors(nominal,
                                                  errors[kWheelbaseRatio],
                                                  errors[kDiameterRatio],
                                                  errors[kScale]));
    // The value runs through the same template steps: equal to the bit.
    EXPECT_EQ(analytic.x_m.a, value.x_m) << trial;
    EXPECT_EQ(analytic.y_m.a, value.y_m) << trial;
    EXPECT_EQ(analytic.yaw_rad.a, value.yaw_rad) << trial;
    // Derivatives: the same quantities by different sums, each rounding
    // ~1e-16 relative per step; 2000 steps of derivatives up to ~1e3 leave
    // ~1e-11 at most, so 1e-10 (relative, absolute below 1).
    constexpr double kDerivativeTolerance = 1e-10;
    const Jet pairs[3][2] = {{analytic.x_m, autodiff.x_m},
                             {analytic.y_m, autodiff.y_m},
                             {analytic.yaw_rad, autodiff.yaw_rad}};
    for (int row = 0; row < 3; ++row) {
      for (int j = 0; j < kNumErrorParams; ++j) {
        const double expected = pairs[row][1].v[j];
        EXPECT_NEAR(pairs[row][0].v[j],
                    expected,
                    kDerivativeTolerance * std::max(1.0, std::abs(expected)))
            << "trial " << trial << " row " << row << " column " << j;
      }
    }
  }
}

TEST(IndexLogs, MapsEverySampleToItsDistinctIncrement) {
  std::mt19937 rng(3);
  const std::vector<IncrementsPtr> logs = {
      std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng)),
      std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng))};
  const IndexedLogs indexed = IndexLogs(logs);
  ASSERT_EQ(indexed.num_logs(), 2u);
  // Both logs draw from the same 2 x 9 x 9 increments.
  EXPECT_LE(indexed.distinct.size(), 2u * 81u);
  for (size_t j = 0; j < logs.size(); ++j) {
    const std::vector<CountIncrement>& log = *logs[j];
    ASSERT_EQ(indexed.begin[j + 1] - indexed.begin[j], log.size());
    for (size_t i = 0; i < log.size(); ++i) {
      const CountIncrement& d =
          indexed.distinct[indexed.of_sample[indexed.begin[j] + i]];
      EXPECT_EQ(d.left, log[i].left);
      EXPECT_EQ(d.right, log[i].right);
    }
  }
  for (size_t a = 0; a < indexed.distinct.size(); ++a) {
    for (size_t b = a + 1; b < indexed.distinct.size(); ++b) {
      EXPECT_FALSE(indexed.distinct[a].left == indexed.distinct[b].left &&
                   indexed.distinct[a].right == indexed.distinct[b].right);
    }
  }
}

TEST(IntegrateWithJacobian, IndexedPassesEqualTheTemplateOnARepetitiveLog) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(4);
  const std::vector<CountIncrement> log = JitteredLog(&rng);
  const double errors[kNumErrorParams] = {0.97, 1.02, 1.01};
  const WheelScales<double> scales = WheelScalesFromErrors(
      nominal, errors[kWheelbaseRatio], errors[kDiameterRatio], errors[kScale]);
  const Pose2T<double> value = IntegrateIncrements(log, scales);
  const Pose2T<Jet> analytic = IntegrateWithJacobian(log, nominal, errors);
  // The table holds what each step would compute: equal to the bit.
  EXPECT_EQ(analytic.x_m.a, value.x_m);
  EXPECT_EQ(analytic.y_m.a, value.y_m);
  EXPECT_EQ(analytic.yaw_rad.a, value.yaw_rad);
  const Pose2T<Jet> autodiff = AutodiffPass(log, nominal, errors);
  // As MatchesTheJetTemplateOnRandomInputs (3000 steps: 1e-10).
  for (int j = 0; j < kNumErrorParams; ++j) {
    EXPECT_NEAR(analytic.x_m.v[j],
                autodiff.x_m.v[j],
                1e-10 * std::max(1.0, std::abs(autodiff.x_m.v[j])));
    EXPECT_NEAR(analytic.y_m.v[j],
                autodiff.y_m.v[j],
                1e-10 * std::max(1.0, std::abs(autodiff.y_m.v[j])));
  }
  // The value-only pass of the grid screen: the same steps, to the bit.
  const auto shared = std::make_shared<const std::vector<CountIncrement>>(log);
  std::vector<Pose2T<double>> poses;
  IntegrateValuesAt(IndexLogs({shared}), nominal, {errors}, &poses);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].x_m, value.x_m);
  EXPECT_EQ(poses[0].y_m, value.y_m);
  EXPECT_EQ(poses[0].yaw_rad, value.yaw_rad);
}

// Both register widths (four lanes only where this CPU has AVX2; kWidest
// is two lanes again elsewhere).
class LaneWidths : public ::testing::TestWithParam<LaneWidth> {};

TEST_P(LaneWidths, LogsInLockstepEqualEachLogsOwnPass) {
  // More logs than lanes, of different lengths (an empty one, and lengths
  // on both sides of the resync interval, 256 steps), so that lanes take
  // new logs mid-pass and resync at different steps of the pass.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(5);
  std::vector<IncrementsPtr> logs;
  for (int n : {700, 1000, 300, 0, 257, 513, 90, 256, 1}) {
    std::vector<CountIncrement> log = JitteredLog(&rng);
    log.resize(size_t(n));
    logs.push_back(std::make_shared<const std::vector<CountIncrement>>(log));
  }
  double errors[kNumErrorParams] = {1.04, 0.95, 0.98};
  std::vector<Pose2T<Jet>> poses;
  IntegrateWithJacobian(IndexLogs(logs), nominal, errors, &poses, GetParam());
  ASSERT_EQ(poses.size(), logs.size());
  // The value-only pass runs the logs in lanes the same way.
  std::vector<Pose2T<double>> values;
  IntegrateValuesAt(IndexLogs(logs), nominal, {errors}, &values, GetParam());
  ASSERT_EQ(values.size(), logs.size());
  for (size_t j = 0; j < logs.size(); ++j) {
    const Pose2T<double> value = IntegrateIncrements(
        *logs[j],
        WheelScalesFromErrors(nominal, errors[0], errors[1], errors[2]));
    EXPECT_EQ(values[j].x_m, value.x_m) << j;
    EXPECT_EQ(values[j].y_m, value.y_m) << j;
    EXPECT_EQ(values[j].yaw_rad, value.yaw_rad) << j;
  }
  for (size_t j = 0; j < logs.size(); ++j) {
    const Pose2T<Jet> alone = IntegrateWithJacobian(*logs[j], nominal, errors);
    for (const auto& [got, want] :
         {std::pair{poses[j].x_m, alone.x_m},
          std::pair{poses[j].y_m, alone.y_m},
          std::pair{poses[j].yaw_rad, alone.yaw_rad}}) {
      EXPECT_EQ(got.a, want.a) << j;
      for (int i = 0; i < kNumErrorParams; ++i) {
        EXPECT_EQ(got.v[i], want.v[i]) << j << " " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(IndexedPasses,
                         LaneWidths,
                         ::testing::Values(LaneWidth::kWidest,
                                           LaneWidth::kTwo));

TEST(IntegrateWithJacobian, MatchesCentralDifferencesOfTheDoublePass) {
  // An independent check of the formulas: central differences of the plain
  // double integration.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(7);
  const std::vector<CountIncrement> log = RandomLog(500, &rng);
  const double errors[kNumErrorParams] = {1.03, 0.97, 1.02};
  const Pose2T<Jet> analytic = IntegrateWithJacobian(log, nominal, errors);
  // Step 1e-6 of parameters ~1: truncation ~ h^2 |f'''| ~ 1e-12 x 1e3, and
  // rounding ~ eps |f| / h ~ 1e-16 x 1e2 / 1e-6 = 1e-8: tolerance 1e-6
  // relative to the derivatives' scale (|d| up to ~1e3).
  constexpr double kStep = 1e-6;
  constexpr double kTolerance = 1e-6;
  for (int j = 0; j < kNumErrorParams; ++j) {
    double plus[kNumErrorParams] = {errors[0], errors[1], errors[2]};
    double minus[kNumErrorParams] = {errors[0], errors[1], errors[2]};
    plus[j] += kStep;
    minus[j] -= kStep;
    const auto at = [&](const double* e) {
      return IntegrateIncrements(
          log, WheelScalesFromErrors(nominal, e[0], e[1], e[2]));
    };
    const Pose2T<double> p = at(plus), m = at(minus);
    const double numeric[3] = {(p.x_m - m.x_m) / (2 * kStep),
                               (p.y_m - m.y_m) / (2 * kStep),
                               (p.yaw_rad - m.yaw_rad) / (2 * kStep)};
    const double derivative[3] = {
        analytic.x_m.v[j], analytic.y_m.v[j], analytic.yaw_rad.v[j]};
    for (int row = 0; row < 3; ++row) {
      EXPECT_NEAR(derivative[row],
                  numeric[row],
                  kTolerance * std::max(1.0, std::abs(numeric[row])))
          << "row " << row << " column " << j;
    }
  }
}

}  // namespace
}  // namespace odocal::internal
