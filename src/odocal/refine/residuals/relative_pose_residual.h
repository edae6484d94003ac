// Predicted against measured relative motion of the base over one segment
// [b0, b1] of a trajectory with ground truth (CONVENTIONS §6).
//
// Units & frames: metres, radians. T_b0_b1 is the pose of the base at the
// segment end in the base frame at the segment start; the measured one comes
// from the ground truth, T_b0_b1 = T_w_b0^-1 * T_w_b1.
//
//   T_pred = IntegrateIncrements(segment increments,
//                                WheelScalesFromErrors(nominal, E))
//   r      = S * [ x_pred - x_meas ; y_pred - y_meas ;
//                  Normalize(yaw_pred - yaw_meas) ]      (all in frame b0)
//   S      = diag(1/sigma_p, 1/sigma_p, 1/sigma_yaw)
#ifndef ODOCAL_REFINE_RESIDUALS_RELATIVE_POSE_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_RELATIVE_POSE_RESIDUAL_H_

#include <cmath>
#include <utility>
#include <vector>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/types.h"

namespace odocal::internal {

// T_a_b0^-1 * T_a_b1: the motion from b0 to b1 expressed in b0.
inline Pose2 RelativePose(const Pose2& T_a_b0, const Pose2& T_a_b1) {
  const double c = std::cos(T_a_b0.yaw_rad);
  const double s = std::sin(T_a_b0.yaw_rad);
  const double dx_m = T_a_b1.x_m - T_a_b0.x_m;
  const double dy_m = T_a_b1.y_m - T_a_b0.y_m;
  return {c * dx_m + s * dy_m,
          -s * dx_m + c * dy_m,
          NormalizeAngle(T_a_b1.yaw_rad - T_a_b0.yaw_rad)};
}

class RelativePoseResidual {
 public:
  RelativePoseResidual(std::vector<CountIncrement> increments,
                       const RobotParams& nominal,
                       const Pose2& measured_T_b0_b1,
                       double position_std_m,
                       double yaw_std_rad)
      : increments_(std::move(increments)),
        nominal_(nominal),
        measured_T_b0_b1_(measured_T_b0_b1),
        sqrt_information_position_(1.0 / position_std_m),
        sqrt_information_yaw_(1.0 / yaw_std_rad) {
    CHECK_GT(position_std_m, 0.0);
    CHECK_GT(yaw_std_rad, 0.0);
  }

  // errors: [E_b, E_d, E_s] (types.h layout).
  template <typename T>
  bool operator()(const T* const errors, T* residuals) const {
    const WheelScales<T> scales = WheelScalesFromErrors(nominal_,
                                                        errors[kWheelbaseRatio],
                                                        errors[kDiameterRatio],
                                                        errors[kScale]);
    const Pose2T<T> predicted_T_b0_b1 =
        IntegrateIncrements(increments_, scales);
    residuals[0] = (predicted_T_b0_b1.x_m - T(measured_T_b0_b1_.x_m)) *
                   T(sqrt_information_position_);
    residuals[1] = (predicted_T_b0_b1.y_m - T(measured_T_b0_b1_.y_m)) *
                   T(sqrt_information_position_);
    residuals[2] = NormalizeAngle(predicted_T_b0_b1.yaw_rad -
                                  T(measured_T_b0_b1_.yaw_rad)) *
                   T(sqrt_information_yaw_);
    return true;
  }

  static ceres::CostFunction* Create(std::vector<CountIncrement> increments,
                                     const RobotParams& nominal,
                                     const Pose2& measured_T_b0_b1,
                                     double position_std_m,
                                     double yaw_std_rad) {
    return new ceres::AutoDiffCostFunction<RelativePoseResidual,
                                           3 /* x, y, yaw */,
                                           kNumErrorParams /* E_b E_d E_s */>(
        new RelativePoseResidual(std::move(increments),
                                 nominal,
                                 measured_T_b0_b1,
                                 position_std_m,
                                 yaw_std_rad));
  }

 private:
  const std::vector<CountIncrement> increments_;
  const RobotParams nominal_;
  const Pose2 measured_T_b0_b1_;
  const double sqrt_information_position_;  // 1/m.
  const double sqrt_information_yaw_;       // 1/rad.
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_RELATIVE_POSE_RESIDUAL_H_
