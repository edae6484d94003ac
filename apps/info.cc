// odocal info: loads and validates an input (LoadInput: a dataset, an
// OptiOdom recording or a bag) and prints the library's summary of it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "apps/bag_input.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "nlohmann/json.hpp"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/ros_import.h"
#include "odocal/version.h"

namespace odocal::apps {
namespace {

nlohmann::json ToJson(const Dataset& dataset, const DatasetSummary& summaries) {
  const bool umbmark = dataset.type == ExperimentType::kUmbmark;
  const bool motions = dataset.type == ExperimentType::kRelativeMotions;
  nlohmann::json json;
  json["format"] = dataset.format;
  json["odocal_version"] = kVersion;
  json["name"] = dataset.name;
  json["type"] = ExperimentTypeName(dataset.type);
  json["robot"] = {
      {"wheel_diameter_left_m", dataset.robot.wheel_diameter_left_m},
      {"wheel_diameter_right_m", dataset.robot.wheel_diameter_right_m},
      {"wheelbase_m", dataset.robot.wheelbase_m},
      {"counts_per_rev", dataset.robot.counts_per_rev}};
  if (dataset.counter_bits > 0) json["counter_bits"] = dataset.counter_bits;
  if (umbmark) json["side_m"] = dataset.side_m;
  json["runs_total"] = dataset.runs.size();
  if (motions) json["motions_yaw_only"] = dataset.motions_yaw_only;
  nlohmann::json runs = nlohmann::json::array();
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    const DatasetRun& run = dataset.runs[i];
    const RunSummary& summary = summaries.runs[i];
    nlohmann::json entry;
    entry["id"] = run.id;
    if (motions) {
      entry["intervals"] = summary.samples;
      entry["duration_s"] = summary.duration_s;
      entry["distance_m"] = summary.distance_m;
      entry["turn_rad"] = summary.turn_rad;
      if (!dataset.motions_yaw_only) {
        entry["sensor_distance_m"] = summary.sensor_distance_m;
      }
      entry["sensor_turn_rad"] = summary.sensor_turn_rad;
      runs.push_back(entry);
      continue;
    }
    if (umbmark || run.direction != Direction::kNone) {
      entry["direction"] = DirectionName(run.direction);
    }
    entry["samples"] = summary.samples;
    entry["duration_s"] = summary.duration_s;
    entry["distance_m"] = summary.distance_m;
    entry["encoders_commanded"] = run.encoders_commanded;
    entry["ground_truth_samples"] = run.ground_truth.size();
    if (run.has_end) {
      entry["end"] = {{"x_m", run.end.x_m}, {"y_m", run.end.y_m}};
      if (run.has_end_yaw) entry["end"]["yaw_rad"] = run.end.yaw_rad;
    }
    runs.push_back(entry);
  }
  json["runs"] = runs;
  if (dataset.has_truth) {
    json["truth"] = {
        {"E_b", dataset.truth.e_b},
        {"E_d", dataset.truth.e_d},
        {"E_s", dataset.truth.e_s},
        {"diameter_model", DiameterModelName(dataset.truth_model)}};
    if (dataset.has_truth_sensor_mount) {
      json["truth"]["sensor_mount"] = {
          {"x_m", dataset.truth_sensor_mount.x_m},
          {"y_m", dataset.truth_sensor_mount.y_m},
          {"yaw_rad", dataset.truth_sensor_mount.yaw_rad}};
    }
    if (dataset.has_truth_gyro_bias) {
      json["truth"]["gyro_bias_rad_s"] = dataset.truth_gyro_bias_rad_s;
    }
  }
  return json;
}

std::string Fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof(text), "%.*f", decimals, value);
  return text;
}

// Right-aligns 'text' in 'width' characters.
std::string Pad(const std::string& text, size_t width) {
  return text.size() >= width ? text
                              : std::string(width - text.size(), ' ') + text;
}
std::string Pad(size_t value, size_t width) {
  return Pad(std::to_string(value), width);
}

// The per-run table of a relative-motions dataset: the intervals, their
// total time, the nominal wheel travel and turn, the sensor's.
void PrintMotionRuns(const Dataset& dataset,
                     const DatasetSummary& summaries,
                     std::ostream& out) {
  out << "\n  id                 intervals  duration_s  distance_m    turn_rad"
         "  sensor_distance_m  sensor_turn_rad\n";
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    const DatasetRun& run = dataset.runs[i];
    const RunSummary& summary = summaries.runs[i];
    std::string id = run.id;
    if (id.size() < 18) id += std::string(18 - id.size(), ' ');
    out << "  " << id << " " << Pad(summary.samples, 9) << "  "
        << Pad(Fixed(summary.duration_s, 3), 10) << "  "
        << Pad(Fixed(summary.distance_m, 4), 10) << "  "
        << Pad(Fixed(summary.turn_rad, 4), 10) << "  "
        << Pad(dataset.motions_yaw_only ? "-"
                                        : Fixed(summary.sensor_distance_m, 4),
               17)
        << "  " << Pad(Fixed(summary.sensor_turn_rad, 4), 15) << "\n";
  }
}

void PrintSummary(const Dataset& dataset,
                  const DatasetSummary& summaries,
                  std::ostream& out) {
  const bool umbmark = dataset.type == ExperimentType::kUmbmark;
  const RobotParams& robot = dataset.robot;
  out << "dataset  " << dataset.name << " (" << dataset.format << ", "
      << dataset.source_path << ")\n";
  const bool motions = dataset.type == ExperimentType::kRelativeMotions;
  out << "type     " << ExperimentTypeName(dataset.type);
  if (umbmark) out << ", square side " << dataset.side_m << " m";
  if (motions) {
    out << (dataset.motions_yaw_only
                ? ", yaw only (a gyro: no dx_m, dy_m)"
                : ", sensor motions with position (dx_m, dy_m, dyaw_rad)");
  }
  out << "\n";
  out << "robot    D_L " << robot.wheel_diameter_left_m << " m, D_R "
      << robot.wheel_diameter_right_m << " m, wheelbase " << robot.wheelbase_m
      << " m, ";
  if (motions) {
    out << "wheel rotations in rad";
  } else {
    out << robot.counts_per_rev << " counts/rev";
  }
  if (dataset.counter_bits > 0) {
    out << ", " << dataset.counter_bits << "-bit counters";
  }
  out << "\n";
  out << "runs     " << dataset.runs.size();
  if (umbmark) {
    out << " (" << summaries.num_cw << " cw, " << summaries.num_ccw << " ccw)";
  }
  out << "\n";
  if (dataset.has_truth) {
    out << "truth    E_b " << dataset.truth.e_b << ", E_d " << dataset.truth.e_d
        << ", E_s " << dataset.truth.e_s << " ("
        << DiameterModelName(dataset.truth_model) << " model)";
    if (dataset.has_truth_sensor_mount) {
      const Pose2& mount = dataset.truth_sensor_mount;
      out << ", sensor mount (" << mount.x_m << " m, " << mount.y_m << " m, "
          << mount.yaw_rad << " rad)";
    }
    if (dataset.has_truth_gyro_bias) {
      out << ", gyro bias " << dataset.truth_gyro_bias_rad_s << " rad/s";
    }
    out << "\n";
  }
  if (motions) {
    PrintMotionRuns(dataset, summaries, out);
    return;
  }
  out << "\n  id                 dir   samples  duration_s  distance_m  end "
         "(x_m, y_m, yaw_rad)\n";
  for (size_t i = 0; i < dataset.runs.size(); ++i) {
    const DatasetRun& run = dataset.runs[i];
    const RunSummary& summary = summaries.runs[i];
    std::string id = run.id;
    if (id.size() < 18) id += std::string(18 - id.size(), ' ');
    std::string direction =
        run.direction == Direction::kNone ? "-" : DirectionName(run.direction);
    direction += std::string(4 - direction.size(), ' ');
    out << "  " << id << " " << direction << " " << Pad(summary.samples, 8)
        << "  " << Pad(Fixed(summary.duration_s, 3), 10) << "  "
        << Pad(Fixed(summary.distance_m, 4), 10);
    if (run.has_end) {
      out << "  (" << Fixed(run.end.x_m, 4) << ", " << Fixed(run.end.y_m, 4);
      if (run.has_end_yaw) out << ", " << Fixed(run.end.yaw_rad, 4);
      out << ")";
    }
    if (run.encoders_commanded) out << "  [commanded counts]";
    out << "\n";
  }
}

const CommandSpec& InfoSpec() {
  static const CommandSpec spec{
      "info DATASET|BAG [--json=FILE] [--config=FILE]",
      "Loads and validates a dataset (an odocal dataset directory or an "
      "OptiOdom recording)\nand prints a summary: robot, experiment, and per "
      "run the samples, duration and\nnominal odometry path length (relative "
      "motions: the intervals, their total time,\nthe nominal wheels' travel "
      "and turn and the sensor's). "
      "--json=- writes the JSON to stdout instead.\nA ROS bag is read with "
      "--config (docs/ros.md) as calibrate reads it; its runs are\nprinted "
      "on stderr first. Without an argument, the bags the --config lists\n"
      "(bags: [...]) are read.",
      {"json", "allow_outside", "config"},
      {}};
  return spec;
}

// Parses the flags into the input and the JSON path; false with
// 'exit_code' set when the command must stop (--help or a usage error).
bool ParseInfoCommand(int argc,
                      char** argv,
                      std::string* input,
                      int* exit_code) {
  const CommandSpec& spec = InfoSpec();
  std::vector<std::string> positionals;
  *exit_code = kExitOk;
  if (!ParseCommandLine(spec, argc, argv, &positionals, exit_code)) {
    return false;
  }
  *exit_code = kExitUsage;
  if (positionals.empty() && FLAGS_config.empty()) {
    PrintUsageError(spec, "DATASET is required");
    return false;
  }
  if (positionals.size() > 1) {
    PrintUsageError(spec, "unexpected argument '" + positionals[1] + "'");
    return false;
  }
  // Without a positional the config's bags are the input (InputLoader).
  *input = positionals.empty() ? FLAGS_config : positionals[0];
  if (FlagWasSet("json") && FLAGS_json.empty()) {
    PrintUsageError(spec, "--json: needs a file name");
    return false;
  }
  std::vector<std::string> inputs = {*input};
  if (!FLAGS_config.empty()) inputs.push_back(FLAGS_config);
  std::string error;
  if (!CheckOutputPaths({{"json", FLAGS_json}}, inputs, &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  *exit_code = kExitOk;
  return true;
}

}  // namespace

int RunInfo(int argc, char** argv) {
  std::string input;
  int exit_code = kExitOk;
  if (!ParseInfoCommand(argc, argv, &input, &exit_code)) return exit_code;
  // The one detector and loader of every command (odocal/input.h).
  InputLoader inputs;
  if (!inputs.Init(LoadOptionsFromFlags())) return kExitInput;
  Dataset dataset;
  ImportReport segmentation;
  std::string error;
  if (!inputs.Load(input, &dataset, &segmentation, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (!segmentation.runs.empty()) {
    std::cerr << FormatImportReport(segmentation);
  }
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  const DatasetSummary summary = SummariseDataset(dataset);
  const std::string& json_path = FLAGS_json;
  if (!json_path.empty() &&
      !WriteFileAtomically(
          json_path,
          ToJson(dataset, summary)
                  .dump(
                      2, ' ', false, nlohmann::json::error_handler_t::replace) +
              "\n",
          &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (json_path != "-") PrintSummary(dataset, summary, std::cout);
  return kExitOk;
}

}  // namespace odocal::apps
