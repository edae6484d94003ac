#include "odocal/refine/segment_predictions.h"

#include <utility>

#include "glog/logging.h"

namespace odocal::internal {

SegmentPredictions::SegmentPredictions(std::vector<IncrementsPtr> logs,
                                       const RobotParams& nominal,
                                       const double* errors)
    : logs_(std::move(logs)),
      nominal_(nominal),
      errors_(errors),
      predictions_(logs_.size()) {
  CHECK(errors_ != nullptr);
  for (const IncrementsPtr& log : logs_) CHECK(log != nullptr);
}

void SegmentPredictions::PrepareForEvaluation(bool evaluate_jacobians,
                                              bool new_evaluation_point) {
  const bool have_jacobians =
      !predictions_.empty() && predictions_.front().has_jacobian;
  if (has_value_ && !new_evaluation_point &&
      (have_jacobians || !evaluate_jacobians)) {
    return;
  }
  using Jet = SegmentPrediction::Jet;
  if (evaluate_jacobians) {
    const WheelScales<Jet> scales =
        WheelScalesFromErrors(nominal_,
                              Jet(errors_[kWheelbaseRatio], kWheelbaseRatio),
                              Jet(errors_[kDiameterRatio], kDiameterRatio),
                              Jet(errors_[kScale], kScale));
    for (size_t i = 0; i < logs_.size(); ++i) {
      predictions_[i].T_b0_b1 = IntegrateIncrements(*logs_[i], scales);
      predictions_[i].has_jacobian = true;
    }
  } else {
    const WheelScales<double> scales =
        WheelScalesFromErrors(nominal_,
                              errors_[kWheelbaseRatio],
                              errors_[kDiameterRatio],
                              errors_[kScale]);
    for (size_t i = 0; i < logs_.size(); ++i) {
      const Pose2T<double> pose = IntegrateIncrements(*logs_[i], scales);
      predictions_[i].T_b0_b1 = {
          Jet(pose.x_m), Jet(pose.y_m), Jet(pose.yaw_rad)};
      predictions_[i].has_jacobian = false;
    }
  }
  has_value_ = true;
}

const SegmentPrediction* SegmentPredictions::prediction(int log) const {
  CHECK_GE(log, 0);
  CHECK_LT(size_t(log), predictions_.size());
  return &predictions_[size_t(log)];
}

}  // namespace odocal::internal
