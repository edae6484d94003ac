// The import's one streaming pass over a bag (bag part): the decoders of the
// topics the config names, their types checked, and each message reduced to
// a reading (messages.h): the wheels' angles, ticks or odometry poses, and
// the ground truth's poses or the gyro's yaw rates.
//
// Units & frames: as messages.h (stamps int64 ns, angles rad, poses T_w_b
// in the message's parent frame, yaw rates rad/s).
#ifndef ODOCAL_ROS_BAG_STREAMS_H_
#define ODOCAL_ROS_BAG_STREAMS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/bag/bag_reader.h"
#include "odocal/ros/messages.h"
#include "odocal/ros/wheel_logs.h"
#include "odocal/ros_import.h"

namespace odocal::internal {

// One topic the import reads.
struct Stream {
  // The config section: "wheels", "ground_truth" or "gyro".
  std::string key;
  std::string topic;
  std::string type;  // Expected ("" = any), without "/msg/".
  int64_t messages = 0;
};

// What the pass collected, over every bag of the drive.
struct Readings {
  std::vector<WheelReading> wheels;
  std::vector<StampedPose> wheel_poses;  // WheelSource::kOdometry.
  std::vector<StampedPose> truth;
  std::vector<std::string> tf_pairs;  // Frame pairs seen on the TF topic.
  std::vector<StampedRate> gyro;      // GyroConfig::topic.
};

// The message type a source needs ("" = any).
std::string ExpectedType(WheelSource source);
std::string ExpectedType(TruthSource source);

// "JointState topics in this bag: /a, /b" (or "none"), for messages.
std::string TopicsOfType(const std::vector<bag::Connection>& connections,
                         const std::string& type);

// Streams the bag into 'readings' and counts the messages per stream;
// 'sensor' is the ground truth's or the gyro's stream. A topic of another
// type than the stream's, or a message that does not decode or lacks a
// field, is refused naming the topic and the message.
bool ReadStreams(const std::string& path,
                 bag::BagReader* reader,
                 const ImportConfig& config,
                 Stream* wheels,
                 Stream* sensor,
                 Readings* readings,
                 ImportReport* report,
                 std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_BAG_STREAMS_H_
