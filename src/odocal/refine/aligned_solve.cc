#include "odocal/refine/aligned_solve.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "Eigen/Core"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/covariance.h"
#include "odocal/refine/ground_truth_alignment.h"
#include "odocal/refine/residuals/marker_offset_residual.h"
#include "odocal/refine/solve_cascade.h"
#include "odocal/refine/terms.h"

namespace odocal::internal {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
// The profile search spans the coarse offset +- this: the coarse peak is
// interpolated on a 20 ms grid, and its error is a fraction of that.
constexpr double kClockBracket_s = 0.06;
// Golden-section steps: the bracket shrinks by 0.618 a step, to 10 us.
constexpr int kGoldenSteps = 18;
// The step of the profile's second difference (its curvature gives the std).
constexpr double kCurvatureStep_s = 0.005;
// More of the truth's travel sideways than this (in the robot frame, after
// the mount) and a differential drive cannot explain the recording: with
// 1 % slip and 1 mm truth noise the simulated figure-8s show 0.2-2 %.
constexpr double kMaxSidewaysFraction = 0.15;

// The likelihood ratio (the profile objective's drop) that a mount or a
// clock offset must reach against the identity or 0 to be kept: the 99 %
// quantiles of chi-square with 3 and 1 degrees of freedom. A nuisance the
// data do not ask for costs the error parameters variance (the OptiOdom
// leave-one-recording-out, docs/refinement.md).
constexpr double kMountLikelihoodRatio = 11.345;
constexpr double kClockLikelihoodRatio = 6.635;

// The profile determines the offset when its std is below this fraction of
// the bracket: a flatter profile means the fit hardly depends on it.
constexpr double kMaxClockStdOfBracket = 1.0 / 3.0;

std::string MountText(const Pose2& T_b_s) {
  char buffer[160];
  std::snprintf(buffer,
                sizeof(buffer),
                "x %.4g m, y %.4g m, yaw %.4g deg",
                T_b_s.x_m,
                T_b_s.y_m,
                kDegPerRad * T_b_s.yaw_rad);
  return buffer;
}

bool WithinBox(const Pose2& T_b_s, const SensorMountBox& box) {
  return std::abs(T_b_s.x_m) <= box.max_lever_arm_m &&
         std::abs(T_b_s.y_m) <= box.max_lever_arm_m &&
         std::abs(T_b_s.yaw_rad) <= box.max_yaw_rad;
}

// out->sensor_mount holds the NLS correction D of the start S_c: the mount
// is S = D * S_c, and its covariance J cov(D) J^T with J = dS/dD.
void ComposeMount(const Pose2& start, RefinementResult* out) {
  const Pose2 correction = out->sensor_mount;
  out->sensor_mount = ComposePoses(correction, start);
  const double c = std::cos(correction.yaw_rad);
  const double s = std::sin(correction.yaw_rad);
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
  jacobian(0, 2) = -s * start.x_m - c * start.y_m;
  jacobian(1, 2) = c * start.x_m - s * start.y_m;
  out->sensor_mount_covariance =
      jacobian * out->sensor_mount_covariance * jacobian.transpose();
  out->sensor_mount_cross_covariance =
      out->sensor_mount_cross_covariance * jacobian.transpose();
  const Eigen::MatrixXd& cov = out->sensor_mount_covariance;
  out->sensor_mount_std = {std::sqrt(cov(kLeverArmX, kLeverArmX)),
                           std::sqrt(cov(kLeverArmY, kLeverArmY)),
                           std::sqrt(cov(kMarkerYaw, kMarkerYaw))};
}

// One solve through 'alignment'; 'estimate_mount' frees the correction.
bool SolveThrough(const Dataset& dataset,
                  const RefinementOptions& options,
                  const ErrorParams& start,
                  const GroundTruthAlignment& alignment,
                  bool estimate_mount,
                  RefinementResult* out,
                  std::string* error) {
  Terms terms;
  if (!BuildTerms(dataset, options.segmentation, alignment, &terms, error)) {
    return false;
  }
  SolveWithScaleRule(dataset,
                     options,
                     start,
                     terms,
                     estimate_mount && !terms.segments.empty(),
                     out);
  return true;
}

// -2 log of the segments' profile likelihood, up to a constant, with the
// noise re-estimated: sum over the groups of rows_g log(std_g^2).
double ProfileObjective(const RefinementResult& fit) {
  const double segments = fit.num_residuals / 3.0;
  const double p = fit.segment_position_std_m, y = fit.segment_yaw_std_rad;
  if (!(p > 0.0) || !(y > 0.0)) return std::nan("");
  return 2.0 * segments * std::log(p * p) + segments * std::log(y * y);
}

// Not usable when the truth moves sideways in the robot frame.
void RefuseSideways(const Dataset& dataset,
                    const GroundTruthAlignment& alignment,
                    RefinementResult* out) {
  if (!HasTrajectories(dataset) || !out->usable) return;
  const double fraction = SidewaysFraction(dataset, alignment);
  if (fraction <= kMaxSidewaysFraction) return;
  char buffer[240];
  std::snprintf(buffer,
                sizeof(buffer),
                "the ground truth moves sideways in the robot frame (%.0f %% "
                "of its travel, > %.0f %%): a differential drive cannot "
                "explain it (an omnidirectional or mecanum base?)",
                100.0 * fraction,
                100.0 * kMaxSidewaysFraction);
  out->usable = false;
  out->reason = buffer;
}

// Where the mount starts and whether the solve frees it: none for end poses
// (measured in the run frame), the dataset's fixed mount, the identity where
// the options do not estimate it, else the closed form (the identity where
// the closed form fails). 'reason' says which; true where the solve frees it.
bool ChooseMountStart(const Dataset& dataset,
                      const RefinementOptions& options,
                      double clock_offset_s,
                      Pose2* T_b_s,
                      std::string* reason) {
  const GroundTruthSensor& sensor = dataset.ground_truth_sensor;
  if (!HasTrajectories(dataset)) {
    // End poses are measured in the run frame: no mount.
    return false;
  }
  if (sensor.mount_fixed) {
    *T_b_s = sensor.mount;
    *reason = "fixed by the dataset (" + MountText(sensor.mount) + ")";
    return false;
  }
  if (!options.estimate_sensor_mount) {
    *reason = "not estimated (estimate_sensor_mount = false): the identity";
    return false;
  }
  MountStart mount;
  if (!ClosedFormMount(dataset, clock_offset_s, &mount, reason)) {
    *reason += "; held at the identity";
    return false;
  }
  *T_b_s = mount.T_b_s;
  return true;
}

// Why the freed mount of 'fit' is not kept, "" where it is: the mount and the
// errors not separable, or, for a closed form within the box of the
// identity, no significant likelihood ratio against the solve at the
// identity ('at_identity', left empty where that solve was not needed).
// False only where that solve fails ('error').
bool WhyMountNotKept(const Dataset& dataset,
                     const RefinementOptions& options,
                     const ErrorParams& start,
                     double clock_offset_s,
                     bool near_identity,
                     const RefinementResult& fit,
                     RefinementResult* at_identity,
                     std::string* why,
                     std::string* error) {
  const int num_errors = fit.estimated_scale ? 3 : 2;
  *why = MarkerOffsetNotSeparable(
      fit, num_errors, options.mount_box, options.weak_correlation);
  if (!why->empty() || !near_identity) return true;
  // Estimated only where the data reject the identity.
  if (!SolveThrough(dataset,
                    options,
                    start,
                    {Pose2(), clock_offset_s},
                    false,
                    at_identity,
                    error)) {
    return false;
  }
  const double ratio = ProfileObjective(*at_identity) - ProfileObjective(fit);
  if (!(ratio >= kMountLikelihoodRatio)) {
    char buffer[200];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "the mount is not significant: likelihood ratio %.3g "
                  "against the identity < %.3g (chi-square, 3 degrees of "
                  "freedom, 99 %%)",
                  ratio,
                  kMountLikelihoodRatio);
    *why = buffer;
  }
  return true;
}

// The mount not kept: held at the identity where the closed form is within
// the box of it (as good as the data can tell), else at the closed form and
// 'out' unusable; 'out' is the solve through the held mount ('at_identity'
// where it was solved already). 'reason' says why and where it is held.
bool HoldMount(const Dataset& dataset,
               const RefinementOptions& options,
               const ErrorParams& start,
               const std::string& why,
               bool near_identity,
               RefinementResult* at_identity,
               GroundTruthAlignment* alignment,
               RefinementResult* out,
               std::string* reason,
               std::string* error) {
  const Pose2 closed_form = alignment->T_b_s;
  if (near_identity) alignment->T_b_s = Pose2();
  if (at_identity->num_residuals > 0) {
    *out = std::move(*at_identity);
  } else if (!SolveThrough(
                 dataset, options, start, *alignment, false, out, error)) {
    return false;
  }
  *reason = why + " (closed form: " + MountText(closed_form) + "); held at " +
            (near_identity ? "the identity" : "the closed form");
  if (!near_identity && out->usable) {
    out->usable = false;
    out->reason = "the ground truth's sensor mount is needed (closed form: " +
                  MountText(closed_form) +
                  ") but these drives do not determine it: " + why;
  }
  return true;
}

// The result of a mount that was not estimated: the mount it was held at,
// no std or covariance, and why.
void ReportHeldMount(const Pose2& T_b_s,
                     const std::string& reason,
                     RefinementResult* out) {
  out->sensor_mount_estimated = false;
  out->sensor_mount = T_b_s;
  out->sensor_mount_std = Pose2{};
  out->sensor_mount_covariance.resize(0, 0);
  out->sensor_mount_cross_covariance.resize(0, 0);
  out->sensor_mount_reason = reason;
}

}  // namespace

bool HasTrajectories(const Dataset& dataset) {
  if (dataset.type != ExperimentType::kTrajectories) return false;
  for (const DatasetRun& run : dataset.runs) {
    if (run.ground_truth.size() >= 2) return true;
  }
  return false;
}

// The mount rule: solve through the chosen start; a freed mount is kept only
// where the data separate it from the errors and, near the identity, reject
// the identity; else it is held (HoldMount).
bool SolveAligned(const Dataset& dataset,
                  const RefinementOptions& options,
                  const ErrorParams& start,
                  double clock_offset_s,
                  RefinementResult* out,
                  std::string* error) {
  GroundTruthAlignment alignment;
  alignment.clock_offset_s = clock_offset_s;
  std::string reason;
  const bool estimate = ChooseMountStart(
      dataset, options, clock_offset_s, &alignment.T_b_s, &reason);
  if (!SolveThrough(dataset, options, start, alignment, estimate, out, error)) {
    return false;
  }
  if (estimate) {
    const bool near_identity = WithinBox(alignment.T_b_s, options.mount_box);
    RefinementResult at_identity;
    std::string why;
    if (!WhyMountNotKept(dataset,
                         options,
                         start,
                         clock_offset_s,
                         near_identity,
                         *out,
                         &at_identity,
                         &why,
                         error)) {
      return false;
    }
    if (why.empty()) {
      out->sensor_mount_estimated = true;
      ComposeMount(alignment.T_b_s, out);
      alignment.T_b_s = out->sensor_mount;
      RefuseSideways(dataset, alignment, out);
      return true;
    }
    if (!HoldMount(dataset,
                   options,
                   start,
                   why,
                   near_identity,
                   &at_identity,
                   &alignment,
                   out,
                   &reason,
                   error)) {
      return false;
    }
  }
  RefuseSideways(dataset, alignment, out);
  ReportHeldMount(alignment.T_b_s, reason, out);
  return true;
}

bool RefineClockOffset(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       double coarse_s,
                       RefinementResult* out,
                       std::string* error) {
  // The profile's solves start from the coarse offset's answer, locally.
  RefinementResult at_coarse;
  if (!SolveAligned(dataset, options, start, coarse_s, &at_coarse, error)) {
    return false;
  }
  RefinementOptions local = options;
  local.start_strategy = StartStrategy::kGiven;
  const ErrorParams from{at_coarse.e_b, at_coarse.e_d, at_coarse.e_s};
  bool failed = false;
  const auto objective = [&](double offset_s) {
    RefinementResult fit;
    if (!SolveAligned(dataset, local, from, offset_s, &fit, error)) {
      failed = true;
      return std::nan("");
    }
    return ProfileObjective(fit);
  };
  constexpr double kGolden = 0.6180339887498949;
  double a = coarse_s - kClockBracket_s, b = coarse_s + kClockBracket_s;
  double x1 = b - kGolden * (b - a), x2 = a + kGolden * (b - a);
  double f1 = objective(x1), f2 = objective(x2);
  for (int step = 0; step < kGoldenSteps && !failed; ++step) {
    if (f1 < f2) {
      b = x2, x2 = x1, f2 = f1;
      x1 = b - kGolden * (b - a);
      f1 = objective(x1);
    } else {
      a = x1, x1 = x2, f1 = f2;
      x2 = a + kGolden * (b - a);
      f2 = objective(x2);
    }
  }
  if (failed) return false;
  const double best_s = f1 < f2 ? x1 : x2;
  const double h = kCurvatureStep_s;
  const double curvature = (objective(best_s + h) - 2.0 * objective(best_s) +
                            objective(best_s - h)) /
                           (h * h);
  if (failed) return false;
  const double std_s =
      curvature > 0.0 ? std::sqrt(2.0 / curvature) : std::nan("");
  const bool determined = std::isfinite(std_s) &&
                          std_s < kMaxClockStdOfBracket * kClockBracket_s &&
                          std::abs(best_s - coarse_s) < 0.99 * kClockBracket_s;
  // Kept only where the data reject the wheels' own clock.
  const double ratio = objective(0.0) - objective(best_s);
  if (failed) return false;
  if (!(ratio >= kClockLikelihoodRatio)) {
    if (!SolveAligned(dataset, options, start, 0.0, out, error)) return false;
    char buffer[240];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "the clock offset %.4g s is not significant: likelihood "
                  "ratio %.3g against 0 < %.3g (chi-square, 1 degree of "
                  "freedom, 99 %%); held at 0",
                  best_s,
                  ratio,
                  kClockLikelihoodRatio);
    out->clock_offset_s = 0.0;
    out->clock_offset_reason = buffer;
    return true;
  }
  const double offset_s = determined ? best_s : coarse_s;
  if (!SolveAligned(dataset, options, start, offset_s, out, error)) {
    return false;
  }
  out->clock_offset_s = offset_s;
  if (determined) {
    // -log L = objective / 2: var = 1 / (curvature / 2).
    out->clock_offset_estimated = true;
    out->clock_offset_s_std = std_s;
    return true;
  }
  // The yaw rates show the offset, the fit hardly depends on it within the
  // bracket: the coarse value stands, without a std.
  char buffer[240];
  std::snprintf(buffer,
                sizeof(buffer),
                "the fit hardly depends on the clock offset near the yaw "
                "rates' %.4g s (profile std %.3g s): held there, no std",
                coarse_s,
                std_s);
  out->clock_offset_reason = buffer;
  return true;
}

}  // namespace odocal::internal
