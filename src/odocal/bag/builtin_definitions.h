// The definitions odocal knows without a file (ros2msg text, as rosbag2
// Humble records without a message_definitions table): sensor_msgs/
// JointState, nav_msgs/Odometry, geometry_msgs/PoseStamped,
// geometry_msgs/TransformStamped, tf2_msgs/TFMessage and their dependencies.
//
// Units & frames: as the ROS messages (SI, REP-103).
#ifndef ODOCAL_BAG_BUILTIN_DEFINITIONS_H_
#define ODOCAL_BAG_BUILTIN_DEFINITIONS_H_

#include <string>

namespace odocal::bag {

// "pkg/Type" or "pkg/msg/Type" without its "/msg/".
std::string NormalizeTypeName(const std::string& type);

// The body of the built-in definition of 'type' (normalized or not), or
// nullptr when odocal has none.
const std::string* BuiltinDefinition(const std::string& type);

}  // namespace odocal::bag

#endif  // ODOCAL_BAG_BUILTIN_DEFINITIONS_H_
