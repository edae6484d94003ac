// ManifestParser, the runs of dataset.yaml: each run's direction, its files
// (resolved inside the dataset directory unless allowed outside), its logs
// (a file named by several runs is read once) and its measured end.
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <utility>

#include "odocal/io/csv.h"
#include "odocal/io/manifest_parser.h"
#include "odocal/io/manifest_parser_impl.h"
#include "odocal/io/motion_log.h"
#include "odocal/io/run_logs.h"
#include "odocal/io/yaml_fields.h"
#include "odocal/odometry.h"
#include "yaml-cpp/yaml.h"

namespace odocal::internal {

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
  if (dataset_->type == ExperimentType::kRelativeMotions) {
    std::string motions;
    return fields_.CheckKeys(node, path, {"id", "motions"}, false) &&
           fields_.GetString(node, path, "id", true, &run->id) &&
           fields_.GetString(node, path, "motions", true, &motions) &&
           LoadMotions(node, path + ".motions", motions, run);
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

void ManifestParser::ResolveDirectory() {
  if (directory_resolved_) return;
  directory_resolved_ = true;
  canonical_dir_ = CanonicalOfExisting(dir_);
  for (std::map<std::string, size_t>* logs :
       {&encoder_logs_, &trajectories_, &motion_logs_}) {
    std::map<std::string, size_t> keyed;
    for (const auto& [key, index] : *logs) {
      keyed.emplace(key.empty() || key[0] != '\0'
                        ? key
                        : (canonical_dir_ / key.substr(1)).string(),
                    index);
    }
    logs->swap(keyed);
  }
}

// Resolves 'file' (the value of 'key'): relative to the dataset directory,
// and refused outside it unless LoadOptions::allow_outside.
bool ManifestParser::Resolve(const YAML::Node& node,
                             const std::string& key,
                             const std::string& file,
                             RunFile* run_file) {
  // A plain name that is no link (the common case) is inside dir_ without
  // resolving dir_: no stat and readlink per component of its path.
  const fs::path named(file);
  const fs::path full = fs::path(dir_) / named;
  if (IsPlainNameInDir(full, named)) {
    *run_file = RunFile();
    run_file->path = full.string();
    run_file->canonical = directory_resolved_
                              ? (canonical_dir_ / named).string()
                              : std::string(1, '\0') + file;
    return true;
  }
  ResolveDirectory();
  *run_file = ResolveNamedFile(dir_, canonical_dir_, file);
  if (run_file->inside || options_.allow_outside) return true;
  const std::string& how = run_file->escape;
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

// A relative-motions run's intervals. Every run of a dataset is one sensor
// kind: with position (dx_m, dy_m) or yaw-only, as the first run's log.
bool ManifestParser::LoadMotions(const YAML::Node& node,
                                 const std::string& key,
                                 const std::string& file,
                                 DatasetRun* run) {
  RunFile run_file;
  if (!Resolve(node, key, file, &run_file)) return false;
  const auto cached = motion_logs_.find(run_file.canonical);
  if (cached != motion_logs_.end()) {
    run->motions = dataset_->runs[cached->second].motions;
    return true;
  }
  bool yaw_only = false;
  if (!ReadMotionLog(
          run_file.path, run_file.inside, &run->motions, &yaw_only, error_)) {
    *error_ += " (" + key + " in " + fields_.file() + ")";
    return false;
  }
  if (first_motions_key_.empty()) {
    first_motions_key_ = key;
    dataset_->motions_yaw_only = yaw_only;
  } else if (yaw_only != dataset_->motions_yaw_only) {
    const auto kind = [](bool yaw) {
      return yaw ? "yaw only (no dx_m, dy_m)" : "dx_m, dy_m and yaw";
    };
    return fields_.Fail(key,
                        QuoteForMessage(file) + " measures " + kind(yaw_only) +
                            ", " + first_motions_key_ + " " + kind(!yaw_only) +
                            "; all runs of a dataset are one sensor kind",
                        node["motions"]);
  }
  motion_logs_.emplace(run_file.canonical, dataset_->runs.size());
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

}  // namespace odocal::internal
