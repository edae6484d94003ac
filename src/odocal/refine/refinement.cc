#include "odocal/refinement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/refine/covariance.h"
#include "odocal/refine/global_start.h"
#include "odocal/refine/noise_groups.h"
#include "odocal/refine/problem.h"
#include "odocal/refine/terms.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

constexpr const char* kSquareScaleReason =
    "a closed square does not observe the mean wheel scale (CONVENTIONS "
    "§3): held at 1";
constexpr const char* kNoSegmentsMarkerReason =
    "no ground-truth trajectory segments: the marker offset applies to "
    "motion-capture trajectories only; held at 0";

bool ValidateInput(const Dataset& dataset,
                   const RefinementOptions& options,
                   const ErrorParams& start,
                   RefinementResult* result,
                   std::string* error) {
  if (result == nullptr) return Fail(error, "refinement: no result to fill");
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

// The result before solving: the clamped start, sizes, zero covariance.
RefinementResult InitialResult(const internal::RefinementState& state,
                               int num_parameters) {
  RefinementResult out;
  out.estimated_scale = state.terms.estimate_scale;
  out.e_b = state.given[kWheelbaseRatio];
  out.e_d = state.given[kDiameterRatio];
  out.e_s = state.given[kScale];
  out.num_residuals = internal::NumResiduals(state.terms);
  out.num_residual_blocks =
      int(state.terms.end_terms.size() + state.terms.segments.size());
  out.covariance = Eigen::MatrixXd::Zero(num_parameters, num_parameters);
  out.corrected = ApplyErrors(state.dataset.robot, {out.e_b, out.e_d, out.e_s});
  return out;
}

// 'out' not usable for 'reason', before or instead of a solution.
void NotUsable(const std::string& reason,
               const std::string& message,
               RefinementResult* out) {
  out->usable = false;
  out->reason = reason;
  out->message = message;
}

// The answer 'best' and its noise scale; 'num_parameters' counts every
// estimated parameter (the marker offset's too).
void FillSolution(const internal::RefinementState& state,
                  const internal::Minimum& best,
                  int num_parameters,
                  RefinementResult* out) {
  out->e_b = best.params[kWheelbaseRatio];
  out->e_d = best.params[kDiameterRatio];
  out->e_s = best.params[kScale];
  out->final_cost = best.cost;
  out->iterations = best.iterations;
  out->termination = best.termination;
  out->message = best.message;
  out->corrected =
      ApplyErrors(state.dataset.robot, {out->e_b, out->e_d, out->e_s});
  if (state.problem->has_marker_offset()) {
    out->marker_offset = {best.marker_offset[internal::kLeverArmX],
                          best.marker_offset[internal::kLeverArmY],
                          best.marker_offset[internal::kMarkerYaw]};
  }
  out->noise_estimated = !state.weights.noise_known;
  // Every present group unknown: the common scale of the weights is free and
  // is the residual variance (~1 after the variance components). A known
  // group fixes it at 1.
  const int dof = out->num_residuals - num_parameters;
  if (out->noise_estimated && state.weights.AllUnknown()) {
    out->sigma2 = dof > 0 ? 2.0 * best.cost / dof : 0.0;
  }
  out->segment_noise_ratio_fixed = state.weights.segment_ratio_fixed;
  if (state.weights.present[internal::kSegmentPosition]) {
    // The stds the residuals were whitened by, times sqrt(sigma2).
    const double scale = std::sqrt(out->sigma2);
    out->segment_position_std_m = scale * state.weights.segment_position_std_m;
    out->segment_yaw_std_rad = scale * state.weights.segment_yaw_std_rad;
  }
}

// The goodness-of-fit test: with every noise std known and no robust loss,
// 2 final_cost is chi-square with m - p degrees of freedom.
void TestFit(const internal::RefinementState& state,
             int num_parameters,
             RefinementResult* out) {
  const int dof = out->num_residuals - num_parameters;
  if (!state.weights.noise_known || state.options.loss != LossType::kNone ||
      dof < 1) {
    return;
  }
  out->fit_tested = true;
  out->chi_square = 2.0 * out->final_cost;
  out->chi_square_quantile = internal::ChiSquareQuantile999(dof);
  if (!out->usable || out->chi_square <= out->chi_square_quantile) return;
  char buffer[300];
  std::snprintf(buffer,
                sizeof(buffer),
                "the fit leaves more error than the stated noise explains: "
                "chi-square %.4g > %.4g (99.9 %% quantile, %d degrees of "
                "freedom); check measurement.position_std_m / yaw_std_rad "
                "and the runs",
                out->chi_square,
                out->chi_square_quantile,
                dof);
  out->usable = false;
  out->reason = buffer;
}

// Solves 'terms' (E_s free or held by terms.estimate_scale, the marker offset
// by terms.estimate_marker_offset) into 'out'.
void SolveTerms(const Dataset& dataset,
                const RefinementOptions& options,
                const internal::Terms& terms,
                const ErrorParams& start,
                RefinementResult* out) {
  internal::RefinementState state(dataset, options, terms, start);
  const int num_parameters = internal::NumErrorParameters(terms);
  const int num_estimated = internal::NumEstimatedParameters(terms);
  *out = InitialResult(state, num_parameters);
  const std::string deficiency = internal::StructuralDeficiency(dataset, terms);
  if (!deficiency.empty()) {
    NotUsable(deficiency, "not solved", out);
    return;
  }
  std::vector<internal::Minimum> minima(1);
  internal::NoiseGroupRedundancy redundancy;
  std::string reason;
  if (!internal::SolveWithNoiseGroups(
          &state, &minima.front(), &redundancy, &reason)) {
    NotUsable(reason, "not solved", out);
    return;
  }
  // The cost at the start: that of the solve from it when no re-weighting
  // rebuilt the problem since (no second pass), else ScreenCost
  // (EvaluateCost's cost at a zero marker offset). Not evaluable at the
  // start: the solve from it failed and says so.
  const internal::Minimum& first = minima.front();
  if (state.num_builds == 1 && first.termination != ceres::FAILURE) {
    out->initial_cost = first.initial_cost;
  } else if (!state.problem->ScreenCost(state.given, &out->initial_cost)) {
    out->initial_cost = 0.0;
  }
  out->num_starts = 1;
  if (options.start_strategy == StartStrategy::kGlobal) {
    const internal::GridScreening grid = internal::ScreenGrid(&state, minima);
    out->grid_points = grid.num_points;
    internal::SolveFromGridMinima(&state, grid, &minima, &out->num_starts);
  }

  const std::vector<internal::Minimum> distinct =
      internal::DistinctMinima(std::move(minima));
  const internal::Minimum& best = distinct.front();
  std::copy(best.params, best.params + kNumErrorParams, state.params);
  std::copy(best.marker_offset,
            best.marker_offset + internal::kNumMarkerOffsetParams,
            state.problem->marker_offset());
  FillSolution(state, best, num_estimated, out);
  out->reason = internal::UsabilityReason(
      best,
      options.box,
      terms.estimate_scale,
      out->noise_estimated,
      out->num_residuals - num_estimated,
      internal::NoRedundancyReason(state.weights, redundancy));
  out->usable = out->reason.empty();
  internal::EstimateCovariance(&state, num_parameters, out);
  internal::FindWeakDirection(num_parameters, options.weak_correlation, out);
  TestFit(state, num_estimated, out);
  internal::FindRunnerUp(distinct, num_parameters, out);
  out->num_passes = state.NumPasses();
}

// Why E_s cannot be told apart from E_b in 'fit' (E_s estimated); "" when
// it can.
std::string ScaleNotObservable(const RefinementResult& fit,
                               const RefinementOptions& options) {
  const Eigen::MatrixXd& c = fit.covariance;
  const double scale = std::sqrt(c(0, 0) * c(2, 2));
  if (scale > 0.0 &&
      std::abs(c(0, 2) / scale) > options.max_scale_correlation) {
    char buffer[200];
    std::snprintf(buffer,
                  sizeof(buffer),
                  "E_s is not observable apart from E_b: corr(E_b, E_s) = "
                  "%.4f (|corr| > %.3g); held at 1",
                  c(0, 2) / scale,
                  options.max_scale_correlation);
    return buffer;
  }
  if (!fit.usable) {
    return "the fit with E_s free is not usable (" + fit.reason +
           "); held at 1";
  }
  return "";
}

// E_s by options.scale (docs/refinement.md): estimated, or held at 1 when
// the data do not separate it; 'terms' holds the final choice.
void SolveWithScaleRule(const Dataset& dataset,
                        const RefinementOptions& options,
                        const ErrorParams& start,
                        internal::Terms* terms,
                        RefinementResult* out) {
  if (!terms->estimate_scale) {
    SolveTerms(dataset, options, *terms, start, out);
    out->e_s_reason = kSquareScaleReason;
  } else if (options.scale == ScaleMode::kHold) {
    terms->estimate_scale = false;
    SolveTerms(dataset, options, *terms, start, out);
    out->e_s_reason = "held at 1 (ScaleMode::kHold)";
  } else {
    SolveTerms(dataset, options, *terms, start, out);
    const std::string why = ScaleNotObservable(*out, options);
    if (why.empty()) {
      out->e_s_observable = true;
    } else {
      terms->estimate_scale = false;
      SolveTerms(dataset, options, *terms, start, out);
      out->e_s_reason = why;
    }
  }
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
                                                 "estimate_marker_offset"};
  return names;
}

bool RefinementOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (std::isnan(loss_scale_m) || std::isinf(loss_scale_m)) {
    return fail("loss_scale_m: must be a finite number (<= 0: automatic)");
  }
  if (max_iterations < 1) return fail("max_iterations: must be >= 1");
  const struct {
    const char* name;
    double lo, hi;
  } ranges[] = {{"e_b", box.e_b_min, box.e_b_max},
                {"e_d", box.e_d_min, box.e_d_max},
                {"e_s", box.e_s_min, box.e_s_max}};
  for (const auto& range : ranges) {
    if (!(range.lo > 0.0) || !std::isfinite(range.lo) ||
        !std::isfinite(range.hi) || !(range.hi > range.lo)) {
      return fail(std::string(range.name) +
                  "_min: must be finite, > 0 and "
                  "below " +
                  range.name + "_max (box." + range.name + "_min, box." +
                  range.name + "_max)");
    }
  }
  if (!(segmentation.max_distance_m > 0.0) ||
      !(segmentation.max_turn_rad > 0.0) ||
      std::isnan(segmentation.max_distance_m) ||
      std::isnan(segmentation.max_turn_rad)) {
    return fail(
        "segment_distance_m, segment_turn_rad: must be > 0 "
        "(segmentation.max_distance_m, segmentation.max_turn_rad)");
  }
  if (!(max_scale_correlation > 0.0 && max_scale_correlation <= 1.0) ||
      !(weak_correlation > 0.0 && weak_correlation <= 1.0)) {
    return fail("max_scale_correlation, weak_correlation: must be in (0, 1]");
  }
  if (!(marker_box.max_lever_arm_m > 0.0) ||
      !std::isfinite(marker_box.max_lever_arm_m) ||
      !(marker_box.max_yaw_rad > 0.0) || !(marker_box.max_yaw_rad <= M_PI)) {
    return fail(
        "marker_box: max_lever_arm_m must be finite and > 0, max_yaw_rad in "
        "(0, pi]");
  }
  if (verbosity < 0) return fail("verbosity: must be >= 0");
  return true;
}

std::string RefinementResult::BriefReport() const {
  std::ostringstream out;
  out.precision(6);
  out << "refined: E_b " << e_b << " +- " << e_b_std << ", E_d " << e_d
      << " +- " << e_d_std;
  if (estimated_scale) out << ", E_s " << e_s << " +- " << e_s_std;
  if (marker_offset_estimated) {
    out << ", marker offset (" << marker_offset.x_m << " +- "
        << marker_offset_std.x_m << " m, " << marker_offset.y_m << " +- "
        << marker_offset_std.y_m << " m, " << marker_offset.yaw_rad << " +- "
        << marker_offset_std.yaw_rad << " rad)";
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

bool RefineCalibration(const Dataset& dataset,
                       const RefinementOptions& options,
                       const ErrorParams& start,
                       RefinementResult* result,
                       std::string* error) {
  if (!ValidateInput(dataset, options, start, result, error)) return false;
  internal::Terms terms;
  if (!internal::BuildTerms(dataset, options.segmentation, &terms, error)) {
    return false;
  }
  terms.marker_box = options.marker_box;
  terms.estimate_marker_offset =
      options.estimate_marker_offset && !terms.segments.empty();
  const bool scale_possible = terms.estimate_scale;
  RefinementResult out;
  SolveWithScaleRule(dataset, options, start, &terms, &out);
  if (terms.estimate_marker_offset) {
    const std::string why =
        internal::MarkerOffsetNotSeparable(out,
                                           internal::NumErrorParameters(terms),
                                           options.marker_box,
                                           options.weak_correlation);
    if (why.empty()) {
      out.marker_offset_estimated = true;
    } else {
      // E_s is decided again without the offset.
      terms.estimate_scale = scale_possible;
      terms.estimate_marker_offset = false;
      SolveWithScaleRule(dataset, options, start, &terms, &out);
      out.marker_offset_reason = why;
    }
  } else if (options.estimate_marker_offset) {
    out.marker_offset_reason = kNoSegmentsMarkerReason;
  }
  if (options.verbosity >= 1) VLOG(1) << out.BriefReport();
  *result = std::move(out);
  return true;
}

}  // namespace odocal
