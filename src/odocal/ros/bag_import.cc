// ImportBag(s): one streaming pass over each bag (bag part),
// the wheel and ground-truth messages decoded and reduced to readings
// (messages.h), then the readings into a Dataset (wheel_logs.h, runs.h).
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"
#include "odocal/ros/messages.h"
#include "odocal/ros/runs.h"
#include "odocal/ros/truth_checks.h"
#include "odocal/ros/wheel_logs.h"
#include "odocal/ros_import.h"
#include "odocal/util/fail.h"
#include "odocal/util/time_span.h"

namespace odocal {
namespace {

using internal::Fail;

using internal::StampedPose;
using internal::WheelReading;

std::string WithoutMsg(const std::string& type) {
  const size_t at = type.find("/msg/");
  return at == std::string::npos ? type
                                 : type.substr(0, at) + type.substr(at + 4);
}

// The message type a source needs ("" = any).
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

// "JointState topics in this bag: /a, /b" (or "none"), for messages.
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

// One topic the import reads.
struct Stream {
  std::string key;  // "wheels" or "ground_truth" (the config section).
  std::string topic;
  std::string type;  // Expected ("" = any).
  int64_t messages = 0;
};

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

struct Readings {
  std::vector<WheelReading> wheels;
  std::vector<StampedPose> wheel_poses;  // WheelSource::kOdometry.
  std::vector<StampedPose> truth;
  std::vector<std::string> tf_pairs;  // Frame pairs seen on the TF topic.
};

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
        if (!internal::JointStateAngles(message,
                                        config_.wheels.left_joint,
                                        config_.wheels.right_joint,
                                        &reading.left_rad,
                                        &reading.right_rad,
                                        error)) {
          return false;
        }
        break;
      case WheelSource::kTicks:
        if (!internal::TickField(message, left_, &reading.left_ticks, error) ||
            !internal::TickField(
                message, right_, &reading.right_ticks, error)) {
          return false;
        }
        break;
      case WheelSource::kAngle:
        if (!internal::AngleField(message, left_, &reading.left_rad, error) ||
            !internal::AngleField(message, right_, &reading.right_rad, error)) {
          return false;
        }
        break;
      case WheelSource::kOdometry: {
        StampedPose pose{reading.t_ns, {}};
        if (!internal::MessagePose(message,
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

  bool Truth(const bag::Value& message, int64_t log_ns, std::string* error) {
    const TruthConfig& truth = config_.truth;
    if (truth.source == TruthSource::kTf) {
      const size_t before = readings_->truth.size();
      if (!internal::TfPoses(message,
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
        !internal::MessagePose(message,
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
    if (internal::HeaderStampNs(message, t_ns, error)) return true;
    if (error != nullptr) *error += " (stamp: log uses the recorder's time)";
    return false;
  }

  const ImportConfig& config_;
  Readings* const readings_;
  bag::FieldPath left_, right_;
};

// Streams the bag into 'readings' and counts the messages per stream.
bool ReadStreams(const std::string& path,
                 bag::BagReader* reader,
                 const ImportConfig& config,
                 Stream* wheels,
                 Stream* truth,
                 Readings* readings,
                 ImportReport* report,
                 std::string* error) {
  const auto& connections = reader->connections();
  std::map<int, std::pair<int, std::unique_ptr<bag::MessageDecoder>>> decoders;
  const bool has_truth = config.truth.source != TruthSource::kNone;
  std::string truth_type;
  if (!AttachDecoders(
          connections, *wheels, 0, &decoders, &report->wheel_type, error) ||
      (has_truth &&
       !AttachDecoders(
           connections, *truth, 1, &decoders, &truth_type, error))) {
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
        Stream* stream = it->second.first == 0 ? wheels : truth;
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

// Refuses too few wheel readings or no truth, naming what the bags have.
bool CheckReadings(const std::string& path,
                   const ImportConfig& config,
                   const std::vector<bag::Connection>& connections,
                   const Stream& wheels,
                   const Stream& truth,
                   const Readings& readings,
                   std::string* error) {
  const bool by_pose = config.wheels.source == WheelSource::kOdometry;
  const size_t wheel_count =
      by_pose ? readings.wheel_poses.size() : readings.wheels.size();
  if (wheel_count < 2) {
    return Fail(error,
                path + ": " + std::to_string(wheels.messages) +
                    " messages on " + wheels.topic + "; " +
                    TopicsOfType(connections, wheels.type));
  }
  if (config.truth.source == TruthSource::kNone || !readings.truth.empty()) {
    return true;
  }
  std::string pairs;
  for (const std::string& pair : readings.tf_pairs) {
    if (pairs.find(pair) == std::string::npos) {
      pairs += (pairs.empty() ? "" : ", ") + pair;
    }
  }
  return Fail(error,
              path + ": " + std::to_string(truth.messages) + " messages on " +
                  truth.topic +
                  (config.truth.source == TruthSource::kTf
                       ? ", none with " + config.truth.parent_frame + " -> " +
                             config.truth.child_frame + "; transforms there: " +
                             (pairs.empty() ? "none" : pairs)
                       : "; " + TopicsOfType(connections, truth.type)));
}

// The readings in time order as one encoder log and the truth on its clock
// (seconds since the first wheel reading).
bool LogsFromReadings(const ImportConfig& config,
                      Readings* readings,
                      std::vector<EncoderSample>* log,
                      std::vector<TrajectorySample>* truth_w,
                      std::vector<double>* truth_up_m,
                      ImportReport* summary,
                      std::string* error) {
  const bool by_pose = config.wheels.source == WheelSource::kOdometry;
  // Repeated stamps (a message recorded twice, or stamped from a clock that
  // did not move) are dropped: a log must move forward in time.
  const int dropped = by_pose ? internal::SortByStamp(&readings->wheel_poses)
                              : internal::SortByStamp(&readings->wheels);
  internal::SortByStamp(&readings->truth);
  if (dropped > 0) {
    summary->warnings.push_back(std::to_string(dropped) + " messages on " +
                                config.wheels.topic +
                                " repeat a stamp; dropped");
  }
  const int64_t t0_ns =
      by_pose ? readings->wheel_poses[0].t_ns : readings->wheels[0].t_ns;
  // A fixed clock offset (the truth's stamp minus the wheels') puts the
  // truth on the wheels' clock here, before the runs are cut at rests.
  const GroundTruthSensor& sensor = config.truth.sensor;
  const double offset_s =
      sensor.clock_offset_fixed ? sensor.clock_offset_s : 0.0;
  for (const StampedPose& pose : readings->truth) {
    truth_w->push_back(
        {internal::SpanSeconds(t0_ns, pose.t_ns) - offset_s, pose.T_w_b});
    truth_up_m->push_back(pose.up_m);
  }
  switch (config.wheels.source) {
    case WheelSource::kJointState:
    case WheelSource::kAngle:
      return internal::CountsFromAngles(
          readings->wheels, config.robot.counts_per_rev, t0_ns, log, error);
    case WheelSource::kTicks:
      return internal::CountsFromTicks(
          readings->wheels, config.wheels.counter_bits, t0_ns, log, error);
    case WheelSource::kOdometry:
      summary->warnings.push_back(
          "wheels from nav_msgs/Odometry: the poses are inverted with the "
          "nominal robot of the config, which must be the parameters the "
          "robot's odometry integrated with; slip the controller filtered, "
          "a fused (EKF) pose or a changed parameter make the estimate wrong");
      return internal::CountsFromOdometry(
          readings->wheel_poses, config.robot, t0_ns, log, error);
  }
  return false;
}

// The config with its ends file resolved against the config's directory and
// the dataset name defaulted, and the measured ends read.
bool ResolveConfig(const std::string& path,
                   const ImportConfig& config,
                   ImportConfig* resolved,
                   std::vector<internal::MeasuredEnd>* ends,
                   std::string* error) {
  *resolved = config;
  if (resolved->name.empty()) {
    resolved->name = std::filesystem::path(path).filename().string();
  }
  if (config.runs.ends_file.empty()) return true;
  std::filesystem::path ends_path(config.runs.ends_file);
  if (ends_path.is_relative() && !config.path.empty()) {
    ends_path = std::filesystem::path(config.path).parent_path() / ends_path;
  }
  resolved->runs.ends_file = ends_path.string();
  return internal::ReadMeasuredEnds(resolved->runs.ends_file, ends, error);
}

}  // namespace

bool ImportBag(const std::string& path,
               const ImportConfig& config,
               Dataset* dataset,
               ImportReport* report,
               std::string* error) {
  return ImportBags({path}, config, dataset, report, error);
}

bool ImportBags(const std::vector<std::string>& paths,
                const ImportConfig& config,
                Dataset* dataset,
                ImportReport* report,
                std::string* error) {
  std::string message;
  std::string* out = error != nullptr ? error : &message;
  if (!config.IsValid(out)) return Fail(error, config.path + ": " + *out);
  if (paths.empty()) {
    return Fail(error,
                config.path +
                    ": no bag: give a BAG or bags: [PATH, ...] "
                    "in the config");
  }
  std::string label;  // The bags as messages name them.
  for (const std::string& path : paths) {
    label += (label.empty() ? "" : " + ") + path;
  }
  ImportConfig resolved;
  std::vector<internal::MeasuredEnd> ends;
  if (!ResolveConfig(paths[0], config, &resolved, &ends, out)) return false;
  ImportReport summary;
  Stream wheels{
      "wheels", config.wheels.topic, ExpectedType(config.wheels.source)};
  Stream truth{
      "ground_truth", config.truth.topic, ExpectedType(config.truth.source)};
  Readings readings;
  std::vector<bag::Connection> connections;  // Of every bag.
  for (const std::string& path : paths) {
    std::unique_ptr<bag::BagReader> reader = bag::OpenBag(path, out);
    if (reader == nullptr) return false;
    const std::string format = bag::BagFormatName(reader->format());
    if (summary.format.find(format) == std::string::npos) {
      summary.format += (summary.format.empty() ? "" : "+") + format;
    }
    if (!ReadStreams(path,
                     reader.get(),
                     config,
                     &wheels,
                     &truth,
                     &readings,
                     &summary,
                     out)) {
      return false;
    }
    connections.insert(connections.end(),
                       reader->connections().begin(),
                       reader->connections().end());
  }
  std::vector<EncoderSample> log;
  std::vector<TrajectorySample> truth_w;
  std::vector<double> truth_up_m;
  if (!CheckReadings(
          label, config, connections, wheels, truth, readings, out)) {
    return false;
  }
  if (!LogsFromReadings(
          config, &readings, &log, &truth_w, &truth_up_m, &summary, out)) {
    return Fail(error, label + ": " + wheels.topic + ": " + *out);
  }
  if (!internal::AssembleDataset(resolved,
                                 log,
                                 truth_w,
                                 ends.empty() ? nullptr : &ends,
                                 dataset,
                                 &summary,
                                 out)) {
    return Fail(error, label + ": " + *out);
  }
  dataset->source_path = paths[0];
  dataset->skid_steer = config.skid_steer;
  dataset->ground_truth_sensor = config.truth.sensor;
  if (config.truth.sensor.clock_offset_fixed) {
    // Applied above: the dataset's truth is on the wheels' clock.
    dataset->ground_truth_sensor.clock_offset_s = 0.0;
  }
  // Ends taken from the truth: the truth must be the robot's pose.
  if (ends.empty() && config.truth.source != TruthSource::kNone &&
      !internal::CheckTruthAgainstWheels(
          resolved, truth_w, truth_up_m, *dataset, summary.runs, out)) {
    return Fail(error, label + ": " + *out);
  }
  summary.wheel_topic = wheels.topic;
  summary.wheel_messages = wheels.messages;
  const bool has_truth = config.truth.source != TruthSource::kNone;
  summary.truth_topic = has_truth ? truth.topic : "";
  summary.truth_messages = int64_t(readings.truth.size());
  dataset->warnings = summary.warnings;
  if (report != nullptr) *report = std::move(summary);
  return true;
}

}  // namespace odocal
