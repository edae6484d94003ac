#include "odocal/odometry.h"

#include <cmath>

#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/core/odometry_arcs.h"
#include "odocal/core/pose2.h"

namespace odocal {
namespace {

// The wheel arcs of the sample from 'previous' to 'current', in metres.
internal::WheelArcs<double> ArcsBetween(
    const internal::WheelScales<double>& scales,
    const EncoderSample& previous,
    const EncoderSample& current) {
  return {scales.left_m_per_count *
              double(current.left_ticks - previous.left_ticks),
          scales.right_m_per_count *
              double(current.right_ticks - previous.right_ticks)};
}

// One sample of 'log' after 'previous' on the heading-carrying state: one
// sin/cos pair (of the half-turn; the heading's cosine and sine are rotated,
// diff_drive_kinematics.h).
void StepSample(const internal::WheelScales<double>& scales,
                const EncoderSample& previous,
                const EncoderSample& current,
                internal::ArcState<double>* state) {
  const internal::WheelArcs<double> arcs =
      ArcsBetween(scales, previous, current);
  internal::StepArcState(arcs.left_m, arcs.right_m, scales.wheelbase_m, state);
}

}  // namespace

namespace internal {

std::vector<CountIncrement> OdometryArcs(
    const std::vector<EncoderSample>& log) {
  std::vector<CountIncrement> arcs;
  if (log.size() >= 2) arcs.reserve(log.size() - 1);
  ForEachMergedIncrement(
      log, [&](const CountIncrement& arc) { arcs.push_back(arc); });
  // A commanded square keeps a few arcs of hundreds of samples.
  if (arcs.capacity() > 2 * arcs.size()) arcs.shrink_to_fit();
  return arcs;
}

Pose2 IntegrateOdometryArcs(const RobotParams& robot,
                            const std::vector<CountIncrement>& arcs) {
  const auto scales = WheelScalesOf<double>(robot);
  ArcState<double> state;
  for (const CountIncrement& arc : arcs) {
    StepArcState(MakeArcIncrement(scales, arc), &state);
  }
  return ToPose2(state.pose);
}

}  // namespace internal

// One pass over the samples; consecutive samples of the same curvature are
// one arc (count_increments.h), so a commanded square of a thousand samples
// takes eight steps, and a step costs one sin/cos pair.
Pose2 IntegrateOdometry(const RobotParams& robot,
                        const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  internal::ArcState<double> state;
  internal::ForEachMergedIncrement(
      log, [&](const internal::CountIncrement& arc) {
        internal::StepArcState(internal::MakeArcIncrement(scales, arc), &state);
      });
  return internal::ToPose2(state.pose);
}

std::vector<Pose2> OdometryTrajectory(const RobotParams& robot,
                                      const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  std::vector<Pose2> poses;
  poses.reserve(log.size());
  internal::ArcState<double> state;
  for (size_t i = 0; i < log.size(); ++i) {
    if (i > 0) StepSample(scales, log[i - 1], log[i], &state);
    poses.push_back(internal::ToPose2(state.pose));
  }
  return poses;
}

double OdometryPathLengthM(const RobotParams& robot,
                           const std::vector<EncoderSample>& log) {
  const auto scales = internal::WheelScalesOf<double>(robot);
  double length_m = 0.0;
  for (size_t i = 1; i < log.size(); ++i) {
    const internal::WheelArcs<double> arcs =
        ArcsBetween(scales, log[i - 1], log[i]);
    length_m += std::abs(0.5 * (arcs.left_m + arcs.right_m));
  }
  return length_m;
}

}  // namespace odocal
