// The planar pose of odocal's templates and its group operations, for double
// and ceres::Jet alike (CONVENTIONS §6: T_a_b = pose of b in a,
// T_a_c = T_a_b * T_b_c).
//
// Units & frames: metres, radians. A pose T_a_b holds the position of b in a
// and the yaw of b relative to a (CCW positive). The templates leave the
// heading as it comes (no angle is normalised, so that they stay smooth for
// Jets); NormalizeYaw wraps it into [-pi, pi) where a caller wants that.
//
// The group operations in exact arithmetic, with R(yaw) the rotation and t
// the translation:
//   T_a_b^-1        = (-R(yaw)^T t, -yaw)
//   T_a_b * T_b_c   = (t_ab + R(yaw_ab) t_bc, yaw_ab + yaw_bc)
//   T_a_b0^-1 T_a_b1 = (R(yaw_0)^T (t_1 - t_0), yaw_1 - yaw_0)
// Between rounds differently from Compose(Inverse(a), b) (the difference of
// the translations first): callers keep the one they were written with, so
// that outputs stay the same to the bit.
#ifndef ODOCAL_CORE_POSE2_H_
#define ODOCAL_CORE_POSE2_H_

#include <cmath>

#include "ceres/jet.h"
#include "odocal/core/normalize_angle.h"
#include "odocal/types.h"

namespace odocal::internal {

template <typename T>
struct Pose2T {
  T x_m = T(0.0);
  T y_m = T(0.0);
  T yaw_rad = T(0.0);
};

// The public pose (include/odocal/types.h) as a template pose and back.
inline Pose2T<double> ToPose2T(const Pose2& pose) {
  return {pose.x_m, pose.y_m, pose.yaw_rad};
}

inline Pose2 ToPose2(const Pose2T<double>& pose) {
  return {pose.x_m, pose.y_m, pose.yaw_rad};
}

// T_a_b^-1 = T_b_a.
template <typename T>
Pose2T<T> Inverse(const Pose2T<T>& T_a_b) {
  using std::cos;
  using std::sin;
  const T s = sin(T_a_b.yaw_rad);
  const T c = cos(T_a_b.yaw_rad);
  return {-c * T_a_b.x_m - s * T_a_b.y_m,
          s * T_a_b.x_m - c * T_a_b.y_m,
          -T_a_b.yaw_rad};
}

// T_a_b * T_b_c = T_a_c.
template <typename T>
Pose2T<T> Compose(const Pose2T<T>& T_a_b, const Pose2T<T>& T_b_c) {
  using std::cos;
  using std::sin;
  const T s = sin(T_a_b.yaw_rad);
  const T c = cos(T_a_b.yaw_rad);
  return {T_a_b.x_m + c * T_b_c.x_m - s * T_b_c.y_m,
          T_a_b.y_m + s * T_b_c.x_m + c * T_b_c.y_m,
          T_a_b.yaw_rad + T_b_c.yaw_rad};
}

// T_a_b0^-1 * T_a_b1 = T_b0_b1: the motion from b0 to b1 expressed in b0.
template <typename T>
Pose2T<T> Between(const Pose2T<T>& T_a_b0, const Pose2T<T>& T_a_b1) {
  using std::cos;
  using std::sin;
  const T c = cos(T_a_b0.yaw_rad);
  const T s = sin(T_a_b0.yaw_rad);
  const T dx_m = T_a_b1.x_m - T_a_b0.x_m;
  const T dy_m = T_a_b1.y_m - T_a_b0.y_m;
  return {c * dx_m + s * dy_m,
          -s * dx_m + c * dy_m,
          T_a_b1.yaw_rad - T_a_b0.yaw_rad};
}

// 'pose' with its yaw wrapped into [-pi, pi).
template <typename T>
Pose2T<T> NormalizeYaw(Pose2T<T> pose) {
  pose.yaw_rad = NormalizeAngle(pose.yaw_rad);
  return pose;
}

// Between of two public poses, the yaw wrapped into [-pi, pi): a run's end,
// a segment's measured motion.
inline Pose2 RelativePose(const Pose2& T_a_b0, const Pose2& T_a_b1) {
  return ToPose2(NormalizeYaw(Between(ToPose2T(T_a_b0), ToPose2T(T_a_b1))));
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_POSE2_H_
