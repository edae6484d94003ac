// What the ros part prints and decides without reading a bag: the names of
// the sources, the segmentation table, the bag-info text, the roles a
// message type can play, whether a path is a bag, and the config's checks.

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

#include "odocal/files.h"
#include "odocal/input.h"
#include "odocal/ros_import.h"
#include "odocal/util/fail.h"
#include "odocal/util/time_span.h"

namespace odocal {
namespace {

using internal::Fail;

std::string Line(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Line(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// "sensor_msgs/msg/JointState" and "sensor_msgs/JointState" -> the same.
std::string WithoutMsg(const std::string& type) {
  const size_t at = type.find("/msg/");
  return at == std::string::npos ? type
                                 : type.substr(0, at) + type.substr(at + 4);
}

}  // namespace

const char* WheelSourceName(WheelSource source) {
  switch (source) {
    case WheelSource::kJointState:
      return "joint_state";
    case WheelSource::kTicks:
      return "ticks";
    case WheelSource::kOdometry:
      return "odometry";
    case WheelSource::kAngle:
      return "angle";
  }
  return "?";
}

const char* TruthSourceName(TruthSource source) {
  switch (source) {
    case TruthSource::kNone:
      return "none";
    case TruthSource::kPoseStamped:
      return "pose";
    case TruthSource::kTf:
      return "tf";
    case TruthSource::kOdometry:
      return "odometry";
  }
  return "?";
}

bool ImportConfig::IsValid(std::string* error) const {
  std::string why;
  if (!robot.IsValid(&why)) return Fail(error, "robot: " + why);
  if (type == ExperimentType::kUmbmark && !(side_m > 0.0)) {
    return Fail(error, "experiment.side_m: must be positive");
  }
  if (wheels.topic.empty()) return Fail(error, "wheels.topic: missing");
  if (wheels.source == WheelSource::kJointState &&
      (wheels.left_joint.empty() || wheels.right_joint.empty())) {
    return Fail(error, "wheels.left_joint / right_joint: missing");
  }
  if ((wheels.source == WheelSource::kTicks ||
       wheels.source == WheelSource::kAngle) &&
      (wheels.left_field.empty() || wheels.right_field.empty())) {
    return Fail(error, "wheels.left_field / right_field: missing");
  }
  if (wheels.counter_bits != 0 &&
      (wheels.counter_bits < 2 || wheels.counter_bits > 64)) {
    return Fail(error, "wheels.counter_bits: expected 2..64");
  }
  const bool has_truth = truth.source != TruthSource::kNone;
  if (has_truth && truth.topic.empty()) {
    return Fail(error, "ground_truth.topic: missing");
  }
  if (truth.source == TruthSource::kTf &&
      (truth.parent_frame.empty() || truth.child_frame.empty())) {
    return Fail(error, "ground_truth.parent_frame / child_frame: missing");
  }
  if (!(runs.rest_s > 0.0) || !(runs.still_m > 0.0) ||
      !(runs.min_distance_m >= 0.0)) {
    return Fail(error,
                "runs: rest_s and still_m must be positive, min_distance_m "
                "not negative");
  }
  if (type == ExperimentType::kTrajectories && !has_truth) {
    return Fail(error, "ground_truth: missing (type trajectories needs it)");
  }
  const bool motions = type == ExperimentType::kRelativeMotions;
  const bool gyro_given = !gyro.topic.empty();
  if (motions != (truth.drifts || gyro_given)) {
    return Fail(error,
                motions ? "relative_motions: needs ground_truth with drifts: "
                          "true or gyro: {topic}"
                        : "ground_truth.drifts / gyro: only with experiment "
                          "type relative_motions");
  }
  if (gyro_given && has_truth) {
    return Fail(error, "gyro: give ground_truth or gyro, not both");
  }
  if (motions && !(interval_s > 0.0 && interval_s <= 10.0)) {
    return Fail(error, "experiment.interval_s: must be in (0, 10] s");
  }
  if (type == ExperimentType::kUmbmark && !has_truth &&
      runs.ends_file.empty()) {
    return Fail(error,
                "runs.ends_file: missing (a umbmark session needs its ends)");
  }
  return true;
}

namespace {

// Relative motions: the sensor, its clock, and the one run of intervals.
std::string FormatMotionsReport(const ImportReport& report) {
  // Shown to 0.1 ms, without a sign on a rounded zero.
  const double rounded_s = std::round(report.clock_offset_s * 1e4) * 1e-4;
  const double offset_s = rounded_s == 0.0 ? 0.0 : rounded_s;
  std::string out = Line("; %s: %s, %lld readings\n",
                         report.sensor.c_str(),
                         PrintableText(report.truth_topic).c_str(),
                         static_cast<long long>(report.truth_messages));
  out += report.clock_offset_estimated
             ? Line(
                   "clock offset %.4f s (estimated: yaw-rate correlation "
                   "%.3f, fit R^2 %.4f)",
                   offset_s,
                   report.clock_correlation,
                   report.clock_fit)
             : Line("clock offset %.4f s (fixed by the config)", offset_s);
  out += Line(
      "; readings every %.4f s (sensor), %.4f s (wheels), medians\n"
      "%d intervals (%d skipped across a gap in the sensor's stream, %d in "
      "the wheels'):\n",
      report.sensor_period_s,
      report.wheel_period_s,
      report.intervals,
      report.skipped_sensor_gaps,
      report.skipped_wheel_gaps);
  out += "run\tintervals\tstart_s\tend_s\tdistance_m\tturn_deg\n";
  for (const ImportedRun& run : report.runs) {
    out += Line("%s\t%d\t%.2f\t%.2f\t%.3f\t%.1f\n",
                PrintableText(run.id).c_str(),
                run.samples,
                run.start_s,
                run.end_s,
                run.distance_m,
                run.turn_rad * 180.0 / M_PI);
  }
  return out;
}

}  // namespace

std::string FormatImportReport(const ImportReport& report) {
  std::string out = Line("wheels: %s (%s), %lld messages",
                         PrintableText(report.wheel_topic).c_str(),
                         PrintableText(report.wheel_type).c_str(),
                         static_cast<long long>(report.wheel_messages));
  if (report.relative_motions) return out + FormatMotionsReport(report);
  if (!report.truth_topic.empty()) {
    out += Line("; ground truth: %s, %lld poses",
                PrintableText(report.truth_topic).c_str(),
                static_cast<long long>(report.truth_messages));
  }
  out += Line("\n%zu runs (%d short motions dropped):\n",
              report.runs.size(),
              report.dropped_motions);
  out +=
      "run\tdirection\tstart_s\tend_s\tsamples\tdistance_m\tturn_deg\t"
      "end_x_m\tend_y_m\tend_from\n";
  for (const ImportedRun& run : report.runs) {
    out += Line("%s\t%s\t%.2f\t%.2f\t%d\t%.3f\t%.1f\t",
                PrintableText(run.id).c_str(),
                DirectionName(run.direction),
                run.start_s,
                run.end_s,
                run.samples,
                run.distance_m,
                run.turn_rad * 180.0 / M_PI);
    out += run.has_end ? Line("%.4f\t%.4f\t", run.end.x_m, run.end.y_m)
                       : std::string("-\t-\t");
    out += (run.end_from.empty() ? "-" : run.end_from) + "\n";
  }
  return out;
}

std::vector<std::string> TopicRoles(const std::string& type) {
  const std::string name = WithoutMsg(type);
  if (name == "sensor_msgs/JointState") return {"wheels (joint_state)"};
  if (name == "nav_msgs/Odometry") {
    return {"wheels (odometry, inverted)", "ground truth (odometry)"};
  }
  if (name == "geometry_msgs/PoseStamped") return {"ground truth (pose)"};
  if (name == "tf2_msgs/TFMessage" || name == "tf/tfMessage") {
    return {"ground truth (tf)"};
  }
  if (name == "sensor_msgs/Imu") return {"gyro (relative motions)"};
  return {};
}

std::string FormatBagInfo(const BagInfo& info) {
  // Topic and type names come from the file: PrintableText keeps each
  // topic on its one line (a tab, a newline or ESC in a name is shown, not
  // acted on).
  std::string out = PrintableText(info.path) + ": " + info.format + ", " +
                    std::to_string(info.topics.size()) + " topics\n" +
                    "topic\ttype\tmessages\tfirst_s\tlast_s\tstamp_first_s\t"
                    "stamp_last_s\tcan serve as\n";
  int64_t first = 0, last = 0, stamp_first = 0, stamp_last = 0;
  bool any = false, any_stamp = false;
  for (const BagTopic& topic : info.topics) {
    std::string roles;
    for (const std::string& role : topic.roles) {
      roles += (roles.empty() ? "" : ", ") + role;
    }
    const bool stamped = topic.stamped_messages > 0;
    const std::string stamps = stamped ? Line("%.3f\t%.3f",
                                              topic.first_stamp_ns * 1e-9,
                                              topic.last_stamp_ns * 1e-9)
                                       : std::string("-\t-");
    out += Line("%s\t%s\t%lld\t%.3f\t%.3f\t%s\t%s\n",
                PrintableText(topic.topic).c_str(),
                PrintableText(topic.type).c_str(),
                static_cast<long long>(topic.messages),
                topic.first_ns * 1e-9,
                topic.last_ns * 1e-9,
                stamps.c_str(),
                roles.empty() ? "-" : roles.c_str());
    if (stamped) {
      stamp_first = any_stamp ? std::min(stamp_first, topic.first_stamp_ns)
                              : topic.first_stamp_ns;
      stamp_last = any_stamp ? std::max(stamp_last, topic.last_stamp_ns)
                             : topic.last_stamp_ns;
      any_stamp = true;
    }
    if (topic.messages == 0) continue;
    first = any ? std::min(first, topic.first_ns) : topic.first_ns;
    last = any ? std::max(last, topic.last_ns) : topic.last_ns;
    any = true;
  }
  out += any ? Line("time span: %.3f s (%.3f .. %.3f)\n",
                    internal::SpanSeconds(first, last),
                    first * 1e-9,
                    last * 1e-9)
             : std::string("no messages\n");
  if (any_stamp) {
    out += Line("header stamps: %.3f s (%.3f .. %.3f)\n",
                (stamp_last - stamp_first) * 1e-9,
                stamp_first * 1e-9,
                stamp_last * 1e-9);
  }
  return out;
}

bool IsBagPath(const std::string& path) {
  return IsBagFormat(DetectInputFormat(path, nullptr));
}

}  // namespace odocal
