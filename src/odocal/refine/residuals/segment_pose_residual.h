// The one residual of the refinement: the predicted against the measured
// pose of the base at the end of a segment [b0, b1] of a log, with optional
// yaw (CONVENTIONS §6). A UMBmark run is the segment from its start to its
// measured end (T_b0_b1 = T_o_b, yaw only when measured); a trajectory
// segment is the relative pose between two ground-truth samples
// (T_b0_b1 = T_w_b0^-1 * T_w_b1, always with yaw).
//
// Units & frames: metres, radians; T_b0_b1 is the base at the segment end in
// the base frame at the segment start (x forward, y left, yaw CCW positive).
//
//   scales(E) = WheelScalesFromErrors(nominal, E_b, E_d, E_s)
//   T_pred    = IntegrateIncrements(segment increments, scales(E))
//   r         = [ (x_pred - x_meas) / sigma_p ;
//                 (y_pred - y_meas) / sigma_p ;
//                 Normalize(yaw_pred - yaw_meas) / sigma_yaw ]  (yaw row only
//                                                               with use_yaw)
//
// Written the Cartographer way: ComputeSegmentPoseError is the error, for
// double and ceres::Jet; SegmentPoseResidual (autodiff, integrates its own
// increments) and SharedSegmentPoseCostFunction (reads the prediction that a
// SegmentPredictions evaluation callback integrated once per log,
// segment_predictions.h) are thin wrappers around it.
#ifndef ODOCAL_REFINE_RESIDUALS_SEGMENT_POSE_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_SEGMENT_POSE_RESIDUAL_H_

#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/refine/passes/logs.h"
#include "odocal/types.h"

namespace odocal::internal {

// The measurement of one segment and its whitening.
struct SegmentPoseMeasurement {
  Pose2 measured_T_b0_b1;
  bool use_yaw = true;                     // Yaw measured: a third row.
  double sqrt_information_position = 1.0;  // 1/m.
  double sqrt_information_yaw = 1.0;       // 1/rad (used with use_yaw).

  int num_residuals() const { return use_yaw ? 3 : 2; }
};

// Whitened error of 'predicted_T_b0_b1' against the measurement, written to
// residuals[0 .. measurement.num_residuals()).
template <typename T>
void ComputeSegmentPoseError(const Pose2T<T>& predicted_T_b0_b1,
                             const SegmentPoseMeasurement& measurement,
                             T* residuals) {
  const Pose2& measured = measurement.measured_T_b0_b1;
  residuals[0] = (predicted_T_b0_b1.x_m - T(measured.x_m)) *
                 T(measurement.sqrt_information_position);
  residuals[1] = (predicted_T_b0_b1.y_m - T(measured.y_m)) *
                 T(measurement.sqrt_information_position);
  if (measurement.use_yaw) {
    residuals[2] =
        NormalizeAngle(predicted_T_b0_b1.yaw_rad - T(measured.yaw_rad)) *
        T(measurement.sqrt_information_yaw);
  }
}

// Fills 'measurement'; false when a needed std is not positive (or so small
// that its inverse overflows).
inline bool MakeSegmentPoseMeasurement(const Pose2& measured_T_b0_b1,
                                       bool use_yaw,
                                       double position_std_m,
                                       double yaw_std_rad,
                                       SegmentPoseMeasurement* measurement) {
  const auto valid = [](double std) {
    return std > 0.0 && std::isfinite(1.0 / std);
  };
  if (!valid(position_std_m) || (use_yaw && !valid(yaw_std_rad))) return false;
  measurement->measured_T_b0_b1 = measured_T_b0_b1;
  measurement->use_yaw = use_yaw;
  measurement->sqrt_information_position = 1.0 / position_std_m;
  measurement->sqrt_information_yaw = use_yaw ? 1.0 / yaw_std_rad : 0.0;
  return true;
}

// The residual with its own integration, for autodiff: the twin that
// SharedSegmentPoseCostFunction is tested against, and the CRLB of
// design/track_design.cc.
class SegmentPoseResidual {
 public:
  SegmentPoseResidual(
      std::shared_ptr<const std::vector<CountIncrement>> increments,
      const RobotParams& nominal,
      const SegmentPoseMeasurement& measurement)
      : increments_(std::move(increments)),
        nominal_(nominal),
        measurement_(measurement) {
    CHECK(increments_ != nullptr);
  }

  // errors: [E_b, E_d, E_s] (types.h layout).
  template <typename T>
  bool operator()(const T* const errors, T* residuals) const {
    const WheelScales<T> scales = WheelScalesAt(nominal_, errors);
    ComputeSegmentPoseError(
        IntegrateIncrements(*increments_, scales), measurement_, residuals);
    return true;
  }

  // The stds must be > 0 (programmer error otherwise: callers validate).
  static ceres::CostFunction* Create(
      std::shared_ptr<const std::vector<CountIncrement>> increments,
      const RobotParams& nominal,
      const Pose2& measured_T_b0_b1,
      bool use_yaw,
      double position_std_m,
      double yaw_std_rad) {
    SegmentPoseMeasurement measurement;
    CHECK(MakeSegmentPoseMeasurement(
        measured_T_b0_b1, use_yaw, position_std_m, yaw_std_rad, &measurement))
        << "position_std_m " << position_std_m << ", yaw_std_rad "
        << yaw_std_rad;
    return new ceres::AutoDiffCostFunction<SegmentPoseResidual,
                                           ceres::DYNAMIC /* 2 or 3 */,
                                           kNumErrorParams /* E_b E_d E_s */>(
        new SegmentPoseResidual(std::move(increments), nominal, measurement),
        measurement.num_residuals());
  }

 private:
  const std::shared_ptr<const std::vector<CountIncrement>> increments_;
  const RobotParams nominal_;
  const SegmentPoseMeasurement measurement_;
};

// The predicted T_b0_b1 of one log at the current parameter point, as a
// SegmentPredictions callback leaves it: the value in .a and d/d[E_b, E_d,
// E_s] in .v (the callback's analytic Jacobian; a Jet holds the pair so that
// ComputeSegmentPoseError chains it through the error).
struct SegmentPrediction {
  using Jet = ErrorJet;
  Pose2T<Jet> T_b0_b1;
};

// The residual over a prediction shared by every residual block of one log.
class SharedSegmentPoseCostFunction : public ceres::CostFunction {
 public:
  SharedSegmentPoseCostFunction(const SegmentPrediction* prediction,
                                const SegmentPoseMeasurement& measurement)
      : prediction_(prediction), measurement_(measurement) {
    CHECK(prediction_ != nullptr);
    set_num_residuals(measurement_.num_residuals());
    mutable_parameter_block_sizes()->push_back(kNumErrorParams);
  }

  bool Evaluate(double const* const* /*parameters: read by the callback*/,
                double* residuals,
                double** jacobians) const override {
    const Pose2T<SegmentPrediction::Jet>& predicted = prediction_->T_b0_b1;
    if (jacobians == nullptr || jacobians[0] == nullptr) {
      const Pose2T<double> value{
          predicted.x_m.a, predicted.y_m.a, predicted.yaw_rad.a};
      ComputeSegmentPoseError(value, measurement_, residuals);
      return true;
    }
    SegmentPrediction::Jet error[3];
    ComputeSegmentPoseError(predicted, measurement_, error);
    for (int i = 0; i < num_residuals(); ++i) {
      residuals[i] = error[i].a;
      for (int j = 0; j < kNumErrorParams; ++j) {
        jacobians[0][i * kNumErrorParams + j] = error[i].v[j];
      }
    }
    return true;
  }

 private:
  const SegmentPrediction* const prediction_;  // Owned by the callback.
  const SegmentPoseMeasurement measurement_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_SEGMENT_POSE_RESIDUAL_H_
