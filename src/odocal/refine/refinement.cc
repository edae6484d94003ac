// RefineCalibration and its solve cascade (docs/refinement.md, "The solve
// cascade"). Each level decides one thing and calls the level below it once
// or more; the file of each is on the right (src/odocal/refine/).
//
//  RefineCalibration                                              refinement.cc
//  |  relative_motions datasets: their own model and start
//  |  (RefineRelativeMotions), not this cascade             relative_motions.cc
//  `- 1 clock offset: the dataset's; else the yaw rates' coarse
//     peak (CoarseClockOffset) refined on the         ground_truth_alignment.cc
//     segments' profile likelihood (RefineClockOffset),
//     held at 0 where not significant                          aligned_solve.cc
//     `- 2 mount rule: the dataset's; else the closed form
//        (ClosedFormMount) refined in the NLS, kept where separable
//        and significant, else held (SolveAligned)             aligned_solve.cc
//        the terms at that offset and mount: BuildTerms                terms.cc
//        `- 3 E_s rule: free where the segments separate it from
//           E_b, else held at 1 (SolveWithScaleRule)           solve_cascade.cc
//           `- one solve and its diagnostics (SolveTerms)      solve_cascade.cc
//              4 noise groups: solve from the start, re-estimate
//                the unknown stds, re-solve
//                (SolveWithNoiseGroups)                         noise_groups.cc
//              5 starts (--start=global): the grid screen's
//                minima at those weights (ScreenGrid,
//                SolveFromGridMinima)                           global_start.cc
//              each solve: SolveFrom                                 problem.cc
//                with the StoppingRule                         stopping_rule.cc
//              then covariance, weak direction, runner-up
//                (EstimateCovariance, FindRunnerUp)               covariance.cc
//
// What the residuals measure travels down as internal::Terms (terms.h), what
// a solve estimates as internal::SolveMode (problem.h): the mount rule
// decides estimate_sensor_mount, the E_s rule estimate_scale. This file also
// holds RefinementOptions::IsValid and RefinementResult::BriefReport.

#include "odocal/refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/refine/aligned_solve.h"
#include "odocal/refine/ground_truth_alignment.h"
#include "odocal/refine/relative_motions.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

// The clock offset search's upper bound: a minute is far past any two
// recordings of one drive, and the search costs linear time in it.
constexpr double kMaxClockOffsetLimit_s = 60.0;

bool ValidateInput(const Dataset& dataset,
                   const RefinementOptions& options,
                   const ErrorParams& start,
                   RefinementResult* result,
                   std::string* error) {
  CHECK(result != nullptr) << "RefineCalibration: null result";
  std::string message;
  if (!options.IsValid(&message)) {
    return Fail(error, "refinement options: " + message);
  }
  if (!dataset.robot.IsValid(&message)) return Fail(error, "robot: " + message);
  for (double value : {start.e_b, start.e_d, start.e_s}) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      return Fail(error, "refinement start: E_b, E_d, E_s must be > 0");
    }
  }
  return true;
}

}  // namespace

const char* LossTypeName(LossType loss) {
  switch (loss) {
    case LossType::kNone:
      return "none";
    case LossType::kHuber:
      return "huber";
    case LossType::kCauchy:
      return "cauchy";
  }
  return "none";
}

bool ParseLossType(const std::string& name, LossType* loss) {
  if (name == "none") {
    *loss = LossType::kNone;
  } else if (name == "huber") {
    *loss = LossType::kHuber;
  } else if (name == "cauchy") {
    *loss = LossType::kCauchy;
  } else {
    return false;
  }
  return true;
}

const char* StartStrategyName(StartStrategy strategy) {
  return strategy == StartStrategy::kGiven ? "given" : "global";
}

bool ParseStartStrategy(const std::string& name, StartStrategy* strategy) {
  if (name == "given") {
    *strategy = StartStrategy::kGiven;
  } else if (name == "global") {
    *strategy = StartStrategy::kGlobal;
  } else {
    return false;
  }
  return true;
}

const std::vector<std::string>& RefinementOptionNames() {
  static const std::vector<std::string> names = {"loss",
                                                 "loss_scale_m",
                                                 "max_iterations",
                                                 "start",
                                                 "e_b_min",
                                                 "e_b_max",
                                                 "e_d_min",
                                                 "e_d_max",
                                                 "e_s_min",
                                                 "e_s_max",
                                                 "segment_distance_m",
                                                 "segment_turn_rad",
                                                 "estimate_sensor_mount",
                                                 "max_clock_offset_s"};
  return names;
}

bool RefinementOptions::IsValid(std::string* error, std::string* field) const {
  if (field != nullptr) field->clear();
  // "<name>: <what>", and the name alone in 'field'.
  const auto fail = [error, field](const std::string& name,
                                   const std::string& what) {
    if (error != nullptr) *error = name + ": " + what;
    if (field != nullptr) *field = name;
    return false;
  };
  if (std::isnan(loss_scale_m) || std::isinf(loss_scale_m)) {
    return fail("loss_scale_m", "must be a finite number (<= 0: automatic)");
  }
  if (max_iterations < 1) return fail("max_iterations", "must be >= 1");
  const struct {
    const char* name;
    double lo, hi;
  } ranges[] = {{"e_b", box.e_b_min, box.e_b_max},
                {"e_d", box.e_d_min, box.e_d_max},
                {"e_s", box.e_s_min, box.e_s_max}};
  for (const auto& range : ranges) {
    const std::string name = range.name;
    if (!std::isfinite(range.hi)) {
      return fail(name + "_max", "must be finite (box." + name + "_max)");
    }
    if (!(range.lo > 0.0) || !std::isfinite(range.lo) ||
        !(range.hi > range.lo)) {
      return fail(name + "_min",
                  "must be finite, > 0 and below " + name + "_max (box." +
                      name + "_min, box." + name + "_max)");
    }
  }
  const struct {
    const char* name;
    double value;
  } segment_limits[] = {{"segment_distance_m", segmentation.max_distance_m},
                        {"segment_turn_rad", segmentation.max_turn_rad}};
  for (const auto& limit : segment_limits) {
    if (!(limit.value > 0.0)) {  // Refuses NaN too; +inf is no limit.
      return fail(limit.name, "must be > 0 (+inf: no limit)");
    }
  }
  if (segmentation.min_segments < 1) {
    return fail("segmentation.min_segments", "must be >= 1");
  }
  if (segmentation.rest_free_windows < 1) {
    return fail("segmentation.rest_free_windows", "must be >= 1");
  }
  if (!(max_scale_correlation > 0.0 && max_scale_correlation <= 1.0)) {
    return fail("max_scale_correlation", "must be in (0, 1]");
  }
  if (!(weak_correlation > 0.0 && weak_correlation <= 1.0)) {
    return fail("weak_correlation", "must be in (0, 1]");
  }
  if (!(max_clock_offset_s >= 0.0) || !std::isfinite(max_clock_offset_s) ||
      max_clock_offset_s > kMaxClockOffsetLimit_s) {
    return fail("max_clock_offset_s", "must be in [0, 60] s");
  }
  if (!(mount_box.max_lever_arm_m > 0.0) ||
      !std::isfinite(mount_box.max_lever_arm_m)) {
    return fail("mount_box.max_lever_arm_m", "must be finite and > 0");
  }
  if (!(mount_box.max_yaw_rad > 0.0) || !(mount_box.max_yaw_rad <= M_PI)) {
    return fail("mount_box.max_yaw_rad", "must be in (0, pi]");
  }
  if (verbosity < 0) return fail("verbosity", "must be >= 0");
  return true;
}

std::string RefinementResult::BriefReport() const {
  std::ostringstream out;
  out.precision(6);
  out << "refined: E_b " << e_b << " +- " << e_b_std << ", E_d " << e_d
      << " +- " << e_d_std;
  if (estimated_scale) out << ", E_s " << e_s << " +- " << e_s_std;
  if (sensor_mount_estimated) {
    out << ", sensor mount (" << sensor_mount.x_m << " +- "
        << sensor_mount_std.x_m << " m, " << sensor_mount.y_m << " +- "
        << sensor_mount_std.y_m << " m, " << sensor_mount.yaw_rad << " +- "
        << sensor_mount_std.yaw_rad << " rad)";
  }
  if (clock_offset_estimated) {
    out << ", clock offset " << clock_offset_s << " +- " << clock_offset_s_std
        << " s";
  }
  out << "; cost " << initial_cost << " -> " << final_cost << " in "
      << iterations << " iterations, " << num_starts << " start(s)";
  if (grid_points > 0) out << ", " << grid_points << " grid points";
  out << (usable ? "; usable" : "; NOT usable: " + reason);
  if (ambiguous) {
    out << "; AMBIGUOUS: runner-up E_b " << runner_up.e_b << ", E_d "
        << runner_up.e_d << " (cost " << runner_up.cost << ")";
  }
  return out.str();
}

// The solve cascade: drawn at the top of this file.
bool RefineCalibration(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       RefinementResult* result,
                       std::string* error) {
  if (!ValidateInput(dataset, options, start, result, error)) return false;
  if (dataset.type == ExperimentType::kRelativeMotions) {
    // Its own model and start (docs/methods.md, "Relative motions").
    if (!internal::RefineRelativeMotions(
            dataset, options, start, result, error)) {
      return false;
    }
    if (options.verbosity >= 1) VLOG(1) << result->BriefReport();
    return true;
  }
  const GroundTruthSensor& sensor = dataset.ground_truth_sensor;
  const bool has_truth = internal::HasTrajectories(dataset);
  RefinementResult out;
  std::string clock_reason;
  internal::ClockStart coarse;
  if (has_truth && !sensor.clock_offset_fixed &&
      options.max_clock_offset_s > 0.0 &&
      internal::CoarseClockOffset(
          dataset, options.max_clock_offset_s, &coarse, &clock_reason)) {
    if (!internal::RefineClockOffset(
            dataset, options, start, coarse.clock_offset_s, &out, error)) {
      return false;
    }
  } else {
    const double offset_s =
        sensor.clock_offset_fixed ? sensor.clock_offset_s : 0.0;
    if (!internal::SolveAligned(
            dataset, options, start, offset_s, &out, error)) {
      return false;
    }
    out.clock_offset_s = offset_s;
    if (!has_truth) {
      // End poses carry no stamps to align.
    } else if (sensor.clock_offset_fixed) {
      out.clock_offset_reason = "fixed by the dataset";
    } else if (options.max_clock_offset_s > 0.0) {
      out.clock_offset_reason = clock_reason + "; held at 0";
    } else {
      out.clock_offset_reason = "not estimated (max_clock_offset_s = 0)";
    }
  }
  if (options.verbosity >= 1) VLOG(1) << out.BriefReport();
  *result = std::move(out);
  return true;
}

}  // namespace odocal
