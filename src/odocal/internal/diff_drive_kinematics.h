// The one differential-drive kinematic model of odocal (CONVENTIONS §2).
// It serves the simulator, the odometry and every residual, for double and
// ceres::Jet alike.
//
// Units & frames: metres, radians, encoder counts. Poses are T_o_b, the base
// in the frame of the run's start (x forward, y left, yaw CCW positive).
//
//   d_w     = pi D_w dticks_w / cpr               (wheel arc of one sample)
//   ds      = (d_R + d_L) / 2,   dtheta = (d_R - d_L) / b
//   x      += ds sinc(dtheta/2) cos(theta + dtheta/2)
//   y      += ds sinc(dtheta/2) sin(theta + dtheta/2)
//   theta  += dtheta
// which is the exact constant-curvature arc (each wheel turns at a constant
// rate inside a sample).
#ifndef ODOCAL_INTERNAL_DIFF_DRIVE_KINEMATICS_H_
#define ODOCAL_INTERNAL_DIFF_DRIVE_KINEMATICS_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "ceres/jet.h"
#include "odocal/types.h"

namespace odocal::internal {

// Below this |u| sinc(u) uses its Taylor series: the truncation error there is
// below u^6/5040 < 2e-28, far under double precision.
constexpr double kSincTaylorThreshold = 1e-4;

// sinc(u) = sin(u)/u, continuous with its derivative through u = 0.
template <typename T>
T Sinc(const T& u) {
  using std::abs;
  using std::sin;
  if (abs(u) < T(kSincTaylorThreshold)) {
    const T u2 = u * u;
    return T(1.0) - u2 / T(6.0) + u2 * u2 / T(120.0);
  }
  return sin(u) / u;
}

template <typename T>
struct Pose2T {
  T x_m = T(0.0);
  T y_m = T(0.0);
  T yaw_rad = T(0.0);
};

// Advances 'T_o_b' by the exact arc of the wheel arcs d_left_m, d_right_m.
template <typename T>
void StepExactArc(const T& d_left_m, const T& d_right_m, const T& wheelbase_m,
                  Pose2T<T>* T_o_b) {
  using std::cos;
  using std::sin;
  const T ds_m = T(0.5) * (d_right_m + d_left_m);
  const T dtheta_rad = (d_right_m - d_left_m) / wheelbase_m;
  const T half_rad = T(0.5) * dtheta_rad;
  const T chord_m = ds_m * Sinc(half_rad);
  const T mid_yaw_rad = T_o_b->yaw_rad + half_rad;
  T_o_b->x_m += chord_m * cos(mid_yaw_rad);
  T_o_b->y_m += chord_m * sin(mid_yaw_rad);
  T_o_b->yaw_rad += dtheta_rad;
}

// Per-sample encoder count increments of one log (exact integers as double).
struct CountIncrement {
  double left = 0.0;
  double right = 0.0;
};

// Wheel scale of a robot: metres of arc per encoder count for each wheel, and
// the wheelbase.
template <typename T>
struct WheelScales {
  T left_m_per_count;
  T right_m_per_count;
  T wheelbase_m;
};

template <typename T>
WheelScales<T> WheelScalesOf(const RobotParams& robot) {
  return {T(M_PI * robot.wheel_diameter_left_m / robot.counts_per_rev),
          T(M_PI * robot.wheel_diameter_right_m / robot.counts_per_rev),
          T(robot.wheelbase_m)};
}

// The wheel scales of 'nominal' corrected by the error block
// errors = [E_b, E_d, E_s] (types.h layout) under the avg diameter model:
//   D_L = 2 D_a E_s / (E_d + 1),  D_R = 2 D_a E_s E_d / (E_d + 1),  b = E_b b_n.
template <typename T>
WheelScales<T> WheelScalesFromErrors(const RobotParams& nominal,
                                     const T& e_b,
                                     const T& e_d,
                                     const T& e_s) {
  const T m_per_count_mean =
      T(M_PI * nominal.MeanDiameterM() / nominal.counts_per_rev) * e_s;
  const T two_over = T(2.0) / (e_d + T(1.0));
  return {m_per_count_mean * two_over, m_per_count_mean * two_over * e_d,
          e_b * T(nominal.wheelbase_m)};
}

// Integrates count increments from 'start' (default: the run frame origin).
template <typename T>
Pose2T<T> IntegrateIncrements(const std::vector<CountIncrement>& increments,
                              const WheelScales<T>& scales,
                              Pose2T<T> start = Pose2T<T>()) {
  for (const CountIncrement& inc : increments) {
    StepExactArc(scales.left_m_per_count * inc.left,
                 scales.right_m_per_count * inc.right, scales.wheelbase_m,
                 &start);
  }
  return start;
}

}  // namespace odocal::internal

#endif  // ODOCAL_INTERNAL_DIFF_DRIVE_KINEMATICS_H_
