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
//
// Evaluated as the same product written out, with two sin/cos pairs instead
// of four (the residuals evaluate it for every interval at every
// iteration): with o = (t_o, dtheta), S = (l, psi),
//   t_s = R(-psi) (t_o + (R(dtheta) - I) l),   yaw_s = dtheta,
// R(dtheta) from the half angle h = dtheta / 2 of the arc
// (cos dtheta = 1 - 2 sin^2 h, sin dtheta = 2 sin h cos h).
template <typename T>
Pose2T<T> PredictSensorMotion(const WheelScales<T>& radii,
                              const T& left_rad,
                              const T& right_rad,
                              const Pose2T<T>& T_b_s) {
  const ArcIncrement<T> inc =
      MakeArcIncrement(T(radii.left_m_per_count * left_rad),
                       T(radii.right_m_per_count * right_rad),
                       radii.wheelbase_m);
  const T sin_turn = T(2.0) * inc.sin_half * inc.cos_half;
  const T cos_turn_minus_1 = T(-2.0) * inc.sin_half * inc.sin_half;
  // t_o + (R(dtheta) - I) l, in b0.
  const T x = inc.chord_m * inc.cos_half + cos_turn_minus_1 * T_b_s.x_m -
              sin_turn * T_b_s.y_m;
  const T y = inc.chord_m * inc.sin_half + sin_turn * T_b_s.x_m +
              cos_turn_minus_1 * T_b_s.y_m;
  T s, c;
  SinCos(T_b_s.yaw_rad, &s, &c);
  return {c * x + s * y, -s * x + c * y, inc.dtheta_rad};
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_RELATIVE_MOTION_MODEL_H_
