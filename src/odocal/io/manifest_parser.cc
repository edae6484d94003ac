// ParseManifest: the validating walk over a parsed dataset.yaml (CONTRACT).
// Every failure is one line naming the file, the key (and its line) and what
// is wrong. No yaml-cpp exception leaves this file.
#include "odocal/io/manifest_parser.h"

#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <utility>

#include "odocal/io/csv.h"
#include "odocal/io/run_logs.h"
#include "odocal/io/yaml_fields.h"
#include "odocal/odometry.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {
namespace {

namespace fs = std::filesystem;

// A run file named in dataset.yaml, resolved.
struct RunFile {
  std::string path;       // As messages name it: <dir>/<file>, or absolute.
  std::string canonical;  // Symbolic links and ".." resolved: the cache key.
  bool inside = true;     // Whether it lies inside the dataset directory.
};

// 'path' with symbolic links and ".." resolved as far as it exists.
fs::path Canonical(const fs::path& path) {
  std::error_code error;
  fs::path canonical = fs::weakly_canonical(path, error);
  if (error) canonical = fs::absolute(path, error).lexically_normal();
  return canonical;
}

// Whether 'path' lies inside 'dir' (both canonical), 'dir' itself excluded.
bool IsInside(const fs::path& path, const fs::path& dir) {
  const fs::path relative = path.lexically_relative(dir);
  return !relative.empty() && *relative.begin() != ".." && relative != ".";
}

class ManifestParser {
 public:
  ManifestParser(std::string dir,
                 std::string manifest_name,
                 const LoadOptions& options,
                 Dataset* dataset,
                 std::string* error)
      : dir_(std::move(dir)),
        options_(options),
        fields_(std::move(manifest_name), error, &dataset->warnings),
        dataset_(dataset),
        error_(error) {}

  bool Parse(const YAML::Node& root);

 private:
  bool ParseRobot(const YAML::Node& root);
  bool ParseWheelDiameters(const YAML::Node& robot);
  bool ParseCounterBits(const YAML::Node& robot);
  bool ParseExperiment(const YAML::Node& root);
  bool ParseMeasurement(const YAML::Node& root);
  bool ParseTruth(const YAML::Node& root);
  bool ParseRuns(const YAML::Node& root);
  bool ParseRun(const YAML::Node& node,
                const std::string& path,
                DatasetRun* run);
  bool ParseRunDirection(const YAML::Node& node,
                         const std::string& path,
                         DatasetRun* run);
  bool LoadRunLogs(const YAML::Node& node,
                   const std::string& path,
                   DatasetRun* run);
  bool GenerateCommandedCounts(const YAML::Node& node,
                               const std::string& path,
                               DatasetRun* run);
  bool ParseRunEnd(const YAML::Node& node,
                   const std::string& path,
                   DatasetRun* run);

  bool Resolve(const YAML::Node& node,
               const std::string& key,
               const std::string& file,
               RunFile* run_file) const;
  bool LoadEncoders(const YAML::Node& node,
                    const std::string& key,
                    const std::string& file,
                    DatasetRun* run);
  bool LoadGroundTruth(const YAML::Node& node,
                       const std::string& key,
                       const std::string& file,
                       DatasetRun* run);

  const std::string dir_;
  const LoadOptions options_;
  const YamlFieldReader fields_;
  Dataset* dataset_;
  std::string* error_;
  double commanded_samples_ = 0.0;
  // The index in dataset_->runs of the run whose log was read from a file,
  // by canonical path: a CSV named by several runs is read once.
  std::map<std::string, size_t> encoder_logs_;
  std::map<std::string, size_t> trajectories_;
};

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
         ParseTruth(root) && ParseRuns(root);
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
                          "counter_bits"},
                         false)) {
    return false;
  }
  RobotParams& params = dataset_->robot;
  if (!fields_.GetNumber(robot,
                         "robot",
                         "counts_per_rev",
                         true,
                         true,
                         &params.counts_per_rev)) {
    return false;
  }
  if (!ParseWheelDiameters(robot)) return false;
  if (!fields_.GetNumber(
          robot, "robot", "wheelbase_m", true, true, &params.wheelbase_m)) {
    return false;
  }
  return ParseCounterBits(robot);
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
  } else {
    return fields_.Fail(
        "experiment.type",
        "expected umbmark or trajectories, got " + QuoteForMessage(type),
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
  if (!fields_.CheckKeys(
          truth, "truth", {"E_b", "E_d", "E_s", "diameter_model"}, false)) {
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

bool ManifestParser::ParseRuns(const YAML::Node& root) {
  const YAML::Node runs = root["runs"];
  if (!runs.IsDefined() || runs.IsNull())
    return fields_.Fail("runs", "missing", root);
  if (!runs.IsSequence()) {
    return fields_.Fail(
        "runs",
        "expected a list of runs, got " + YamlFieldReader::Describe(runs),
        runs);
  }
  if (runs.size() == 0)
    return fields_.Fail("runs", "empty; need at least one run", runs);
  std::map<std::string, size_t> ids;
  for (size_t i = 0; i < runs.size(); ++i) {
    const std::string path = "runs[" + std::to_string(i) + "]";
    DatasetRun run;
    if (!ParseRun(runs[i], path, &run)) return false;
    const auto [it, inserted] = ids.emplace(run.id, i);
    if (!inserted) {
      return fields_.Fail(path + ".id",
                          "duplicate id " + QuoteForMessage(run.id) +
                              " (also runs[" + std::to_string(it->second) +
                              "])",
                          runs[i]["id"]);
    }
    dataset_->runs.push_back(std::move(run));
  }
  return true;
}

bool ManifestParser::ParseRun(const YAML::Node& node,
                              const std::string& path,
                              DatasetRun* run) {
  if (!node.IsMap()) {
    return fields_.Fail(
        path, "expected a map, got " + YamlFieldReader::Describe(node), node);
  }
  if (!fields_.CheckKeys(node,
                         path,
                         {"id", "direction", "encoders", "ground_truth", "end"},
                         false)) {
    return false;
  }
  return fields_.GetString(node, path, "id", true, &run->id) &&
         ParseRunDirection(node, path, run) && LoadRunLogs(node, path, run) &&
         ParseRunEnd(node, path, run);
}

bool ManifestParser::ParseRunDirection(const YAML::Node& node,
                                       const std::string& path,
                                       DatasetRun* run) {
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  bool present = false;
  std::string direction;
  if (!fields_.GetString(
          node, path, "direction", umbmark, &direction, &present)) {
    return false;
  }
  if (!present) return true;
  if (direction == "cw") {
    run->direction = Direction::kCw;
  } else if (direction == "ccw") {
    run->direction = Direction::kCcw;
  } else {
    return fields_.Fail(path + ".direction",
                        "expected cw or ccw, got " + QuoteForMessage(direction),
                        node["direction"]);
  }
  return true;
}

// The encoder log (or, for a UMBmark run without one, the commanded counts)
// and the ground truth.
bool ManifestParser::LoadRunLogs(const YAML::Node& node,
                                 const std::string& path,
                                 DatasetRun* run) {
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  bool present = false;
  std::string encoders;
  if (!fields_.GetString(
          node, path, "encoders", !umbmark, &encoders, &present)) {
    return false;
  }
  if (!present) {
    if (!GenerateCommandedCounts(node, path, run)) return false;
  } else if (!LoadEncoders(node, path + ".encoders", encoders, run)) {
    return false;
  }
  std::string ground_truth;
  if (!fields_.GetString(
          node, path, "ground_truth", !umbmark, &ground_truth, &present)) {
    return false;
  }
  return !present ||
         LoadGroundTruth(node, path + ".ground_truth", ground_truth, run);
}

// Resolves 'file' (the value of 'key'): relative to the dataset directory,
// and refused outside it unless LoadOptions::allow_outside.
bool ManifestParser::Resolve(const YAML::Node& node,
                             const std::string& key,
                             const std::string& file,
                             RunFile* run_file) const {
  const fs::path named(file);
  const fs::path full = named.is_absolute() ? named : fs::path(dir_) / named;
  run_file->path = full.string();
  run_file->canonical = Canonical(full).string();
  run_file->inside = IsInside(run_file->canonical, Canonical(dir_));
  if (run_file->inside || options_.allow_outside) return true;
  const char* how =
      named.is_absolute() ? "an absolute path"
      : IsInside(Canonical(dir_) / named.lexically_normal(), Canonical(dir_))
          ? "a symbolic link"
          : "\"..\"";
  return fields_.Fail(key,
                      QuoteForMessage(file) +
                          " leads outside the dataset "
                          "directory (" +
                          how +
                          "); run files must lie inside it unless reading "
                          "outside is allowed (LoadOptions::allow_outside)",
                      node[key.substr(key.rfind('.') + 1)]);
}

bool ManifestParser::LoadEncoders(const YAML::Node& node,
                                  const std::string& key,
                                  const std::string& file,
                                  DatasetRun* run) {
  RunFile run_file;
  if (!Resolve(node, key, file, &run_file)) return false;
  const auto cached = encoder_logs_.find(run_file.canonical);
  if (cached != encoder_logs_.end()) {
    run->encoders = dataset_->runs[cached->second].encoders;
    return true;
  }
  RunLogOptions log_options;
  log_options.counter_bits = dataset_->counter_bits;
  log_options.counts_per_rev = dataset_->robot.counts_per_rev;
  log_options.show_excerpts = run_file.inside;
  if (!ReadEncoderLog(run_file.path,
                      log_options,
                      &run->encoders,
                      &dataset_->warnings,
                      error_)) {
    *error_ += " (" + key + " in " + fields_.file() + ")";
    return false;
  }
  // 'run' becomes dataset_->runs[size] once parsed (ParseRuns).
  encoder_logs_.emplace(run_file.canonical, dataset_->runs.size());
  return true;
}

bool ManifestParser::LoadGroundTruth(const YAML::Node& node,
                                     const std::string& key,
                                     const std::string& file,
                                     DatasetRun* run) {
  RunFile run_file;
  if (!Resolve(node, key, file, &run_file)) return false;
  const auto cached = trajectories_.find(run_file.canonical);
  if (cached != trajectories_.end()) {
    run->ground_truth = dataset_->runs[cached->second].ground_truth;
    return true;
  }
  RunLogOptions log_options;
  log_options.show_excerpts = run_file.inside;
  if (!ReadTrajectoryLog(run_file.path,
                         log_options,
                         &run->ground_truth,
                         &dataset_->warnings,
                         error_)) {
    *error_ += " (" + key + " in " + fields_.file() + ")";
    return false;
  }
  trajectories_.emplace(run_file.canonical, dataset_->runs.size());
  return true;
}

// CONVENTIONS §6/§7: a run without a log executed the commanded square
// exactly. Refuses squares that would need too many samples.
bool ManifestParser::GenerateCommandedCounts(const YAML::Node& node,
                                             const std::string& path,
                                             DatasetRun* run) {
  const RobotParams& robot = dataset_->robot;
  const double samples =
      4.0 * (dataset_->side_m + 0.25 * M_PI * robot.wheelbase_m) /
          (dataset_->speed_mps * dataset_->dt_s) +
      8.0;
  commanded_samples_ += samples;
  if (!(samples <= kMaxCommandedSamplesPerRun) ||
      !(commanded_samples_ <= kMaxCommandedSamplesTotal)) {
    return fields_.Fail(path + ".encoders",
                        "missing, and the commanded square (side_m / "
                        "(speed_mps * dt_s)) would need too many samples",
                        node);
  }
  std::string message;
  if (!CommandedSquareCounts(robot,
                             dataset_->side_m,
                             run->direction,
                             dataset_->speed_mps,
                             dataset_->dt_s,
                             &run->encoders,
                             &message)) {
    return fields_.Fail(path + ".encoders", "missing, and " + message, node);
  }
  run->encoders_commanded = true;
  return true;
}

bool ManifestParser::ParseRunEnd(const YAML::Node& node,
                                 const std::string& path,
                                 DatasetRun* run) {
  const bool umbmark = dataset_->type == ExperimentType::kUmbmark;
  YAML::Node end;
  if (!fields_.GetMap(node, path, "end", umbmark, &end, &run->has_end)) {
    return false;
  }
  if (!run->has_end) return true;
  const std::string end_path = path + ".end";
  return fields_.CheckKeys(end, end_path, {"x_m", "y_m", "yaw_rad"}, false) &&
         fields_.GetNumber(end, end_path, "x_m", true, false, &run->end.x_m) &&
         fields_.GetNumber(end, end_path, "y_m", true, false, &run->end.y_m) &&
         fields_.GetNumber(end,
                           end_path,
                           "yaw_rad",
                           false,
                           false,
                           &run->end.yaw_rad,
                           &run->has_end_yaw);
}

}  // namespace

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
