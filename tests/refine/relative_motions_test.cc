// The relative-motions estimator against simulated sessions with known
// errors, mount and gyro bias (SimulateRelativeMotions): the closed form
// on noise-free data, the truth within 3 reported std, the z RMS over 50
// seeds, the mounting-yaw metamorphic test, the observability verdicts of
// turns, straights and a gyro, and the guards.
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/dataset.h"
#include "odocal/methods.h"
#include "odocal/refine/relative_motions_closed_form.h"
#include "odocal/refinement.h"
#include "odocal/simulation.h"

namespace odocal {
namespace {

const ErrorParams kTruth{1.03, 0.985, 1.02};
// A lidar behind and left of the axle, turned by -107 degrees (as on one of
// Censi's robots).
const Pose2 kMount{-0.12, 0.07, -107.0 * M_PI / 180.0};

MotionSimulationOptions Session(int intervals, uint64_t seed) {
  MotionSimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = kTruth;
  options.sensor_mount = kMount;
  options.intervals_per_run = intervals;
  options.motion_position_std_m = 0.002;
  options.motion_yaw_std_rad = 0.003;
  options.outlier_fraction = 0.05;
  options.seed = seed;
  return options;
}

Dataset Simulate(const MotionSimulationOptions& options) {
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateRelativeMotions(options, &dataset, &error)) << error;
  return dataset;
}

RefinementResult Refine(const Dataset& dataset,
                        RefinementOptions options = RefinementOptions()) {
  RefinementResult result;
  std::string error;
  EXPECT_TRUE(
      RefineCalibration(dataset, options, ErrorParams(), &result, &error))
      << error;
  return result;
}

// The six estimates, the truth and the stds in one layout.
struct Six {
  double value[6];
};
Six Estimates(const RefinementResult& r) {
  return {{r.e_b,
           r.e_d,
           r.e_s,
           r.sensor_mount.x_m,
           r.sensor_mount.y_m,
           r.sensor_mount.yaw_rad}};
}
Six Stds(const RefinementResult& r) {
  return {{r.e_b_std,
           r.e_d_std,
           r.e_s_std,
           r.sensor_mount_std.x_m,
           r.sensor_mount_std.y_m,
           r.sensor_mount_std.yaw_rad}};
}
constexpr Six kTruthSix{
    {1.03, 0.985, 1.02, -0.12, 0.07, -107.0 * M_PI / 180.0}};
const char* kNames[6] = {"E_b", "E_d", "E_s", "x_m", "y_m", "yaw_rad"};

double Difference(int i, double estimate, double truth) {
  return i == 5 ? internal::NormalizeAngle(estimate - truth) : estimate - truth;
}

// Noise-free motions satisfy the closed form's equations exactly: it returns
// the truth to rounding (1e-9 allows for the conditioning of the 5 x 5
// normal equations).
TEST(RelativeMotionsClosedForm, ExactOnNoiseFreeMotions) {
  MotionSimulationOptions options = Session(200, 3);
  options.motion_position_std_m = 0.0;
  options.motion_yaw_std_rad = 0.0;
  options.outlier_fraction = 0.0;
  const Dataset dataset = Simulate(options);
  std::vector<const RelativeMotion*> motions;
  for (const RelativeMotion& m : dataset.runs[0].motions) motions.push_back(&m);
  const internal::MotionsClosedForm closed =
      internal::ClosedFormRelativeMotions(dataset.robot, motions, false);
  ASSERT_TRUE(closed.ok) << closed.reason;
  EXPECT_NEAR(closed.errors.e_b, kTruth.e_b, 1e-9);
  EXPECT_NEAR(closed.errors.e_d, kTruth.e_d, 1e-9);
  EXPECT_NEAR(closed.errors.e_s, kTruth.e_s, 1e-9);
  EXPECT_NEAR(closed.mount.x_m, kMount.x_m, 1e-9);
  EXPECT_NEAR(closed.mount.y_m, kMount.y_m, 1e-9);
  EXPECT_NEAR(closed.mount.yaw_rad, kMount.yaw_rad, 1e-9);
}

TEST(RelativeMotions, TruthWithinThreeStdWithGrossOutliers) {
  const Dataset dataset = Simulate(Session(1000, 1));
  const RefinementResult r = Refine(dataset);
  ASSERT_TRUE(r.usable) << r.reason;
  EXPECT_TRUE(r.estimated_scale);
  EXPECT_TRUE(r.sensor_mount_estimated) << r.sensor_mount_reason;
  EXPECT_TRUE(r.closed_form_usable) << r.closed_form_reason;
  const Six est = Estimates(r), std = Stds(r);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(std.value[i], 0.0) << kNames[i];
    EXPECT_LT(std::abs(Difference(i, est.value[i], kTruthSix.value[i])),
              3.0 * std.value[i])
        << kNames[i];
  }
  // 5 % of 1000 intervals are gross errors: 50 +- 3 sqrt(1000 0.05 0.95) =
  // 21 (a few of them may be small enough to stay in as inliers).
  EXPECT_NEAR(r.num_outliers, 50, 21);
  // The noise re-estimated on the inliers: within 10 % of the simulated
  // stds (the sample std of ~2000 draws is within 5 % at 3 sigma; the
  // trimming's 99.9 % cut takes less than 1 % more).
  EXPECT_NEAR(r.segment_position_std_m, 0.002, 0.0002);
  EXPECT_NEAR(r.segment_yaw_std_rad, 0.003, 0.0003);
  // Absolute geometry from the corrected robot.
  EXPECT_NEAR(r.corrected.wheelbase_m, 0.385 * r.e_b, 1e-12);
}

// Over 50 seeds the errors divided by the reported stds have an RMS near 1
// when the stds are right: with 50 draws the RMS of a unit Gaussian lies in
// [0.8, 1.25] with probability ~0.95 (the window).
TEST(RelativeMotions, ZRmsOverFiftySeeds) {
  double sum_z2[6] = {0, 0, 0, 0, 0, 0};
  const int seeds = 50;
  for (int seed = 1; seed <= seeds; ++seed) {
    const RefinementResult r = Refine(Simulate(Session(300, 100 + seed)));
    ASSERT_TRUE(r.usable) << "seed " << seed << ": " << r.reason;
    ASSERT_TRUE(r.sensor_mount_estimated) << r.sensor_mount_reason;
    const Six est = Estimates(r), std = Stds(r);
    for (int i = 0; i < 6; ++i) {
      const double z =
          Difference(i, est.value[i], kTruthSix.value[i]) / std.value[i];
      sum_z2[i] += z * z;
    }
  }
  for (int i = 0; i < 6; ++i) {
    const double rms = std::sqrt(sum_z2[i] / seeds);
    EXPECT_GE(rms, 0.8) << kNames[i];
    EXPECT_LE(rms, 1.25) << kNames[i];
  }
}

// The same motions seen by the sensor turned by alpha on its mount
// (S' = S * R(alpha): each measured translation rotated by -alpha, the yaw
// unchanged): the fitted mount yaw moves by alpha, nothing else moves. 1e-9:
// the fits converge to 1e-13 in the parameters; the closed-form starts
// differ by rounding.
TEST(RelativeMotions, MountingYawMetamorphic) {
  const Dataset base = Simulate(Session(400, 5));
  const RefinementResult r0 = Refine(base);
  ASSERT_TRUE(r0.usable) << r0.reason;
  for (double alpha : {M_PI / 2, -2.5, M_PI}) {
    Dataset turned = base;
    const double c = std::cos(alpha), s = std::sin(alpha);
    for (RelativeMotion& m : turned.runs[0].motions) {
      const double x = m.sensor_motion.x_m, y = m.sensor_motion.y_m;
      m.sensor_motion.x_m = c * x + s * y;
      m.sensor_motion.y_m = -s * x + c * y;
    }
    const RefinementResult r = Refine(turned);
    ASSERT_TRUE(r.usable) << r.reason;
    EXPECT_NEAR(internal::NormalizeAngle(r.sensor_mount.yaw_rad -
                                         r0.sensor_mount.yaw_rad - alpha),
                0.0,
                1e-9)
        << alpha;
    EXPECT_NEAR(r.e_b, r0.e_b, 1e-9);
    EXPECT_NEAR(r.e_d, r0.e_d, 1e-9);
    EXPECT_NEAR(r.e_s, r0.e_s, 1e-9);
    EXPECT_NEAR(r.sensor_mount.x_m, r0.sensor_mount.x_m, 1e-9);
    EXPECT_NEAR(r.sensor_mount.y_m, r0.sensor_mount.y_m, 1e-9);
    EXPECT_NEAR(r.e_b_std, r0.e_b_std, 1e-9);
    EXPECT_NEAR(r.sensor_mount_std.yaw_rad, r0.sensor_mount_std.yaw_rad, 1e-9);
    EXPECT_EQ(r.num_outliers, r0.num_outliers);
  }
}

// Turns on the spot see r / b and the lever arm in the sensor's axes only:
// E_s and the mount (its yaw) are not observed, nor E_d (r_L + r_R does not
// depend on it). E_b with E_s held at 1 is b / r relative to the nominal:
// the truth's E_b / E_s.
TEST(RelativeMotions, TurnsOnlyObserveROverBAlone) {
  MotionSimulationOptions options = Session(600, 11);
  options.path = MotionPath::kTurnsOnly;
  const RefinementResult r = Refine(Simulate(options));
  // E_d held at 1 would be a guess in the ros2_control file: not usable.
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.reason.find("do not observe E_d"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.estimated_scale);
  EXPECT_FALSE(r.e_s_observable);
  EXPECT_NE(r.e_s_reason.find("not observed"), std::string::npos);
  EXPECT_FALSE(r.sensor_mount_estimated);
  EXPECT_NE(r.sensor_mount_reason.find("yaw_rad"), std::string::npos)
      << r.sensor_mount_reason;
  EXPECT_NE(r.sensor_mount_reason.find("sensor's axes"), std::string::npos);
  EXPECT_FALSE(r.e_d_observable);
  EXPECT_TRUE(r.e_b_observable);
  EXPECT_NEAR(r.e_b, kTruth.e_b / kTruth.e_s, 3.0 * r.e_b_std);
}

// Straight lines see the scale and the sensor's yaw (the direction of
// travel in its frame) but neither the axle nor the lever arm. E_d = 1: the
// lines are straight.
TEST(RelativeMotions, StraightsOnlyObserveScaleAndSensorYaw) {
  MotionSimulationOptions options = Session(600, 12);
  options.path = MotionPath::kStraightsOnly;
  options.errors.e_d = 1.0;
  const RefinementResult r = Refine(Simulate(options));
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.reason.find("do not observe E_b"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.e_b_observable);
  EXPECT_NE(r.e_b_reason.find("not observed"), std::string::npos);
  EXPECT_FALSE(r.sensor_mount_estimated);
  EXPECT_NE(r.sensor_mount_reason.find("the mount yaw is"), std::string::npos)
      << r.sensor_mount_reason;
  ASSERT_TRUE(r.estimated_scale);
  EXPECT_NEAR(r.e_s, kTruth.e_s, 3.0 * r.e_s_std);
  EXPECT_NEAR(r.e_d, 1.0, 3.0 * r.e_d_std);
}

// A gyro: E_d and b / r_mean (E_b with E_s held at 1: the truth's
// E_b / E_s) and the rate bias, never E_s, no mount.
TEST(RelativeMotions, YawOnlyRecoversEdEbOverEsAndTheBias) {
  MotionSimulationOptions options = Session(1000, 13);
  options.yaw_only = true;
  options.gyro_bias_rad_s = 0.004;
  options.outlier_fraction = 0.0;
  const Dataset dataset = Simulate(options);
  const RefinementResult r = Refine(dataset);
  ASSERT_TRUE(r.usable) << r.reason;
  EXPECT_FALSE(r.estimated_scale);
  EXPECT_NE(r.e_s_reason.find("yaw-only"), std::string::npos);
  EXPECT_FALSE(r.sensor_mount_estimated);
  EXPECT_FALSE(r.sensor_mount_reason.empty());
  ASSERT_TRUE(r.gyro_bias_estimated);
  EXPECT_NEAR(r.gyro_bias_rad_s, 0.004, 3.0 * r.gyro_bias_rad_s_std);
  EXPECT_NEAR(r.e_d, kTruth.e_d, 3.0 * r.e_d_std);
  EXPECT_NEAR(r.e_b, kTruth.e_b / kTruth.e_s, 3.0 * r.e_b_std);
  EXPECT_GT(r.gyro_bias_rad_s_std, 0.0);
}

// A mount the dataset fixes is held where it says (not at the closed
// form's), and E_s held by the options stays at 1: the errors are then
// fitted around them.
TEST(RelativeMotions, FixedMountAndHeldScaleStayWhereTheySay) {
  MotionSimulationOptions options = Session(400, 21);
  options.errors.e_s = 1.0;
  Dataset dataset = Simulate(options);
  dataset.ground_truth_sensor.mount_fixed = true;
  dataset.ground_truth_sensor.mount = kMount;
  RefinementOptions refine;
  refine.scale = ScaleMode::kHold;
  const RefinementResult r = Refine(dataset, refine);
  ASSERT_TRUE(r.usable) << r.reason;
  EXPECT_FALSE(r.sensor_mount_estimated);
  EXPECT_EQ(r.sensor_mount_reason, "fixed by the dataset");
  EXPECT_EQ(r.e_s, 1.0);
  EXPECT_FALSE(r.estimated_scale);
  EXPECT_NEAR(r.e_b, kTruth.e_b, 3.0 * r.e_b_std);
  EXPECT_NEAR(r.e_d, kTruth.e_d, 3.0 * r.e_d_std);
}

// Too few intervals: 15 noisy intervals would fit six parameters (45
// residuals) and report stds from 39 degrees of freedom with outliers among
// them.
TEST(RelativeMotionsGuards, TooFewIntervals) {
  const RefinementResult r = Refine(Simulate(Session(15, 2)));
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.reason.find("too few intervals"), std::string::npos) << r.reason;
}

TEST(RelativeMotionsGuards, NoMotion) {
  MotionSimulationOptions options = Session(100, 2);
  options.max_speed_mps = 0.0;
  options.max_yaw_rate_rad_s = 0.0;
  const RefinementResult r = Refine(Simulate(options));
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.reason.find("no motion"), std::string::npos) << r.reason;
}

// A gyro on a robot spinning at one constant rate: every interval has the
// same rotations and duration, so r / b and the bias are one number. A fit
// that held the bias at 0 would put it into E_b.
TEST(RelativeMotionsGuards, GyroAtOneConstantRateIsSingular) {
  Dataset dataset = Simulate(Session(1, 1));
  dataset.motions_yaw_only = true;
  RelativeMotion m;
  m.dt_s = 0.8;
  m.left_rad = -2.0;
  m.right_rad = 2.0;
  dataset.runs[0].motions.clear();
  for (int k = 0; k < 100; ++k) {
    m.t_s = 0.8 * k;
    // r = 0.075 m, b = 0.385 m, bias 0.004 rad/s, a little noise.
    m.sensor_motion.yaw_rad =
        2.0 * 2.0 * 0.075 / 0.385 + 0.004 * 0.8 + 1e-3 * std::sin(k);
    dataset.runs[0].motions.push_back(m);
  }
  const RefinementResult r = Refine(dataset);
  EXPECT_FALSE(r.usable);
  EXPECT_NE(r.reason.find("singular"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace odocal
