// RefineCalibration with RefinementOptions::estimate_sensor_mount on
// simulated recordings whose ground truth is a marker at a known offset
// T_b_m from the wheel axis (docs/refinement.md, "Marker offset").
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/dataset.h"
#include "odocal/refinement.h"

namespace odocal {
namespace {

using internal::Pose2T;

// Constant wheel rates for 'samples' samples of 0.1 s (counts per sample;
// 424 counts = 0.02 m on the paper robot's 0.15 m wheel).
struct Leg {
  int samples;
  double left, right;
};

// One run of mixed motion that ends at rest: a straight, an arc of
// 'arc_samples' to the left (sign +1) or right (-1), a shorter straight and a
// turn in place the other way.
std::vector<Leg> MixedRun(int arc_samples, int turn_samples, double sign) {
  const double fast = 548.0, slow = 300.0;
  return {{40, 424, 424},
          {arc_samples, sign > 0 ? slow : fast, sign > 0 ? fast : slow},
          {20, 424, 424},
          {turn_samples, sign > 0 ? 300.0 : -300.0, sign > 0 ? -300.0 : 300.0}};
}

// Eight runs whose net turns differ (0.7 to 3 rad), so that the lever arm
// (seen through I - R(yaw)) and the yaw offset (seen through the direction of
// each run's translation) are both observed with one segment per run.
std::vector<std::vector<Leg>> MixedRuns() {
  std::vector<std::vector<Leg>> runs;
  for (int r = 0; r < 8; ++r) {
    runs.push_back(MixedRun(30 + 12 * r, 5 + 3 * r, r % 2 == 0 ? 1.0 : -1.0));
  }
  return runs;
}

// Full circles of the true robot 'truth': every run ends where it started,
// with its start heading (to one count of the last, partial sample).
std::vector<std::vector<Leg>> ClosedCircles(const ErrorParams& truth) {
  const auto scales = internal::WheelScalesFromErrors(
      PaperRobot(), truth.e_b, truth.e_d, truth.e_s);
  std::vector<std::vector<Leg>> runs;
  for (int r = 0; r < 6; ++r) {
    const double left = r % 2 ? 548.0 : 300.0, right = r % 2 ? 300.0 : 548.0;
    const double turn_rad = std::abs(scales.right_m_per_count * right -
                                     scales.left_m_per_count * left) /
                            scales.wheelbase_m;
    const int whole = int(2.0 * M_PI / turn_rad);
    const double part = 2.0 * M_PI / turn_rad - whole;
    runs.push_back({{whole, left, right},
                    {1, std::round(part * left), std::round(part * right)}});
  }
  return runs;
}

// A trajectory dataset of the paper robot: the counts of 'runs', the ground
// truth the pose of a marker at T_b_m on the true robot (E 'truth'), whose
// wheel arcs slip by a multiplicative N(0, slip_std) per sample and wheel.
Dataset SimulateMarkerRecording(const std::vector<std::vector<Leg>>& runs,
                                const ErrorParams& truth,
                                const SensorMount& T_b_m,
                                double slip_std,
                                uint64_t seed) {
  Dataset dataset;
  dataset.name = "marker";
  dataset.type = ExperimentType::kTrajectories;
  dataset.robot = PaperRobot();
  const auto scales = internal::WheelScalesFromErrors(
      dataset.robot, truth.e_b, truth.e_d, truth.e_s);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> slip(0.0, slip_std);
  const auto marker_pose = [&](const Pose2T<double>& T_o_b) {
    const double c = std::cos(T_o_b.yaw_rad), s = std::sin(T_o_b.yaw_rad);
    return Pose2{T_o_b.x_m + c * T_b_m.x_m - s * T_b_m.y_m,
                 T_o_b.y_m + s * T_b_m.x_m + c * T_b_m.y_m,
                 T_o_b.yaw_rad + T_b_m.yaw_rad};
  };
  for (size_t r = 0; r < runs.size(); ++r) {
    DatasetRun run;
    run.id = "run-" + std::to_string(r);
    run.encoders = {EncoderSample{}};
    Pose2T<double> T_o_b;
    run.ground_truth.push_back({0.0, marker_pose(T_o_b)});
    for (const Leg& leg : runs[r]) {
      for (int k = 0; k < leg.samples; ++k) {
        // A copy: the push_back below may reallocate the log.
        const EncoderSample last = run.encoders.back();
        run.encoders.push_back({last.t_s + 0.1,
                                last.left_ticks + int64_t(leg.left),
                                last.right_ticks + int64_t(leg.right)});
        // The right wheel's slip drawn first, as g++ evaluated the two
        // draws when they were arguments of one call (the order of
        // arguments is unspecified: clang++ drew the left first, another
        // realisation of the 100 recordings).
        const double right_slip = slip(rng);
        const double left_slip = slip(rng);
        internal::StepExactArc(
            scales.left_m_per_count * leg.left * (1.0 + left_slip),
            scales.right_m_per_count * leg.right * (1.0 + right_slip),
            scales.wheelbase_m,
            &T_o_b);
        run.ground_truth.push_back({last.t_s + 0.1, marker_pose(T_o_b)});
      }
    }
    dataset.runs.push_back(std::move(run));
  }
  return dataset;
}

// These recordings rest between runs and share one clock: rest-to-rest
// segments only (min_segments 1), no clock offset; the rest-free windows and
// the clock are tested in sensor_mount_refinement_test.cc.
RefinementResult Refine(const Dataset& dataset, bool estimate_sensor_mount) {
  RefinementOptions options;
  options.estimate_sensor_mount = estimate_sensor_mount;
  options.segmentation.min_segments = 1;
  options.max_clock_offset_s = 0.0;
  RefinementResult result;
  std::string error;
  EXPECT_TRUE(
      RefineCalibration(dataset, options, ErrorParams(), &result, &error))
      << error;
  return result;
}

// The issue-13 offset: 0.5 degrees of yaw (OptiOdom) and a 5 cm / -2 cm
// lever arm.
const SensorMount kOffset{0.05, -0.02, 0.5 * M_PI / 180.0};
const ErrorParams kTruth{1.012, 0.9985, 1.0};

TEST(RefineMarkerOffset, RecoversTheOffsetAndTheErrorsWithoutNoise) {
  // Noise-free: exact up to the solver's tolerances. (Without the option the
  // noise-free errors are exact too: the offset leaves the yaw rows alone,
  // and the estimated yaw noise of exact data is 0, so yaw alone decides.
  // The bias it causes needs noise: see the Monte Carlo test below.)
  constexpr double kRecoveryTolerance = 1e-8;
  const Dataset dataset =
      SimulateMarkerRecording(MixedRuns(), kTruth, kOffset, 0.0, 1);
  const RefinementResult with = Refine(dataset, true);
  ASSERT_TRUE(with.usable) << with.reason;
  ASSERT_TRUE(with.sensor_mount_estimated) << with.sensor_mount_reason;
  EXPECT_TRUE(with.sensor_mount_reason.empty());
  EXPECT_NEAR(with.e_b, kTruth.e_b, kRecoveryTolerance);
  EXPECT_NEAR(with.e_d, kTruth.e_d, kRecoveryTolerance);
  EXPECT_NEAR(with.sensor_mount.x_m, kOffset.x_m, kRecoveryTolerance);
  EXPECT_NEAR(with.sensor_mount.y_m, kOffset.y_m, kRecoveryTolerance);
  EXPECT_NEAR(with.sensor_mount.yaw_rad, kOffset.yaw_rad, kRecoveryTolerance);
  EXPECT_EQ(with.sensor_mount_covariance.rows(), 3);
  EXPECT_EQ(with.sensor_mount_cross_covariance.rows(), with.covariance.rows());
  EXPECT_NE(with.BriefReport().find("sensor mount"), std::string::npos);
  const RefinementResult without = Refine(dataset, false);
  EXPECT_FALSE(without.sensor_mount_estimated);
  EXPECT_NE(without.sensor_mount_reason.find("not estimated"),
            std::string::npos)
      << without.sensor_mount_reason;
  EXPECT_EQ(without.sensor_mount_covariance.size(), 0);
}

// Monte Carlo over seeded slip: errors of E_b, E_d against the truth and
// z-scores of the offset against its stated std.
struct TrialStats {
  int trials = 0;
  int offset_estimated = 0;
  double mean_error[2] = {0.0, 0.0};  // E_b, E_d.
  double rmse[2] = {0.0, 0.0};
  double rms_z[3] = {0.0, 0.0, 0.0};  // x_m, y_m, yaw_rad.
  double mean_z[3] = {0.0, 0.0, 0.0};

  void Add(const RefinementResult& r, const SensorMount& truth) {
    ++trials;
    const double e[2] = {r.e_b - kTruth.e_b, r.e_d - kTruth.e_d};
    for (int i = 0; i < 2; ++i) {
      mean_error[i] += e[i];
      rmse[i] += e[i] * e[i];
    }
    if (!r.sensor_mount_estimated) return;
    ++offset_estimated;
    const double z[3] = {
        (r.sensor_mount.x_m - truth.x_m) / r.sensor_mount_std.x_m,
        (r.sensor_mount.y_m - truth.y_m) / r.sensor_mount_std.y_m,
        (r.sensor_mount.yaw_rad - truth.yaw_rad) / r.sensor_mount_std.yaw_rad};
    for (int i = 0; i < 3; ++i) {
      mean_z[i] += z[i];
      rms_z[i] += z[i] * z[i];
    }
  }
  void Finish() {
    for (int i = 0; i < 2; ++i) {
      mean_error[i] /= trials;
      rmse[i] = std::sqrt(rmse[i] / trials);
    }
    for (int i = 0; i < 3; ++i) {
      mean_z[i] /= std::max(1, offset_estimated);
      rms_z[i] = std::sqrt(rms_z[i] / std::max(1, offset_estimated));
    }
  }
};

// 100 recordings of the eight mixed runs, 1 % slip per sample and wheel
// (E_b std ~1.4e-3, E_d std ~4e-4 with the option).
constexpr int kTrials = 100;
constexpr double kSlipStd = 0.01;

void RunTrials(const SensorMount& truth,
               TrialStats* with,
               TrialStats* without) {
  for (int t = 0; t < kTrials; ++t) {
    const Dataset dataset = SimulateMarkerRecording(
        MixedRuns(), kTruth, truth, kSlipStd, 100 + uint64_t(t));
    const RefinementResult a = Refine(dataset, true);
    const RefinementResult b = Refine(dataset, false);
    ASSERT_TRUE(a.usable && b.usable) << a.reason << " / " << b.reason;
    with->Add(a, truth);
    without->Add(b, truth);
  }
  with->Finish();
  without->Finish();
}

TEST(RefineMarkerOffset, RecoversAKnownOffsetWithinItsStdAndRemovesTheBias) {
  TrialStats with, without;
  RunTrials(kOffset, &with, &without);
  EXPECT_EQ(with.offset_estimated, kTrials);
  // The mean error of an unbiased estimator is within 3 standard errors
  // (rmse / sqrt(trials)) of 0.
  const double n = std::sqrt(double(kTrials));
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(with.mean_error[i]), 3.0 * with.rmse[i] / n)
        << "parameter " << i;
  }
  // The stated std covers the error: the z-scores' RMS is at most 1 plus
  // 3 sampling errors of an RMS from 100 trials (1/sqrt(2 * 100) = 0.07),
  // and their mean within 3 standard errors (0.3) of 0. Measured: RMS 1.00
  // (x), 0.60 (y: the stated std is conservative there), 0.88 (yaw).
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(with.rms_z[i], 1.0 + 3.0 / std::sqrt(2.0 * kTrials))
        << "offset component " << i;
    EXPECT_LT(std::abs(with.mean_z[i]), 3.0 / n) << "offset component " << i;
  }
  // Without the option the offset biases E_b (measured mean error 1.03e-2,
  // 9x the RMSE with the option) and E_d (-1.8e-4): the mean errors lie more
  // than 5 standard errors of the with-option estimate away from 0.
  EXPECT_GT(std::abs(without.mean_error[0]), 5.0 * with.rmse[0]);
  EXPECT_GT(std::abs(without.mean_error[1]), 3.0 * with.rmse[1] / n);
  EXPECT_GT(without.rmse[0], 5.0 * with.rmse[0]);
}

TEST(RefineMarkerOffset, AZeroOffsetIsHeldAtTheIdentityAndCostsNothing) {
  TrialStats with, without;
  RunTrials(SensorMount(), &with, &without);
  // A true identity mount is kept only when the likelihood ratio against the
  // identity passes its 99 % quantile: about 1 % of the trials by chance;
  // at most 5 of 100 (binomial: P(> 5) = 0.06 %).
  EXPECT_LE(with.offset_estimated, 5);
  // Held, the answer is the one without the option: the same RMSE within
  // what the few kept trials can move (5 %).
  EXPECT_LT(with.rmse[0], 1.05 * without.rmse[0]);
  EXPECT_LT(with.rmse[1], 1.05 * without.rmse[1]);
  const double n = std::sqrt(double(kTrials));
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(with.mean_error[i]), 3.0 * with.rmse[i] / n);
  }
}

TEST(RefineMarkerOffset, ClosedCirclesDoNotSeparateItAndHoldItAtZero) {
  // Each run ends where it started: R(yaw) = I and t = 0 up to the slip, so
  // the lever arm and the yaw offset move the residuals only through the
  // slip's few mrad and mm.
  const Dataset dataset = SimulateMarkerRecording(
      ClosedCircles(kTruth), kTruth, kOffset, kSlipStd, 1);
  const RefinementResult result = Refine(dataset, true);
  EXPECT_FALSE(result.sensor_mount_estimated) << result.BriefReport();
  // Measured: "the marker offset x_m is not determined: its std 0.337 is
  // more than a quarter of its box (1 wide); held at 0 (closed form: ...);
  // held at the identity".
  EXPECT_NE(result.sensor_mount_reason.find("not determined"),
            std::string::npos)
      << result.sensor_mount_reason;
  EXPECT_NE(result.sensor_mount_reason.find("held at the identity"),
            std::string::npos)
      << result.sensor_mount_reason;
  EXPECT_EQ(result.sensor_mount.x_m, 0.0);
  EXPECT_EQ(result.sensor_mount.yaw_rad, 0.0);
  EXPECT_EQ(result.sensor_mount_covariance.size(), 0);
  // The answer is the one without the option.
  const RefinementResult without = Refine(dataset, false);
  EXPECT_EQ(result.e_b, without.e_b);
  EXPECT_EQ(result.e_d, without.e_d);
  EXPECT_EQ(result.usable, without.usable);
}

TEST(RefineMarkerOffset, UmbmarkSquaresHaveNoSegmentsToApplyItTo) {
  Dataset dataset =
      SimulateMarkerRecording(MixedRuns(), kTruth, kOffset, 0.0, 1);
  dataset.type = ExperimentType::kUmbmark;
  for (DatasetRun& run : dataset.runs) {
    run.has_end = true;
    run.end = run.ground_truth.back().T_w_b;
    run.direction = run.id.back() % 2 ? Direction::kCw : Direction::kCcw;
  }
  // End poses are measured in the run frame: no mount to estimate or report.
  const RefinementResult result = Refine(dataset, true);
  EXPECT_FALSE(result.sensor_mount_estimated);
  EXPECT_TRUE(result.sensor_mount_reason.empty()) << result.sensor_mount_reason;
  EXPECT_TRUE(result.clock_offset_reason.empty()) << result.clock_offset_reason;
}

TEST(RefinementOptions, RejectsAnEmptyMarkerBox) {
  RefinementOptions options;
  options.mount_box.max_lever_arm_m = 0.0;
  std::string error;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("mount_box"), std::string::npos) << error;
  options = RefinementOptions();
  options.mount_box.max_yaw_rad = 4.0;
  EXPECT_FALSE(options.IsValid(&error));
}

}  // namespace
}  // namespace odocal
