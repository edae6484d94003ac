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
#ifndef ODOCAL_CORE_DIFF_DRIVE_KINEMATICS_H_
#define ODOCAL_CORE_DIFF_DRIVE_KINEMATICS_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include "ceres/jet.h"
#include "odocal/core/pose2.h"
#include "odocal/types.h"

namespace odocal::internal {

// Below this |u| sinc(u) uses its Taylor series: the truncation error there is
// below u^6/5040 < 2e-28, far under double precision.
constexpr double kSincTaylorThreshold = 1e-4;

// The Taylor series of sinc(u) = sin(u)/u to degree 4, u2 = u * u.
template <typename T>
T SincTaylor(const T& u2) {
  return T(1.0) - u2 / T(6.0) + u2 * u2 / T(120.0);
}

// sinc(u) given sin(u): sin(u)/u, or its Taylor series for small |u|, so
// that it is continuous with its derivative through u = 0. (The lanes of
// the refinement's passes have their own, the same operations as a select:
// refine/passes/lanes.h.)
template <typename T>
T SincFromSin(const T& u, const T& sin_u) {
  using std::abs;
  if (abs(u) < T(kSincTaylorThreshold)) return SincTaylor(u * u);
  return sin_u / u;
}

// sinc(u) = sin(u)/u.
template <typename T>
T Sinc(const T& u) {
  using std::sin;
  return SincFromSin(u, sin(u));
}

// sin and cos of u. For a Jet, the scalar sin and cos are computed once and
// shared by value and derivative (ceres' sin(Jet) and cos(Jet) would each
// compute both).
template <typename T>
void SinCos(const T& u, T* sin_u, T* cos_u) {
  using std::cos;
  using std::sin;
  *sin_u = sin(u);
  *cos_u = cos(u);
}

template <typename T, int N>
void SinCos(const ceres::Jet<T, N>& u,
            ceres::Jet<T, N>* sin_u,
            ceres::Jet<T, N>* cos_u) {
  using std::cos;
  using std::sin;
  const T s = sin(u.a);
  const T c = cos(u.a);
  sin_u->a = s;
  sin_u->v = c * u.v;
  cos_u->a = c;
  cos_u->v = -s * u.v;
}

// A pose together with the cosine and sine of its heading. The step below
// rotates (cos, sin) by the half-turn twice instead of evaluating the
// trigonometric functions of the heading, so a step costs one sin/cos pair:
//   cos(theta + h) = cos(theta) cos(h) - sin(theta) sin(h),  h = dtheta/2
//   sin(theta + h) = sin(theta) cos(h) + cos(theta) sin(h)
// Rounding in the rotations drifts by ~1e-16 per step;
// kArcStateResyncSteps bounds it by recomputing (cos, sin) from the heading.
template <typename T>
struct ArcState {
  Pose2T<T> pose;
  T cos_yaw = T(1.0);
  T sin_yaw = T(0.0);
  int steps_since_resync = 0;
};

constexpr int kArcStateResyncSteps = 256;

template <typename T>
ArcState<T> MakeArcState(const Pose2T<T>& pose) {
  ArcState<T> state;
  state.pose = pose;
  SinCos(pose.yaw_rad, &state.sin_yaw, &state.cos_yaw);
  return state;
}

// The quantities of one exact-arc step that depend on the wheel arcs alone,
// not on the heading: samples with equal arcs share them (one sin/cos pair
// per distinct increment of a log, refine/passes/indexed_passes.h).
template <typename T>
struct ArcIncrement {
  T ds_m;        // (d_R + d_L) / 2.
  T dtheta_rad;  // (d_R - d_L) / b.
  T half_rad;    // dtheta / 2.
  T sin_half;    // sin(half), cos(half).
  T cos_half;
  T sinc_half;  // sinc(half).
  T chord_m;    // ds sinc(half): the chord of the arc.
};

// The sin/cos of a step's half-turn: SinCos (libm) unless a pass asks for
// another (the grid screen's PolynomialSinCosOf, refine/passes/screen.h).
struct LibmSinCos {
  template <typename T>
  void operator()(const T& u, T* sin_u, T* cos_u) const {
    SinCos(u, sin_u, cos_u);
  }
};

// The one step's increment parts, its sin/cos by 'sin_cos'.
template <typename T, typename SinCosOf = LibmSinCos>
ArcIncrement<T> MakeArcIncrement(const T& d_left_m,
                                 const T& d_right_m,
                                 const T& wheelbase_m,
                                 const SinCosOf& sin_cos = SinCosOf()) {
  ArcIncrement<T> inc;
  inc.ds_m = T(0.5) * (d_right_m + d_left_m);
  inc.dtheta_rad = (d_right_m - d_left_m) / wheelbase_m;
  inc.half_rad = T(0.5) * inc.dtheta_rad;
  sin_cos(inc.half_rad, &inc.sin_half, &inc.cos_half);
  inc.sinc_half = SincFromSin(inc.half_rad, inc.sin_half);
  inc.chord_m = inc.ds_m * inc.sinc_half;
  return inc;
}

// The inverse of the step's first half: the wheel arcs that give the body
// motion (ds, dtheta) = ((d_R + d_L) / 2, (d_R - d_L) / b) of MakeArcIncrement,
//   d_L = ds - dtheta b / 2,   d_R = ds + dtheta b / 2.
// Read as rates, a speed and a yaw rate give the wheels' speeds.
template <typename T>
struct WheelArcs {
  T left_m;
  T right_m;
};

template <typename T>
WheelArcs<T> WheelArcsOf(const T& ds_m,
                         const T& dtheta_rad,
                         const T& wheelbase_m) {
  const T half_turn_m = dtheta_rad * (T(0.5) * wheelbase_m);
  return {ds_m - half_turn_m, ds_m + half_turn_m};
}

// The mid heading theta + half of a step from 'state': what AdvanceArcState
// applies, and what an analytic Jacobian of the step needs.
template <typename T>
struct MidHeading {
  T cos_mid;
  T sin_mid;
};

template <typename T>
MidHeading<T> MidHeadingOf(const ArcIncrement<T>& inc,
                           const ArcState<T>& state) {
  return {state.cos_yaw * inc.cos_half - state.sin_yaw * inc.sin_half,
          state.sin_yaw * inc.cos_half + state.cos_yaw * inc.sin_half};
}

// Moves 'state' along 'inc', whose mid heading from it is 'mid'.
template <typename T>
void AdvanceArcState(const ArcIncrement<T>& inc,
                     const MidHeading<T>& mid,
                     ArcState<T>* state) {
  state->pose.x_m += inc.chord_m * mid.cos_mid;
  state->pose.y_m += inc.chord_m * mid.sin_mid;
  state->pose.yaw_rad += inc.dtheta_rad;
  if (++state->steps_since_resync >= kArcStateResyncSteps) {
    SinCos(state->pose.yaw_rad, &state->sin_yaw, &state->cos_yaw);
    state->steps_since_resync = 0;
  } else {
    state->cos_yaw = mid.cos_mid * inc.cos_half - mid.sin_mid * inc.sin_half;
    state->sin_yaw = mid.sin_mid * inc.cos_half + mid.cos_mid * inc.sin_half;
  }
}

// Moves 'state' along 'inc' (its increment parts made once, elsewhere).
template <typename T>
void StepArcState(const ArcIncrement<T>& inc, ArcState<T>* state) {
  AdvanceArcState(inc, MidHeadingOf(inc, *state), state);
}

// The exact arc of the wheel arcs d_left_m, d_right_m (CONVENTIONS §2):
//   x += ds sinc(dtheta/2) cos(theta + dtheta/2), same with sin for y.
template <typename T>
void StepArcState(const T& d_left_m,
                  const T& d_right_m,
                  const T& wheelbase_m,
                  ArcState<T>* state) {
  StepArcState(MakeArcIncrement(d_left_m, d_right_m, wheelbase_m), state);
}

// Advances 'T_o_b' by the exact arc of the wheel arcs d_left_m, d_right_m.
template <typename T>
void StepExactArc(const T& d_left_m,
                  const T& d_right_m,
                  const T& wheelbase_m,
                  Pose2T<T>* T_o_b) {
  ArcState<T> state = MakeArcState(*T_o_b);
  StepArcState(d_left_m, d_right_m, wheelbase_m, &state);
  *T_o_b = state.pose;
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

// Metres of arc per encoder count of a wheel of diameter 'wheel_diameter_m'
// at 'counts_per_rev' counts per revolution: pi D / cpr. The one place a
// count becomes a distance (and a distance a count: divide by it).
inline double MetresPerCount(double wheel_diameter_m, double counts_per_rev) {
  return M_PI * wheel_diameter_m / counts_per_rev;
}

// Radians of wheel rotation per encoder count: 2 pi / cpr.
inline double RadiansPerCount(double counts_per_rev) {
  return 2.0 * M_PI / counts_per_rev;
}

template <typename T>
WheelScales<T> WheelScalesOf(const RobotParams& robot) {
  return {T(MetresPerCount(robot.wheel_diameter_left_m, robot.counts_per_rev)),
          T(MetresPerCount(robot.wheel_diameter_right_m, robot.counts_per_rev)),
          T(robot.wheelbase_m)};
}

// The increment parts of the step of count increment 'inc' under 'scales',
// its sin/cos by 'sin_cos'.
template <typename T, typename SinCosOf = LibmSinCos>
ArcIncrement<T> MakeArcIncrement(const WheelScales<T>& scales,
                                 const CountIncrement& inc,
                                 const SinCosOf& sin_cos = SinCosOf()) {
  return MakeArcIncrement(scales.left_m_per_count * inc.left,
                          scales.right_m_per_count * inc.right,
                          scales.wheelbase_m,
                          sin_cos);
}

// The wheel scales of 'nominal' corrected by the error block
// errors = [E_b, E_d, E_s] (types.h layout) under the avg diameter model:
//   D_L = 2 D_a E_s / (E_d + 1),  D_R = 2 D_a E_s E_d / (E_d + 1),  b = E_b
//   b_n.
template <typename T>
WheelScales<T> WheelScalesFromErrors(const RobotParams& nominal,
                                     const T& e_b,
                                     const T& e_d,
                                     const T& e_s) {
  const T m_per_count_mean =
      T(MetresPerCount(nominal.MeanDiameterM(), nominal.counts_per_rev)) * e_s;
  const T two_over = T(2.0) / (e_d + T(1.0));
  return {m_per_count_mean * two_over,
          m_per_count_mean * two_over * e_d,
          e_b * T(nominal.wheelbase_m)};
}

// WheelScalesFromErrors of an error block errors = [E_b, E_d, E_s] (types.h
// layout).
template <typename T>
WheelScales<T> WheelScalesAt(const RobotParams& nominal, const T* errors) {
  return WheelScalesFromErrors(
      nominal, errors[kWheelbaseRatio], errors[kDiameterRatio], errors[kScale]);
}

// d k / dE_d of the two wheel scales of WheelScalesFromErrors at E_d = e_d
// (metres per count): k_L' = -k_L / (E_d + 1), k_R' = k_R / (E_d (E_d + 1)).
struct WheelScaleSlopes {
  double left_m_per_count;
  double right_m_per_count;
};

inline WheelScaleSlopes WheelScalesByDiameterRatio(
    const WheelScales<double>& scales, double e_d) {
  return {-scales.left_m_per_count / (e_d + 1.0),
          scales.right_m_per_count / (e_d * (e_d + 1.0))};
}

// Integrates count increments from 'start' (default: the run frame origin).
template <typename T>
Pose2T<T> IntegrateIncrements(const std::vector<CountIncrement>& increments,
                              const WheelScales<T>& scales,
                              Pose2T<T> start = Pose2T<T>()) {
  ArcState<T> state = MakeArcState(start);
  for (const CountIncrement& inc : increments) {
    StepArcState(MakeArcIncrement(scales, inc), &state);
  }
  return state.pose;
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_DIFF_DRIVE_KINEMATICS_H_
