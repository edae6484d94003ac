// odocal calibrate: estimates E_b and E_d of a dataset with the closed forms
// (and any other method the library offers), prints a comparison table and
// writes the result JSON and a ros2_control parameter file (CONTRACT).
#include <algorithm>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "apps/bag_input.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "gflags/gflags.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/report.h"

DEFINE_string(ros_params,
              "",
              "write a ros2_control diff_drive_controller parameter file "
              "(- = stdout)");
DEFINE_string(ros_method,
              "",
              "method whose parameters --ros_params writes (default: refined "
              "when estimated, else umbmark)");

DEFINE_string(ros_controller_name,
              odocal::RosParamsOptions().controller_name,
              "--ros_params: the controller's name (its key and its entry "
              "under controller_manager)");
DEFINE_string(left_wheel_joints,
              "",
              "--ros_params: comma-separated left wheel joint names "
              "(left_wheel_names)");
DEFINE_string(right_wheel_joints,
              "",
              "--ros_params: comma-separated right wheel joint names "
              "(right_wheel_names)");

namespace odocal::apps {
namespace {

// "a,b" -> {"a", "b"}; "" -> {}.
std::vector<std::string> SplitNames(const std::string& list) {
  std::vector<std::string> names;
  size_t begin = 0;
  while (!list.empty() && begin <= list.size()) {
    const size_t comma = std::min(list.find(',', begin), list.size());
    names.push_back(list.substr(begin, comma - begin));
    begin = comma + 1;
  }
  return names;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    joined += (joined.empty() ? "" : ",") + name;
  }
  return joined;
}

// The parsed command line.
struct CalibrateCommand {
  std::string dataset;
  CalibrationOptions options;
  std::string report_path;
  std::string json_path;
  std::string ros_params_path;
  RosParamsOptions ros;
};

const CommandSpec& CalibrateSpec() {
  static const CommandSpec spec{
      "calibrate DATASET|BAG [flags]",
      "Calibrates E_b (wheelbase) and E_d (wheel diameter ratio) from a "
      "dataset directory\n(dataset.yaml, or an OptiOdom recording) and "
      "prints a table comparing the methods.\nMethods: " +
          JoinNames(KnownMethodNames()) +
          ". An output given as - goes to stdout instead of the table.\nA "
          "ROS bag is read with --config (docs/ros.md); its runs are "
          "printed on stderr first.\nWithout an argument, the bags the "
          "--config lists (bags: [...]) are read.",
      Concat(MethodFlagNames(),
             {"report",
              "json",
              "ros_params",
              "ros_method",
              "ros_controller_name",
              "left_wheel_joints",
              "right_wheel_joints",
              "allow_outside",
              "config"}),
      {}};
  return spec;
}

// Checks the output flags against each other; prints the usage error.
bool ValidateOutputFlags(const CalibrateCommand& command) {
  const CommandSpec& spec = CalibrateSpec();
  const std::vector<OutputPath> outputs = {
      {"json", command.json_path},
      {"ros_params", command.ros_params_path},
      {"report", command.report_path}};
  for (const OutputPath& output : outputs) {
    if (FlagWasSet(output.flag) && output.path.empty()) {
      PrintUsageError(spec, "--" + output.flag + ": empty file name");
      return false;
    }
  }
  std::string error;
  std::vector<std::string> inputs = {command.dataset};
  if (!FLAGS_config.empty()) inputs.push_back(FLAGS_config);
  if (!CheckOutputPaths(outputs, inputs, &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  std::string field;
  if (!command.options.IsValid(&error, &field)) {
    // The refinement's errors start with their option's name already.
    const bool named = field != "methods" && field != "ros_method";
    PrintUsageError(spec, "--" + (named ? error : field + ": " + error));
    return false;
  }
  // Without --ros_method the default must be among explicit --methods.
  if (!command.ros_params_path.empty() && command.options.ros_method.empty() &&
      DefaultRosMethod(command.options.methods).empty()) {
    PrintUsageError(spec,
                    "--ros_params: the default method (refined, else "
                    "umbmark) is not among --methods; give --ros_method");
    return false;
  }
  return true;
}

// Parses and validates the flags; returns false with 'exit_code' set when
// the command must stop (--help or a usage error).
bool ParseCalibrateCommand(int argc,
                           char** argv,
                           CalibrateCommand* command,
                           int* exit_code) {
  const CommandSpec& spec = CalibrateSpec();
  std::vector<std::string> positionals;
  *exit_code = kExitOk;
  if (!ParseCommandLine(spec, argc, argv, &positionals, exit_code)) {
    return false;
  }
  *exit_code = kExitUsage;
  if (positionals.empty() && FLAGS_config.empty()) {
    PrintUsageError(spec,
                    "a DATASET directory (or a BAG with --config, or "
                    "--config listing bags) is required");
    return false;
  }
  if (positionals.size() > 1) {
    PrintUsageError(spec, "unexpected argument '" + positionals[1] + "'");
    return false;
  }
  // Without a positional the config's bags are the input (InputLoader).
  command->dataset = positionals.empty() ? FLAGS_config : positionals[0];
  command->report_path = FLAGS_report;
  command->json_path = FLAGS_json;
  command->ros_params_path = FLAGS_ros_params;
  std::string error;
  if (!ApplyMethodFlags(&command->options, &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  if (FlagWasSet("ros_method")) {
    if (command->ros_params_path.empty()) {
      PrintUsageError(spec, "--ros_method needs --ros_params");
      return false;
    }
    command->options.ros_method = FLAGS_ros_method;
  }
  command->ros.controller_name = FLAGS_ros_controller_name;
  command->ros.left_wheel_names = SplitNames(FLAGS_left_wheel_joints);
  command->ros.right_wheel_names = SplitNames(FLAGS_right_wheel_joints);
  if (!command->ros.IsValid(&error)) {
    PrintUsageError(spec, "--ros_controller_name / --*_wheel_joints: " + error);
    return false;
  }
  if (!ValidateOutputFlags(*command)) return false;
  *exit_code = kExitOk;
  return true;
}

// Writes the requested files (all or none) and prints the table.
int WriteOutputs(const CalibrateCommand& command,
                 const Dataset& dataset,
                 const CalibrationResult& result) {
  std::vector<FileContent> outputs;
  if (!command.json_path.empty()) {
    outputs.push_back({command.json_path, ResultToJson(result) + "\n"});
  }
  if (!command.ros_params_path.empty()) {
    if (result.ros_method.empty() ||
        result.Find(result.ros_method) == nullptr) {
      std::cerr << "odocal: --ros_params: no estimate of the default method "
                   "(refined, else umbmark); give --ros_method\n";
      return kExitUsage;
    }
    std::string warning, yaml, ros_error;
    if (!RosParamsYaml(result,
                       result.ros_method,
                       command.ros,
                       &yaml,
                       &warning,
                       &ros_error)) {
      std::cerr << "odocal: --ros_params: " << PrintableText(ros_error) << "\n";
      return kExitUsage;
    }
    outputs.push_back({command.ros_params_path, std::move(yaml)});
    if (!warning.empty())
      std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  std::string error;
  if (!command.report_path.empty()) {
    std::string svg;
    if (!RenderCalibrationReportSvg(dataset, result, &svg, &error)) {
      std::cerr << "odocal: --report: " << PrintableText(error) << "\n";
      return kExitInput;
    }
    outputs.push_back({command.report_path, std::move(svg)});
  }
  if (!WriteFilesAtomically(outputs, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (!command.report_path.empty() && command.report_path != "-") {
    std::cerr << "odocal: wrote " << command.report_path << "\n";
  }
  const bool to_stdout = command.json_path == "-" ||
                         command.ros_params_path == "-" ||
                         command.report_path == "-";
  if (!to_stdout) std::cout << FormatResultTable(result);
  if (!command.json_path.empty() && command.json_path != "-") {
    std::cerr << "odocal: wrote " << command.json_path << "\n";
  }
  if (!command.ros_params_path.empty() && command.ros_params_path != "-") {
    std::cerr << "odocal: wrote " << command.ros_params_path << " ("
              << result.ros_method << ")\n";
  }
  return kExitOk;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  CalibrateCommand command;
  int exit_code = kExitOk;
  if (!ParseCalibrateCommand(argc, argv, &command, &exit_code)) {
    return exit_code;
  }
  InputLoader inputs;
  if (!inputs.Init(LoadOptionsFromFlags())) return kExitInput;
  inputs.ApplySkidSteer(&command.options);
  Dataset dataset;
  ImportReport segmentation;
  std::string error;
  if (!inputs.Load(command.dataset, &dataset, &segmentation, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (!segmentation.runs.empty()) {
    std::cerr << FormatImportReport(segmentation);
  }
  std::cerr << "odocal: loaded " << dataset.runs.size() << " runs from "
            << command.dataset << "\n";
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  CalibrationResult result;
  const bool calibrated = Calibrate(dataset, command.options, &result, &error);
  for (const std::string& warning : result.warnings) {  // Plausibility.
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  if (!calibrated || !result.IsUsable(&error)) {
    std::cerr << "odocal: estimation failed: " << PrintableText(error) << "\n";
    return kExitEstimation;
  }
  return WriteOutputs(command, dataset, result);
}

}  // namespace odocal::apps
