#include "odocal/validation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/pose2.h"
#include "odocal/files.h"
#include "odocal/odometry.h"
#include "odocal/refine/calibration_ratios.h"
#include "odocal/refine/ground_truth_alignment.h"
#include "odocal/refine/terms.h"
#include "odocal/util/fail.h"

namespace odocal {

namespace internal {

bool CheckCalibrationRatios(const ErrorParams& errors, std::string* error) {
  const std::pair<const char*, double> ratios[] = {
      {"E_b", errors.e_b}, {"E_d", errors.e_d}, {"E_s", errors.e_s}};
  for (const auto& [name, value] : ratios) {
    if (!(value >= kMinCalibrationRatio && value <= kMaxCalibrationRatio)) {
      return Fail(error,
                  std::string("calibration: ") + name + ": " +
                      FormatDouble(value) + " is outside [" +
                      FormatDouble(kMinCalibrationRatio) + ", " +
                      FormatDouble(kMaxCalibrationRatio) + "]");
    }
  }
  return true;
}

}  // namespace internal

namespace {

using internal::Fail;

double FinalError_m(const RobotParams& robot,
                    const std::vector<EncoderSample>& counts,
                    const Pose2& measured_T_o_b) {
  const Pose2 T_o_b = IntegrateOdometry(robot, counts);
  return std::hypot(T_o_b.x_m - measured_T_o_b.x_m,
                    T_o_b.y_m - measured_T_o_b.y_m);
}

// The final position error of a trajectory run through 'alignment': the
// odometry of 'robot' over the truth's first-to-last interval inside the
// wheel log, against the base motion of the truth over it. False when fewer
// than two truth samples fall inside the log.
bool AlignedFinalError_m(const RobotParams& robot,
                         const std::vector<EncoderSample>& counts,
                         const std::vector<TrajectorySample>& gt,
                         const internal::GroundTruthAlignment& alignment,
                         double* error_m) {
  const double offset_s = alignment.clock_offset_s;
  size_t first = gt.size(), last = 0;
  for (size_t i = 0; i < gt.size(); ++i) {
    const double t_s = gt[i].t_s - offset_s;
    if (t_s < counts.front().t_s || t_s > counts.back().t_s) continue;
    first = std::min(first, i);
    last = i;
  }
  if (first >= last) return false;
  const Pose2 measured = internal::BaseMotionFromSensorMotion(
      alignment.T_b_s, internal::RelativePose(gt[first].T_w_b, gt[last].T_w_b));
  const internal::Pose2T<double> odometry = internal::IntegrateIncrements(
      internal::IncrementsBetween(
          counts, gt[first].t_s - offset_s, gt[last].t_s - offset_s),
      internal::WheelScalesOf<double>(robot));
  *error_m =
      std::hypot(odometry.x_m - measured.x_m, odometry.y_m - measured.y_m);
  return true;
}

void Summarise(DatasetValidation* out) {
  double nominal_sum_m = 0.0, calibrated_sum_m = 0.0;
  for (const RunValidation& run : out->runs) {
    nominal_sum_m += run.nominal_error_m;
    calibrated_sum_m += run.calibrated_error_m;
    out->nominal_max_m = std::max(out->nominal_max_m, run.nominal_error_m);
    out->calibrated_max_m =
        std::max(out->calibrated_max_m, run.calibrated_error_m);
  }
  out->nominal_mean_m = nominal_sum_m / out->runs.size();
  out->calibrated_mean_m = calibrated_sum_m / out->runs.size();
}

}  // namespace

bool ValidateCalibration(const Dataset& dataset,
                         const ErrorParams& errors,
                         DatasetValidation* validation,
                         std::string* error) {
  return ValidateCalibration(
      dataset, errors, GroundTruthSensor(), validation, error);
}

bool ValidateCalibration(const Dataset& dataset,
                         const ErrorParams& errors,
                         const GroundTruthSensor& calibration_alignment,
                         DatasetValidation* validation,
                         std::string* error) {
  const GroundTruthSensor& own = dataset.ground_truth_sensor;
  internal::GroundTruthAlignment alignment;
  alignment.T_b_s = own.mount_fixed ? own.mount : calibration_alignment.mount;
  alignment.clock_offset_s = own.clock_offset_fixed
                                 ? own.clock_offset_s
                                 : calibration_alignment.clock_offset_s;
  const bool aligned =
      alignment.clock_offset_s != 0.0 || alignment.T_b_s.x_m != 0.0 ||
      alignment.T_b_s.y_m != 0.0 || alignment.T_b_s.yaw_rad != 0.0;
  if (!internal::CheckCalibrationRatios(errors, error)) return false;
  const RobotParams calibrated = ApplyErrors(dataset.robot, errors);
  DatasetValidation out;
  out.dataset = dataset.name;
  for (const DatasetRun& run : dataset.runs) {
    const bool has_trajectory = run.ground_truth.size() >= 2;
    if (!has_trajectory && !run.has_end) continue;
    std::vector<EncoderSample> storage;
    const std::vector<EncoderSample>* counts =
        RunCounts(dataset, run, &storage, error);
    if (counts == nullptr) return false;
    RunValidation validated{run.id, 0.0, 0.0};
    if (has_trajectory && aligned) {
      if (!AlignedFinalError_m(dataset.robot,
                               *counts,
                               run.ground_truth,
                               alignment,
                               &validated.nominal_error_m) ||
          !AlignedFinalError_m(calibrated,
                               *counts,
                               run.ground_truth,
                               alignment,
                               &validated.calibrated_error_m)) {
        continue;  // No truth inside the wheel log at this offset.
      }
    } else {
      const Pose2& measured =
          has_trajectory ? run.ground_truth.back().T_w_b : run.end;
      validated.nominal_error_m =
          FinalError_m(dataset.robot, *counts, measured);
      validated.calibrated_error_m =
          FinalError_m(calibrated, *counts, measured);
    }
    out.runs.push_back(validated);
  }
  if (out.runs.empty()) {
    return Fail(
        error,
        "dataset " + dataset.name +
            ": no run with a ground-truth trajectory or a measured end");
  }
  Summarise(&out);
  *validation = std::move(out);
  return true;
}

}  // namespace odocal
