#include "odocal/ros/truth_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/odometry.h"
#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

// A run's start and end are looked up this far outside its span
// (runs.cc, kMaxTruthGap_s): the stream is checked over the same stretch.
constexpr double kMargin_s = 0.5;

std::string Format(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), format, value);
  return buffer;
}

std::string Metres(double value) { return Format("%.3f", value) + " m"; }
std::string Degrees(double rad) { return Format("%.0f", rad * 180 / M_PI); }

// "ground_truth.topic /mocap/robot/pose" or, for TF, with the frame pair.
std::string TruthLabel(const ImportConfig& config) {
  std::string label = "ground_truth.topic " + config.truth.topic;
  if (config.truth.source == TruthSource::kTf) {
    label += " (" + config.truth.parent_frame + " -> " +
             config.truth.child_frame + ")";
  }
  return label;
}

std::string At(double t_s) { return "t = " + Format("%.2f", t_s) + " s"; }

std::string RunLabel(size_t index, const ImportedRun& row) {
  return "run " + std::to_string(index + 1) + " (" +
         Format("%.2f", row.start_s) + ".." + Format("%.2f", row.end_s) + " s)";
}

// Lost track (the exact origin after another pose), jumps faster than a
// robot drives, and an up coordinate that spans like a ground-plane one,
// over the samples [begin, end).
bool CheckStream(const ImportConfig& config,
                 const std::vector<TrajectorySample>& truth,
                 const std::vector<double>& up_m,
                 size_t begin,
                 size_t end,
                 std::string* error) {
  const std::string label = TruthLabel(config);
  bool seen_elsewhere = false;
  double min_x = INFINITY, max_x = -INFINITY, min_y = INFINITY,
         max_y = -INFINITY, min_up = INFINITY, max_up = -INFINITY;
  for (size_t i = begin; i < end; ++i) {
    const Pose2& p = truth[i].T_w_b;
    const bool at_origin = p.x_m == 0.0 && p.y_m == 0.0 && up_m[i] == 0.0;
    if (at_origin && seen_elsewhere) {
      const Pose2& q = truth[i - 1].T_w_b;
      return Fail(error,
                  label + ": the pose at " + At(truth[i].t_s) +
                      " is exactly (0, 0, 0) after (" + Format("%.3f", q.x_m) +
                      ", " + Format("%.3f", q.y_m) + ") at " +
                      At(truth[i - 1].t_s) +
                      ": the tracker lost the body (motion capture reports "
                      "the origin then); record the session again or cut "
                      "the bag");
    }
    seen_elsewhere = seen_elsewhere || !at_origin;
    if (i > begin) {
      const Pose2& q = truth[i - 1].T_w_b;
      const double step_m = std::hypot(p.x_m - q.x_m, p.y_m - q.y_m);
      const double dt_s = truth[i].t_s - truth[i - 1].t_s;
      if (step_m > kMaxTruthSpeed_mps * dt_s + kTruthJumpSlack_m) {
        return Fail(error,
                    label + ": the pose jumps " + Metres(step_m) + " in " +
                        Format("%.3f", dt_s) + " s at " + At(truth[i].t_s) +
                        ", faster than " + Format("%g", kMaxTruthSpeed_mps) +
                        " m/s: the tracker swapped or lost the body; record "
                        "the session again or cut the bag");
      }
    }
    min_x = std::min(min_x, p.x_m), max_x = std::max(max_x, p.x_m);
    min_y = std::min(min_y, p.y_m), max_y = std::max(max_y, p.y_m);
    min_up = std::min(min_up, up_m[i]), max_up = std::max(max_up, up_m[i]);
  }
  if (end <= begin) return true;
  const double plane_m = std::hypot(max_x - min_x, max_y - min_y);
  const double up_span_m = max_up - min_up;
  if (up_span_m > std::max(kMinUpSpan_m, kMaxUpSpanFraction * plane_m)) {
    const bool z_up = config.truth.up_axis == UpAxis::kZ;
    return Fail(error,
                "ground_truth.up_axis: " + std::string(z_up ? "z" : "y") +
                    ": the pose's " + (z_up ? "z" : "y") +
                    " (the up axis) spans " + Metres(up_span_m) +
                    " during the runs while the ground plane (" +
                    (z_up ? "x-y" : "x-z") + ") spans " + Metres(plane_m) +
                    "; a robot on a floor keeps its height: the truth is " +
                    (z_up ? "Y" : "Z") + " up (up_axis: " + (z_up ? "y" : "z") +
                    ") on " + config.truth.topic);
  }
  return true;
}

// The wheels' signed distance (nominal robot) at each sample of 'log'.
std::vector<double> WheelDistances(const RobotParams& robot,
                                   const std::vector<EncoderSample>& log) {
  const WheelScales<double> scales = WheelScalesOf<double>(robot);
  const double left_m = scales.left_m_per_count;
  const double right_m = scales.right_m_per_count;
  std::vector<double> s(log.size(), 0.0);
  for (size_t i = 0; i < log.size(); ++i) {
    s[i] = 0.5 * (double(log[i].left_ticks - log[0].left_ticks) * left_m +
                  double(log[i].right_ticks - log[0].right_ticks) * right_m);
  }
  return s;
}

// 'values' over the times of 'log', linearly interpolated at 't_s'.
double At(const std::vector<EncoderSample>& log,
          const std::vector<double>& values,
          double t_s) {
  const auto upper = std::upper_bound(
      log.begin(), log.end(), t_s, [](double t, const EncoderSample& s) {
        return t < s.t_s;
      });
  if (upper == log.begin()) return values.front();
  if (upper == log.end()) return values.back();
  const size_t i = size_t(upper - log.begin());
  const double w = (t_s - log[i - 1].t_s) / (log[i].t_s - log[i - 1].t_s);
  return values[i - 1] + w * (values[i] - values[i - 1]);
}

// The cosine between the truth's forward motion and the wheels' distance on
// kForwardWindows windows of the truth samples [begin, end); NaN when the
// wheels drive too little.
double ForwardCosine(const std::vector<TrajectorySample>& truth,
                     size_t begin,
                     size_t end,
                     const std::vector<EncoderSample>& log,
                     const std::vector<double>& distance_m) {
  double forward[kForwardWindows] = {}, wheels[kForwardWindows] = {};
  const double t0_s = truth[begin].t_s;
  const double span_s = truth[end - 1].t_s - t0_s;
  if (!(span_s > 0.0)) return NAN;
  for (size_t i = begin + 1; i < end; ++i) {
    const Pose2& p = truth[i].T_w_b;
    const Pose2& q = truth[i - 1].T_w_b;
    const double yaw = q.yaw_rad + 0.5 * NormalizeAngle(p.yaw_rad - q.yaw_rad);
    const int k =
        std::min(kForwardWindows - 1,
                 int((truth[i].t_s - t0_s) / span_s * kForwardWindows));
    forward[k] +=
        std::cos(yaw) * (p.x_m - q.x_m) + std::sin(yaw) * (p.y_m - q.y_m);
    wheels[k] += At(log, distance_m, truth[i].t_s) -
                 At(log, distance_m, truth[i - 1].t_s);
  }
  double dot = 0.0, forward_sq = 0.0, wheels_sq = 0.0, driven_m = 0.0;
  for (int k = 0; k < kForwardWindows; ++k) {
    dot += forward[k] * wheels[k];
    forward_sq += forward[k] * forward[k];
    wheels_sq += wheels[k] * wheels[k];
    driven_m += std::abs(wheels[k]);
  }
  if (driven_m < kMinExcursion_m || !(forward_sq > 0.0)) return NAN;
  return dot / std::sqrt(forward_sq * wheels_sq);
}

// Frozen or rescaled truth, opposite or missing turns, and (with
// 'check_forward') driving against the truth, in one run (truth samples
// [begin, end)).
bool CheckRun(const ImportConfig& config,
              const std::vector<TrajectorySample>& truth,
              size_t begin,
              size_t end,
              const DatasetRun& run,
              const std::string& label,
              bool check_forward,
              std::string* error) {
  const std::string truth_label = TruthLabel(config);
  const std::vector<Pose2> odometry =
      OdometryTrajectory(config.robot, run.encoders);
  double odometry_m = 0.0, truth_m = 0.0, truth_turn_rad = 0.0;
  for (const Pose2& pose : odometry) {
    odometry_m = std::max(odometry_m, std::hypot(pose.x_m, pose.y_m));
  }
  const Pose2& first = truth[begin].T_w_b;
  for (size_t i = begin; i < end; ++i) {
    const Pose2& p = truth[i].T_w_b;
    truth_m =
        std::max(truth_m, std::hypot(p.x_m - first.x_m, p.y_m - first.y_m));
    if (i > begin) {
      truth_turn_rad += NormalizeAngle(p.yaw_rad - truth[i - 1].T_w_b.yaw_rad);
    }
  }
  if (odometry_m >= kMinExcursion_m) {
    const double ratio = truth_m / odometry_m;
    if (ratio < kMinExcursionRatio || ratio > kMaxExcursionRatio) {
      return Fail(
          error,
          truth_label + ": in " + label + " the truth gets at most " +
              Metres(truth_m) + " from the run's start while the wheels' " +
              "odometry gets " + Metres(odometry_m) +
              (ratio < kMinExcursionRatio
                   ? ": the truth is frozen or stale (a tracker that stopped "
                     "updating), or the wrong body"
                   : ": the truth is in other units (mm?) or the wheels' "
                     "robot.wheel_diameter_m / counts_per_rev are off"));
    }
  }
  const double wheel_turn_rad = odometry.back().yaw_rad;
  const std::string turns = truth_label + ": in " + label +
                            " the wheels turn " + Degrees(wheel_turn_rad) +
                            " deg and the truth " + Degrees(truth_turn_rad) +
                            " deg";
  if (std::max(std::abs(wheel_turn_rad), std::abs(truth_turn_rad)) >=
      kMinTurnToCompare_rad) {
    if (wheel_turn_rad * truth_turn_rad < 0.0 &&
        std::abs(truth_turn_rad) >= kMinTurnToCompare_rad) {
      return Fail(error,
                  turns +
                      ": they turn opposite ways; wheels.left_joint and "
                      "right_joint (or left_field and right_field) look "
                      "swapped, or the truth is mirrored");
    }
    const double ratio =
        std::abs(wheel_turn_rad) / std::max(std::abs(truth_turn_rad), 1e-9);
    if (ratio > kMaxTurnRatio || ratio < 1.0 / kMaxTurnRatio) {
      return Fail(error,
                  turns +
                      ": the truth's orientation does not follow the robot "
                      "(ground_truth.up_axis, or the body's frame), or "
                      "robot.wheelbase_m is far off");
    }
  }
  if (!check_forward) return true;
  const double cosine =
      ForwardCosine(truth,
                    begin,
                    end,
                    run.encoders,
                    WheelDistances(config.robot, run.encoders));
  if (cosine < kMinForwardCosine) {
    return Fail(error,
                truth_label + ": in " + label +
                    " the wheels drive against or across the truth's heading "
                    "(cosine " +
                    Format("%.2f", cosine) +
                    "): both wheel joints count backwards, or the tracked "
                    "body's x axis is not the robot's forward axis");
  }
  return true;
}

size_t FirstAtOrAfter(const std::vector<TrajectorySample>& truth, double t_s) {
  return size_t(std::lower_bound(truth.begin(),
                                 truth.end(),
                                 t_s,
                                 [](const TrajectorySample& s, double t) {
                                   return s.t_s < t;
                                 }) -
                truth.begin());
}

}  // namespace

bool CheckTruthAgainstWheels(const ImportConfig& config,
                             const std::vector<TrajectorySample>& truth_w,
                             const std::vector<double>& truth_up_m,
                             const Dataset& dataset,
                             const std::vector<ImportedRun>& rows,
                             std::string* error) {
  if (rows.empty() || truth_w.size() != truth_up_m.size() ||
      rows.size() != dataset.runs.size()) {
    return true;
  }
  if (!CheckStream(config,
                   truth_w,
                   truth_up_m,
                   FirstAtOrAfter(truth_w, rows.front().start_s - kMargin_s),
                   FirstAtOrAfter(truth_w, rows.back().end_s + kMargin_s),
                   error)) {
    return false;
  }
  // A trajectory's sensor mount is the refinement's to estimate, any yaw
  // (docs/refinement.md, "Sensor mount and clock"): its truth may point any
  // way. Ends taken from the truth, or a fixed mount, must face forward.
  const bool check_forward = dataset.type != ExperimentType::kTrajectories ||
                             dataset.ground_truth_sensor.mount_fixed;
  for (size_t i = 0; i < rows.size(); ++i) {
    const size_t begin = FirstAtOrAfter(truth_w, rows[i].start_s);
    const size_t end = FirstAtOrAfter(truth_w, rows[i].end_s);
    if (end < begin + 2) continue;
    if (!CheckRun(config,
                  truth_w,
                  begin,
                  end,
                  dataset.runs[i],
                  RunLabel(i, rows[i]),
                  check_forward,
                  error)) {
      return false;
    }
  }
  return true;
}

}  // namespace odocal::internal
