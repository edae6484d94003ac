// ValidateMotions (odocal/validation.h): the RMS of predicted minus measured
// sensor motions of a relative-motions dataset, over all intervals and over
// those that are no gross outlier.
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "odocal/core/normalize_angle.h"
#include "odocal/core/pose2.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/files.h"
#include "odocal/refine/calibration_ratios.h"
#include "odocal/util/fail.h"
#include "odocal/validation.h"

namespace odocal {
namespace {

using internal::Fail;

// The errors (x, y, yaw) of every interval of 'dataset' under 'errors',
// 'mount' and 'gyro_bias_rad_s': predicted minus measured.
std::vector<std::array<double, 3>> MotionErrors(const Dataset& dataset,
                                                const ErrorParams& errors,
                                                const Pose2& mount,
                                                double gyro_bias_rad_s) {
  const internal::WheelScales<double> radii = internal::WheelScalesFromErrors(
      dataset.robot, errors.e_b, errors.e_d, errors.e_s);
  const internal::Pose2T<double> T_b_s = internal::ToPose2T(mount);
  const bool yaw_only = dataset.motions_yaw_only;
  std::vector<std::array<double, 3>> out;
  for (const DatasetRun& run : dataset.runs) {
    for (const RelativeMotion& motion : run.motions) {
      const internal::Pose2T<double> s = internal::PredictSensorMotion(
          radii, motion.left_rad, motion.right_rad, T_b_s);
      const Pose2& measured = motion.sensor_motion;
      const double bias_rad = yaw_only ? gyro_bias_rad_s * motion.dt_s : 0.0;
      out.push_back(
          {yaw_only ? 0.0 : s.x_m - measured.x_m,
           yaw_only ? 0.0 : s.y_m - measured.y_m,
           internal::NormalizeAngle(s.yaw_rad + bias_rad - measured.yaw_rad)});
    }
  }
  return out;
}

double Median(std::vector<double> values) {
  const size_t middle = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + middle, values.end());
  const double upper = values[middle];
  if (values.size() % 2 == 1) return upper;
  return 0.5 *
         (upper + *std::max_element(values.begin(), values.begin() + middle));
}

// Marks the gross outliers of 'errors' (odocal/validation.h): an error more
// than kMotionOutlierThreshold robust stds from its median.
std::vector<bool> GrossOutliers(
    const std::vector<std::array<double, 3>>& errors, bool yaw_only) {
  std::vector<bool> outlier(errors.size(), false);
  for (int axis = yaw_only ? 2 : 0; axis < 3; ++axis) {
    std::vector<double> values(errors.size());
    for (size_t i = 0; i < errors.size(); ++i) values[i] = errors[i][axis];
    const double median = Median(values);
    for (double& value : values) value = std::fabs(value - median);
    const double robust_std = 1.4826 * Median(values);
    const double limit =
        std::max(kMotionOutlierThreshold * robust_std, kMotionOutlierFloor);
    for (size_t i = 0; i < errors.size(); ++i) {
      if (std::fabs(errors[i][axis] - median) > limit) outlier[i] = true;
    }
  }
  return outlier;
}

// The RMS of 'errors' over the intervals not marked in 'skip' (null: all).
MotionErrorRms Rms(const std::vector<std::array<double, 3>>& errors,
                   const std::vector<bool>* skip) {
  double position_m2 = 0.0, yaw_rad2 = 0.0;
  size_t count = 0;
  for (size_t i = 0; i < errors.size(); ++i) {
    if (skip != nullptr && (*skip)[i]) continue;
    position_m2 += errors[i][0] * errors[i][0] + errors[i][1] * errors[i][1];
    yaw_rad2 += errors[i][2] * errors[i][2];
    ++count;
  }
  if (count == 0) return {};
  return {std::sqrt(position_m2 / (2.0 * count)), std::sqrt(yaw_rad2 / count)};
}

bool CheckCalibration(const MotionCalibration& calibration,
                      std::string* error) {
  const ErrorParams& errors = calibration.errors;
  if (!internal::CheckCalibrationRatios(errors, error)) return false;
  const Pose2& mount = calibration.sensor_mount;
  if (!std::isfinite(mount.x_m) || !std::isfinite(mount.y_m) ||
      !std::isfinite(mount.yaw_rad)) {
    return Fail(error, "calibration: sensor_mount: not finite");
  }
  if (!std::isfinite(calibration.gyro_bias_rad_s)) {
    return Fail(error, "calibration: gyro_bias_rad_s: not finite");
  }
  return true;
}

}  // namespace

bool ValidateMotions(const Dataset& dataset,
                     const MotionCalibration& calibration,
                     MotionValidation* validation,
                     std::string* error) {
  if (dataset.type != ExperimentType::kRelativeMotions) {
    return Fail(error,
                "dataset " + dataset.name + ": not a relative_motions dataset");
  }
  if (!CheckCalibration(calibration, error)) return false;
  MotionValidation out;
  out.dataset = dataset.name;
  out.yaw_only = dataset.motions_yaw_only;
  const GroundTruthSensor& own = dataset.ground_truth_sensor;
  out.sensor_mount = own.mount_fixed ? own.mount : calibration.sensor_mount;
  const auto calibrated = MotionErrors(dataset,
                                       calibration.errors,
                                       out.sensor_mount,
                                       calibration.gyro_bias_rad_s);
  if (calibrated.empty()) {
    return Fail(error, "dataset " + dataset.name + ": no intervals");
  }
  const auto nominal = MotionErrors(
      dataset, ErrorParams{}, out.sensor_mount, calibration.gyro_bias_rad_s);
  out.intervals = static_cast<int>(calibrated.size());
  out.nominal = Rms(nominal, nullptr);
  out.calibrated = Rms(calibrated, nullptr);
  const std::vector<bool> outliers = GrossOutliers(calibrated, out.yaw_only);
  out.outliers =
      static_cast<int>(std::count(outliers.begin(), outliers.end(), true));
  out.nominal_inliers = Rms(nominal, &outliers);
  out.calibrated_inliers = Rms(calibrated, &outliers);
  *validation = std::move(out);
  return true;
}

}  // namespace odocal
