#include "odocal/validation.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "odocal/files.h"
#include "odocal/odometry.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

double FinalError_m(const RobotParams& robot,
                    const std::vector<EncoderSample>& counts,
                    const Pose2& measured_T_o_b) {
  const Pose2 T_o_b = IntegrateOdometry(robot, counts);
  return std::hypot(T_o_b.x_m - measured_T_o_b.x_m,
                    T_o_b.y_m - measured_T_o_b.y_m);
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
    const Pose2& measured =
        has_trajectory ? run.ground_truth.back().T_o_b : run.end;
    out.runs.push_back({run.id,
                        FinalError_m(dataset.robot, *counts, measured),
                        FinalError_m(calibrated, *counts, measured)});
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
