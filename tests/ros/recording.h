// A continuous recording of a simulated UMBmark session, as a ROS driver and
// a motion-capture system would publish it: the simulator's runs one after
// the other with rests between them, the wheel counts as JointState angles
// and the true poses (the counts integrated with the TRUE robot, chained run
// after run in a world frame) as PoseStamped, TF or Odometry messages,
// built as the bag decoder's value trees (bag::Value).
//
// Units & frames: stamps int64 ns; angles rad; poses T_w_b in the world
// frame, z up (or y up when asked: the ground plane is then x-z with
// planar y = -z).
#ifndef ODOCAL_TESTS_ROS_RECORDING_H_
#define ODOCAL_TESTS_ROS_RECORDING_H_

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "odocal/bag/message_decoder.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"
#include "odocal/ros_import.h"
#include "odocal/simulation.h"
#include "odocal/types.h"

namespace odocal::testing {

struct RecordedSample {
  int64_t t_ns = 0;
  double left_rad = 0.0;
  double right_rad = 0.0;
  int64_t left_ticks = 0;  // Cumulative counts over the whole recording.
  int64_t right_ticks = 0;
  Pose2 T_w_b;  // True pose.
};

// 1.7e18 ns: a stamp in 2023, so that seconds-since-epoch arithmetic is
// exercised with realistic magnitudes.
constexpr int64_t kRecordingStart_ns = 1'700'000'000'000'000'000;

// Chains the runs of 'simulated' (a SimulateUmbmark dataset) with 'rest_s'
// of standing still before, between and after them.
inline std::vector<RecordedSample> RecordSession(const Dataset& simulated,
                                                 double rest_s,
                                                 double dt_s) {
  const RobotParams truth =
      ApplyErrors(simulated.robot, simulated.truth, simulated.truth_model);
  std::vector<RecordedSample> out;
  RecordedSample current;
  current.t_ns = kRecordingStart_ns;
  const int rest_samples = int(std::ceil(rest_s / dt_s)) + 1;
  const auto rest = [&] {
    for (int i = 0; i < rest_samples; ++i) {
      out.push_back(current);
      current.t_ns += int64_t(dt_s * 1e9);
    }
  };
  rest();
  for (const DatasetRun& run : simulated.runs) {
    const Pose2 start = current.T_w_b;
    const std::vector<Pose2> path = OdometryTrajectory(truth, run.encoders);
    const int64_t left0 = current.left_ticks, right0 = current.right_ticks;
    for (size_t i = 1; i < run.encoders.size(); ++i) {
      const Pose2& p = path[i];
      const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
      current.T_w_b = {start.x_m + c * p.x_m - s * p.y_m,
                       start.y_m + s * p.x_m + c * p.y_m,
                       start.yaw_rad + p.yaw_rad};
      current.left_ticks = left0 + run.encoders[i].left_ticks;
      current.right_ticks = right0 + run.encoders[i].right_ticks;
      out.push_back(current);
      current.t_ns += int64_t(dt_s * 1e9);
    }
    rest();
  }
  for (RecordedSample& sample : out) {
    sample.left_rad =
        2.0 * M_PI * double(sample.left_ticks) / simulated.robot.counts_per_rev;
    sample.right_rad = 2.0 * M_PI * double(sample.right_ticks) /
                       simulated.robot.counts_per_rev;
  }
  return out;
}

inline bag::Value Number(double value) {
  bag::Value v;
  v.number = value;
  return v;
}

inline bag::Value Integer(int64_t value) {
  bag::Value v;
  v.number = double(value);
  v.integer = value;
  v.is_integer = true;
  return v;
}

inline bag::Value Text(const std::string& text) {
  bag::Value v;
  v.kind = bag::Value::Kind::kString;
  v.text = text;
  return v;
}

inline bag::Value Struct(
    const std::string& type,
    std::vector<std::pair<std::string, bag::Value>> fields) {
  bag::Value v;
  v.kind = bag::Value::Kind::kStruct;
  v.type = type;
  v.fields = std::move(fields);
  return v;
}

inline bag::Value Array(std::vector<bag::Value> elements) {
  bag::Value v;
  v.kind = bag::Value::Kind::kArray;
  v.elements = std::move(elements);
  return v;
}

// std_msgs/Header (ROS 2 layout, or ROS 1 with seq and {secs, nsecs}).
inline bag::Value Header(int64_t t_ns, const std::string& frame, bool ros1) {
  const int64_t sec = t_ns / 1'000'000'000, nsec = t_ns % 1'000'000'000;
  bag::Value stamp =
      ros1 ? Struct("time", {{"secs", Integer(sec)}, {"nsecs", Integer(nsec)}})
           : Struct("builtin_interfaces/msg/Time",
                    {{"sec", Integer(sec)}, {"nanosec", Integer(nsec)}});
  std::vector<std::pair<std::string, bag::Value>> fields;
  if (ros1) fields.push_back({"seq", Integer(0)});
  fields.push_back({"stamp", stamp});
  fields.push_back({"frame_id", Text(frame)});
  return Struct("std_msgs/msg/Header", std::move(fields));
}

inline bag::Value JointStateMessage(const RecordedSample& sample, bool ros1) {
  return Struct(
      "sensor_msgs/msg/JointState",
      {{"header", Header(sample.t_ns, "", ros1)},
       {"name",
        Array({Text("caster_joint"), Text("left_wheel"), Text("right_wheel")})},
       {"position",
        Array(
            {Number(0.3), Number(sample.left_rad), Number(sample.right_rad)})},
       {"velocity", Array({})},
       {"effort", Array({})}});
}

// geometry_msgs/Pose of a planar pose, z up or y up.
inline bag::Value PoseValue(const Pose2& T_w_b, UpAxis up) {
  const double h = 0.5 * T_w_b.yaw_rad;
  // z up: rotation about z. y up: about y, with planar y = -z, so a CCW yaw
  // seen from above (+y) is a rotation about +y by yaw.
  const bool z_up = up == UpAxis::kZ;
  return Struct("geometry_msgs/msg/Pose",
                {{"position",
                  Struct("geometry_msgs/msg/Point",
                         {{"x", Number(T_w_b.x_m)},
                          {"y", Number(z_up ? T_w_b.y_m : 0.25)},
                          {"z", Number(z_up ? 0.25 : -T_w_b.y_m)}})},
                 {"orientation",
                  Struct("geometry_msgs/msg/Quaternion",
                         {{"x", Number(0.0)},
                          {"y", Number(z_up ? 0.0 : std::sin(h))},
                          {"z", Number(z_up ? std::sin(h) : 0.0)},
                          {"w", Number(std::cos(h))}})}});
}

inline bag::Value PoseStampedMessage(const RecordedSample& sample, UpAxis up) {
  return Struct("geometry_msgs/msg/PoseStamped",
                {{"header", Header(sample.t_ns, "world", false)},
                 {"pose", PoseValue(sample.T_w_b, up)}});
}

// A TFMessage with an unrelated transform before the robot's.
inline bag::Value TfMessage(const RecordedSample& sample,
                            const std::string& parent,
                            const std::string& child) {
  const auto transform = [&](const std::string& from, const std::string& to) {
    const bag::Value pose = PoseValue(sample.T_w_b, UpAxis::kZ);
    bag::Value position = pose.fields[0].second;
    position.type = "geometry_msgs/msg/Vector3";
    return Struct("geometry_msgs/msg/TransformStamped",
                  {{"header", Header(sample.t_ns, from, false)},
                   {"child_frame_id", Text(to)},
                   {"transform",
                    Struct("geometry_msgs/msg/Transform",
                           {{"translation", position},
                            {"rotation", pose.fields[1].second}})}});
  };
  return Struct("tf2_msgs/msg/TFMessage",
                {{"transforms",
                  Array({transform("odom", "base_footprint"),
                         transform(parent, child)})}});
}

inline bag::Value OdometryMessage(const RecordedSample& sample) {
  return Struct("nav_msgs/msg/Odometry",
                {{"header", Header(sample.t_ns, "odom", false)},
                 {"child_frame_id", Text("base_link")},
                 {"pose",
                  Struct("geometry_msgs/msg/PoseWithCovariance",
                         {{"pose", PoseValue(sample.T_w_b, UpAxis::kZ)},
                          {"covariance", Array({})}})}});
}

// The paper's robot with E_b, E_d errors, 'runs' runs per direction on a
// 'side_m' square, no noise.
inline Dataset SimulatedSession(double e_b,
                                double e_d,
                                double side_m,
                                int runs) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.errors = {e_b, e_d, 1.0};
  options.side_m = side_m;
  options.runs_per_direction = runs;
  Dataset dataset;
  std::string error;
  SimulateUmbmark(options, &dataset, &error);
  return dataset;
}

// An import config for the paper's robot, JointState wheels, PoseStamped
// truth, UMBmark on 'side_m'.
inline ImportConfig SessionConfig(double side_m) {
  ImportConfig config;
  config.robot = PaperRobot();
  config.has_counts_per_rev = true;
  config.side_m = side_m;
  config.wheels.topic = "/joint_states";
  config.wheels.left_joint = "left_wheel";
  config.wheels.right_joint = "right_wheel";
  config.truth.source = TruthSource::kPoseStamped;
  config.truth.topic = "/mocap/pose";
  return config;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_ROS_RECORDING_H_
