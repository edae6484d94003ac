#include "odocal/refine/segment_predictions.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace odocal::internal {
namespace {

using Jet = SegmentPrediction::Jet;

// Random logs of every kind of sample: straights, arcs, turns in place,
// reversals, samples below the sinc Taylor threshold, standstills.
std::vector<CountIncrement> RandomLog(int num_samples, std::mt19937* rng) {
  std::uniform_real_distribution<double> counts(-3000.0, 3000.0);
  std::uniform_int_distribution<int> kind(0, 4);
  std::uniform_int_distribution<int> jitter(-1, 1);
  std::vector<CountIncrement> log;
  for (int i = 0; i < num_samples; ++i) {
    const double c = std::round(counts(*rng));
    switch (kind(*rng)) {
      case 0:  // Straight with +-1 count of jitter per wheel.
        log.push_back({c + jitter(*rng), c + jitter(*rng)});
        break;
      case 1:  // Turn in place.
        log.push_back({-c, c});
        break;
      case 2:  // Half-turn 1e-6 rad: sinc's Taylor branch.
        log.push_back({c, c + 1.0});
        break;
      case 3:  // Standstill.
        log.push_back({0.0, 0.0});
        break;
      default:  // Any arc.
        log.push_back({c, std::round(counts(*rng))});
    }
  }
  return log;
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
    const Pose2T<Jet> autodiff = IntegrateIncrements(
        log,
        WheelScalesFromErrors(nominal,
                              Jet(errors[kWheelbaseRatio], kWheelbaseRatio),
                              Jet(errors[kDiameterRatio], kDiameterRatio),
                              Jet(errors[kScale], kScale)));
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

// A log of a constant speed with +-1 count of reading jitter: increments
// of 420..428 counts, so at most 9 x 9 distinct ones among 3000 samples,
// and a turn in place; the solves' indexed passes read each one's step
// quantities from a table.
std::vector<CountIncrement> JitteredLog(std::mt19937* rng) {
  std::uniform_int_distribution<int> jitter(-4, 4);
  std::vector<CountIncrement> log;
  for (int i = 0; i < 3000; ++i) {
    const double c = i < 2500 ? 424.0 : 300.0;
    log.push_back({(i < 2500 ? c : -c) + jitter(*rng), c + jitter(*rng)});
  }
  return log;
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
  const Pose2T<Jet> autodiff = IntegrateIncrements(
      log,
      WheelScalesFromErrors(nominal,
                            Jet(errors[kWheelbaseRatio], kWheelbaseRatio),
                            Jet(errors[kDiameterRatio], kDiameterRatio),
                            Jet(errors[kScale], kScale)));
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
  SegmentPredictions predictions({shared}, nominal, errors);
  std::vector<Pose2T<double>> poses;
  predictions.IntegrateValues(errors, &poses);
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].x_m, value.x_m);
  EXPECT_EQ(poses[0].y_m, value.y_m);
  EXPECT_EQ(poses[0].yaw_rad, value.yaw_rad);
}

TEST(IntegrateWithJacobian, LogsInLockstepEqualEachLogsOwnPass) {
  // Three logs of different lengths: the first two run in the two lanes
  // of one register over their common length, the third alone.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(5);
  std::vector<IncrementsPtr> logs;
  for (int n : {700, 1000, 300}) {
    std::vector<CountIncrement> log = JitteredLog(&rng);
    log.resize(size_t(n));
    logs.push_back(std::make_shared<const std::vector<CountIncrement>>(log));
  }
  double errors[kNumErrorParams] = {1.04, 0.95, 0.98};
  std::vector<Pose2T<Jet>> poses;
  IntegrateWithJacobian(IndexLogs(logs), nominal, errors, &poses);
  ASSERT_EQ(poses.size(), 3u);
  // The value-only pass pairs the logs the same way: against the template.
  SegmentPredictions predictions(logs, nominal, errors);
  std::vector<Pose2T<double>> values;
  predictions.IntegrateValues(errors, &values);
  ASSERT_EQ(values.size(), 3u);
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

TEST(SegmentPredictions, ScreenPointsInLanesEqualOnePointAtATime) {
  // Five points: four in the lanes of two registers, the fifth alone.
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(6);
  std::vector<IncrementsPtr> logs;
  for (int j = 0; j < 3; ++j) {
    logs.push_back(
        std::make_shared<const std::vector<CountIncrement>>(JitteredLog(&rng)));
  }
  double params[kNumErrorParams] = {1.0, 1.0, 1.0};
  SegmentPredictions predictions(logs, nominal, params);
  const double at[5][kNumErrorParams] = {{0.8, 0.9, 1.0},
                                         {0.95, 1.02, 1.0},
                                         {1.1, 1.05, 1.0},
                                         {1.25, 1.1, 1.0},
                                         {1.01, 0.99, 1.0}};
  std::vector<const double*> points;
  for (const auto& point : at) points.push_back(point);
  std::vector<Pose2T<double>> poses;
  std::vector<double> bounds;
  predictions.IntegrateScreenLogs(points, &poses, &bounds);
  ASSERT_EQ(poses.size(), 15u);
  for (size_t p = 0; p < points.size(); ++p) {
    std::vector<Pose2T<double>> alone;
    std::vector<double> alone_bounds;
    predictions.IntegrateScreenLogs({points[p]}, &alone, &alone_bounds);
    for (size_t j = 0; j < logs.size(); ++j) {
      EXPECT_EQ(poses[p * 3 + j].x_m, alone[j].x_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].y_m, alone[j].y_m) << p << " " << j;
      EXPECT_EQ(poses[p * 3 + j].yaw_rad, alone[j].yaw_rad) << p << " " << j;
      EXPECT_EQ(bounds[p * 3 + j], alone_bounds[j]) << p << " " << j;
    }
  }
}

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

TEST(SegmentPredictions, IntegratesEveryLogOncePerPointWithItsJacobian) {
  const RobotParams nominal = PaperRobot();
  const auto log = std::make_shared<const std::vector<CountIncrement>>(
      std::vector<CountIncrement>{{1000, 1200}, {800, 700}});
  double errors[kNumErrorParams] = {1.02, 0.99, 1.01};
  SegmentPredictions predictions({log, log}, nominal, errors);
  const Pose2T<Jet> expected = IntegrateWithJacobian(*log, nominal, errors);
  // A cost-only evaluation already carries the Jacobian...
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/false, true);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.a, expected.x_m.a);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.v[kDiameterRatio],
            expected.x_m.v[kDiameterRatio]);
  // ...so the Jacobian at the same point costs no second pass.
  predictions.PrepareForEvaluation(/*evaluate_jacobians=*/true, false);
  EXPECT_EQ(predictions.num_passes(), 1);
  EXPECT_EQ(predictions.prediction(0)->T_b0_b1.yaw_rad.v[kWheelbaseRatio],
            expected.yaw_rad.v[kWheelbaseRatio]);
  // A new point is picked up from the parameter block.
  errors[kWheelbaseRatio] = 0.9;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 2);
  EXPECT_NE(predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad.a);
  // Back to the point before (a solve's answer after a rejected step): kept.
  errors[kWheelbaseRatio] = 1.02;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 2);
  EXPECT_EQ(predictions.prediction(0)->T_b0_b1.yaw_rad.a, expected.yaw_rad.a);
  EXPECT_EQ(predictions.prediction(1)->T_b0_b1.x_m.v[kDiameterRatio],
            expected.x_m.v[kDiameterRatio]);
  // A third point is integrated.
  errors[kDiameterRatio] = 1.05;
  predictions.PrepareForEvaluation(true, true);
  EXPECT_EQ(predictions.num_passes(), 3);
}

TEST(SegmentPredictions, CheapPassEqualsTheDoubleIntegrationOfEveryLog) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(3);
  const auto a =
      std::make_shared<const std::vector<CountIncrement>>(RandomLog(300, &rng));
  const auto b =
      std::make_shared<const std::vector<CountIncrement>>(RandomLog(40, &rng));
  double errors[kNumErrorParams] = {1.0, 1.0, 1.0};
  SegmentPredictions predictions({a, b}, nominal, errors);
  const double at[kNumErrorParams] = {0.93, 1.04, 1.1};
  std::vector<Pose2T<double>> poses;
  predictions.IntegrateValues(at, &poses);
  ASSERT_EQ(poses.size(), 2u);
  const auto scales = WheelScalesFromErrors(nominal, 0.93, 1.04, 1.1);
  EXPECT_EQ(poses[0].x_m, IntegrateIncrements(*a, scales).x_m);
  EXPECT_EQ(poses[1].yaw_rad, IntegrateIncrements(*b, scales).yaw_rad);
  EXPECT_EQ(predictions.num_passes(), 0);
}

// A drive with bounded reading jitter: straights, arcs of changing
// curvature, turns in place and a reversal, 424 counts per sample.
std::vector<CountIncrement> JitteredDrive(std::mt19937* rng) {
  std::uniform_int_distribution<int> jitter(-1, 1);
  std::vector<CountIncrement> log;
  int previous_left = 0, previous_right = 0;
  const auto add = [&](double left, double right) {
    const int jl = jitter(*rng), jr = jitter(*rng);
    log.push_back({left + jl - previous_left, right + jr - previous_right});
    previous_left = jl;
    previous_right = jr;
  };
  for (int i = 0; i < 200; ++i) add(424, 424);
  for (int i = 0; i < 16; ++i) add(-300, 300);
  for (int i = 0; i < 150; ++i) add(424 - i, 424 + i);  // Curvature grows.
  for (int i = 0; i < 50; ++i) add(-424, -400);         // Backwards.
  return log;
}

TEST(CompressForScreen, BoundsThePositionErrorOfTheMergedArcs) {
  const RobotParams nominal = PaperRobot();
  std::mt19937 rng(11);
  const std::vector<CountIncrement> log = JitteredDrive(&rng);
  // The nominal factor for 1 mm per arc, as SegmentPredictions uses it.
  const double unit[kNumErrorParams] = {1.0, 1.0, 1.0};
  const ScreenLog screen =
      CompressForScreen(log, 1e-3 / ScreenBoundScale(nominal, unit));
  // Straights and backwards runs merge 64 samples at a time; the turns in
  // place do not merge.
  EXPECT_LT(screen.arcs.size(), log.size() / 4);
  std::uniform_real_distribution<double> e_b(0.8, 1.25), e_d(0.9, 1.1),
      e_s(0.8, 1.25);
  for (int trial = 0; trial < 50; ++trial) {
    const double errors[kNumErrorParams] = {e_b(rng), e_d(rng), e_s(rng)};
    const auto scales =
        WheelScalesFromErrors(nominal, errors[0], errors[1], errors[2]);
    const Pose2T<double> exact = IntegrateIncrements(log, scales);
    const Pose2T<double> merged = IntegrateIncrements(screen.arcs, scales);
    const double bound_m =
        ScreenBoundScale(nominal, errors) * screen.bound_counts2;
    const double error_m =
        std::hypot(exact.x_m - merged.x_m, exact.y_m - merged.y_m);
    // A bound, not an estimate: above the error, but not by orders of
    // magnitude (the error is a signed sum the bound takes in absolute).
    EXPECT_LE(error_m, bound_m) << trial;
    EXPECT_GT(error_m, 1e-3 * bound_m) << trial;
    // The heading is linear in the counts: exact up to rounding (416 vs
    // ~100 sums of ~0.3 rad steps).
    EXPECT_NEAR(exact.yaw_rad, merged.yaw_rad, 1e-12) << trial;
  }
}

}  // namespace
}  // namespace odocal::internal
