// The wheel readings of a recording as one encoder log of cumulative counts
// (an odocal EncoderSample log): JointState angles stored at a resolution of
// counts_per_rev, integer ticks unwrapped at their counter width, or the
// poses of nav_msgs/Odometry inverted with the nominal robot.
//
// Units & frames: stamps int64 ns; angles rad; counts cumulative, increasing
// when the wheel drives the robot forward; log times t_s in seconds since
// 't0_ns'. Odometry poses are in the odometry frame (x forward at its
// origin, yaw CCW positive).
#ifndef ODOCAL_ROS_WHEEL_LOGS_H_
#define ODOCAL_ROS_WHEEL_LOGS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/ros/messages.h"
#include "odocal/types.h"

namespace odocal::internal {

// One wheel reading: angles (rad) or raw counter values, by source.
struct WheelReading {
  int64_t t_ns = 0;
  double left_rad = 0.0;
  double right_rad = 0.0;
  int64_t left_ticks = 0;
  int64_t right_ticks = 0;
};

// Sorts 'readings' by stamp and drops every reading whose stamp repeats an
// earlier one; returns how many were dropped.
template <typename Reading>
int SortByStamp(std::vector<Reading>* readings);

// Wheel angles to counts: round(rad / (2 pi) * counts_per_rev), each angle
// taken relative to the first reading. False (with 'error') when a count
// leaves the range of int64 (an absurd angle).
bool CountsFromAngles(const std::vector<WheelReading>& readings,
                      double counts_per_rev,
                      int64_t t0_ns,
                      std::vector<EncoderSample>* log,
                      std::string* error);

// Raw counter values to cumulative counts from zero, each per-reading
// difference unwrapped at 'counter_bits' (0: no wrapping; a difference
// beyond int64 is refused).
bool CountsFromTicks(const std::vector<WheelReading>& readings,
                     int counter_bits,
                     int64_t t0_ns,
                     std::vector<EncoderSample>* log,
                     std::string* error);

// The counts that drive 'robot' (nominal) along 'poses': each step between
// two poses is taken as a constant-curvature arc (CONVENTIONS §2) with
// dtheta = the wrapped yaw change and ds = the chord / sinc(dtheta / 2),
// negative when the chord points backwards; the wheel arcs ds -/+ dtheta b /
// 2 become counts at counts_per_rev, summed as reals and rounded. False
// (with 'error') when a count leaves the range of int64.
bool CountsFromOdometry(const std::vector<StampedPose>& poses,
                        const RobotParams& robot,
                        int64_t t0_ns,
                        std::vector<EncoderSample>* log,
                        std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_WHEEL_LOGS_H_
