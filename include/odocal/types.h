// Plain value types shared by every part of odocal.
//
// Units & frames: SI units (m, rad, s). Poses are in a run's frame: the
// robot's pose at the start of the run, x forward, y left, yaw
// counter-clockwise positive (REP-103). Encoder counts are cumulative int64
// counts that increase when the wheel drives the robot forward.
#ifndef ODOCAL_TYPES_H_
#define ODOCAL_TYPES_H_

#include <cstdint>
#include <string>

namespace odocal {

// Layout of the systematic-error parameter block (a double[kNumErrorParams]).
enum ErrorParamIndex {
  kWheelbaseRatio = 0,  // E_b = b_actual / b_nominal.
  kDiameterRatio = 1,   // E_d = D_R / D_L (actual diameters).
  kScale = 2,           // E_s = D_a,actual / D_a,nominal (mean wheel scale).
  kNumErrorParams = 3,
};

// A planar pose T_a_b: position of b in a (metres) and heading (radians).
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

// One row of an encoder log: cumulative counts at time t_s.
struct EncoderSample {
  double t_s = 0.0;
  int64_t left_ticks = 0;
  int64_t right_ticks = 0;
};

// One row of a ground-truth trajectory: the pose T_w_b that the ground truth
// measured, in its own fixed frame w (not the odometry's frame o). An
// OptiOdom recording's w is its motion-capture frame, whose origin is the
// robot's start; an imported ROS run re-expresses the truth in its pose at
// the run's start. Segments compare only the truth's motions between
// samples. Where GroundTruthSensor (dataset.h) mounts the truth's sensor s
// off the base, the pose is that of s, T_w_s.
struct TrajectorySample {
  double t_s = 0.0;
  Pose2 T_w_b;
};

// The physical range of a robot's wheel diameters and wheelbase: a
// millimetre (below any wheel a robot rolls on; a denormal such as 1e-320
// is a corrupt file) to 100 m (beyond any vehicle). And of its counts per
// revolution: at least one count, at most 2^40 (a 32-bit absolute encoder
// behind a 256:1 gear).
constexpr double kMinRobotLength_m = 1e-3;
constexpr double kMaxRobotLength_m = 100.0;
constexpr double kMinCountsPerRev = 1.0;
constexpr double kMaxCountsPerRev = 1099511627776.0;  // 2^40.

// Empty when 'value' of the robot field 'field' ("wheelbase_m",
// "counts_per_rev", "wheel_diameter_m", ...) is finite and within its range
// above; else what is wrong ("1e-320 is outside [0.001, 100] m").
std::string RobotFieldProblem(const std::string& field, double value);

// The kinematic parameters of a differential-drive robot.
// Every field starts at 0, "never set": IsValid refuses such a robot, so no
// default robot is ever calibrated by accident (PaperRobot() names one).
struct RobotParams {
  double wheel_diameter_left_m = 0.0;
  double wheel_diameter_right_m = 0.0;
  double wheelbase_m = 0.0;
  // Counts per wheel revolution (gear ratio x encoder counts; may be
  // fractional, e.g. 43.7 x 64 = 2796.8).
  double counts_per_rev = 0.0;

  // D_a = (D_L + D_R) / 2.
  double MeanDiameterM() const {
    return 0.5 * (wheel_diameter_left_m + wheel_diameter_right_m);
  }
  // True when every field is finite and within its physical range
  // (RobotFieldProblem); otherwise fills 'error' (may be null) with the first
  // offending field, or says that the robot was never set when every field
  // is still 0.
  bool IsValid(std::string* error) const;
};

// The robot of the seed paper's experiments (its Fig. 6): D_L = D_R =
// 0.150 m, b = 0.385 m, 10000 counts per revolution. Write it out where that
// robot is meant; a RobotParams that was never set is not a robot.
RobotParams PaperRobot();

// The systematic errors of a robot relative to its nominal parameters.
struct ErrorParams {
  double e_b = 1.0;  // b_actual / b_nominal.
  double e_d = 1.0;  // D_R / D_L.
  double e_s = 1.0;  // D_a,actual / D_a,nominal.
};

// How E_d is split between the two wheels (CONVENTIONS §3).
enum class DiameterModel {
  kAvg,    // The mean diameter is right (Borenstein's, the default).
  kLeft,   // D_L = D_L,n, D_R = E_d D_L,n.
  kRight,  // D_R = D_R,n, D_L = D_R,n / E_d.
};

// Parses "avg", "left", "right". Returns false on anything else.
bool ParseDiameterModel(const std::string& name, DiameterModel* model);
const char* DiameterModelName(DiameterModel model);

// The actual robot that 'errors' describe for a nominal robot: b = E_b b_n and
// the diameters from E_d (and E_s, which scales both) under 'model'.
RobotParams ApplyErrors(const RobotParams& nominal,
                        const ErrorParams& errors,
                        DiameterModel model = DiameterModel::kAvg);

// Square direction of a UMBmark run; kNone for general trajectories.
enum class Direction { kNone, kCw, kCcw };
const char* DirectionName(Direction direction);  // "cw", "ccw", "none".

}  // namespace odocal

#endif  // ODOCAL_TYPES_H_
