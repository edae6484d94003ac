// The relative-motions simulator (include/odocal/simulation.h; the model:
// core/relative_motion_model.h).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/simulation.h"
#include "odocal/util/fail.h"

namespace odocal {

using internal::Fail;

namespace {

bool PositiveFinite(double value) {
  return value > 0.0 && std::isfinite(value);
}
bool NonNegativeFinite(double value) {
  return value >= 0.0 && std::isfinite(value);
}

// Commanded speed (m/s) and yaw rate (rad/s) of one interval. A turn or a
// straight has a magnitude uniform in [0.3, 1] of its maximum, so that no
// interval of those paths is (nearly) at rest; an arc draws both uniform in
// [-max, max].
struct Command {
  double speed_mps = 0.0;
  double yaw_rate_rad_s = 0.0;
};

Command DrawCommand(const MotionSimulationOptions& options,
                    std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto signed_magnitude = [&](double max) {
    const double u = unit(*rng);
    return (u < 0.0 ? -1.0 : 1.0) * max * (0.3 + 0.7 * std::abs(u));
  };
  Command command;
  switch (options.path) {
    case MotionPath::kMixed:
      command.speed_mps = options.max_speed_mps * unit(*rng);
      command.yaw_rate_rad_s = options.max_yaw_rate_rad_s * unit(*rng);
      break;
    case MotionPath::kTurnsOnly:
      command.yaw_rate_rad_s = signed_magnitude(options.max_yaw_rate_rad_s);
      break;
    case MotionPath::kStraightsOnly:
      command.speed_mps = signed_magnitude(options.max_speed_mps);
      break;
  }
  return command;
}

}  // namespace

bool MotionSimulationOptions::IsValid(std::string* error) const {
  RobotParams robot = nominal;
  robot.counts_per_rev = internal::kRadiansPerRev;
  std::string robot_error;
  if (!robot.IsValid(&robot_error)) return Fail(error, "robot: " + robot_error);
  if (!PositiveFinite(errors.e_b))
    return Fail(error, "e_b: must be a positive finite number");
  if (!PositiveFinite(errors.e_d))
    return Fail(error, "e_d: must be a positive finite number");
  if (!PositiveFinite(errors.e_s))
    return Fail(error, "e_s: must be a positive finite number");
  if (!std::isfinite(sensor_mount.x_m) || !std::isfinite(sensor_mount.y_m) ||
      !std::isfinite(sensor_mount.yaw_rad)) {
    return Fail(error, "sensor_mount: must be finite");
  }
  if (runs < 1) return Fail(error, "runs: must be >= 1");
  if (intervals_per_run < 1)
    return Fail(error, "intervals_per_run: must be >= 1");
  // About 1e8 intervals in all is beyond any session (and any memory).
  if (double(runs) * double(intervals_per_run) > 1e8)
    return Fail(error, "runs * intervals_per_run: more than 1e8 intervals");
  if (!PositiveFinite(interval_s))
    return Fail(error, "interval_s: must be a positive finite number");
  if (!NonNegativeFinite(max_speed_mps))
    return Fail(error, "max_speed_mps: must be a finite number >= 0");
  if (!NonNegativeFinite(max_yaw_rate_rad_s))
    return Fail(error, "max_yaw_rate_rad_s: must be a finite number >= 0");
  if (!NonNegativeFinite(slip_std))
    return Fail(error, "slip_std: must be a finite number >= 0");
  if (!NonNegativeFinite(motion_position_std_m))
    return Fail(error, "motion_position_std_m: must be a finite number >= 0");
  if (!NonNegativeFinite(motion_yaw_std_rad))
    return Fail(error, "motion_yaw_std_rad: must be a finite number >= 0");
  if (!(outlier_fraction >= 0.0 && outlier_fraction < 1.0))
    return Fail(error, "outlier_fraction: must be in [0, 1)");
  if (!std::isfinite(gyro_bias_rad_s))
    return Fail(error, "gyro_bias_rad_s: must be finite");
  return true;
}

bool SimulateRelativeMotions(const MotionSimulationOptions& options,
                             Dataset* dataset,
                             std::string* error) {
  CHECK(dataset != nullptr);
  if (!options.IsValid(error)) return false;
  RobotParams robot = options.nominal;
  robot.counts_per_rev = internal::kRadiansPerRev;
  // Metres per radian of the actual wheels (avg diameter model) and of the
  // nominal ones, which command the wheels.
  const internal::WheelScales<double> true_radii =
      internal::WheelScalesFromErrors(
          robot, options.errors.e_b, options.errors.e_d, options.errors.e_s);
  const double nominal_left_m = 0.5 * robot.wheel_diameter_left_m;
  const double nominal_right_m = 0.5 * robot.wheel_diameter_right_m;
  const internal::Pose2T<double> mount{options.sensor_mount.x_m,
                                       options.sensor_mount.y_m,
                                       options.sensor_mount.yaw_rad};

  Dataset out;
  out.name = options.name;
  out.format = "odocal/1";
  out.robot = robot;
  out.type = ExperimentType::kRelativeMotions;
  out.motions_yaw_only = options.yaw_only;
  out.has_truth = true;
  out.truth = options.errors;
  out.truth_model = DiameterModel::kAvg;

  // The size of a failed scan match: a motion uniform over the largest the
  // session commands in one interval (at least 0.1 m and 0.1 rad).
  const double gross_position_m =
      std::max(0.1, options.max_speed_mps * options.interval_s);
  const double gross_yaw_rad =
      std::max(0.1, options.max_yaw_rate_rad_s * options.interval_s);

  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int r = 0; r < options.runs; ++r) {
    DatasetRun run;
    char id[32];
    std::snprintf(id, sizeof(id), "run-%02d", r + 1);
    run.id = id;
    run.motions.reserve(size_t(options.intervals_per_run));
    for (int k = 0; k < options.intervals_per_run; ++k) {
      const Command command = DrawCommand(options, &rng);
      const double dt_s = options.interval_s;
      // The wheels' speeds (m/s) of the commanded speed and yaw rate.
      const internal::WheelArcs<double> wheel_mps = internal::WheelArcsOf(
          command.speed_mps, command.yaw_rate_rad_s, robot.wheelbase_m);
      RelativeMotion motion;
      motion.t_s = dt_s * double(k);
      motion.dt_s = dt_s;
      motion.left_rad = wheel_mps.left_m * dt_s / nominal_left_m;
      motion.right_rad = wheel_mps.right_m * dt_s / nominal_right_m;
      double true_left_rad = motion.left_rad;
      double true_right_rad = motion.right_rad;
      if (options.slip_std > 0.0) {
        true_left_rad *= 1.0 + options.slip_std * normal(rng);
        true_right_rad *= 1.0 + options.slip_std * normal(rng);
      }
      const internal::Pose2T<double> s = internal::PredictSensorMotion(
          true_radii, true_left_rad, true_right_rad, mount);
      Pose2& measured = motion.sensor_motion;
      if (options.yaw_only) {
        measured.yaw_rad = s.yaw_rad + options.gyro_bias_rad_s * dt_s +
                           options.motion_yaw_std_rad * normal(rng);
      } else {
        measured = {s.x_m + options.motion_position_std_m * normal(rng),
                    s.y_m + options.motion_position_std_m * normal(rng),
                    s.yaw_rad + options.motion_yaw_std_rad * normal(rng)};
      }
      if (options.outlier_fraction > 0.0 &&
          uniform(rng) < options.outlier_fraction) {
        // A failed match: a uniformly random motion, nothing of the true one.
        measured.yaw_rad = gross_yaw_rad * (2.0 * uniform(rng) - 1.0);
        if (!options.yaw_only) {
          measured.x_m = gross_position_m * (2.0 * uniform(rng) - 1.0);
          measured.y_m = gross_position_m * (2.0 * uniform(rng) - 1.0);
        }
      }
      run.motions.push_back(motion);
    }
    out.runs.push_back(std::move(run));
  }
  *dataset = std::move(out);
  return true;
}

}  // namespace odocal
