#include "odocal/odometry.h"

#include <cmath>

#include "odocal/core/diff_drive_kinematics.h"

namespace odocal {
namespace {

// The wheel arcs of the sample from 'previous' to 'current', in metres.
struct WheelArcs {
  double left_m;
  double right_m;
};

WheelArcs ArcsBetween(const internal::WheelScales<double>& scales,
                      const EncoderSample& previous,
                      const EncoderSample& current) {
  return {scales.left_m_per_count *
              double(current.left_ticks - previous.left_ticks),
          scales.right_m_per_count *
              double(current.right_ticks - previous.right_ticks)};
}

void StepSample(const internal::WheelScales<double>& scales,
                const EncoderSample& previous,
                const EncoderSample& current,
                internal::Pose2T<double>* T_o_b) {
  const WheelArcs arcs = ArcsBetween(scales, previous, current);
  internal::StepExactArc(arcs.left_m, arcs.right_m, scales.wheelbase_m, T_o_b);
}

Pose2 ToPose2(const internal::Pose2T<double>& pose) {
  return {pose.x_m, pose.y_m, pose.yaw_rad};
}

}  // namespace

Pose2 IntegrateOdometry(const RobotParams& robot,
                        const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  internal::Pose2T<double> T_o_b;
  for (size_t i = 1; i < log.size(); ++i) {
    StepSample(scales, log[i - 1], log[i], &T_o_b);
  }
  return ToPose2(T_o_b);
}

std::vector<Pose2> OdometryTrajectory(const RobotParams& robot,
                                      const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  std::vector<Pose2> poses;
  poses.reserve(log.size());
  internal::Pose2T<double> T_o_b;
  for (size_t i = 0; i < log.size(); ++i) {
    if (i > 0) StepSample(scales, log[i - 1], log[i], &T_o_b);
    poses.push_back(ToPose2(T_o_b));
  }
  return poses;
}

double OdometryPathLengthM(const RobotParams& robot,
                           const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  double length_m = 0.0;
  for (size_t i = 1; i < log.size(); ++i) {
    const WheelArcs arcs = ArcsBetween(scales, log[i - 1], log[i]);
    length_m += std::abs(0.5 * (arcs.left_m + arcs.right_m));
  }
  return length_m;
}

}  // namespace odocal
