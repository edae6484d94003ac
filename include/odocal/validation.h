// Held-out validation of a calibration: integrates the encoder logs of
// recordings it was not fitted to, with the nominal and with the calibrated
// robot, and compares each run's final position with the measured one
// (docs/refinement.md, "Validation").
//
// Units & frames: metres. Each run in its own frame (start pose (0, 0, 0),
// x forward, y left); the final position error is |p_odometry - p_measured|
// at the run's last ground-truth sample, or its measured end.
#ifndef ODOCAL_VALIDATION_H_
#define ODOCAL_VALIDATION_H_

#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal {

// The range a calibration's E_b, E_d and E_s must lie in to be validated:
// twice beyond the widest box odocal estimates in (E_b up to 2.5 for skid
// steer, kSkidSteerMaxWheelbaseRatio) on either side. A ratio outside it is
// no calibration of a real robot (a corrupt or hand-edited file).
constexpr double kMinCalibrationRatio = 0.2;
constexpr double kMaxCalibrationRatio = 5.0;

struct RunValidation {
  std::string id;
  double nominal_error_m = 0.0;     // Final position error, nominal robot.
  double calibrated_error_m = 0.0;  // ... and with the calibration.
};

struct DatasetValidation {
  std::string dataset;  // Dataset::name.
  std::vector<RunValidation> runs;
  // Mean and max of the runs' final position errors.
  double nominal_mean_m = 0.0, nominal_max_m = 0.0;
  double calibrated_mean_m = 0.0, calibrated_max_m = 0.0;
};

// Validates 'errors' (applied to dataset.robot with ApplyErrors) on every run
// of 'dataset' with a ground-truth trajectory or a measured end. Returns
// false and fills 'error' (when not null) when an error is not finite or
// outside [kMinCalibrationRatio, kMaxCalibrationRatio] (naming it), a run's
// counts cannot be formed, or no run has a measured final position.
bool ValidateCalibration(const Dataset& dataset,
                         const ErrorParams& errors,
                         DatasetValidation* validation,
                         std::string* error);

// The same with the ground-truth alignment the calibration was fitted with
// (RefinementResult::sensor_mount, clock_offset_s; refinement.h), used where
// the dataset does not fix its own (Dataset::ground_truth_sensor): a run's
// measured final position is then that of the base, S * M * S^-1 with M the
// truth's motion from its first to its last sample inside the wheel log
// (stamps minus the offset), against the odometry over the same interval.
// With the identity mount and a zero offset this is the overload above.
bool ValidateCalibration(const Dataset& dataset,
                         const ErrorParams& errors,
                         const GroundTruthSensor& calibration_alignment,
                         DatasetValidation* validation,
                         std::string* error);

// Relative motions (Dataset::kRelativeMotions; docs/refinement.md,
// "Validation"): per interval, the sensor motion a calibration predicts from
// the wheel rotations (PredictSensorMotion, s = S^-1 o(E) S) against the
// measured one, in the sensor's frame at the interval's start; for a
// yaw-only sensor (a gyro) the predicted yaw plus gyro_bias_rad_s * dt_s.
// Yaw errors are wrapped into [-pi, pi).
struct MotionErrorRms {
  // RMS per axis of the position error, sqrt(mean((e_x^2 + e_y^2) / 2)),
  // metres (0 for a yaw-only sensor): the per-axis noise std when the
  // calibration is the truth.
  double position_m = 0.0;
  double yaw_rad = 0.0;  // RMS of the yaw error.
};

// What the calibration is validated with: its E_b, E_d, E_s, the sensor's
// mount S = T_b_s (x_m, y_m in the base frame, yaw_rad of s relative to b)
// and, for a yaw-only sensor, its yaw-rate bias (the sensor's rate minus the
// robot's, rad/s).
struct MotionCalibration {
  ErrorParams errors;
  Pose2 sensor_mount;
  double gyro_bias_rad_s = 0.0;
};

// A gross outlier (a scan matcher's failure) is an interval one of whose
// errors (x, y and yaw; yaw alone for a yaw-only sensor) under the
// calibration lies more than kMotionOutlierThreshold robust stds from that
// error's median over the dataset; the robust std is 1.4826 times the
// median absolute deviation, and deviations below kMotionOutlierFloor (m or
// rad; rounding) are never outliers. For Gaussian noise 5 robust stds drop
// about 6e-7 of the intervals per error.
constexpr double kMotionOutlierThreshold = 5.0;
constexpr double kMotionOutlierFloor = 1e-9;

struct MotionValidation {
  std::string dataset;  // Dataset::name.
  bool yaw_only = false;
  int intervals = 0;
  Pose2 sensor_mount;  // The mount used (the dataset's when it fixes one).
  // Over all intervals: the nominal robot (E = 1, with the calibration's
  // mount and bias) and the calibrated one.
  MotionErrorRms nominal;
  MotionErrorRms calibrated;
  // The same over the intervals that are no gross outlier under the
  // calibration.
  int outliers = 0;
  MotionErrorRms nominal_inliers;
  MotionErrorRms calibrated_inliers;
};

// Validates 'calibration' on every interval of the relative-motions
// 'dataset'. The dataset's own mount (ground_truth_sensor.mount_fixed)
// replaces the calibration's. Returns false and fills 'error' (when not
// null) when the dataset is of another kind or has no intervals, or an
// error ratio is outside [kMinCalibrationRatio, kMaxCalibrationRatio], or
// the mount or bias is not finite.
bool ValidateMotions(const Dataset& dataset,
                     const MotionCalibration& calibration,
                     MotionValidation* validation,
                     std::string* error);

}  // namespace odocal

#endif  // ODOCAL_VALIDATION_H_
