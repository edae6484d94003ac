#include "odocal/bag/builtin_definitions.h"

#include <map>

namespace odocal::bag {
namespace {

// The fields of the ROS 2 (Humble to Jazzy) definitions, comments dropped.
const std::map<std::string, std::string>& Definitions() {
  static const auto* const kDefinitions =
      new std::map<std::string, std::string>{
          {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
          {"std_msgs/Header",
           "builtin_interfaces/Time stamp\nstring frame_id\n"},
          {"sensor_msgs/JointState",
           "std_msgs/Header header\nstring[] name\nfloat64[] position\n"
           "float64[] velocity\nfloat64[] effort\n"},
          {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
          {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
          {"geometry_msgs/Quaternion",
           "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
          {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
          {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
          {"geometry_msgs/PoseWithCovariance",
           "Pose pose\nfloat64[36] covariance\n"},
          {"geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n"},
          {"geometry_msgs/TwistWithCovariance",
           "Twist twist\nfloat64[36] covariance\n"},
          {"geometry_msgs/Transform",
           "Vector3 translation\nQuaternion rotation\n"},
          {"geometry_msgs/TransformStamped",
           "std_msgs/Header header\nstring child_frame_id\n"
           "Transform transform\n"},
          {"nav_msgs/Odometry",
           "std_msgs/Header header\nstring child_frame_id\n"
           "geometry_msgs/PoseWithCovariance pose\n"
           "geometry_msgs/TwistWithCovariance twist\n"},
          {"tf2_msgs/TFMessage",
           "geometry_msgs/TransformStamped[] transforms\n"},
      };
  return *kDefinitions;
}

}  // namespace

std::string NormalizeTypeName(const std::string& type) {
  const size_t msg = type.find("/msg/");
  if (msg == std::string::npos) return type;
  return type.substr(0, msg) + "/" + type.substr(msg + 5);
}

const std::string* BuiltinDefinition(const std::string& type) {
  const auto it = Definitions().find(NormalizeTypeName(type));
  return it == Definitions().end() ? nullptr : &it->second;
}

}  // namespace odocal::bag
