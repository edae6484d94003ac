// The ground-truth marker offset of the refinement (docs/refinement.md,
// "Marker offset"): motion capture reports the pose T_w_m of a marker frame
// m rigidly attached to the base b, T_w_m = T_w_b * T_b_m, with T_b_m
// constant. A segment's measured base motion is the conjugate of the
// measured marker motion M = T_m0_m1 = T_w_m0^-1 * T_w_m1:
//
//   T_b0_b1 = T_b_m * M * T_b_m^-1
//   t_b0_b1 = R(delta) * t_M + (I - R(yaw_M)) * l,   yaw_b0_b1 = yaw_M
//
// with T_b_m = (l = (l_x, l_y), delta). The lever arm l is seen only through
// the segment's rotation (I - R(yaw_M)), the yaw offset delta only through
// the direction of its translation, and the yaw row not at all.
//
// MarkerOffsetSegmentCostFunction decorates a segment residual computed
// against the marker motion M itself (any ceres::CostFunction with one
// parameter block [E_b, E_d, E_s] and rows x, y[, yaw] whitened by one
// position weight): since the residual is predicted - measured and the
// offset moves only the measured x, y, the residual against the base motion
// is that residual plus
//
//   c(T_b_m) = w_p * (t_M - t_b0_b1(T_b_m))   (rows x, y; 0 on the yaw row)
//
// and the Jacobian of the inner block is unchanged. c is autodiffed
// (MarkerOffsetCorrection, ceres::Jet), the inner cost function keeps its own
// derivatives (autodiff or analytic).
//
// Units & frames: metres, radians; l in the base frame b, delta the yaw of
// m relative to b (CCW positive); M in the marker frame at the segment start.
#ifndef ODOCAL_REFINE_RESIDUALS_MARKER_OFFSET_RESIDUAL_H_
#define ODOCAL_REFINE_RESIDUALS_MARKER_OFFSET_RESIDUAL_H_

#include <cmath>
#include <memory>

#include "ceres/ceres.h"
#include "glog/logging.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// Layout of the marker offset parameter block T_b_m.
enum MarkerOffsetParam {
  kLeverArmX = 0,  // l_x, m.
  kLeverArmY,      // l_y, m.
  kMarkerYaw,      // delta, rad.
  kNumMarkerOffsetParams
};

// The base motion T_b0_b1 = T_b_m * T_m0_m1 * T_b_m^-1 (header comment),
// for double and ceres::Jet offsets.
template <typename T>
Pose2T<T> BaseMotionFromMarkerMotion(const Pose2& T_m0_m1, const T* T_b_m) {
  using std::cos;
  using std::sin;
  const T c_delta = cos(T_b_m[kMarkerYaw]);
  const T s_delta = sin(T_b_m[kMarkerYaw]);
  const double c_yaw = std::cos(T_m0_m1.yaw_rad);
  const double s_yaw = std::sin(T_m0_m1.yaw_rad);
  const T& l_x = T_b_m[kLeverArmX];
  const T& l_y = T_b_m[kLeverArmY];
  Pose2T<T> out;
  out.x_m = c_delta * T_m0_m1.x_m - s_delta * T_m0_m1.y_m +
            T(1.0 - c_yaw) * l_x + T(s_yaw) * l_y;
  out.y_m = s_delta * T_m0_m1.x_m + c_delta * T_m0_m1.y_m - T(s_yaw) * l_x +
            T(1.0 - c_yaw) * l_y;
  out.yaw_rad = T(T_m0_m1.yaw_rad);
  return out;
}

// c(T_b_m) of the header comment: what the offset adds to the whitened x, y
// rows of a residual computed against the marker motion.
class MarkerOffsetCorrection {
 public:
  MarkerOffsetCorrection(const Pose2& measured_T_m0_m1,
                         double sqrt_information_position)
      : measured_T_m0_m1_(measured_T_m0_m1),
        sqrt_information_position_(sqrt_information_position) {}

  template <typename T>
  bool operator()(const T* const T_b_m, T* correction) const {
    const Pose2T<T> base = BaseMotionFromMarkerMotion(measured_T_m0_m1_, T_b_m);
    correction[0] =
        (T(measured_T_m0_m1_.x_m) - base.x_m) * T(sqrt_information_position_);
    correction[1] =
        (T(measured_T_m0_m1_.y_m) - base.y_m) * T(sqrt_information_position_);
    return true;
  }

 private:
  const Pose2 measured_T_m0_m1_;            // m, rad.
  const double sqrt_information_position_;  // 1/m.
};

// A segment residual against the base motion: 'inner' (owned) evaluated
// against the marker motion, plus MarkerOffsetCorrection. Parameter blocks:
// the inner one ([E_b, E_d, E_s]), then T_b_m (kNumMarkerOffsetParams).
class MarkerOffsetSegmentCostFunction : public ceres::CostFunction {
 public:
  MarkerOffsetSegmentCostFunction(ceres::CostFunction* inner,
                                  const Pose2& measured_T_m0_m1,
                                  double sqrt_information_position)
      : inner_(inner),
        correction_(new MarkerOffsetCorrection(measured_T_m0_m1,
                                               sqrt_information_position)) {
    CHECK(inner_ != nullptr);
    CHECK_EQ(inner_->parameter_block_sizes().size(), 1u);
    CHECK_GE(inner_->num_residuals(), 2);
    set_num_residuals(inner_->num_residuals());
    *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
    mutable_parameter_block_sizes()->push_back(kNumMarkerOffsetParams);
  }

  bool Evaluate(double const* const* parameters,
                double* residuals,
                double** jacobians) const override {
    double* inner_jacobians[1] = {jacobians != nullptr ? jacobians[0]
                                                       : nullptr};
    if (!inner_->Evaluate(parameters,
                          residuals,
                          jacobians != nullptr ? inner_jacobians : nullptr)) {
      return false;
    }
    const bool offset_jacobian =
        jacobians != nullptr && jacobians[1] != nullptr;
    double correction[2];
    double correction_jacobian[2 * kNumMarkerOffsetParams];  // Row-major.
    double* correction_jacobians[1] = {correction_jacobian};
    if (!correction_.Evaluate(
            &parameters[1],
            correction,
            offset_jacobian ? correction_jacobians : nullptr)) {
      return false;
    }
    residuals[0] += correction[0];
    residuals[1] += correction[1];
    if (!offset_jacobian) return true;
    double* out = jacobians[1];
    for (int i = 0; i < num_residuals(); ++i) {
      for (int j = 0; j < kNumMarkerOffsetParams; ++j) {
        out[i * kNumMarkerOffsetParams + j] =
            i < 2 ? correction_jacobian[i * kNumMarkerOffsetParams + j] : 0.0;
      }
    }
    return true;
  }

 private:
  const std::unique_ptr<ceres::CostFunction> inner_;
  const ceres::AutoDiffCostFunction<MarkerOffsetCorrection,
                                    2 /* rows x, y */,
                                    kNumMarkerOffsetParams /* l_x l_y delta */>
      correction_;
};

}  // namespace odocal::internal

#endif  // ODOCAL_REFINE_RESIDUALS_MARKER_OFFSET_RESIDUAL_H_
