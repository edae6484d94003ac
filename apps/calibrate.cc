// odocal calibrate: estimates E_b and E_d of a dataset with the closed forms
// (and any other method the library offers), prints a comparison table and
// writes the result JSON and a ros2_control parameter file (CONTRACT).
#include <iostream>
#include <string>
#include <vector>

#include "apps/calibration_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flags.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/report.h"

namespace odocal::apps {
namespace {

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) {
    joined += (joined.empty() ? "" : ",") + name;
  }
  return joined;
}

}  // namespace

int RunCalibrate(int argc, char** argv) {
  MethodFlags method_flags;
  std::string report_path;
  std::string json_path;
  std::string ros_params_path;
  std::string ros_method;
  FlagSet flags(
      "calibrate DATASET [flags]",
      "Calibrates E_b (wheelbase) and E_d (wheel diameter ratio) from a "
      "dataset directory\n(dataset.yaml, or an OptiOdom recording) and prints "
      "a table comparing the methods.\nMethods: " +
          JoinNames(KnownMethodNames()) + ".");
  AddMethodFlags(&flags, &method_flags);
  flags.AddString("report",
                  &report_path,
                  "write an SVG report (paths, return-error scatter before "
                  "and after correction, methods table) to this file");
  flags.AddString("json",
                  &json_path,
                  "write the result JSON (odocal-result/1) to this file");
  flags.AddString("ros_params",
                  &ros_params_path,
                  "write a ros2_control diff_drive_controller parameter file");
  flags.AddString("ros_method",
                  &ros_method,
                  "method whose parameters --ros_params writes (default: "
                  "refined when estimated, else umbmark)");
  std::vector<std::string> positionals;
  int exit_code = kExitOk;
  if (!flags.ParseOrExit(argc, argv, &positionals, &exit_code)) {
    return exit_code;
  }
  if (positionals.empty()) {
    flags.PrintUsageError("a DATASET directory is required");
    return kExitUsage;
  }
  if (positionals.size() > 1) {
    flags.PrintUsageError("unexpected argument '" + positionals[1] + "'");
    return kExitUsage;
  }

  CalibrationOptions options;
  std::string error;
  if (!ApplyMethodFlags(flags, method_flags, &options, &error)) {
    flags.PrintUsageError(error);
    return kExitUsage;
  }
  if (flags.WasSet("ros_method")) {
    if (ros_params_path.empty()) {
      flags.PrintUsageError("--ros_method needs --ros_params");
      return kExitUsage;
    }
    options.ros_method = ros_method;
  }
  if (flags.WasSet("report") && report_path.empty()) {
    flags.PrintUsageError("--report: empty file name");
    return kExitUsage;
  }
  if (flags.WasSet("json") && json_path.empty()) {
    flags.PrintUsageError("--json: empty file name");
    return kExitUsage;
  }
  if (flags.WasSet("ros_params") && ros_params_path.empty()) {
    flags.PrintUsageError("--ros_params: empty file name");
    return kExitUsage;
  }
  if (!options.IsValid(&error)) {
    flags.PrintUsageError("--ros_method: " + error);
    return kExitUsage;
  }
  // Without --ros_method the default must be among explicit --methods.
  if (!ros_params_path.empty() && options.ros_method.empty() &&
      !options.methods.empty()) {
    bool has_default = false;
    for (const std::string& method : options.methods) {
      has_default |= method == "refined" || method == "umbmark";
    }
    if (!has_default) {
      flags.PrintUsageError(
          "--ros_params: the default method (refined, else umbmark) is not "
          "among --methods; give --ros_method");
      return kExitUsage;
    }
  }

  Dataset dataset;
  if (!LoadDataset(positionals[0], &dataset, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  std::cerr << "odocal: loaded " << dataset.runs.size() << " runs from "
            << positionals[0] << "\n";
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << warning << "\n";
  }

  CalibrationResult result;
  if (!Calibrate(dataset, options, &result, &error) ||
      !result.IsUsable(&error)) {
    std::cerr << "odocal: estimation failed: " << error << "\n";
    return kExitEstimation;
  }

  std::string ros_yaml;
  if (!ros_params_path.empty()) {
    if (result.ros_method.empty() ||
        result.Find(result.ros_method) == nullptr) {
      std::cerr << "odocal: --ros_params: no estimate of the default method "
                   "(refined, else umbmark); give --ros_method\n";
      return kExitUsage;
    }
    std::string warning;
    ros_yaml = RosParamsYaml(result, result.ros_method, &warning);
    if (!warning.empty()) std::cerr << "odocal: warning: " << warning << "\n";
  }

  // Outputs only after every estimate succeeded, and all files or none.
  std::vector<FileContent> outputs;
  if (!json_path.empty()) {
    outputs.push_back({json_path, ResultToJson(result) + "\n"});
  }
  if (!ros_params_path.empty()) outputs.push_back({ros_params_path, ros_yaml});
  if (!report_path.empty()) {
    std::string svg;
    if (!RenderCalibrationReportSvg(dataset, result, &svg, &error)) {
      std::cerr << "odocal: --report: " << error << "\n";
      return kExitInput;
    }
    outputs.push_back({report_path, std::move(svg)});
  }
  if (!WriteFilesAtomically(outputs, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  if (!report_path.empty()) {
    std::cerr << "odocal: wrote " << report_path << "\n";
  }
  std::cout << FormatResultTable(result);
  if (!json_path.empty()) {
    std::cerr << "odocal: wrote " << json_path << "\n";
  }
  if (!ros_params_path.empty()) {
    std::cerr << "odocal: wrote " << ros_params_path << " ("
              << result.ros_method << ")\n";
  }
  return kExitOk;
}

}  // namespace odocal::apps
