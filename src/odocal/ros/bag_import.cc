// ImportBag(s): one streaming pass over each bag (bag_streams.h), the
// wheel and sensor messages reduced to readings (messages.h), then the
// readings into a Dataset: runs cut at rests (wheel_logs.h, runs.h), or the
// intervals of relative motions (motions.h).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "odocal/bag/bag_reader.h"
#include "odocal/ros/bag_streams.h"
#include "odocal/ros/messages.h"
#include "odocal/ros/motions.h"
#include "odocal/ros/runs.h"
#include "odocal/ros/truth_checks.h"
#include "odocal/ros/wheel_logs.h"
#include "odocal/ros_import.h"
#include "odocal/util/fail.h"
#include "odocal/util/time_span.h"

namespace odocal {
namespace {

using internal::ExpectedType;
using internal::Fail;
using internal::Readings;
using internal::StampedPose;
using internal::Stream;
using internal::TopicsOfType;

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
  if (!config.gyro.topic.empty()) {
    if (readings.gyro.size() >= 2) return true;
    return Fail(error,
                path + ": " + std::to_string(truth.messages) + " messages on " +
                    truth.topic + "; " + TopicsOfType(connections, truth.type));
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

// The stamp of the first wheel reading (the dataset's time 0).
int64_t FirstWheelStampNs(const ImportConfig& config,
                          const Readings& readings) {
  return config.wheels.source == WheelSource::kOdometry
             ? readings.wheel_poses[0].t_ns
             : readings.wheels[0].t_ns;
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
  internal::SortByStamp(&readings->gyro);
  if (dropped > 0) {
    summary->warnings.push_back(std::to_string(dropped) + " messages on " +
                                config.wheels.topic +
                                " repeat a stamp; dropped");
  }
  const int64_t t0_ns = FirstWheelStampNs(config, *readings);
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

// Relative motions: the sensor's readings (ground-truth poses with drifts,
// or gyro rates; sorted) and the wheel log into intervals.
bool MotionsFromReadings(const ImportConfig& config,
                         const std::vector<EncoderSample>& log,
                         const Stream& sensor,
                         Readings* readings,
                         Dataset* dataset,
                         ImportReport* report,
                         std::string* error) {
  internal::MotionSensorReadings motion;
  motion.gyro = !config.gyro.topic.empty();
  motion.key = sensor.key;
  motion.topic = sensor.topic;
  motion.poses = std::move(readings->truth);
  motion.rates = std::move(readings->gyro);
  return internal::AssembleMotions(config,
                                   log,
                                   FirstWheelStampNs(config, *readings),
                                   motion,
                                   dataset,
                                   report,
                                   error);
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
  resolved->runs.ends_file = ImportEndsFilePath(config);
  return internal::ReadMeasuredEnds(resolved->runs.ends_file, ends, error);
}

// Every bag's messages of the two streams into 'readings', in the order of
// 'paths'; the formats met are named in 'summary', and the connections of
// every bag are kept for CheckReadings, whose refusals name the topics the
// bags have.
bool ReadBags(const std::vector<std::string>& paths,
              const ImportConfig& config,
              Stream* wheels,
              Stream* truth,
              Readings* readings,
              std::vector<bag::Connection>* connections,
              ImportReport* summary,
              std::string* error) {
  for (const std::string& path : paths) {
    std::unique_ptr<bag::BagReader> reader = bag::OpenBag(path, error);
    if (reader == nullptr) return false;
    const std::string format = bag::BagFormatName(reader->format());
    if (summary->format.find(format) == std::string::npos) {
      summary->format += (summary->format.empty() ? "" : "+") + format;
    }
    if (!internal::ReadStreams(path,
                               reader.get(),
                               config,
                               wheels,
                               truth,
                               readings,
                               summary,
                               error)) {
      return false;
    }
    connections->insert(connections->end(),
                        reader->connections().begin(),
                        reader->connections().end());
  }
  return true;
}

// A UMBmark or trajectories dataset: the log cut into runs at rests (ends
// measured or taken from the truth), the truth's sensor as the config gives
// it, and, where the ends come from the truth, the truth checked to be the
// robot's pose. 'config' is as given, 'resolved' as ResolveConfig made it.
bool RunsFromLogs(const ImportConfig& config,
                  const ImportConfig& resolved,
                  const std::vector<EncoderSample>& log,
                  const std::vector<TrajectorySample>& truth_w,
                  const std::vector<double>& truth_up_m,
                  const std::vector<internal::MeasuredEnd>& ends,
                  Dataset* dataset,
                  ImportReport* summary,
                  std::string* error) {
  if (!internal::AssembleDataset(resolved,
                                 log,
                                 truth_w,
                                 ends.empty() ? nullptr : &ends,
                                 dataset,
                                 summary,
                                 error)) {
    return false;
  }
  dataset->ground_truth_sensor = config.truth.sensor;
  if (config.truth.sensor.clock_offset_fixed) {
    // Applied by LogsFromReadings: the dataset's truth is on the wheels'
    // clock.
    dataset->ground_truth_sensor.clock_offset_s = 0.0;
  }
  // Ends taken from the truth: the truth must be the robot's pose.
  return !ends.empty() || config.truth.source == TruthSource::kNone ||
         internal::CheckTruthAgainstWheels(
             resolved, truth_w, truth_up_m, *dataset, summary->runs, error);
}

// What the dataset and the report keep of the import: the first bag as the
// source, the config's skid steer, the topics read (the sensor's only where
// the config has one) and the warnings.
void RecordImport(const std::string& source_path,
                  const ImportConfig& config,
                  const Stream& wheels,
                  const Stream& truth,
                  ImportReport* summary,
                  Dataset* dataset) {
  dataset->source_path = source_path;
  dataset->skid_steer = config.skid_steer;
  summary->wheel_topic = wheels.topic;
  summary->wheel_messages = wheels.messages;
  const bool has_sensor =
      config.truth.source != TruthSource::kNone || !config.gyro.topic.empty();
  summary->truth_topic = has_sensor ? truth.topic : "";
  dataset->warnings = summary->warnings;
}

}  // namespace

std::string ImportEndsFilePath(const ImportConfig& config) {
  if (config.runs.ends_file.empty()) return "";
  std::filesystem::path ends_path(config.runs.ends_file);
  if (ends_path.is_relative() && !config.path.empty()) {
    ends_path = std::filesystem::path(config.path).parent_path() / ends_path;
  }
  return ends_path.string();
}

bool ImportBag(const std::string& path,
               const ImportConfig& config,
               Dataset* dataset,
               ImportReport* report,
               std::string* error) {
  return ImportBags({path}, config, dataset, report, error);
}

// Check the request, read every bag, turn the readings into logs, cut them
// into runs or motions, and report what was read.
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
  // The ground truth, or the motion sensor of relative motions.
  Stream truth = config.gyro.topic.empty()
                     ? Stream{"ground_truth",
                              config.truth.topic,
                              ExpectedType(config.truth.source)}
                     : Stream{"gyro", config.gyro.topic, "sensor_msgs/Imu"};
  Readings readings;
  std::vector<bag::Connection> connections;  // Of every bag.
  if (!ReadBags(paths,
                config,
                &wheels,
                &truth,
                &readings,
                &connections,
                &summary,
                out)) {
    return false;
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
  summary.truth_messages = int64_t(
      config.gyro.topic.empty() ? readings.truth.size() : readings.gyro.size());
  const bool assembled =
      config.type == ExperimentType::kRelativeMotions
          ? MotionsFromReadings(
                resolved, log, truth, &readings, dataset, &summary, out)
          : RunsFromLogs(config,
                         resolved,
                         log,
                         truth_w,
                         truth_up_m,
                         ends,
                         dataset,
                         &summary,
                         out);
  if (!assembled) return Fail(error, label + ": " + *out);
  RecordImport(paths[0], config, wheels, truth, &summary, dataset);
  if (report != nullptr) *report = std::move(summary);
  return true;
}

}  // namespace odocal
