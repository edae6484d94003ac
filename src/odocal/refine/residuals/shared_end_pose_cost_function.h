// The end-pose residual of EndPoseResidual, for runs that share one encoder
// log (runs without logs execute the same commanded counts; noise-only
// simulated runs too): the integration, value and autodiff Jacobian, is done
// once per parameter point and reused by every run of that log.
//
// Units & frames: as EndPoseResidual (metres, radians, run frame).
//
//   T_pred, J_pred = IntegrateIncrements(increments, scales(E)) with
//                    Jet<double, 3> (the kinematics template, autodiff)
//   r              = S (T_pred - T_meas),   dr/dE = S J_pred
// S = diag(1/sigma_p, 1/sigma_p[, 1/sigma_yaw]); yaw wrapped with
// NormalizeAngle. Tested against the EndPoseResidual autodiff twin.
#ifndef ODOCAL_REFINE_RESIDUALS_SHARED_END_POSE_COST_FUNCTION_H_
#define ODOCAL_REFINE_RESIDUALS_SHARED_END_POSE_COST_FUNCTION_H_

#include <algorithm>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/types.h"

namespace odocal::internal {

// The end pose of one log as a function of the error parameters, memoised on
// the last parameter point (Ceres evaluates every residual block at the same
// point before moving on). Thread-safe.
class EndPosePrediction {
 public:
  EndPosePrediction(
      std::shared_ptr<const std::vector<CountIncrement>> increments,
      const RobotParams& nominal)
      : increments_(std::move(increments)), nominal_(nominal) {
    CHECK(increments_ != nullptr);
  }

  // pose = (x, y, yaw) at errors = [E_b, E_d, E_s]; jacobian (may be null):
  // row-major 3 x 3, d pose / d errors.
  void Evaluate(const double* errors, double* pose, double* jacobian) const {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool same_point =
        has_value_ && std::equal(errors, errors + kNumErrorParams, errors_);
    if (!same_point || (jacobian != nullptr && !has_jacobian_)) {
      std::copy(errors, errors + kNumErrorParams, errors_);
      if (jacobian != nullptr) {
        using Jet = ceres::Jet<double, kNumErrorParams>;
        const auto scales =
            WheelScalesFromErrors(nominal_,
                                  Jet(errors[kWheelbaseRatio], kWheelbaseRatio),
                                  Jet(errors[kDiameterRatio], kDiameterRatio),
                                  Jet(errors[kScale], kScale));
        const Pose2T<Jet> p = IntegrateIncrements(*increments_, scales);
        const Jet* rows[3] = {&p.x_m, &p.y_m, &p.yaw_rad};
        for (int i = 0; i < 3; ++i) {
          pose_[i] = rows[i]->a;
          for (int j = 0; j < kNumErrorParams; ++j) {
            jacobian_[i * kNumErrorParams + j] = rows[i]->v[j];
          }
        }
        has_jacobian_ = true;
      } else {
        const auto scales = WheelScalesFromErrors(nominal_,
                                                  errors[kWheelbaseRatio],
                                                  errors[kDiameterRatio],
                                                  errors[kScale]);
        const Pose2T<double> p = IntegrateIncrements(*increments_, scales);
        pose_[0] = p.x_m;
        pose_[1] = p.y_m;
        pose_[2] = p.yaw_rad;
        has_jacobian_ = false;
      }
      has_value_ = true;
    }
    std::copy(pose_, pose_ + 3, pose);
    if (jacobian != nullptr) {
      std::copy(jacobian_, jacobian_ + 3 * kNumErrorParams, jacobian);
    }
  }

 private:
  const std::shared_ptr<const std::vector<CountIncrement>> increments_;
  const RobotParams nominal_;
  mutable std::mutex mutex_;
  mutable bool has_value_ = false;
  mutable bool has_jacobian_ = false;
  mutable double errors_[kNumErrorParams] = {0.0, 0.0, 0.0};
  mutable double pose_[3] = {0.0, 0.0, 0.0};
  mutable double jacobian_[3 * kNumErrorParams] = {};
};

class SharedEndPoseCostFunction : public ceres::CostFunction {
 public:
  SharedEndPoseCostFunction(std::shared_ptr<const EndPosePrediction> prediction,
                            const Pose2& measured_T_o_b,
                            bool use_yaw,
                            double position_std_m,
                            double yaw_std_rad)
      : prediction_(std::move(prediction)),
        measured_T_o_b_(measured_T_o_b),
        use_yaw_(use_yaw),
        sqrt_information_{1.0 / position_std_m,
                          1.0 / position_std_m,
                          use_yaw ? 1.0 / yaw_std_rad : 0.0} {
    CHECK(prediction_ != nullptr);
    CHECK_GT(position_std_m, 0.0);
    CHECK(!use_yaw || yaw_std_rad > 0.0) << "yaw_std_rad " << yaw_std_rad;
    set_num_residuals(use_yaw ? 3 : 2);
    mutable_parameter_block_sizes()->push_back(kNumErrorParams);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    double pose[3];
    double jacobian[3 * kNumErrorParams];
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    prediction_->Evaluate(
        parameters[0], pose, want_jacobian ? jacobian : nullptr);
    residuals[0] = (pose[0] - measured_T_o_b_.x_m) * sqrt_information_[0];
    residuals[1] = (pose[1] - measured_T_o_b_.y_m) * sqrt_information_[1];
    if (use_yaw_) {
      residuals[2] = NormalizeAngle(pose[2] - measured_T_o_b_.yaw_rad) *
                     sqrt_information_[2];
    }
    if (want_jacobian) {
      for (int i = 0; i < num_residuals(); ++i) {
        for (int j = 0; j < kNumErrorParams; ++j) {
          jacobians[0][i * kNumErrorParams + j] =
              jacobian[i * kNumErrorParams + j] * sqrt_information_[i];
        }
      }
    }
    return true;
  }

 private:
  const std::shared_ptr<const EndPosePrediction> prediction_;
  const Pose2 measured_T_o_b_;
  const bool use_yaw_;
  const double sqrt_information_[3];  // 1/m, 1/m, 1/rad.
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_SHARED_END_POSE_COST_FUNCTION_H_
