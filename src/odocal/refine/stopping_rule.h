// When a solve stops: Ceres' tolerances, plus a rule for the last steps that
// the cost cannot verify (docs/refinement.md, "Stopping").
//
// Near the optimum Levenberg-Marquardt on these problems converges linearly:
// every accepted step is about q times the one before (q ~ 0.045 on the
// jittered benchmark square, whose residuals are not small). Once the next
// step's decrease of the cost is below the cost's rounding, Ceres accepts or
// rejects its candidates by rounding noise, and its parameter tolerance stops
// only after a string of rejected steps (10 of 19 passes on that square).
// After two accepted steps in a row, s_{k-1} and s_k, with q = s_k / s_{k-1},
// the optimum lies about q s_k / (1 - q) from the current point, and the next
// step would decrease the cost by about q^2 times the last decrease. The rule
// stops the solve at the current point when
//   - the estimated distance is within Ceres' parameter tolerance, or
//   - the next decrease is below kCostRounding of the cost and the estimated
//     distance is within kRoundingStopDistance (relative to |x|),
// and the solve then reports CONVERGENCE.
//
// Units: the step norms of ceres::IterationSummary (the parameter block's
// tangent space: E_b, E_d, E_s, and the marker offset when estimated).
#ifndef ODOCAL_REFINE_STOPPING_RULE_H_
#define ODOCAL_REFINE_STOPPING_RULE_H_

#include <string>

#include "ceres/iteration_callback.h"

namespace odocal::internal {

// The relative rounding of a cost evaluation: on the jittered square the
// cost (7.9) moved by up to 3e-13 (4e-14 relative) between points closer
// than 1e-9.
constexpr double kCostRounding = 1e-13;
// The largest estimated distance to the optimum, relative to |x|, at which
// the rule stops for rounding (docs/refinement.md: the optimum to ~1e-9).
constexpr double kRoundingStopDistance = 1e-9;
// Steps must contract at least this fast for the estimate to hold.
constexpr double kMaxContraction = 0.5;
// Accepted steps whose actual / predicted decrease is below this are not
// model steps (damped or far from the optimum) and restart the estimate.
constexpr double kMinModelAgreement = 0.5;

class StoppingRule : public ceres::IterationCallback {
 public:
  // x_norm: |x| at the start (the scale of the relative distances);
  // parameter_tolerance: Ceres' Solver::Options::parameter_tolerance.
  StoppingRule(double x_norm, double parameter_tolerance);

  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override;

  // True when the rule, not Ceres, ended the solve.
  bool stopped() const { return stopped_; }
  // Its estimate of the distance to the optimum when it stopped.
  double estimated_distance() const { return estimated_distance_; }
  // Why it stopped: "" (it did not), or the solver message.
  const std::string& message() const { return message_; }

 private:
  const double x_norm_;
  const double parameter_tolerance_;
  double previous_step_ = 0.0;  // The last accepted step; 0: none in a row.
  bool stopped_ = false;
  double estimated_distance_ = 0.0;
  std::string message_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_STOPPING_RULE_H_
