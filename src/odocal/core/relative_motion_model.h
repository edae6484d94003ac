// The model of a relative-motions interval (CONTRACT, "Relative motions";
// Censi et al. 2013, "Simultaneous calibration of odometry and sensor
// parameters for mobile robots", IEEE T-RO 29(2)): the base moves along the
// exact constant-curvature arc o(E) of the wheels' rotations (the one
// kinematics template, diff_drive_kinematics.h), and a sensor rigidly
// mounted at S = T_b_s sees the conjugate motion
//   s = S^-1 * o(E) * S
// in its own frame at the interval's start. Jet-safe: it serves the
// simulator, the estimator's residuals and validation alike.
//
// Units & frames: metres, radians. S = (x_m, y_m) the lever arm in the base
// frame b, yaw_rad the yaw of s relative to b (any value; no angle here is
// normalised, so that the template stays smooth for ceres::Jet).
#ifndef ODOCAL_CORE_RELATIVE_MOTION_MODEL_H_
#define ODOCAL_CORE_RELATIVE_MOTION_MODEL_H_

#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/types.h"

namespace odocal::internal {

// A relative-motions dataset counts wheel rotation in radians: its robot's
// counts_per_rev is 2 pi, so that WheelScales (metres per count) hold the
// wheel radii in metres per radian.
constexpr double kRadiansPerRev = 2.0 * M_PI;

// T_a_b * T_b_c, the heading not normalised.
template <typename T>
Pose2T<T> ComposeT(const Pose2T<T>& T_a_b, const Pose2T<T>& T_b_c) {
  T s, c;
  SinCos(T_a_b.yaw_rad, &s, &c);
  return {T_a_b.x_m + c * T_b_c.x_m - s * T_b_c.y_m,
          T_a_b.y_m + s * T_b_c.x_m + c * T_b_c.y_m,
          T_a_b.yaw_rad + T_b_c.yaw_rad};
}

// T_a_b^-1, the heading not normalised.
template <typename T>
Pose2T<T> InverseT(const Pose2T<T>& T_a_b) {
  T s, c;
  SinCos(T_a_b.yaw_rad, &s, &c);
  return {-c * T_a_b.x_m - s * T_a_b.y_m,
          s * T_a_b.x_m - c * T_a_b.y_m,
          -T_a_b.yaw_rad};
}

// The base's motion T_b0_b1 over wheel arcs (d_L, d_R) in metres: the exact
// arc (chord ds sinc(h) along the mid heading h = dtheta / 2).
template <typename T>
Pose2T<T> BaseArcMotion(const T& d_left_m,
                        const T& d_right_m,
                        const T& wheelbase_m) {
  const ArcIncrement<T> inc =
      MakeArcIncrement(d_left_m, d_right_m, wheelbase_m);
  return {
      inc.chord_m * inc.cos_half, inc.chord_m * inc.sin_half, inc.dtheta_rad};
}

// The sensor's motion s = S^-1 * o * S predicted for wheel rotations
// (left_rad, right_rad) under wheel scales 'radii' (metres per radian, from
// WheelScalesFromErrors of a robot with counts_per_rev = kRadiansPerRev) and
// mount S = T_b_s.
template <typename T>
Pose2T<T> PredictSensorMotion(const WheelScales<T>& radii,
                              const T& left_rad,
                              const T& right_rad,
                              const Pose2T<T>& T_b_s) {
  const Pose2T<T> base = BaseArcMotion(radii.left_m_per_count * left_rad,
                                       radii.right_m_per_count * right_rad,
                                       radii.wheelbase_m);
  return ComposeT(InverseT(T_b_s), ComposeT(base, T_b_s));
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_RELATIVE_MOTION_MODEL_H_
