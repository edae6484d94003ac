// When a solve stops: Ceres' tolerances, plus a rule for the last steps that
// the cost cannot verify (docs/refinement.md, "Stopping").
//
// Near the optimum Levenberg-Marquardt on these problems converges linearly:
// every accepted step is about q times the one before (q ~ 0.045 on the
// jittered benchmark square, whose residuals are not small). Once a step's
// predicted decrease of the cost is below the cost's rounding, Ceres accepts
// or rejects it by rounding noise, and when it rejects it its parameter
// tolerance stops only after a string of further rejected steps (10 of 19
// passes on that square). The rule stops the solve at the current point,
// reported as CONVERGENCE:
//   - after an accepted step: when the last three accepted steps in a row
//     contract (q = the larger of the last two ratios, <= kMaxContraction)
//     and twice the extrapolated distance to the optimum, q s / (1 - q), is
//     within kRoundingStopDistance |x| (the estimate assumes the contraction
//     holds, so it gets half the distance the bound below gets);
//   - after a rejected step that follows an accepted one: when its predicted
//     decrease is below kCostRounding of the cost (the rejection is rounding)
//     and twice its length is within kRoundingStopDistance |x|. That step is
//     a Gauss-Newton step from the current point (the trust region had just
//     grown), so it measures the distance to the optimum: the distance is at
//     most s / (1 - q) <= 2 s while the accepted steps contracted by q <= 1/2.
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
// The largest distance to the optimum, relative to |x|, at which the rule
// stops on a rounding-level rejection (docs/refinement.md: the optimum to
// ~1e-9).
constexpr double kRoundingStopDistance = 1e-9;
// Accepted steps must contract at least this fast for the estimates to hold.
constexpr double kMaxContraction = 0.5;
// Accepted steps whose actual / predicted decrease is below this are not
// model steps (damped or far from the optimum) and restart the estimate.
constexpr double kMinModelAgreement = 0.5;

class StoppingRule : public ceres::IterationCallback {
 public:
  // x_norm: |x| at the start (the scale of the relative distances).
  explicit StoppingRule(double x_norm);

  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary& summary) override;

  // True when the rule, not Ceres, ended the solve.
  bool stopped() const { return stopped_; }
  // Its estimate of the distance to the optimum when it stopped.
  double estimated_distance() const { return estimated_distance_; }
  // Why it stopped: "" (it did not), or the solver message.
  const std::string& message() const { return message_; }

 private:
  ceres::CallbackReturnType OnAccepted(const ceres::IterationSummary& summary);
  ceres::CallbackReturnType OnRejected(const ceres::IterationSummary& summary);
  ceres::CallbackReturnType Stop(double distance, const char* why);
  // The larger ratio of consecutive steps among the last three of the
  // streak (0 with fewer than two).
  double Contraction() const;

  const double x_norm_;
  // The accepted model steps in a row so far (reset by a rejected or a poor
  // step): how many, and the last three, the latest last.
  int streak_ = 0;
  double steps_[3] = {0.0, 0.0, 0.0};
  bool stopped_ = false;
  double estimated_distance_ = 0.0;
  std::string message_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_STOPPING_RULE_H_
