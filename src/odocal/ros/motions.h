// A continuous recording cut into the intervals of a relative-motions
// dataset (CONTRACT, "Relative motions"; docs/ros.md): the motion sensor (a
// drifting odometry's poses, or a gyro's yaw rates) is put on the wheels'
// clock (a fixed offset, or one estimated from the yaw rates), cut into
// consecutive intervals between its stamps of about interval_s each,
// skipping the intervals that span a gap in either stream, and each
// interval gets the wheels' rotations interpolated at its ends and the
// sensor's motion over it.
//
// Units & frames: stamps int64 ns; dataset times in seconds since 't0_ns'
// (the first wheel reading) on the wheels' clock; wheel rotations in
// radians (the log's counts at robot.counts_per_rev); the sensor's poses
// T_o_s in its own (drifting) frame o, its motion T_s0_s1 in its frame at
// the interval's start; yaw rates in rad/s, CCW positive.
#ifndef ODOCAL_ROS_MOTIONS_H_
#define ODOCAL_ROS_MOTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"
#include "odocal/ros/messages.h"
#include "odocal/ros_import.h"
#include "odocal/types.h"

namespace odocal::internal {

// A gyro needs this many samples per interval (its median period at most
// interval_s / kMinGyroSamplesPerInterval) for the trapezoid to follow the
// turns; a pose sensor needs two (an interval from one stamp to one about
// interval_s later, and rates to find the clock offset by).
constexpr int kMinGyroSamplesPerInterval = 20;
constexpr int kMinPosesPerInterval = 2;
// A step between consecutive readings longer than this many times the
// stream's median period is a gap (a dropped stretch, a lost track).
constexpr double kGapPeriods = 3.0;

// The motion sensor's readings, sorted by stamp on its own clock: poses
// (ground_truth with drifts: true) or yaw rates (gyro).
struct MotionSensorReadings {
  bool gyro = false;
  std::string key;    // The config section, for messages.
  std::string topic;  // For messages.
  std::vector<StampedPose> poses;
  std::vector<StampedRate> rates;
};

// Builds the relative-motions dataset (one run, 'run-01') from the wheel
// log (cumulative counts, times since t0_ns) and the sensor's readings, and
// fills the report's relative-motions fields and its one run. False and a
// one-line 'error' naming the config key: a sensor too slow for the
// intervals, a clock offset that cannot be estimated, no interval found.
bool AssembleMotions(const ImportConfig& config,
                     const std::vector<EncoderSample>& log,
                     int64_t t0_ns,
                     const MotionSensorReadings& sensor,
                     Dataset* dataset,
                     ImportReport* report,
                     std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_MOTIONS_H_
