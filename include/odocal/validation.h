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

}  // namespace odocal

#endif  // ODOCAL_VALIDATION_H_
