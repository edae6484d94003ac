// Reading the standard ROS messages out of decoded values (bag::Value):
// stamps, sensor_msgs/JointState joint positions, and planar poses from
// geometry_msgs/PoseStamped, nav_msgs/Odometry and tf2_msgs/TFMessage, and
// integer or float wheel fields of any message by field path, and the
// yaw rate of sensor_msgs/Imu. ROS 2
// and ROS 1 layouts alike (builtin_interfaces/Time {sec, nanosec} or ROS 1
// time {secs, nsecs}).
//
// Units & frames: stamps in int64 nanoseconds; joint positions in radians;
// yaw rates in rad/s about the sensor's z axis (CCW positive);
// poses T_w_b of the base b in the message's parent frame w, reduced to the
// ground plane of the chosen up axis (ros_import.h): with z up the plane is
// x-y; with y up (motion capture) it is x-z, planar x = x, planar y = -z
// (a +90 degree rotation about x takes y up to z up). Yaw is the heading of
// the body x axis in that plane, CCW positive seen from above.
#ifndef ODOCAL_ROS_MESSAGES_H_
#define ODOCAL_ROS_MESSAGES_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "odocal/bag/message_decoder.h"
#include "odocal/ros_import.h"
#include "odocal/types.h"

namespace odocal::internal {

// A ground-truth pose at a stamp.
struct StampedPose {
  int64_t t_ns = 0;
  Pose2 T_w_b;
  double up_m = 0.0;  // The position along the up axis (z, or y when Y up).
};

// A stamp {sec, nanosec} or {secs, nsecs} in nanoseconds.
bool StampNs(const bag::Value& stamp, int64_t* t_ns, std::string* error);

// msg.header.stamp in nanoseconds.
bool HeaderStampNs(const bag::Value& message,
                   int64_t* t_ns,
                   std::string* error);

// The positions (rad) of two joints of a sensor_msgs/JointState. The error
// names the joints the message has.
bool JointStateAngles(const bag::Value& message,
                      const std::string& left_joint,
                      const std::string& right_joint,
                      double* left_rad,
                      double* right_rad,
                      std::string* error);

// A geometry_msgs/Pose {position, orientation} on the ground plane; the
// position along the up axis into 'up_m' when not null.
bool PlanarPose(const bag::Value& pose,
                UpAxis up_axis,
                Pose2* T_w_b,
                std::string* error,
                double* up_m = nullptr);

// The pose of a geometry_msgs/PoseStamped (pose) or nav_msgs/Odometry
// (pose.pose), by 'source' (kPoseStamped or kOdometry).
bool MessagePose(const bag::Value& message,
                 TruthSource source,
                 UpAxis up_axis,
                 Pose2* T_w_b,
                 std::string* error,
                 double* up_m = nullptr);

// The transforms parent_frame -> child_frame of a tf2_msgs/TFMessage,
// appended to 'poses' with their header stamps (frame names compared without
// a leading '/', as ROS 1 writes them). The frame pairs the message holds
// are added to 'frame_pairs' ("world -> base_link") for error messages.
bool TfPoses(const bag::Value& message,
             const std::string& parent_frame,
             const std::string& child_frame,
             UpAxis up_axis,
             std::vector<StampedPose>* poses,
             std::vector<std::string>* frame_pairs,
             std::string* error);

// The integer field at 'path' of any message (wheels: source: ticks):
// refused, naming the field, when it is not an integer.
bool TickField(const bag::Value& message,
               const bag::FieldPath& path,
               int64_t* ticks,
               std::string* error);

// The float field at 'path' of any message, a wheel angle in radians
// (wheels: source: angle): refused, naming the field, when it is an integer
// or not finite.
bool AngleField(const bag::Value& message,
                const bag::FieldPath& path,
                double* rad,
                std::string* error);

// A gyro reading: the yaw rate of a sensor_msgs/Imu at a stamp.
struct StampedRate {
  int64_t t_ns = 0;
  double yaw_rate_rad_s = 0.0;  // angular_velocity.z, CCW positive.
};

// angular_velocity.z of a sensor_msgs/Imu (rad/s); refused when missing or
// not finite.
bool ImuYawRate(const bag::Value& message,
                double* yaw_rate_rad_s,
                std::string* error);

}  // namespace odocal::internal

#endif  // ODOCAL_ROS_MESSAGES_H_
