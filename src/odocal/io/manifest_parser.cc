// ParseManifest: the validating walk over a parsed dataset.yaml (CONTRACT).
// Every failure is one line naming the file, the key (and its line) and what
// is wrong. No yaml-cpp exception leaves this file.
#include "odocal/io/manifest_parser.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <utility>

#include "odocal/core/relative_motion_model.h"
#include "odocal/io/csv.h"
#include "odocal/io/manifest_parser_impl.h"
#include "odocal/io/run_logs.h"
#include "odocal/io/truth_sensor_fields.h"
#include "odocal/io/yaml_fields.h"
#include "odocal/io/yaml_subset.h"
#include "odocal/odometry.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

bool ManifestParser::Parse(const YAML::Node& root) {
  if (!root.IsMap()) {
    return fields_.Fail(
        "(top level)",
        "expected a map of keys, got " + YamlFieldReader::Describe(root),
        root);
  }
  if (!fields_.CheckKeys(root,
                         "",
                         {"format",
                          "name",
                          "robot",
                          "experiment",
                          "measurement",
                          "ground_truth_sensor",
                          "runs",
                          "truth"},
                         /*warn_unknown=*/true)) {
    return false;
  }
  std::string format;
  if (!fields_.GetString(root, "", "format", true, &format)) return false;
  if (format != "odocal/1") {
    return fields_.Fail("format",
                        "unknown format " + QuoteForMessage(format) +
                            " (this odocal reads odocal/1)",
                        root["format"]);
  }
  dataset_->format = format;
  dataset_->name = std::filesystem::path(dir_).filename().string();
  if (!fields_.GetString(root, "", "name", false, &dataset_->name)) {
    return false;
  }
  return ParseRobot(root) && ParseExperiment(root) && ParseMeasurement(root) &&
         ParseGroundTruthSensor(root) && ParseTruth(root) && ParseRuns(root);
}

bool ManifestParser::ParseRobot(const YAML::Node& root) {
  YAML::Node robot;
  if (!fields_.GetMap(root, "", "robot", true, &robot)) return false;
  if (!fields_.CheckKeys(robot,
                         "robot",
                         {"counts_per_rev",
                          "wheel_diameter_m",
                          "wheel_diameter_left_m",
                          "wheel_diameter_right_m",
                          "wheelbase_m",
                          "counter_bits",
                          "skid_steer"},
                         false)) {
    return false;
  }
  RobotParams& params = dataset_->robot;
  // What the robot block needs depends on the experiment, which is checked
  // after it (ParseExperiment): a log of radians needs no counts_per_rev.
  // (A missing key is an invalid node: only IsDefined may be asked of it.)
  const YAML::Node experiment = root["experiment"];
  bool radians = false;
  if (experiment.IsDefined() && experiment.IsMap()) {
    const YAML::Node type = experiment["type"];
    radians = type.IsDefined() && type.IsScalar() &&
              type.Scalar() == "relative_motions";
  }
  if (radians) {
    if (!ParseRelativeMotionsRobot(robot)) return false;
  } else if (!fields_.GetNumber(robot,
                                "robot",
                                "counts_per_rev",
                                true,
                                true,
                                &params.counts_per_rev) ||
             !ParseCounterBits(robot)) {
    return false;
  }
  if (!ParseWheelDiameters(robot)) return false;
  if (!fields_.GetNumber(
          robot, "robot", "wheelbase_m", true, true, &params.wheelbase_m)) {
    return false;
  }
  return ParseSkidSteer(robot);
}

// A relative-motions log gives wheel rotations in radians: counts_per_rev is
// 2 pi (core/relative_motion_model.h), and a counts_per_rev or counter_bits
// of the file is not used (one warning each).
bool ManifestParser::ParseRelativeMotionsRobot(const YAML::Node& robot) {
  dataset_->robot.counts_per_rev = kRadiansPerRev;
  for (const char* key : {"counts_per_rev", "counter_bits"}) {
    const YAML::Node node = robot[key];
    if (!node.IsDefined()) continue;
    dataset_->warnings.push_back(
        fields_.file() + ": robot." + key + ": ignored (line " +
        std::to_string(node.Mark().line + 1) +
        "): a relative_motions log gives wheel rotations in radians");
  }
  return true;
}

// robot.skid_steer: true | false (absent: false).
bool ManifestParser::ParseSkidSteer(const YAML::Node& robot) {
  const YAML::Node node = robot["skid_steer"];
  dataset_->skid_steer = false;
  if (!node.IsDefined() || node.IsNull()) return true;
  if (!node.IsScalar() ||
      (node.Scalar() != "true" && node.Scalar() != "false")) {
    return fields_.Fail(
        "robot.skid_steer",
        "expected true or false, got " + YamlFieldReader::Describe(node),
        node);
  }
  dataset_->skid_steer = node.Scalar() == "true";
  return true;
}

// ground_truth_sensor: {mount, clock_offset_s} (docs/datasets.md); absent:
// both estimated.
bool ManifestParser::ParseGroundTruthSensor(const YAML::Node& root) {
  YAML::Node map;
  bool present = false;
  dataset_->ground_truth_sensor = GroundTruthSensor{};
  if (!fields_.GetMap(root, "", "ground_truth_sensor", false, &map, &present)) {
    return false;
  }
  if (!present) return true;
  return fields_.CheckKeys(
             map, "ground_truth_sensor", {"mount", "clock_offset_s"}, false) &&
         ParseGroundTruthSensorKeys(fields_,
                                    map,
                                    "ground_truth_sensor",
                                    &dataset_->ground_truth_sensor);
}

// Either wheel_diameter_m or both wheel_diameter_left_m and
// wheel_diameter_right_m.
bool ManifestParser::ParseWheelDiameters(const YAML::Node& robot) {
  RobotParams& params = dataset_->robot;
  const bool has_single = robot["wheel_diameter_m"].IsDefined();
  const bool has_left = robot["wheel_diameter_left_m"].IsDefined();
  const bool has_right = robot["wheel_diameter_right_m"].IsDefined();
  if (has_single && (has_left || has_right)) {
    return fields_.Fail(
        "robot.wheel_diameter_m",
        "give either wheel_diameter_m or wheel_diameter_left_m + "
        "wheel_diameter_right_m, not both",
        robot["wheel_diameter_m"]);
  }
  if (has_left || has_right) {
    if (!fields_.GetNumber(robot,
                           "robot",
                           "wheel_diameter_left_m",
                           true,
                           true,
                           &params.wheel_diameter_left_m) ||
        !fields_.GetNumber(robot,
                           "robot",
                           "wheel_diameter_right_m",
                           true,
                           true,
                           &params.wheel_diameter_right_m)) {
      return false;
    }
  } else {
    double diameter_m = 0.0;
    if (!fields_.GetNumber(
            robot, "robot", "wheel_diameter_m", true, true, &diameter_m)) {
      return false;
    }
    params.wheel_diameter_left_m = diameter_m;
    params.wheel_diameter_right_m = diameter_m;
  }
  return true;
}

bool ManifestParser::ParseCounterBits(const YAML::Node& robot) {
  const YAML::Node bits = robot["counter_bits"];
  dataset_->counter_bits = 0;
  if (bits.IsDefined() && !bits.IsNull()) {
    int64_t value = 0;
    if (!bits.IsScalar() || !ParseInt64(bits.Scalar(), &value)) {
      return fields_.Fail(
          "robot.counter_bits",
          "expected an integer, got " + YamlFieldReader::Describe(bits),
          bits);
    }
    if (value < 2 || value > 64) {
      return fields_.Fail(
          "robot.counter_bits",
          "must be between 2 and 64, got " + QuoteForMessage(bits.Scalar()),
          bits);
    }
    dataset_->counter_bits = static_cast<int>(value);
  }
  return true;
}

bool ManifestParser::ParseExperiment(const YAML::Node& root) {
  YAML::Node experiment;
  if (!fields_.GetMap(root, "", "experiment", true, &experiment)) {
    return false;
  }
  if (!fields_.CheckKeys(experiment,
                         "experiment",
                         {"type", "side_m", "speed_mps", "dt_s"},
                         false)) {
    return false;
  }
  std::string type;
  if (!fields_.GetString(experiment, "experiment", "type", true, &type)) {
    return false;
  }
  if (type == "umbmark") {
    dataset_->type = ExperimentType::kUmbmark;
  } else if (type == "trajectories") {
    dataset_->type = ExperimentType::kTrajectories;
  } else if (type == "relative_motions") {
    dataset_->type = ExperimentType::kRelativeMotions;
  } else {
    return fields_.Fail("experiment.type",
                        "expected umbmark, trajectories or relative_motions, "
                        "got " +
                            QuoteForMessage(type),
                        experiment["type"]);
  }
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  if (!umbmark) {
    for (const char* key : {"side_m", "speed_mps", "dt_s"}) {
      if (experiment[key].IsDefined()) {
        return fields_.Fail(std::string("experiment.") + key,
                            "only valid for type umbmark",
                            experiment[key]);
      }
    }
    return true;
  }
  return fields_.GetNumber(experiment,
                           "experiment",
                           "side_m",
                           true,
                           true,
                           &dataset_->side_m) &&
         fields_.GetNumber(experiment,
                           "experiment",
                           "speed_mps",
                           false,
                           true,
                           &dataset_->speed_mps) &&
         fields_.GetNumber(
             experiment, "experiment", "dt_s", false, true, &dataset_->dt_s);
}

bool ManifestParser::ParseMeasurement(const YAML::Node& root) {
  const YAML::Node measurement = root["measurement"];
  dataset_->has_measurement = measurement.IsDefined();
  if (!dataset_->has_measurement || measurement.IsNull()) return true;
  if (!measurement.IsMap()) {
    return fields_.Fail(
        "measurement",
        "expected a map, got " + YamlFieldReader::Describe(measurement),
        measurement);
  }
  if (!fields_.CheckKeys(measurement,
                         "measurement",
                         {"position_std_m", "yaw_std_rad"},
                         false)) {
    return false;
  }
  return fields_.GetNumber(measurement,
                           "measurement",
                           "position_std_m",
                           false,
                           true,
                           &dataset_->measurement.position_std_m) &&
         fields_.GetNumber(measurement,
                           "measurement",
                           "yaw_std_rad",
                           false,
                           true,
                           &dataset_->measurement.yaw_std_rad);
}

bool ManifestParser::ParseTruth(const YAML::Node& root) {
  YAML::Node truth;
  bool present = false;
  if (!fields_.GetMap(root, "", "truth", false, &truth, &present)) return false;
  dataset_->has_truth = present;
  if (!present) return true;
  if (!fields_.CheckKeys(truth,
                         "truth",
                         {"E_b",
                          "E_d",
                          "E_s",
                          "diameter_model",
                          "sensor_mount",
                          "gyro_bias_rad_s"},
                         false) ||
      !ParseTruthOfMotions(truth)) {
    return false;
  }
  if (!fields_.GetNumber(
          truth, "truth", "E_b", true, true, &dataset_->truth.e_b) ||
      !fields_.GetNumber(
          truth, "truth", "E_d", true, true, &dataset_->truth.e_d) ||
      !fields_.GetNumber(
          truth, "truth", "E_s", false, true, &dataset_->truth.e_s)) {
    return false;
  }
  std::string model;
  if (!fields_.GetString(
          truth, "truth", "diameter_model", false, &model, &present)) {
    return false;
  }
  if (present && !ParseDiameterModel(model, &dataset_->truth_model)) {
    return fields_.Fail(
        "truth.diameter_model",
        "expected avg, left or right, got " + QuoteForMessage(model),
        truth["diameter_model"]);
  }
  return true;
}

// truth.sensor_mount {x_m, y_m, yaw_rad} and truth.gyro_bias_rad_s, both
// optional: a simulated relative-motions session's sensor.
bool ManifestParser::ParseTruthOfMotions(const YAML::Node& truth) {
  YAML::Node mount;
  Pose2& T_b_s = dataset_->truth_sensor_mount;
  if (!fields_.GetMap(truth,
                      "truth",
                      "sensor_mount",
                      false,
                      &mount,
                      &dataset_->has_truth_sensor_mount)) {
    return false;
  }
  if (dataset_->has_truth_sensor_mount &&
      (!fields_.CheckKeys(
           mount, "truth.sensor_mount", {"x_m", "y_m", "yaw_rad"}, false) ||
       !fields_.GetNumber(
           mount, "truth.sensor_mount", "x_m", true, false, &T_b_s.x_m) ||
       !fields_.GetNumber(
           mount, "truth.sensor_mount", "y_m", true, false, &T_b_s.y_m) ||
       !fields_.GetNumber(mount,
                          "truth.sensor_mount",
                          "yaw_rad",
                          true,
                          false,
                          &T_b_s.yaw_rad))) {
    return false;
  }
  return fields_.GetNumber(truth,
                           "truth",
                           "gyro_bias_rad_s",
                           false,
                           false,
                           &dataset_->truth_gyro_bias_rad_s,
                           &dataset_->has_truth_gyro_bias);
}

bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   Dataset* dataset,
                   std::string* error) {
  return ParseManifest(
      yaml_text, dir, manifest_name, LoadOptions{}, dataset, error);
}

bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   const LoadOptions& options,
                   Dataset* dataset,
                   std::string* error) {
  *dataset = Dataset{};
  dataset->source_path = dir;
  if (yaml_text.size() > kMaxManifestBytes) {
    *error = manifest_name + ": file too large (" +
             std::to_string(yaml_text.size()) + " bytes; the limit is " +
             SizeInWords(kMaxManifestBytes) + ")";
    return false;
  }
  if (yaml_text.find('\0') != std::string::npos) {
    *error = manifest_name + ": binary data (NUL byte), expected YAML text";
    return false;
  }
  // The plain YAML of odocal's own writers is read without yaml-cpp's
  // scanner (io/yaml_subset.h); its tree has no line numbers, so a dataset
  // that it does not load is read again below for the messages.
  try {
    YAML::Node root;
    if (ParseYamlSubset(yaml_text, &root)) {
      std::string ignored;
      ManifestParser parser(dir, manifest_name, options, dataset, &ignored);
      if (parser.Parse(root)) return true;
    }
  } catch (const std::exception&) {
  }
  *dataset = Dataset{};
  dataset->source_path = dir;
  // Deep nesting needs no guard here: yaml-cpp 0.7 limits its recursion
  // (DepthGuard) and throws a ParserException, reported below.
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    ManifestParser parser(dir, manifest_name, options, dataset, error);
    return parser.Parse(root);
  } catch (const YAML::ParserException& e) {
    *error = manifest_name + ":" + std::to_string(e.mark.line + 1) +
             ": YAML syntax error: " + e.msg;
  } catch (const YAML::Exception& e) {
    *error = manifest_name + ": YAML error: " + e.msg;
  } catch (const std::exception& e) {
    *error = manifest_name + ": " + e.what();
  }
  return false;
}

}  // namespace odocal::internal
