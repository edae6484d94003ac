// The import config (YAML, docs/ros.md): topics, joints or field paths, the
// nominal robot and the run rules. Every key is checked: an unknown key, or
// a key the chosen source does not use, is an error, never ignored.
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "odocal/io/csv.h"
#include "odocal/io/truth_sensor_fields.h"
#include "odocal/io/yaml_fields.h"
#include "odocal/ros/config_fields.h"
#include "odocal/ros_import.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using internal::YamlFieldReader;

class ConfigParser {
 public:
  ConfigParser(const std::string& file,
               ImportConfig* config,
               std::string* error)
      : reader_(file, error, &warnings_), config_(config) {}

  bool Parse(const YAML::Node& root) {
    if (!root.IsMap()) {
      return reader_.Fail("(top level)", "expected a map of sections", root);
    }
    return reader_.CheckKeys(root,
                             "",
                             {"name",
                              "bags",
                              "robot",
                              "experiment",
                              "measurement",
                              "wheels",
                              "ground_truth",
                              "gyro",
                              "runs"},
                             false) &&
           reader_.GetString(root, "", "name", false, &config_->name) &&
           ParseBags(root) && ParseRobot(root) && ParseExperiment(root) &&
           ParseMeasurement(root) && ParseWheels(root) && ParseTruth(root) &&
           internal::ParseGyro(reader_, root, config_) && ParseRuns(root);
  }

 private:
  bool GetChoice(const YAML::Node& map,
                 const std::string& path,
                 const std::string& key,
                 const std::vector<std::string>& choices,
                 int* index) const {
    return internal::GetChoice(reader_, map, path, key, choices, index);
  }

  bool Unused(const YAML::Node& map,
              const std::string& path,
              const std::string& key,
              bool used,
              const std::string& why) const {
    return internal::RefuseUnused(reader_, map, path, key, used, why);
  }

  // bags: [PATH, ...], each relative to the config's directory.
  bool ParseBags(const YAML::Node& root) {
    const YAML::Node list = root["bags"];
    if (!list.IsDefined() || list.IsNull()) return true;
    if (!list.IsSequence() || list.size() == 0) {
      return reader_.Fail(
          "bags",
          "expected a list of bag paths, got " +
              (list.IsSequence() ? std::string("an empty list")
                                 : YamlFieldReader::Describe(list)),
          list);
    }
    const std::filesystem::path dir =
        std::filesystem::path(reader_.file()).parent_path();
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node item = list[i];
      const std::string key = "bags[" + std::to_string(i) + "]";
      if (!item.IsScalar() || item.Scalar().empty()) {
        return reader_.Fail(
            key,
            "expected a path, got " + YamlFieldReader::Describe(item),
            item);
      }
      const std::filesystem::path bag(item.Scalar());
      config_->bags.push_back(bag.is_relative() ? (dir / bag).string()
                                                : bag.string());
    }
    return true;
  }

  bool ParseRobot(const YAML::Node& root) {
    YAML::Node robot;
    RobotParams& params = config_->robot;
    if (!reader_.GetMap(root, "", "robot", true, &robot) ||
        !reader_.CheckKeys(robot,
                           "robot",
                           {"wheel_diameter_m",
                            "wheel_diameter_left_m",
                            "wheel_diameter_right_m",
                            "wheelbase_m",
                            "counts_per_rev",
                            "skid_steer"},
                           false) ||
        !reader_.GetNumber(
            robot, "robot", "wheelbase_m", true, true, &params.wheelbase_m) ||
        !reader_.GetNumber(robot,
                           "robot",
                           "counts_per_rev",
                           false,
                           true,
                           &params.counts_per_rev,
                           &config_->has_counts_per_rev)) {
      return false;
    }
    if (!config_->has_counts_per_rev) {
      params.counts_per_rev = kDefaultAngleCountsPerRev;
    }
    int skid = 0;
    if (!GetChoice(robot, "robot", "skid_steer", {"false", "true"}, &skid)) {
      return false;
    }
    config_->skid_steer = skid == 1;
    if (robot["wheel_diameter_m"].IsDefined()) {
      if (robot["wheel_diameter_left_m"].IsDefined() ||
          robot["wheel_diameter_right_m"].IsDefined()) {
        return reader_.Fail("robot.wheel_diameter_m",
                            "give either wheel_diameter_m or "
                            "wheel_diameter_left_m + wheel_diameter_right_m",
                            robot);
      }
      if (!reader_.GetNumber(robot,
                             "robot",
                             "wheel_diameter_m",
                             true,
                             true,
                             &params.wheel_diameter_left_m)) {
        return false;
      }
      params.wheel_diameter_right_m = params.wheel_diameter_left_m;
      return true;
    }
    if (!robot["wheel_diameter_left_m"].IsDefined() &&
        !robot["wheel_diameter_right_m"].IsDefined()) {
      return reader_.Fail("robot.wheel_diameter_m",
                          "missing (or wheel_diameter_left_m + "
                          "wheel_diameter_right_m)",
                          robot);
    }
    return reader_.GetNumber(robot,
                             "robot",
                             "wheel_diameter_left_m",
                             true,
                             true,
                             &params.wheel_diameter_left_m) &&
           reader_.GetNumber(robot,
                             "robot",
                             "wheel_diameter_right_m",
                             true,
                             true,
                             &params.wheel_diameter_right_m);
  }

  bool ParseExperiment(const YAML::Node& root) {
    YAML::Node experiment;
    int type = 0;
    if (!reader_.GetMap(root, "", "experiment", true, &experiment) ||
        !reader_.CheckKeys(experiment,
                           "experiment",
                           {"type", "side_m", "interval_s"},
                           false) ||
        !GetChoice(experiment,
                   "experiment",
                   "type",
                   {"umbmark", "trajectories", "relative_motions"},
                   &type)) {
      return false;
    }
    config_->type = static_cast<ExperimentType>(type);
    const bool umbmark = config_->type == ExperimentType::kUmbmark;
    if (!internal::ParseMotionInterval(reader_, experiment, config_)) {
      return false;
    }
    return Unused(experiment,
                  "experiment",
                  "side_m",
                  umbmark,
                  "only for type umbmark") &&
           (!umbmark || reader_.GetNumber(experiment,
                                          "experiment",
                                          "side_m",
                                          true,
                                          true,
                                          &config_->side_m));
  }

  bool ParseMeasurement(const YAML::Node& root) {
    YAML::Node measurement;
    bool position = false, yaw = false;
    if (!reader_.GetMap(root,
                        "",
                        "measurement",
                        false,
                        &measurement,
                        &config_->has_measurement)) {
      return false;
    }
    if (!config_->has_measurement) return true;
    if (config_->type == ExperimentType::kRelativeMotions) {
      return reader_.Fail("measurement",
                          "not used by type relative_motions (the "
                          "estimator estimates the motions' noise)",
                          measurement);
    }
    return reader_.CheckKeys(measurement,
                             "measurement",
                             {"position_std_m", "yaw_std_rad"},
                             false) &&
           reader_.GetNumber(measurement,
                             "measurement",
                             "position_std_m",
                             false,
                             true,
                             &config_->measurement.position_std_m,
                             &position) &&
           reader_.GetNumber(measurement,
                             "measurement",
                             "yaw_std_rad",
                             false,
                             true,
                             &config_->measurement.yaw_std_rad,
                             &yaw);
  }

  bool ParseWheels(const YAML::Node& root) {
    YAML::Node map;
    WheelConfig& wheels = config_->wheels;
    int source = 0, stamp = 0;
    if (!reader_.GetMap(root, "", "wheels", true, &map) ||
        !reader_.CheckKeys(map,
                           "wheels",
                           {"source",
                            "topic",
                            "left_joint",
                            "right_joint",
                            "left_field",
                            "right_field",
                            "counter_bits",
                            "stamp"},
                           false) ||
        !GetChoice(map,
                   "wheels",
                   "source",
                   {"joint_state", "ticks", "odometry", "angle"},
                   &source) ||
        !reader_.GetString(map, "wheels", "topic", true, &wheels.topic) ||
        !GetChoice(map, "wheels", "stamp", {"header", "log"}, &stamp)) {
      return false;
    }
    wheels.source = static_cast<WheelSource>(source);
    wheels.stamp = static_cast<StampSource>(stamp);
    const bool joints = wheels.source == WheelSource::kJointState;
    const bool ticks = wheels.source == WheelSource::kTicks;
    const bool angle = wheels.source == WheelSource::kAngle;
    const char* fields_why = "only with source ticks or angle";
    if (!Unused(map, "wheels", "left_joint", joints, "only with joint_state") ||
        !Unused(
            map, "wheels", "right_joint", joints, "only with joint_state") ||
        !Unused(map, "wheels", "left_field", ticks || angle, fields_why) ||
        !Unused(map, "wheels", "right_field", ticks || angle, fields_why) ||
        !Unused(
            map, "wheels", "counter_bits", ticks, "only with source ticks")) {
      return false;
    }
    if (joints) {
      return reader_.GetString(
                 map, "wheels", "left_joint", true, &wheels.left_joint) &&
             reader_.GetString(
                 map, "wheels", "right_joint", true, &wheels.right_joint);
    }
    if (angle) {
      return reader_.GetString(
                 map, "wheels", "left_field", true, &wheels.left_field) &&
             reader_.GetString(
                 map, "wheels", "right_field", true, &wheels.right_field);
    }
    if (!ticks) return true;
    if (!config_->has_counts_per_rev) {
      return reader_.Fail("robot.counts_per_rev",
                          "required with wheels.source ticks",
                          root["robot"]);
    }
    double bits = 0.0;
    bool has_bits = false;
    if (!reader_.GetString(
            map, "wheels", "left_field", true, &wheels.left_field) ||
        !reader_.GetString(
            map, "wheels", "right_field", true, &wheels.right_field) ||
        !reader_.GetNumber(
            map, "wheels", "counter_bits", false, true, &bits, &has_bits)) {
      return false;
    }
    if (has_bits && (bits != std::floor(bits) || bits < 2 || bits > 64)) {
      return reader_.Fail(
          "wheels.counter_bits",
          "expected an integer in 2..64, got " +
              internal::QuoteForMessage(map["counter_bits"].Scalar()),
          map["counter_bits"]);
    }
    wheels.counter_bits = has_bits ? int(bits) : 0;
    return true;
  }

  bool ParseTruth(const YAML::Node& root) {
    YAML::Node map;
    TruthConfig& truth = config_->truth;
    bool present = false;
    int source = 0, up = 0, stamp = 0;
    if (!reader_.GetMap(root, "", "ground_truth", false, &map, &present)) {
      return false;
    }
    if (!present) return true;
    if (!reader_.CheckKeys(map,
                           "ground_truth",
                           {"source",
                            "topic",
                            "parent_frame",
                            "child_frame",
                            "up_axis",
                            "stamp",
                            "mount",
                            "clock_offset_s",
                            "drifts"},
                           false) ||
        !internal::ParseGroundTruthSensorKeys(
            reader_, map, "ground_truth", &truth.sensor) ||
        !GetChoice(map,
                   "ground_truth",
                   "source",
                   {"pose", "tf", "odometry"},
                   &source) ||
        !GetChoice(map, "ground_truth", "up_axis", {"z", "y"}, &up) ||
        !GetChoice(map, "ground_truth", "stamp", {"header", "log"}, &stamp) ||
        !internal::ParseDrifts(reader_, map, config_)) {
      return false;
    }
    truth.source = static_cast<TruthSource>(source + 1);
    truth.up_axis = up == 0 ? UpAxis::kZ : UpAxis::kY;
    truth.stamp = static_cast<StampSource>(stamp);
    const bool tf = truth.source == TruthSource::kTf;
    truth.topic = tf ? "/tf" : "";
    if (!reader_.GetString(map, "ground_truth", "topic", !tf, &truth.topic) ||
        !Unused(map, "ground_truth", "parent_frame", tf, "only with tf") ||
        !Unused(map, "ground_truth", "child_frame", tf, "only with tf")) {
      return false;
    }
    return !tf ||
           (reader_.GetString(map,
                              "ground_truth",
                              "parent_frame",
                              true,
                              &truth.parent_frame) &&
            reader_.GetString(
                map, "ground_truth", "child_frame", true, &truth.child_frame));
  }

  bool ParseRuns(const YAML::Node& root) {
    YAML::Node map;
    RunRules& runs = config_->runs;
    bool present = false;
    const bool umbmark = config_->type == ExperimentType::kUmbmark;
    const bool truth = config_->truth.source != TruthSource::kNone;
    if (!reader_.GetMap(root, "", "runs", false, &map, &present)) return false;
    if (config_->type == ExperimentType::kRelativeMotions) {
      return internal::CheckMotionSensor(reader_, root, *config_);
    }
    if (present &&
        (!reader_.CheckKeys(
             map,
             "runs",
             {"rest_s", "still_m", "min_distance_m", "ends_file"},
             false) ||
         !reader_.GetNumber(map, "runs", "rest_s", false, true, &runs.rest_s) ||
         !reader_.GetNumber(
             map, "runs", "still_m", false, true, &runs.still_m) ||
         !reader_.GetNumber(map,
                            "runs",
                            "min_distance_m",
                            false,
                            false,
                            &runs.min_distance_m) ||
         !Unused(map, "runs", "ends_file", umbmark, "only for type umbmark") ||
         !reader_.GetString(
             map, "runs", "ends_file", false, &runs.ends_file))) {
      return false;
    }
    if (runs.min_distance_m < 0.0) {
      return reader_.Fail(
          "runs.min_distance_m", "must not be negative", map["min_distance_m"]);
    }
    if (!umbmark && !truth) {
      return reader_.Fail("ground_truth",
                          "missing (type trajectories needs ground truth)",
                          root);
    }
    if (umbmark && !truth && runs.ends_file.empty()) {
      return reader_.Fail("runs.ends_file",
                          "missing: a umbmark session needs its run ends, "
                          "from ground_truth or a measured-ends file",
                          root);
    }
    return true;
  }

  std::vector<std::string> warnings_;  // CheckKeys never warns here.
  YamlFieldReader reader_;
  ImportConfig* const config_;
};

}  // namespace

bool LoadImportConfig(const std::string& path,
                      ImportConfig* config,
                      std::string* error) {
  constexpr uint64_t kMaxConfigBytes = 1 << 20;
  std::string text, message;
  std::string* out = error != nullptr ? error : &message;
  if (!internal::ReadBoundedFile(path, kMaxConfigBytes, &text, out)) {
    return false;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    *out = path + ":" + std::to_string(e.mark.line + 1) +
           ": YAML syntax error: " + e.msg;
    return false;
  }
  ImportConfig parsed;
  parsed.path = path;
  ConfigParser parser(path, &parsed, out);
  if (!parser.Parse(root)) return false;
  *config = parsed;
  return true;
}

}  // namespace odocal
