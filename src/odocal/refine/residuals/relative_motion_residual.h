// The residuals of a relative-motions interval (docs/methods.md, "Relative
// motions"; the model: core/relative_motion_model.h).
//
//   RelativeMotionResidual (a scan matcher, a visual odometry):
//     r = W (PredictSensorMotion(E, phi_L, phi_R, S) - s_measured)
//     rows x, y (whitened by 1 / sigma_p) and yaw, wrapped (NormalizeAngle),
//     whitened by 1 / sigma_yaw; parameter blocks [E_b, E_d, E_s] and
//     S = [x_m, y_m, yaw_rad] (no bound, no normalisation on the yaw).
//   GyroYawResidual (a gyro, yaw alone):
//     r = (dtheta(E, phi_L, phi_R) + bias dt - dyaw_measured) / sigma_yaw
//     wrapped; parameter blocks [E_b, E_d, E_s] and [bias_rad_s]. The
//     conjugation by S leaves the yaw unchanged: a gyro sees no mount.
//
// The weights are read through a pointer so that re-estimating the noise
// needs no new problem.
//
// Units & frames: metres, radians, seconds; the sensor motion in the
// sensor's frame at the interval's start.
#ifndef ODOCAL_REFINE_RESIDUALS_RELATIVE_MOTION_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_RELATIVE_MOTION_RESIDUAL_H_

#include "ceres/ceres.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/core/relative_motion_model.h"
#include "odocal/dataset.h"
#include "odocal/types.h"

namespace odocal::internal {

// Layout of the mount block S = T_b_s.
enum SensorMountParam {
  kMountX = 0,  // x_m, lever arm in b.
  kMountY,      // y_m.
  kMountYaw,    // yaw_rad, of s relative to b.
  kNumMountParams
};

// 1 / sigma of the two noise groups, shared by every residual of a fit.
struct MotionWeights {
  double position_per_m = 1.0;
  double yaw_per_rad = 1.0;
};

class RelativeMotionResidual {
 public:
  RelativeMotionResidual(const RobotParams& nominal,
                         const RelativeMotion& motion,
                         const MotionWeights* weights)
      : nominal_(nominal), motion_(motion), weights_(weights) {}

  template <typename T>
  bool operator()(const T* errors, const T* T_b_s, T* residual) const {
    const WheelScales<T> radii = WheelScalesAt(nominal_, errors);
    const Pose2T<T> mount{T_b_s[kMountX], T_b_s[kMountY], T_b_s[kMountYaw]};
    const Pose2T<T> predicted = PredictSensorMotion(
        radii, T(motion_.left_rad), T(motion_.right_rad), mount);
    const Pose2& measured = motion_.sensor_motion;
    residual[0] =
        (predicted.x_m - T(measured.x_m)) * T(weights_->position_per_m);
    residual[1] =
        (predicted.y_m - T(measured.y_m)) * T(weights_->position_per_m);
    residual[2] = NormalizeAngle(predicted.yaw_rad - T(measured.yaw_rad)) *
                  T(weights_->yaw_per_rad);
    return true;
  }

  static ceres::CostFunction* Create(const RobotParams& nominal,
                                     const RelativeMotion& motion,
                                     const MotionWeights* weights) {
    return new ceres::AutoDiffCostFunction<RelativeMotionResidual,
                                           3,  // x, y, yaw.
                                           kNumErrorParams,
                                           kNumMountParams>(
        new RelativeMotionResidual(nominal, motion, weights));
  }

 private:
  const RobotParams nominal_;  // counts_per_rev = 2 pi: radii in m/rad.
  const RelativeMotion motion_;
  const MotionWeights* weights_;
};

class GyroYawResidual {
 public:
  GyroYawResidual(const RobotParams& nominal,
                  const RelativeMotion& motion,
                  const MotionWeights* weights)
      : nominal_(nominal), motion_(motion), weights_(weights) {}

  template <typename T>
  bool operator()(const T* errors, const T* bias_rad_s, T* residual) const {
    const WheelScales<T> radii = WheelScalesAt(nominal_, errors);
    const T dtheta_rad = (radii.right_m_per_count * T(motion_.right_rad) -
                          radii.left_m_per_count * T(motion_.left_rad)) /
                         radii.wheelbase_m;
    residual[0] = NormalizeAngle(dtheta_rad + bias_rad_s[0] * motion_.dt_s -
                                 T(motion_.sensor_motion.yaw_rad)) *
                  T(weights_->yaw_per_rad);
    return true;
  }

  static ceres::CostFunction* Create(const RobotParams& nominal,
                                     const RelativeMotion& motion,
                                     const MotionWeights* weights) {
    return new ceres::AutoDiffCostFunction<GyroYawResidual,
                                           1,  // yaw.
                                           kNumErrorParams,
                                           1>(  // bias_rad_s.
        new GyroYawResidual(nominal, motion, weights));
  }

 private:
  const RobotParams nominal_;
  const RelativeMotion motion_;
  const MotionWeights* weights_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_RELATIVE_MOTION_RESIDUAL_H_
