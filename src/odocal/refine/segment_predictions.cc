#include "odocal/refine/segment_predictions.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "glog/logging.h"

namespace odocal::internal {
SegmentPredictions::SegmentPredictions(std::vector<IncrementsPtr> logs,
                                       const RobotParams& nominal,
                                       const double* errors)
    : logs_(std::move(logs)),
      nominal_(nominal),
      indexed_(IndexLogs(logs_)),
      errors_(errors),
      predictions_(logs_.size()) {
  CHECK(errors_ != nullptr);
}

void SegmentPredictions::PrepareForEvaluation(bool /*evaluate_jacobians*/,
                                              bool new_evaluation_point) {
  // Problem::Evaluate calls always say "new point"; the refinement evaluates
  // the Jacobian and the raw residuals at one point in turn.
  const auto is_at = [this](const double* point) {
    return std::equal(errors_, errors_ + kNumErrorParams, point);
  };
  if (has_value_ && (!new_evaluation_point || is_at(last_errors_))) return;
  if (has_previous_ && is_at(previous_errors_)) {
    // Back at the point before (a solve's answer after a rejected step).
    std::swap(poses_, previous_poses_);
    std::swap(last_errors_, previous_errors_);
  } else {
    if (has_value_) {
      std::swap(poses_, previous_poses_);
      std::copy(last_errors_, last_errors_ + kNumErrorParams, previous_errors_);
      has_previous_ = true;
    }
    std::copy(errors_, errors_ + kNumErrorParams, last_errors_);
    IntegrateWithJacobian(indexed_, nominal_, errors_, &poses_);
    ++num_passes_;
  }
  for (size_t i = 0; i < logs_.size(); ++i) {
    predictions_[i].T_b0_b1 = poses_[i];
  }
  has_value_ = true;
}

void SegmentPredictions::IntegrateValues(
    const double* errors, std::vector<Pose2T<double>>* poses) const {
  IntegrateValuesAt(indexed_, nominal_, {errors}, poses);
}

const SegmentPrediction* SegmentPredictions::prediction(int log) const {
  CHECK_GE(log, 0);
  CHECK_LT(size_t(log), predictions_.size());
  return &predictions_[size_t(log)];
}

}  // namespace odocal::internal
