#include "odocal/refine/stopping_rule.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace odocal::internal {

StoppingRule::StoppingRule(double x_norm) : x_norm_(x_norm) {}

ceres::CallbackReturnType StoppingRule::operator()(
    const ceres::IterationSummary& summary) {
  if (summary.iteration == 0) return ceres::SOLVER_CONTINUE;
  return summary.step_is_successful ? OnAccepted(summary) : OnRejected(summary);
}

double StoppingRule::Contraction() const {
  if (streak_ < 2) return 0.0;
  const double last = steps_[2] / steps_[1];
  return streak_ < 3 ? last : std::max(last, steps_[1] / steps_[0]);
}

ceres::CallbackReturnType StoppingRule::OnAccepted(
    const ceres::IterationSummary& summary) {
  const double step = summary.step_norm;
  if (!(summary.relative_decrease >= kMinModelAgreement) || !(step > 0.0)) {
    streak_ = 0;
    return ceres::SOLVER_CONTINUE;
  }
  steps_[0] = steps_[1];
  steps_[1] = steps_[2];
  steps_[2] = step;
  ++streak_;
  if (streak_ < 3) return ceres::SOLVER_CONTINUE;
  const double q = Contraction();
  if (!(q <= kMaxContraction)) return ceres::SOLVER_CONTINUE;
  // An estimate (it assumes the contraction holds), not a bound: it must be
  // within half the stated distance, as the rejected-step rule's bound 2 s
  // is within all of it.
  const double distance = q * step / (1.0 - q);
  if (2.0 * distance <= kRoundingStopDistance * x_norm_) {
    return Stop(distance, "the contraction's extrapolation");
  }
  return ceres::SOLVER_CONTINUE;
}

ceres::CallbackReturnType StoppingRule::OnRejected(
    const ceres::IterationSummary& summary) {
  // A streak means the iteration before was an accepted model step.
  const bool after_accepted = streak_ > 0;
  const bool contracting = Contraction() <= kMaxContraction;
  streak_ = 0;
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
