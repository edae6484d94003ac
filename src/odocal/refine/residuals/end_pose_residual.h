// The end pose of one run: its recorded counts integrated with candidate
// error parameters, against the measured final pose (CONVENTIONS §6).
//
// Units & frames: metres, radians; poses T_o_b in the run frame (start pose
// (0, 0, 0), x forward, y left, yaw CCW positive).
//
//   scales(E)  = WheelScalesFromErrors(nominal, E_b, E_d, E_s)
//   T_pred     = IntegrateIncrements(increments, scales(E))
//   r          = [ (x_pred - x_meas) / sigma_p ;
//                  (y_pred - y_meas) / sigma_p ;
//                  Normalize(yaw_pred - yaw_meas) / sigma_yaw ]   (yaw row
//                                                   only when yaw is measured)
#ifndef ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_

#include <memory>
#include <utility>
#include <vector>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/types.h"

namespace odocal::internal {

class EndPoseResidual {
 public:
  // 'increments' may be shared by runs with identical logs. Residuals are
  // divided by position_std_m (x, y) and yaw_std_rad (yaw, when use_yaw).
  EndPoseResidual(std::shared_ptr<const std::vector<CountIncrement>> increments,
                  const RobotParams& nominal,
                  const Pose2& measured_T_o_b,
                  bool use_yaw,
                  double position_std_m,
                  double yaw_std_rad)
      : increments_(std::move(increments)),
        nominal_(nominal),
        measured_T_o_b_(measured_T_o_b),
        use_yaw_(use_yaw),
        sqrt_information_position_(1.0 / position_std_m),
        sqrt_information_yaw_(1.0 / yaw_std_rad) {
    CHECK(increments_ != nullptr);
    CHECK_GT(position_std_m, 0.0);
    CHECK(!use_yaw || yaw_std_rad > 0.0) << "yaw_std_rad " << yaw_std_rad;
  }

  int num_residuals() const { return use_yaw_ ? 3 : 2; }

  // errors: [E_b, E_d, E_s] (types.h layout).
  template <typename T>
  bool operator()(const T* const errors, T* residuals) const {
    const WheelScales<T> scales = WheelScalesFromErrors(nominal_,
                                                        errors[kWheelbaseRatio],
                                                        errors[kDiameterRatio],
                                                        errors[kScale]);
    const Pose2T<T> predicted_T_o_b = IntegrateIncrements(*increments_, scales);
    residuals[0] = (predicted_T_o_b.x_m - T(measured_T_o_b_.x_m)) *
                   T(sqrt_information_position_);
    residuals[1] = (predicted_T_o_b.y_m - T(measured_T_o_b_.y_m)) *
                   T(sqrt_information_position_);
    if (use_yaw_) {
      residuals[2] =
          NormalizeAngle(predicted_T_o_b.yaw_rad - T(measured_T_o_b_.yaw_rad)) *
          T(sqrt_information_yaw_);
    }
    return true;
  }

  static ceres::CostFunction* Create(
      std::shared_ptr<const std::vector<CountIncrement>> increments,
      const RobotParams& nominal,
      const Pose2& measured_T_o_b,
      bool use_yaw,
      double position_std_m,
      double yaw_std_rad) {
    auto* functor = new EndPoseResidual(std::move(increments),
                                        nominal,
                                        measured_T_o_b,
                                        use_yaw,
                                        position_std_m,
                                        yaw_std_rad);
    const int num_residuals = functor->num_residuals();
    return new ceres::AutoDiffCostFunction<EndPoseResidual,
                                           ceres::DYNAMIC /* 2 or 3 */,
                                           kNumErrorParams /* E_b E_d E_s */>(
        functor, num_residuals);
  }

 private:
  const std::shared_ptr<const std::vector<CountIncrement>> increments_;
  const RobotParams nominal_;
  const Pose2 measured_T_o_b_;
  const bool use_yaw_;
  const double sqrt_information_position_;  // 1/m.
  const double sqrt_information_yaw_;       // 1/rad.
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_END_POSE_RESIDUAL_H_
