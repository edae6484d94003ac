#include "odocal/odometry.h"

#include <cmath>

#include "odocal/internal/diff_drive_kinematics.h"

namespace odocal {
namespace {

Pose2 ToPose2(const internal::Pose2T<double>& pose) {
  return {pose.x_m, pose.y_m, pose.yaw_rad};
}

}  // namespace

Pose2 IntegrateOdometry(const RobotParams& robot,
                        const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  internal::Pose2T<double> T_o_b;
  for (size_t i = 1; i < log.size(); ++i) {
    internal::StepExactArc(
        scales.left_m_per_count *
            double(log[i].left_ticks - log[i - 1].left_ticks),
        scales.right_m_per_count *
            double(log[i].right_ticks - log[i - 1].right_ticks),
        scales.wheelbase_m, &T_o_b);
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
    if (i > 0) {
      internal::StepExactArc(
          scales.left_m_per_count *
              double(log[i].left_ticks - log[i - 1].left_ticks),
          scales.right_m_per_count *
              double(log[i].right_ticks - log[i - 1].right_ticks),
          scales.wheelbase_m, &T_o_b);
    }
    poses.push_back(ToPose2(T_o_b));
  }
  return poses;
}

double OdometryPathLengthM(const RobotParams& robot,
                           const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  double length_m = 0.0;
  for (size_t i = 1; i < log.size(); ++i) {
    const double d_left_m = scales.left_m_per_count *
                            double(log[i].left_ticks - log[i - 1].left_ticks);
    const double d_right_m =
        scales.right_m_per_count *
        double(log[i].right_ticks - log[i - 1].right_ticks);
    length_m += std::abs(0.5 * (d_left_m + d_right_m));
  }
  return length_m;
}

}  // namespace odocal
