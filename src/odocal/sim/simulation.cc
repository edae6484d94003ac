#include "odocal/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/util/fail.h"

namespace odocal {

using internal::Fail;

bool SimulationOptions::IsValid(std::string* error) const {
  std::string robot_error;
  if (!nominal.IsValid(&robot_error))
    return Fail(error, "robot: " + robot_error);
  if (!(errors.e_b > 0.0) || !std::isfinite(errors.e_b)) {
    return Fail(error, "e_b: must be a positive finite number");
  }
  if (!(errors.e_d > 0.0) || !std::isfinite(errors.e_d)) {
    return Fail(error, "e_d: must be a positive finite number");
  }
  if (!(errors.e_s > 0.0) || !std::isfinite(errors.e_s)) {
    return Fail(error, "e_s: must be a positive finite number");
  }
  if (!(side_m > 0.0) || !std::isfinite(side_m)) {
    return Fail(error, "side_m: must be a positive finite number");
  }
  if (runs_per_direction < 1)
    return Fail(error, "runs_per_direction: must be >= 1");
  if (!(speed_mps > 0.0) || !std::isfinite(speed_mps)) {
    return Fail(error, "speed_mps: must be a positive finite number");
  }
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    return Fail(error, "dt_s: must be a positive finite number");
  }
  if (!(slip_std >= 0.0) || !std::isfinite(slip_std)) {
    return Fail(error, "slip_std: must be a finite number >= 0");
  }
  if (!(endpoint_std_m >= 0.0) || !std::isfinite(endpoint_std_m)) {
    return Fail(error, "endpoint_std_m: must be a finite number >= 0");
  }
  if (std::isnan(yaw_std_rad) || std::isinf(yaw_std_rad)) {
    return Fail(error, "yaw_std_rad: must be a finite number");
  }
  // Guard against logs too long to hold: about 1e8 samples per run.
  const double samples_per_run =
      4.0 * (side_m + M_PI * 0.5 * nominal.wheelbase_m) / (speed_mps * dt_s);
  if (samples_per_run > 1e8) {
    return Fail(error,
                "side_m / (speed_mps * dt_s): more than 1e8 samples per run");
  }
  return true;
}

bool SimulateUmbmark(const SimulationOptions& options,
                     Dataset* dataset,
                     std::string* error) {
  CHECK(dataset != nullptr);
  if (!options.IsValid(error)) return false;
  const RobotParams actual =
      ApplyErrors(options.nominal, options.errors, options.diameter_model);
  const auto true_scales = internal::WheelScalesOf<double>(actual);

  Dataset out;
  out.name = options.name;
  out.format = "odocal/1";
  out.robot = options.nominal;
  out.type = ExperimentType::kUmbmark;
  out.side_m = options.side_m;
  out.speed_mps = options.speed_mps;
  out.dt_s = options.dt_s;
  out.has_measurement =
      options.endpoint_std_m > 0.0 || options.yaw_std_rad > 0.0;
  out.measurement.position_std_m = options.endpoint_std_m;
  out.measurement.yaw_std_rad = std::max(0.0, options.yaw_std_rad);
  out.has_truth = true;
  out.truth = options.errors;
  out.truth_model = options.diameter_model;

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    std::vector<EncoderSample> log;
    if (!CommandedSquareCounts(options.nominal,
                               options.side_m,
                               direction,
                               options.speed_mps,
                               options.dt_s,
                               &log,
                               error)) {
      return false;
    }
    for (int i = 0; i < options.runs_per_direction; ++i) {
      DatasetRun run;
      char id[32];
      std::snprintf(id, sizeof(id), "%s-%02d", DirectionName(direction), i + 1);
      run.id = id;
      run.direction = direction;
      run.encoders = log;
      internal::Pose2T<double> T_o_b;
      for (size_t k = 1; k < log.size(); ++k) {
        double d_left_m = true_scales.left_m_per_count *
                          double(log[k].left_ticks - log[k - 1].left_ticks);
        double d_right_m = true_scales.right_m_per_count *
                           double(log[k].right_ticks - log[k - 1].right_ticks);
        if (options.slip_std > 0.0) {
          d_left_m *= 1.0 + options.slip_std * normal(rng);
          d_right_m *= 1.0 + options.slip_std * normal(rng);
        }
        internal::StepExactArc(
            d_left_m, d_right_m, true_scales.wheelbase_m, &T_o_b);
      }
      run.has_end = true;
      run.end = {T_o_b.x_m, T_o_b.y_m, internal::NormalizeAngle(T_o_b.yaw_rad)};
      if (options.endpoint_std_m > 0.0) {
        run.end.x_m += options.endpoint_std_m * normal(rng);
        run.end.y_m += options.endpoint_std_m * normal(rng);
      }
      if (options.yaw_std_rad >= 0.0) {
        run.has_end_yaw = true;
        if (options.yaw_std_rad > 0.0) {
          run.end.yaw_rad += options.yaw_std_rad * normal(rng);
        }
      }
      out.runs.push_back(std::move(run));
    }
  }
  *dataset = std::move(out);
  return true;
}

}  // namespace odocal
