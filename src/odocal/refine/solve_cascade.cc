#include "odocal/refine/solve_cascade.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "odocal/refine/covariance.h"
#include "odocal/refine/global_start.h"
#include "odocal/refine/noise_groups.h"

namespace odocal::internal {
namespace {

// E_s with a std at most this (0.5 %: finer than a tape-measured wheel
// diameter) is estimated even when it correlates with E_b above
// max_scale_correlation: held at 1, a true E_s of 0.97 moves E_b by 3 % on
// noise-free windows (tests/refine/refinement_test.cc); a lidar's motions
// determine E_s to 0.2-0.3 % at |corr| 0.989-0.996 (Censi et al. 2013).
// Above kDegenerateScaleCorrelation the two are one direction, whatever the
// std says: a closed square (CONVENTIONS §3), where a free E_s ran to its
// bound with a tiny std (tests/apps/import_sensor_cli_test.cc).
constexpr double kMaxHeldScaleStd = 0.005;
constexpr double kDegenerateScaleCorrelation = 0.9999;

constexpr const char* kSquareScaleReason =
    "a closed square does not observe the mean wheel scale (CONVENTIONS "
    "§3): held at 1";

// The result before solving: the clamped start, sizes, zero covariance.
RefinementResult InitialResult(const RefinementState& state,
                               int num_parameters) {
  RefinementResult out;
  out.estimated_scale = state.mode.estimate_scale;
  out.e_b = state.given[kWheelbaseRatio];
  out.e_d = state.given[kDiameterRatio];
  out.e_s = state.given[kScale];
  out.num_residuals = NumResiduals(state.terms);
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
void FillSolution(const RefinementState& state,
                  const Minimum& best,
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
    out->sensor_mount = {best.marker_offset[kLeverArmX],
                         best.marker_offset[kLeverArmY],
                         best.marker_offset[kMarkerYaw]};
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
  if (state.weights.present[kSegmentPosition]) {
    // The stds the residuals were whitened by, times sqrt(sigma2).
    const double scale = std::sqrt(out->sigma2);
    out->segment_position_std_m = scale * state.weights.segment_position_std_m;
    out->segment_yaw_std_rad = scale * state.weights.segment_yaw_std_rad;
  }
}

// The goodness-of-fit test: with every noise std known and no robust loss,
// 2 final_cost is chi-square with m - p degrees of freedom.
void TestFit(const RefinementState& state,
             int num_parameters,
             RefinementResult* out) {
  const int dof = out->num_residuals - num_parameters;
  if (!state.weights.noise_known || state.options.loss != LossType::kNone ||
      dof < 1) {
    return;
  }
  out->fit_tested = true;
  out->chi_square = 2.0 * out->final_cost;
  out->chi_square_quantile = ChiSquareQuantile999(dof);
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

// Why E_s cannot be told apart from E_b in 'fit' (E_s estimated); "" when
// it can.
std::string ScaleNotObservable(const RefinementResult& fit,
                               const RefinementOptions& options) {
  const Eigen::MatrixXd& c = fit.covariance;
  const double scale = std::sqrt(c(0, 0) * c(2, 2));
  // A correlated E_s is held only when it is also imprecise or the two are
  // one direction: a well determined one (std <= kMaxHeldScaleStd) is
  // estimated at |corr| up to kDegenerateScaleCorrelation.
  const double correlation = scale > 0.0 ? std::abs(c(0, 2) / scale) : 0.0;
  if (correlation > options.max_scale_correlation &&
      (std::sqrt(c(2, 2)) > kMaxHeldScaleStd ||
       correlation > kDegenerateScaleCorrelation)) {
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

}  // namespace

void SolveTerms(const Dataset& dataset,
                const RefinementOptions& options,
                const Terms& terms,
                const SolveMode& mode,
                const ErrorParams& start,
                RefinementResult* out) {
  RefinementState state(dataset, options, terms, mode, start);
  const int num_parameters = NumErrorParameters(mode);
  const int num_estimated = NumEstimatedParameters(mode);
  *out = InitialResult(state, num_parameters);
  const std::string deficiency = StructuralDeficiency(dataset, terms);
  if (!deficiency.empty()) {
    NotUsable(deficiency, "not solved", out);
    return;
  }
  std::vector<Minimum> minima(1);
  NoiseGroupRedundancy redundancy;
  std::string reason;
  if (!SolveWithNoiseGroups(&state, &minima.front(), &redundancy, &reason)) {
    NotUsable(reason, "not solved", out);
    return;
  }
  // The cost at the start: that of the solve from it when no re-weighting
  // rebuilt the problem since (no second pass), else ScreenCost
  // (EvaluateCost's cost at a zero marker offset). Not evaluable at the
  // start: the solve from it failed and says so.
  const Minimum& first = minima.front();
  if (state.num_builds == 1 && first.termination != ceres::FAILURE) {
    out->initial_cost = first.initial_cost;
  } else if (!state.problem->ScreenCost(state.given, &out->initial_cost)) {
    out->initial_cost = 0.0;
  }
  out->num_starts = 1;
  if (options.start_strategy == StartStrategy::kGlobal) {
    const GridScreening grid = ScreenGrid(&state, minima);
    out->grid_points = grid.num_points;
    SolveFromGridMinima(&state, grid, &minima, &out->num_starts);
  }

  const std::vector<Minimum> distinct = DistinctMinima(std::move(minima));
  const Minimum& best = distinct.front();
  std::copy(best.params, best.params + kNumErrorParams, state.params);
  std::copy(best.marker_offset,
            best.marker_offset + kNumMarkerOffsetParams,
            state.problem->marker_offset());
  FillSolution(state, best, num_estimated, out);
  out->reason = UsabilityReason(best,
                                options.box,
                                mode.estimate_scale,
                                out->noise_estimated,
                                out->num_residuals - num_estimated,
                                NoRedundancyReason(state.weights, redundancy));
  out->usable = out->reason.empty();
  EstimateCovariance(&state, num_parameters, out);
  FindWeakDirection(num_parameters, options.weak_correlation, out);
  TestFit(state, num_estimated, out);
  FindRunnerUp(distinct, num_parameters, out);
  out->num_passes = state.NumPasses();
}

void SolveWithScaleRule(const Dataset& dataset,
                        const RefinementOptions& options,
                        const ErrorParams& start,
                        const Terms& terms,
                        bool estimate_sensor_mount,
                        RefinementResult* out) {
  const SolveMode held{
      /*estimate_scale=*/false, estimate_sensor_mount, options.mount_box};
  if (terms.segments.empty()) {
    SolveTerms(dataset, options, terms, held, start, out);
    out->e_s_reason = kSquareScaleReason;
  } else if (options.scale == ScaleMode::kHold) {
    SolveTerms(dataset, options, terms, held, start, out);
    out->e_s_reason = "held at 1 (ScaleMode::kHold)";
  } else {
    SolveMode free = held;
    free.estimate_scale = true;
    SolveTerms(dataset, options, terms, free, start, out);
    const std::string why = ScaleNotObservable(*out, options);
    if (why.empty()) {
      out->e_s_observable = true;
    } else {
      SolveTerms(dataset, options, terms, held, start, out);
      out->e_s_reason = why;
    }
  }
}

}  // namespace odocal::internal
