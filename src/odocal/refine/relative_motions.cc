// The relative-motions estimator (relative_motions.h; docs/methods.md,
// "Relative motions").
#include "odocal/refine/relative_motions.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <utility>
#include <vector>

#include "Eigen/Dense"
#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/relative_motions_closed_form.h"
#include "odocal/refine/relative_motions_fit.h"
#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

// A free E parameter this close to a bound of the box is on it (Ceres
// projects onto the bound exactly).
constexpr double kOnBound = 1e-6;

std::string Number(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

bool CheckRows(const Dataset& dataset,
               std::vector<const RelativeMotion*>* motions,
               std::string* error) {
  for (const DatasetRun& run : dataset.runs) {
    for (size_t k = 0; k < run.motions.size(); ++k) {
      const RelativeMotion& m = run.motions[k];
      const Pose2& s = m.sensor_motion;
      for (double v :
           {m.dt_s, m.left_rad, m.right_rad, s.x_m, s.y_m, s.yaw_rad}) {
        if (!std::isfinite(v)) {
          return Fail(error,
                      "run " + run.id + ": interval " + std::to_string(k + 1) +
                          ": a value is not finite");
        }
      }
      motions->push_back(&m);
    }
  }
  return true;
}

int CountMoving(const std::vector<const RelativeMotion*>& motions) {
  int moving = 0;
  for (const RelativeMotion* m : motions) {
    if (std::max(std::abs(m->left_rad), std::abs(m->right_rad)) >=
        kRestRotation_rad) {
      ++moving;
    }
  }
  return moving;
}

// The start: the closed form, clamped into the box; or 'fallback' with the
// mount yaw that best explains the translations (a grid of 72 yaws).
void StartFit(const Dataset& dataset,
              const RefinementOptions& options,
              const ErrorParams& fallback,
              MotionFit* fit,
              RefinementResult* out) {
  const MotionsClosedForm closed = ClosedFormRelativeMotions(
      dataset.robot, fit->motions, dataset.motions_yaw_only);
  out->closed_form_usable = closed.ok;
  out->closed_form_reason = closed.reason;
  ErrorParams e = fallback;
  if (closed.ok) {
    out->closed_form = closed.errors;
    out->closed_form_sensor_mount = closed.mount;
    out->closed_form_gyro_bias_rad_s = closed.gyro_bias_rad_s;
    e = closed.errors;
  }
  const ParameterBox& box = options.box;
  fit->params[kFitEb] = std::clamp(e.e_b, box.e_b_min, box.e_b_max);
  fit->params[kFitEd] = std::clamp(e.e_d, box.e_d_min, box.e_d_max);
  fit->params[kFitEs] = std::clamp(e.e_s, box.e_s_min, box.e_s_max);
  if (dataset.motions_yaw_only) {
    fit->params[kFitBias] = closed.ok ? closed.gyro_bias_rad_s : 0.0;
    return;
  }
  if (closed.ok) {
    fit->params[kFitMountX] = closed.mount.x_m;
    fit->params[kFitMountY] = closed.mount.y_m;
    fit->params[kFitMountYaw] = closed.mount.yaw_rad;
    return;
  }
  double best_cost = INFINITY;
  double best_yaw = 0.0;
  fit->params[kFitMountX] = fit->params[kFitMountY] = 0.0;
  for (int i = 0; i < 72; ++i) {
    fit->params[kFitMountYaw] = -M_PI + 2.0 * M_PI * i / 72.0;
    const double cost = fit->PositionCost();
    if (cost < best_cost) {
      best_cost = cost;
      best_yaw = fit->params[kFitMountYaw];
    }
  }
  fit->params[kFitMountYaw] = best_yaw;
}

// The held parameters the dataset and the options impose: E_s for a gyro
// (it never sees a length) or ScaleMode::kHold, the mount when fixed by the
// dataset or not estimated.
void ImposedHolds(const Dataset& dataset,
                  const RefinementOptions& options,
                  MotionFit* fit,
                  FitReasons* reasons) {
  if (dataset.motions_yaw_only) {
    fit->held[kFitEs] = true;
    reasons->e_s =
        "a yaw-only sensor (a gyro) observes r / b, never the scale: held "
        "at 1, E_b is b / r_mean relative to the nominal";
    fit->params[kFitEs] = 1.0;
    reasons->mount = "a yaw-only sensor (a gyro) sees no mount";
    for (int i : {kFitMountY, kFitMountYaw}) fit->held[i] = true;
    return;
  }
  if (options.scale == ScaleMode::kHold) {
    fit->held[kFitEs] = true;
    fit->params[kFitEs] = 1.0;
    reasons->e_s = "held at 1 (scale: hold)";
  }
  const GroundTruthSensor& sensor = dataset.ground_truth_sensor;
  if (sensor.mount_fixed || !options.estimate_sensor_mount) {
    const Pose2 mount = sensor.mount_fixed ? sensor.mount : Pose2();
    fit->params[kFitMountX] = mount.x_m;
    fit->params[kFitMountY] = mount.y_m;
    fit->params[kFitMountYaw] = mount.yaw_rad;
    for (int i : {kFitMountX, kFitMountY, kFitMountYaw}) fit->held[i] = true;
    reasons->mount = sensor.mount_fixed
                         ? "fixed by the dataset"
                         : "not estimated (estimate_sensor_mount = false)";
  }
}

// Trims, fits and re-estimates the noise (relative_motions.h): at most
// kTrimRounds rounds, then the fit in the inlier noise.
bool TrimAndFit(const RefinementOptions& options,
                MotionFit* fit,
                std::string* error) {
  // The first round trims at the start (the closed form, or the last fit).
  for (int round = 0; round < kTrimRounds; ++round) {
    fit->SetRobustNoise();
    if (fit->Trim() == 0) break;
    fit->GaussNewtonStep(options.box);
  }
  fit->SetInlierNoise();
  if (!fit->Solve(options, error)) return false;
  fit->SetInlierNoise();
  return true;
}

// The observability rule, applied to the fit's current point; when it holds
// more than before, the fit is run again with those held.
bool ApplyObservability(const RefinementOptions& options,
                        MotionFit* fit,
                        FitReasons* reasons,
                        std::string* error) {
  for (int pass = 0; pass < 2; ++pass) {
    if (!fit->HoldUnobserved(options, reasons)) return true;
    if (!TrimAndFit(options, fit, error)) return false;
  }
  return true;
}

void FillUsability(const RefinementOptions& options,
                   const MotionFit& fit,
                   const FitReasons& reasons,
                   RefinementResult* out) {
  const ParameterBox& box = options.box;
  const double lo[3] = {box.e_b_min, box.e_d_min, box.e_s_min};
  const double hi[3] = {box.e_b_max, box.e_d_max, box.e_s_max};
  const char* names[3] = {"E_b", "E_d", "E_s"};
  out->usable = true;
  if (fit.held[kFitEb] && fit.held[kFitEd] && fit.held[kFitEs]) {
    out->usable = false;
    out->reason =
        "singular: the motions determine none of E_b, E_d, E_s (no turning "
        "and no travel the model can use)";
    return;
  }
  if (!reasons.bias.empty()) {  // Yaw-only: the bias held.
    out->usable = false;
    out->reason = "singular: the gyro's rate bias is " + reasons.bias +
                  ", and E_b, E_d without it would absorb it";
    return;
  }
  // E_b and E_d are what a correction of the odometry needs (the
  // ros2_control multipliers): one of them held at 1 is a guess, not an
  // estimate. The record keeps what was observed, with the reasons.
  if (fit.held[kFitEb] || fit.held[kFitEd]) {
    const std::string missing = fit.held[kFitEb] && fit.held[kFitEd]
                                    ? "E_b and E_d"
                                    : (fit.held[kFitEb] ? "E_b" : "E_d");
    out->usable = false;
    out->reason = "not determined: these motions do not observe " + missing +
                  " (turns alone see b / r only, straights alone the scale "
                  "and the sensor's yaw; drive arcs, or turns and "
                  "straights both)";
    return;
  }
  if (out->termination != ceres::CONVERGENCE) {
    out->usable = false;
    out->reason = "not converged: " + out->message;
    return;
  }
  for (int i = 0; i < 3; ++i) {
    if (fit.held[i]) continue;
    if (fit.params[i] - lo[i] < kOnBound || hi[i] - fit.params[i] < kOnBound) {
      out->usable = false;
      out->reason = std::string(names[i]) + " = " + Number(fit.params[i]) +
                    " is on the bound of the box";
      return;
    }
  }
  if (!fit.CovarianceOk()) {
    out->usable = false;
    out->reason =
        "singular: the information of the free parameters is not "
        "invertible";
  }
}

}  // namespace

bool RefineRelativeMotions(const Dataset& dataset,
                           const RefinementOptions& options,
                           const ErrorParams& start,
                           RefinementResult* result,
                           std::string* error) {
  if (dataset.type != ExperimentType::kRelativeMotions) {
    return Fail(error, "refinement: not a relative-motions dataset");
  }
  RefinementResult out;
  MotionFit fit(dataset.robot, dataset.motions_yaw_only);
  if (!CheckRows(dataset, &fit.motions, error)) return false;
  out.num_intervals = int(fit.motions.size());
  const int moving = CountMoving(fit.motions);
  if (moving == 0) {
    out.reason = "no motion: no interval turns a wheel by " +
                 Number(kRestRotation_rad) + " rad or more";
  } else if (moving < kMinMotionIntervals) {
    out.reason = "too few intervals: " + std::to_string(moving) +
                 " that move (at least " + std::to_string(kMinMotionIntervals) +
                 ")";
  }
  if (!out.reason.empty()) {
    out.usable = false;
    out.corrected = dataset.robot;
    out.e_s_reason = out.reason;
    out.sensor_mount_reason = out.reason;
    *result = std::move(out);
    return true;
  }
  fit.BuildCostFunctions();
  FitReasons reasons;
  // The start first: the holds then set the values they hold at.
  StartFit(dataset, options, start, &fit, &out);
  ImposedHolds(dataset, options, &fit, &reasons);
  fit.SetRobustNoise();
  out.initial_cost = fit.Cost();
  fit.HoldUnobserved(options, &reasons);
  if (!TrimAndFit(options, &fit, error)) return false;
  if (!ApplyObservability(options, &fit, &reasons, error)) return false;
  fit.FillResult(reasons, &out);
  FillUsability(options, fit, reasons, &out);
  *result = std::move(out);
  return true;
}

}  // namespace odocal::internal
