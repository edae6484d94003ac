#include "odocal/refine/stopping_rule.h"

#include <cmath>
#include <cstdio>

namespace odocal::internal {

StoppingRule::StoppingRule(double x_norm, double parameter_tolerance)
    : x_norm_(x_norm), parameter_tolerance_(parameter_tolerance) {}

ceres::CallbackReturnType StoppingRule::operator()(
    const ceres::IterationSummary& summary) {
  if (summary.iteration == 0) return ceres::SOLVER_CONTINUE;
  if (!summary.step_is_successful ||
      !(summary.relative_decrease >= kMinModelAgreement) ||
      !(summary.step_norm > 0.0)) {
    previous_step_ = 0.0;
    return ceres::SOLVER_CONTINUE;
  }
  const double step = summary.step_norm;
  const double previous = previous_step_;
  previous_step_ = step;
  if (!(previous > 0.0)) return ceres::SOLVER_CONTINUE;
  const double q = step / previous;
  if (!(q <= kMaxContraction)) return ceres::SOLVER_CONTINUE;
  const double distance = q * step / (1.0 - q);
  const double next_decrease = q * q * summary.cost_change;
  // Ceres' own test: |step| <= tol (|x| + tol).
  const bool within_tolerance =
      distance <= parameter_tolerance_ * (x_norm_ + parameter_tolerance_);
  const bool below_rounding = next_decrease <= kCostRounding * summary.cost &&
                              distance <= kRoundingStopDistance * x_norm_;
  if (!within_tolerance && !below_rounding) return ceres::SOLVER_CONTINUE;
  stopped_ = true;
  estimated_distance_ = distance;
  char buffer[160];
  std::snprintf(buffer,
                sizeof(buffer),
                "converged: estimated distance to the optimum %.2e (%s)",
                distance,
                within_tolerance
                    ? "within the parameter tolerance"
                    : "the next step's decrease is below the cost's rounding");
  message_ = buffer;
  return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
}

}  // namespace odocal::internal
