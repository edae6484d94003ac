// The import's one streaming pass over a bag: the decoders of the topics
// the config names (their types checked), each message reduced to a reading
// (messages.h).
#include "odocal/ros/bag_streams.h"

#include <algorithm>
#include <map>
#include <memory>
#include <utility>

#include "odocal/util/fail.h"

namespace odocal::internal {
namespace {

std::string WithoutMsg(const std::string& type) {
  const size_t at = type.find("/msg/");
  return at == std::string::npos ? type
                                 : type.substr(0, at) + type.substr(at + 4);
}

}  // namespace

std::string ExpectedType(WheelSource source) {
  switch (source) {
    case WheelSource::kJointState:
      return "sensor_msgs/JointState";
    case WheelSource::kOdometry:
      return "nav_msgs/Odometry";
    case WheelSource::kTicks:
    case WheelSource::kAngle:
      return "";
  }
  return "";
}

std::string ExpectedType(TruthSource source) {
  switch (source) {
    case TruthSource::kPoseStamped:
      return "geometry_msgs/PoseStamped";
    case TruthSource::kTf:
      return "tf2_msgs/TFMessage";
    case TruthSource::kOdometry:
      return "nav_msgs/Odometry";
    case TruthSource::kNone:
      return "";
  }
  return "";
}

std::string TopicsOfType(const std::vector<bag::Connection>& connections,
                         const std::string& type) {
  std::vector<std::string> topics;
  for (const bag::Connection& c : connections) {
    if ((type.empty() || WithoutMsg(c.type) == type) &&
        std::find(topics.begin(), topics.end(), c.topic) == topics.end()) {
      topics.push_back(c.topic);
    }
  }
  std::string list;
  for (const std::string& topic : topics) {
    list += (list.empty() ? "" : ", ") + topic;
  }
  const std::string what =
      type.empty() ? "topics" : type.substr(type.find('/') + 1) + " topics";
  return what + " in this bag: " + (list.empty() ? "none" : list);
}

namespace {

// The decoders of the connections on 'stream.topic', checked for type.
bool AttachDecoders(
    const std::vector<bag::Connection>& connections,
    const Stream& stream,
    int role,
    std::map<int, std::pair<int, std::unique_ptr<bag::MessageDecoder>>>* out,
    std::string* type_found,
    std::string* error) {
  for (const bag::Connection& c : connections) {
    if (c.topic != stream.topic) continue;
    if (!stream.type.empty() && WithoutMsg(c.type) != stream.type) {
      return Fail(error,
                  stream.key + ".topic: " + stream.topic + " is " + c.type +
                      ", not " + stream.type + "; " +
                      TopicsOfType(connections, stream.type));
    }
    std::unique_ptr<bag::MessageDecoder> decoder;
    if (!bag::MessageDecoder::Create(c, &decoder, error)) return false;
    (*out)[c.id] = {role, std::move(decoder)};
    *type_found = c.type;
  }
  return true;
}

class MessageSink {
 public:
  MessageSink(const ImportConfig& config, Readings* readings)
      : config_(config), readings_(readings) {}

  bool Init(std::string* error) {
    if (config_.wheels.source != WheelSource::kTicks &&
        config_.wheels.source != WheelSource::kAngle) {
      return true;
    }
    return bag::FieldPath::Parse(config_.wheels.left_field, &left_, error) &&
           bag::FieldPath::Parse(config_.wheels.right_field, &right_, error);
  }

  bool Wheel(const bag::Value& message, int64_t log_ns, std::string* error) {
    WheelReading reading;
    if (!Stamp(message, config_.wheels.stamp, log_ns, &reading.t_ns, error)) {
      return false;
    }
    switch (config_.wheels.source) {
      case WheelSource::kJointState:
        if (!JointStateAngles(message,
                              config_.wheels.left_joint,
                              config_.wheels.right_joint,
                              &reading.left_rad,
                              &reading.right_rad,
                              error)) {
          return false;
        }
        break;
      case WheelSource::kTicks:
        if (!TickField(message, left_, &reading.left_ticks, error) ||
            !TickField(message, right_, &reading.right_ticks, error)) {
          return false;
        }
        break;
      case WheelSource::kAngle:
        if (!AngleField(message, left_, &reading.left_rad, error) ||
            !AngleField(message, right_, &reading.right_rad, error)) {
          return false;
        }
        break;
      case WheelSource::kOdometry: {
        StampedPose pose{reading.t_ns, {}};
        if (!MessagePose(message,
                         TruthSource::kOdometry,
                         UpAxis::kZ,
                         &pose.T_w_b,
                         error)) {
          return false;
        }
        readings_->wheel_poses.push_back(pose);
        return true;
      }
    }
    readings_->wheels.push_back(reading);
    return true;
  }

  // The motion sensor's or the ground truth's message.
  bool Truth(const bag::Value& message, int64_t log_ns, std::string* error) {
    if (!config_.gyro.topic.empty()) {
      StampedRate rate;
      if (!Stamp(message, config_.gyro.stamp, log_ns, &rate.t_ns, error) ||
          !ImuYawRate(message, &rate.yaw_rate_rad_s, error)) {
        return false;
      }
      readings_->gyro.push_back(rate);
      return true;
    }
    const TruthConfig& truth = config_.truth;
    if (truth.source == TruthSource::kTf) {
      const size_t before = readings_->truth.size();
      if (!TfPoses(message,
                   truth.parent_frame,
                   truth.child_frame,
                   truth.up_axis,
                   &readings_->truth,
                   &readings_->tf_pairs,
                   error)) {
        return false;
      }
      if (truth.stamp == StampSource::kLog) {
        for (size_t i = before; i < readings_->truth.size(); ++i) {
          readings_->truth[i].t_ns = log_ns;
        }
      }
      return true;
    }
    StampedPose pose;
    if (!Stamp(message, truth.stamp, log_ns, &pose.t_ns, error) ||
        !MessagePose(message,
                     truth.source,
                     truth.up_axis,
                     &pose.T_w_b,
                     error,
                     &pose.up_m)) {
      return false;
    }
    readings_->truth.push_back(pose);
    return true;
  }

 private:
  static bool Stamp(const bag::Value& message,
                    StampSource source,
                    int64_t log_ns,
                    int64_t* t_ns,
                    std::string* error) {
    if (source == StampSource::kLog) {
      *t_ns = log_ns;
      return true;
    }
    if (HeaderStampNs(message, t_ns, error)) return true;
    if (error != nullptr) *error += " (stamp: log uses the recorder's time)";
    return false;
  }

  const ImportConfig& config_;
  Readings* const readings_;
  bag::FieldPath left_, right_;
};

}  // namespace

bool ReadStreams(const std::string& path,
                 bag::BagReader* reader,
                 const ImportConfig& config,
                 Stream* wheels,
                 Stream* sensor,
                 Readings* readings,
                 ImportReport* report,
                 std::string* error) {
  const auto& connections = reader->connections();
  std::map<int, std::pair<int, std::unique_ptr<bag::MessageDecoder>>> decoders;
  const bool has_sensor =
      config.truth.source != TruthSource::kNone || !config.gyro.topic.empty();
  std::string sensor_type;
  if (!AttachDecoders(
          connections, *wheels, 0, &decoders, &report->wheel_type, error) ||
      (has_sensor &&
       !AttachDecoders(
           connections, *sensor, 1, &decoders, &sensor_type, error))) {
    return false;
  }
  MessageSink sink(config, readings);
  if (!sink.Init(error)) return Fail(error, "wheels: " + *error);
  bag::Value value;
  std::string failure;
  const bool read = reader->ReadMessages(
      [&](const bag::Message& message) {
        const auto it = decoders.find(message.connection_id);
        if (it == decoders.end()) return true;
        Stream* stream = it->second.first == 0 ? wheels : sensor;
        ++stream->messages;
        if (!it->second.second->Decode(
                message.data, message.size, &value, &failure) ||
            !(it->second.first == 0
                  ? sink.Wheel(value, message.log_time_ns, &failure)
                  : sink.Truth(value, message.log_time_ns, &failure))) {
          failure = path + ": " + stream->topic + " message " +
                    std::to_string(stream->messages) + ": " + failure;
          return false;
        }
        return true;
      },
      error);
  if (!failure.empty()) return Fail(error, failure);
  return read;
}

}  // namespace odocal::internal
