#include "odocal/refine/stopping_rule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace odocal::internal {

StoppingRule::StoppingRule(double x_norm, double parameter_tolerance)
    : x_norm_(x_norm), parameter_tolerance_(parameter_tolerance) {}

ceres::CallbackReturnType StoppingRule::operator()(
    const ceres::IterationSummary& summary) {
  if (summary.iteration == 0) return ceres::SOLVER_CONTINUE;
  const ceres::CallbackReturnType result =
      summary.step_is_successful ? OnAccepted(summary) : OnRejected(summary);
  previous_accepted_ = summary.step_is_successful;
  return result;
}

ceres::CallbackReturnType StoppingRule::OnAccepted(
    const ceres::IterationSummary& summary) {
  const double step = summary.step_norm;
  if (!(summary.relative_decrease >= kMinModelAgreement) || !(step > 0.0)) {
    accepted_in_a_row_ = 0;
    return ceres::SOLVER_CONTINUE;
  }
  ratio_before_ = last_ratio_;
  last_ratio_ = accepted_in_a_row_ > 0 ? step / last_step_ : 0.0;
  last_step_ = step;
  ++accepted_in_a_row_;
  if (accepted_in_a_row_ < 3) return ceres::SOLVER_CONTINUE;
  const double q = std::max(last_ratio_, ratio_before_);
  if (!(q <= kMaxContraction)) return ceres::SOLVER_CONTINUE;
  const double distance = q * step / (1.0 - q);
  // Ceres' own test: |step| <= tol (|x| + tol).
  if (distance <= parameter_tolerance_ * (x_norm_ + parameter_tolerance_)) {
    return Stop(distance, "within the parameter tolerance");
  }
  return ceres::SOLVER_CONTINUE;
}

ceres::CallbackReturnType StoppingRule::OnRejected(
    const ceres::IterationSummary& summary) {
  const bool after_accepted = previous_accepted_ && accepted_in_a_row_ > 0;
  const bool contracting =
      accepted_in_a_row_ < 2 ||
      std::max(last_ratio_, ratio_before_) <= kMaxContraction;
  accepted_in_a_row_ = 0;
  if (!after_accepted || !contracting || summary.relative_decrease == 0.0) {
    return ceres::SOLVER_CONTINUE;
  }
  // The model's decrease, from actual / predicted.
  const double predicted =
      std::abs(summary.cost_change / summary.relative_decrease);
  const double distance = 2.0 * summary.step_norm;
  if (predicted <= kCostRounding * summary.cost &&
      distance <= kRoundingStopDistance * x_norm_) {
    return Stop(distance,
                "the last step's decrease is below the cost's rounding");
  }
  return ceres::SOLVER_CONTINUE;
}

ceres::CallbackReturnType StoppingRule::Stop(double distance, const char* why) {
  stopped_ = true;
  estimated_distance_ = distance;
  char buffer[160];
  std::snprintf(buffer,
                sizeof(buffer),
                "converged: estimated distance to the optimum %.2e (%s)",
                distance,
                why);
  message_ = buffer;
  return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
}

}  // namespace odocal::internal
