// odocal info: loads and validates a dataset and summarises it.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "nlohmann/json.hpp"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/odometry.h"
#include "odocal/version.h"

namespace odocal::apps {
namespace {

struct RunSummary {
  size_t samples = 0;
  double duration_s = 0.0;
  double distance_m = 0.0;
};

RunSummary Summarise(const Dataset& dataset, const DatasetRun& run) {
  RunSummary summary;
  summary.samples = run.encoders.size();
  if (!run.encoders.empty()) {
    summary.duration_s = run.encoders.back().t_s - run.encoders.front().t_s;
  }
  summary.distance_m = OdometryPathLengthM(dataset.robot, run.encoders);
  return summary;
}

nlohmann::json ToJson(const Dataset& dataset) {
  const bool umbmark = dataset.type == ExperimentType::kUmbmark;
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
  nlohmann::json runs = nlohmann::json::array();
  for (const DatasetRun& run : dataset.runs) {
    const RunSummary summary = Summarise(dataset, run);
    nlohmann::json entry;
    entry["id"] = run.id;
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

void PrintSummary(const Dataset& dataset, std::ostream& out) {
  const bool umbmark = dataset.type == ExperimentType::kUmbmark;
  const RobotParams& robot = dataset.robot;
  int cw = 0;
  int ccw = 0;
  for (const DatasetRun& run : dataset.runs) {
    cw += run.direction == Direction::kCw ? 1 : 0;
    ccw += run.direction == Direction::kCcw ? 1 : 0;
  }
  out << "dataset  " << dataset.name << " (" << dataset.format << ", "
      << dataset.source_path << ")\n";
  out << "type     " << ExperimentTypeName(dataset.type);
  if (umbmark) out << ", square side " << dataset.side_m << " m";
  out << "\n";
  out << "robot    D_L " << robot.wheel_diameter_left_m << " m, D_R "
      << robot.wheel_diameter_right_m << " m, wheelbase " << robot.wheelbase_m
      << " m, " << robot.counts_per_rev << " counts/rev";
  if (dataset.counter_bits > 0) {
    out << ", " << dataset.counter_bits << "-bit counters";
  }
  out << "\n";
  out << "runs     " << dataset.runs.size();
  if (umbmark) out << " (" << cw << " cw, " << ccw << " ccw)";
  out << "\n";
  if (dataset.has_truth) {
    out << "truth    E_b " << dataset.truth.e_b << ", E_d " << dataset.truth.e_d
        << ", E_s " << dataset.truth.e_s << " ("
        << DiameterModelName(dataset.truth_model) << " model)\n";
  }
  out << "\n  id                 dir   samples  duration_s  distance_m  end "
         "(x_m, y_m, yaw_rad)\n";
  for (const DatasetRun& run : dataset.runs) {
    const RunSummary summary = Summarise(dataset, run);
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
      "info DATASET [--json=FILE]",
      "Loads and validates a dataset (an odocal dataset directory or an "
      "OptiOdom recording)\nand prints a summary: robot, experiment, and per "
      "run the samples, duration and\nnominal odometry path length. "
      "--json=- writes the JSON to stdout instead.",
      {"json", "allow_outside"},
      {}};
  return spec;
}

}  // namespace

int RunInfo(int argc, char** argv) {
  const CommandSpec& spec = InfoSpec();
  std::string dataset_path;
  int exit_code = kExitOk;
  if (!ParseOneArgument(
          spec, argc, argv, "DATASET", &dataset_path, &exit_code)) {
    return exit_code;
  }
  const std::string& json_path = FLAGS_json;
  std::string error;
  if (FlagWasSet("json") && json_path.empty()) {
    PrintUsageError(spec, "--json: needs a file name");
    return kExitUsage;
  }
  if (!CheckOutputPaths({{"json", json_path}}, {dataset_path}, &error)) {
    PrintUsageError(spec, error);
    return kExitUsage;
  }
  Dataset dataset;
  if (!LoadDataset(dataset_path, LoadOptionsFromFlags(), &dataset, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  if (!json_path.empty() &&
      !WriteFileAtomically(
          json_path,
          ToJson(dataset).dump(
              2, ' ', false, nlohmann::json::error_handler_t::replace) +
              "\n",
          &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (json_path != "-") PrintSummary(dataset, std::cout);
  return kExitOk;
}

}  // namespace odocal::apps
