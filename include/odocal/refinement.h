// Nonlinear least-squares refinement of the systematic errors E_b, E_d (and,
// from trajectories with ground truth, the mean wheel scale E_s) over the full
// encoder logs (CONVENTIONS §6). See docs/refinement.md.
//
// Units & frames: metres, radians. Every pose is in its run's frame (start
// pose (0, 0, 0), x forward, y left, yaw CCW positive). E_b, E_d, E_s are
// dimensionless ratios (types.h).
//
// Residuals:
//  - UMBmark runs: the predicted final pose (the run's counts integrated with
//    the candidate parameters) minus the measured final pose; x, y always,
//    yaw when measured; whitened by Dataset::measurement. Position and yaw
//    are separate noise groups: an unknown std is estimated from its own
//    group's residuals (docs/refinement.md, "Noise groups").
//  - Trajectory runs with ground truth: predicted minus measured relative
//    pose over consecutive segments of the ground truth.
//
// Sensor mount and clock (CONTRACT, "Ground truth from a sensor mounted
// anywhere, on its own clock"; docs/refinement.md): the ground truth of a
// trajectory is the pose of a sensor s rigidly mounted at S = T_b_s =
// (x_m, y_m, yaw_rad) in the base frame b (the wheel-axis centre, x forward,
// y left; any yaw), stamped clock_offset_s ahead of the wheels. The measured
// base motion of a segment is S * T_s0_s1 * S^-1, its counts those between
// the truth's stamps minus the offset. Unless the dataset fixes them
// (Dataset::ground_truth_sensor), S is estimated from a closed-form start
// (windows of motion, ground_truth_alignment.h) refined in the NLS, and the
// offset from the cross-correlation of the yaw rates refined on the profile
// likelihood.
#ifndef ODOCAL_REFINEMENT_H_
#define ODOCAL_REFINEMENT_H_

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "ceres/types.h"
#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal {

enum class LossType { kNone, kHuber, kCauchy };
// "none", "huber", "cauchy".
const char* LossTypeName(LossType loss);
bool ParseLossType(const std::string& name, LossType* loss);

enum class StartStrategy {
  // Solve from the given start only.
  kGiven,
  // Also screen a coarse grid over the parameter box and solve from the
  // best distinct grid minima; keep the lowest cost (docs/refinement.md).
  kGlobal,
};
// "given", "global".
const char* StartStrategyName(StartStrategy strategy);
bool ParseStartStrategy(const std::string& name, StartStrategy* strategy);

// The physically plausible box; also the Ceres bounds. The global start
// screens its grid over the whole box (docs/refinement.md).
struct ParameterBox {
  double e_b_min = 0.8, e_b_max = 1.25;
  double e_d_min = 0.9, e_d_max = 1.1;
  double e_s_min = 0.8, e_s_max = 1.25;
};

// The pose S = T_b_s of the ground-truth sensor s in the base frame b:
// lever arm (x_m, y_m) in metres in b, yaw_rad the yaw of s relative to b
// (CCW positive, [-pi, pi)). Its stds use the same layout.
using SensorMount = Pose2;

// The Ceres bounds of the NLS correction of the mount around its closed-form
// start (|x_m|, |y_m| <= max_lever_arm_m, |yaw_rad| <= max_yaw_rad, relative
// to the start): the start is within a few degrees where the data observe
// the mount, so an estimate on this box means they do not.
struct SensorMountBox {
  double max_lever_arm_m = 0.5;
  double max_yaw_rad = 0.1;
};

// The upper E_b bound for skid-steer and tracked robots (Jackal, Husky):
// their effective wheelbase, what diff_drive_controller's
// wheel_separation_multiplier scales, is 1.5-2 times the geometric one
// (docs/ros.md, "Skid steer"). `skid_steer: true` in an import config sets
// ParameterBox::e_b_max to it.
constexpr double kSkidSteerMaxWheelbaseRatio = 2.5;

// How trajectories with ground truth are cut into segments
// (docs/refinement.md, "Segmentation"). Default (both infinite): one segment
// per run, from its first ground-truth sample to its last (rest to rest).
// Otherwise, once the distance travelled (ground truth) reaches
// max_distance_m or the absolute turned angle reaches max_turn_rad, the
// segment ends at the sample at rest (ground-truth speed below 0.01 m/s)
// nearest to that point within max_distance_m / 4 of travel before or after
// it, else at the slowest sample in that stretch; a tail shorter than
// max_distance_m / 2 is joined to the segment before it.
//
// A drive that never rests is never one end pose: when the default gives
// fewer than min_segments segments in all, every run is cut as above at
// max_distance_m = (the dataset's ground-truth travel) / rest_free_windows
// (docs/refinement.md, "Rest-free drives").
struct SegmentationOptions {
  double max_distance_m = std::numeric_limits<double>::infinity();
  double max_turn_rad = std::numeric_limits<double>::infinity();
  int min_segments = 4;
  int rest_free_windows = 64;
};

// Whether the refinement estimates the mean wheel scale E_s (trajectories
// only; a closed square never observes it).
enum class ScaleMode {
  // Estimate E_s when the data separate it from E_b (the fitted correlation
  // |corr(E_b, E_s)| <= max_scale_correlation) and the fit with it is
  // usable; otherwise hold it at 1 and say why (RefinementResult).
  kAuto,
  kHold,  // Always hold E_s at 1.
};

struct RefinementOptions {
  LossType loss = LossType::kNone;
  // Scale of the robust loss in metres (position residuals; yaw residuals use
  // the same number of standard deviations). <= 0: automatic, 1.345 (Huber)
  // or 2.385 (Cauchy) times the position std: the known measurement std, or
  // else 1.4826 x the median absolute position residual at the start.
  double loss_scale_m = 0.0;
  int max_iterations = 100;  // Per Ceres solve.
  ParameterBox box;
  StartStrategy start_strategy = StartStrategy::kGlobal;
  SegmentationOptions segmentation;
  ScaleMode scale = ScaleMode::kAuto;
  // kAuto: E_s is held at 1 when |corr(E_b, E_s)| exceeds this.
  double max_scale_correlation = 0.99;
  // A parameter pair whose |correlation| exceeds this is reported as a weak
  // direction (RefinementResult::weak_direction).
  double weak_correlation = 0.99;
  // Estimate the sensor mount S of the ground truth (trajectory segments
  // only, and only where Dataset::ground_truth_sensor does not fix it;
  // docs/refinement.md, "Sensor mount and clock"). It is held, with the
  // reason, when the data cannot separate it: a correlation above
  // weak_correlation with E_b, E_d, E_s or between its own components, a
  // singular or unusable fit with it, a correction on the bound of mount_box
  // or a std above a quarter of it. Held at the identity when its closed form
  // is within mount_box of it, else the result is not usable.
  bool estimate_sensor_mount = true;
  SensorMountBox mount_box;
  // The clock offset of the ground truth is estimated within
  // +-max_clock_offset_s where the dataset does not fix it; 0: held at 0.
  double max_clock_offset_s = 5.0;
  // 0: silent. >= 1: per-iteration Ceres logging and one line per solve,
  // under glog VLOG(1) (visible with --v=1). >= 2: the Ceres full report.
  int verbosity = 0;

  // False with 'error' (may be null) "<field>: <what is wrong>" for the
  // first invalid field, and that field's name alone in 'field' (may be
  // null; cleared when valid): the option's name where a front end sets it
  // (RefinementOptionTable: "e_b_min", "segment_turn_rad"), else its path
  // in this struct ("segmentation.min_segments", "mount_box.max_yaw_rad",
  // "verbosity").
  bool IsValid(std::string* error, std::string* field = nullptr) const;
};

// The names by which the front ends set RefinementOptions: the flags of
// `odocal calibrate` and `batch`, and the keywords of the Python package's
// calibrate() (loss, loss_scale_m, max_iterations, start, the box bounds
// e_b_min ... e_s_max, segment_distance_m, segment_turn_rad,
// estimate_sensor_mount).
const std::vector<std::string>& RefinementOptionNames();

// A second local minimum of the cost over the box.
struct RefinementMinimum {
  double e_b = 1.0;
  double e_d = 1.0;
  double e_s = 1.0;
  double cost = 0.0;  // Ceres cost: 0.5 * sum of squared (whitened) residuals.
};

// Ratio of the segment yaw std to the segment position std used when the two
// cannot be estimated apart (docs/refinement.md, "Noise groups").
constexpr double kFixedSegmentYawPerPosition_rad_per_m = 1.0;

struct RefinementResult {
  double e_b = 1.0;
  double e_d = 1.0;
  double e_s = 1.0;
  bool estimated_scale = false;  // E_s estimated (trajectories) or held at 1.
  // False when E_s is held at 1 because the data cannot determine it apart
  // from E_b (always for UMBmark squares), with the reason.
  bool e_s_observable = false;
  std::string e_s_reason;
  double e_b_std = 0.0;
  double e_d_std = 0.0;
  double e_s_std = 0.0;  // 0 unless estimated_scale.
  // Covariance of (E_b, E_d) or, with estimated_scale, (E_b, E_d, E_s).
  Eigen::MatrixXd covariance;
  // The covariance is the sandwich estimate of the segments' scores (many
  // trajectory segments: docs/refinement.md, "Covariance"), not sigma2
  // times the inverse information.
  bool sandwich_covariance = false;
  RobotParams corrected;  // The nominal robot with e_b, e_d, e_s applied.

  double initial_cost = 0.0;  // At the given start.
  double final_cost = 0.0;
  int iterations = 0;  // Of the solve that produced the answer.
  int num_residuals = 0;
  int num_residual_blocks = 0;
  int num_starts = 0;   // Ceres solves run (1 with kGiven).
  int grid_points = 0;  // Grid evaluations of kGlobal (0: grid skipped).
  // Passes over every log with the analytic Jacobian (one per point Ceres
  // evaluated): all solves, the noise groups and the covariance. The grid
  // adds grid_points cheaper passes (values only).
  int num_passes = 0;
  // Residual variance the covariance is scaled by: 2 final_cost /
  // (num_residuals - num_parameters) when no noise group has a known std
  // (then ~1 once several groups are estimated), else 1 (docs/refinement.md,
  // "Noise groups").
  double sigma2 = 1.0;
  bool noise_estimated = false;  // Some group's std estimated from residuals.
  // The segment position and yaw groups could not be estimated apart (too
  // few segments): their stds were held in the fixed ratio
  // kFixedSegmentYawPerPosition_rad_per_m and scaled together.
  bool segment_noise_ratio_fixed = false;
  // The whitened residuals' noise, in the groups' final stds (m, rad).
  double segment_position_std_m = 0.0;  // 0 without segments.
  double segment_yaw_std_rad = 0.0;

  // The largest |correlation| between two estimated parameters, and a text
  // naming them when it exceeds RefinementOptions::weak_correlation ("" when
  // every direction is determined).
  double max_correlation = 0.0;
  std::string weak_direction;

  // The sensor mount S (RefinementOptions::estimate_sensor_mount). With
  // sensor_mount_estimated: the estimate, its stds, its 3 x 3 covariance
  // (x_m, y_m, yaw_rad; m^2, m rad, rad^2) and its cross-covariance with the
  // estimated error parameters (rows as 'covariance', columns x_m, y_m,
  // yaw_rad), from the same inverse information as 'covariance' (which is
  // marginal over the mount). Otherwise sensor_mount is the mount used (the
  // dataset's, or the identity) with zero stds, and sensor_mount_reason says
  // why it was not estimated.
  bool sensor_mount_estimated = false;
  std::string sensor_mount_reason;
  SensorMount sensor_mount;
  SensorMount sensor_mount_std;
  Eigen::MatrixXd sensor_mount_covariance;
  Eigen::MatrixXd sensor_mount_cross_covariance;

  // The clock offset of the ground truth (truth stamp minus wheel stamp),
  // seconds: estimated with its std (the curvature of the profile
  // likelihood), or the one used (the dataset's, or 0) and the reason.
  bool clock_offset_estimated = false;
  double clock_offset_s = 0.0;
  double clock_offset_s_std = 0.0;
  std::string clock_offset_reason;

  // Relative motions (Dataset::kRelativeMotions): the intervals dropped as
  // gross outliers (scan-matcher failures) before the final fit, and, for a
  // yaw-only sensor (a gyro), its constant yaw-rate bias (rad/s, the
  // sensor's rate minus the robot's) with its std.
  int num_outliers = 0;
  bool gyro_bias_estimated = false;
  double gyro_bias_rad_s = 0.0;
  double gyro_bias_rad_s_std = 0.0;
  // Relative motions: the intervals fitted (num_intervals - num_outliers
  // inliers). E_b and E_d may go unobserved too (straights alone never see
  // the axle, turns alone never E_d): then they are held at the start, with
  // zero std, and reported null with the reason (docs/methods.md,
  // "Relative motions"). Always observable for the other kinds.
  int num_intervals = 0;
  bool e_b_observable = true;
  std::string e_b_reason;
  bool e_d_observable = true;
  std::string e_d_reason;
  // Relative motions: the closed-form start (Censi's linear step; for a
  // yaw-only sensor E_s = 1 and the gyro bias instead of the mount),
  // reported beside the refinement, or why there is none.
  bool closed_form_usable = false;
  std::string closed_form_reason;
  ErrorParams closed_form;
  SensorMount closed_form_sensor_mount;
  double closed_form_gyro_bias_rad_s = 0.0;

  // Goodness of fit, only when every noise group's std is known and there is
  // no robust loss: chi_square = 2 final_cost against its 99.9 % quantile
  // with num_residuals - num_parameters degrees of freedom. Above it the fit
  // leaves more error than the stated noise explains: not usable.
  bool fit_tested = false;
  double chi_square = 0.0;
  double chi_square_quantile = 0.0;  // 99.9 %.

  bool usable = false;
  std::string reason;  // Why not usable ("" when usable).
  ceres::TerminationType termination = ceres::FAILURE;
  std::string message;  // Ceres' message.

  // Two distinct minima whose costs differ by less than the 95 % quantile of
  // chi-square with as many degrees of freedom as estimated parameters
  // (in units of sigma2): the data do not tell them apart.
  bool ambiguous = false;
  bool has_runner_up = false;
  RefinementMinimum runner_up;  // Lowest distinct other minimum found.

  bool IsUsable() const { return usable; }
  std::string BriefReport() const;
};

// Refines E_b, E_d (and E_s for trajectories) from 'start'. Returns false and
// fills 'error' for invalid input (invalid options, no run with a measured
// end or ground truth, a run without counts). A problem that cannot determine
// the parameters (only CW or only CCW runs; trajectories without turning;
// a singular Jacobian) returns true with result->usable == false and the
// reason. 'result' must not be null.
bool RefineCalibration(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       RefinementResult* result,
                       std::string* error);

}  // namespace odocal

#endif  // ODOCAL_REFINEMENT_H_
