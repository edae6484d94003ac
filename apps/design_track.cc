// odocal design-track: which UMBmark square side calibrates best for a robot
// and its noise (Monte Carlo per side and method, with the Cramer-Rao bound).
// See docs/track_design.md.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flags.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/methods.h"
#include "odocal/track_design.h"

namespace odocal::apps {
namespace {

bool ParseSides(const std::string& list,
                std::vector<double>* sides,
                std::string* error) {
  sides->clear();
  std::stringstream stream(list);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const double value = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() ||
        !std::isfinite(value) || !(value > 0.0)) {
      *error =
          "--sides_m: expected a comma-separated list of positive "
          "numbers, got \"" +
          item + "\" in \"" + list + "\"";
      return false;
    }
    sides->push_back(value);
  }
  if (sides->empty()) {
    *error = "--sides_m: empty list";
    return false;
  }
  return true;
}

// A progress bar on stderr, drawn only once the study has run for a second.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled)
      : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}

  void Update(int done, int total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - start_ < std::chrono::seconds(1)) return;
    if (shown_ && done != total &&
        now - last_ < std::chrono::milliseconds(200)) {
      return;
    }
    last_ = now;
    shown_ = true;
    constexpr int kWidth = 30;
    const int filled = total > 0 ? kWidth * done / total : kWidth;
    const double elapsed_s =
        std::chrono::duration<double>(now - start_).count();
    std::fprintf(stderr,
                 "\rdesign-track [%s%s] %3d%% %d/%d trials %.0f s",
                 std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(),
                 total > 0 ? 100 * done / total : 100,
                 done,
                 total,
                 elapsed_s);
    std::fflush(stderr);
  }

  void Finish() {
    if (shown_) std::fprintf(stderr, "\n");
  }

 private:
  const bool enabled_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool shown_ = false;
};

// The flags of design-track: DesignOptions fields bind directly, the others
// are parsed into it by ApplyDesignFlags. Not copyable: the flag set holds
// pointers into it.
struct DesignFlags {
  DesignFlags() = default;
  DesignFlags(const DesignFlags&) = delete;
  DesignFlags& operator=(const DesignFlags&) = delete;

  DesignOptions options;
  RobotFlags robot_flags;
  std::string robot_dataset;
  std::string sides = "0.5,1,2,3,4";
  std::string diameter_model = "avg";
  std::string noise = "paper";
  std::string methods;
  std::string json_path;
  std::string report_path;
  bool show_progress = true;
};

void AddDesignFlags(FlagSet* flags, DesignFlags* f) {
  DesignOptions& options = f->options;
  flags->AddString("robot",
                   &f->robot_dataset,
                   "take the nominal robot (and its speed_mps, dt_s) from "
                   "this dataset instead of the robot flags");
  f->robot_flags.robot = &options.robot;
  f->robot_flags.speed_mps = &options.speed_mps;
  f->robot_flags.dt_s = &options.dt_s;
  AddRobotFlags(flags, &f->robot_flags);
  flags->AddString(
      "sides_m", &f->sides, "comma-separated square sides to compare, m");
  flags->AddInt("runs_per_direction",
                &options.runs_per_direction,
                "runs per direction (CW and CCW) of each calibration");
  flags->AddDouble("e_b", &options.errors.e_b, "true E_b = b_actual/b_nominal");
  flags->AddDouble("e_d", &options.errors.e_d, "true E_d = D_R/D_L");
  flags->AddString(
      "diameter_model",
      &f->diameter_model,
      "how the true E_d splits between the wheels: avg|left|right");
  flags->AddString("noise",
                   &f->noise,
                   "final-position std per axis: paper (Table 1) | "
                   "linear:STD_PER_M | table:FILE (CSV side_m,std_m)");
  flags->AddDouble("slip_std",
                   &options.slip_std,
                   "std of the per-sample multiplicative wheel slip");
  flags->AddInt("trials", &options.trials, "Monte Carlo trials per side");
  flags->AddUint64(
      "seed", &options.seed, "seed; the output depends on it, never on --jobs");
  flags->AddString("methods",
                   &f->methods,
                   "comma-separated methods (default: all): umbmark, "
                   "umbmark_y, umbmark_xy, coupled, coupled_y, coupled_xy, "
                   "refined");
  flags->AddDouble("validation_side_m",
                   &options.validation_side_m,
                   "side of the noise-free validation square, m");
  flags->AddInt("jobs", &options.jobs, "worker threads");
  flags->AddString("json",
                   &f->json_path,
                   "write the result (format odocal-design/1) to this file; "
                   "'-': to stdout instead of the table");
  flags->AddString("report",
                   &f->report_path,
                   "write an SVG plot of validation error and RMSE vs side");
  flags->AddBool("progress",
                 &f->show_progress,
                 "progress bar on stderr when the study runs longer than 1 s");
}

// --robot: the nominal robot (and, unless given, speed and dt) of a dataset.
// Returns kExitOk or the exit code, after printing why.
int TakeRobotFromDataset(const FlagSet& flags, DesignFlags* f) {
  for (const char* robot_flag :
       {"wheel_diameter_m", "wheelbase_m", "counts_per_rev"}) {
    if (flags.WasSet(robot_flag)) {
      flags.PrintUsageError(std::string("--robot and --") + robot_flag +
                            " exclude each other");
      return kExitUsage;
    }
  }
  Dataset dataset;
  std::string error;
  if (!LoadDataset(f->robot_dataset, &dataset, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << warning << "\n";
  }
  f->options.robot = dataset.robot;
  if (!flags.WasSet("speed_mps")) f->options.speed_mps = dataset.speed_mps;
  if (!flags.WasSet("dt_s")) f->options.dt_s = dataset.dt_s;
  return kExitOk;
}

// Parses the string flags into f->options and validates them. Returns
// kExitOk or the exit code, after printing why.
int ApplyDesignFlags(const FlagSet& flags, DesignFlags* f) {
  DesignOptions& options = f->options;
  std::string error;
  if (!ParseSides(f->sides, &options.sides_m, &error)) {
    flags.PrintUsageError(error);
    return kExitUsage;
  }
  if (!ParseDiameterModel(f->diameter_model, &options.diameter_model)) {
    flags.PrintUsageError(
        "--diameter_model: expected avg, left or right, got \"" +
        f->diameter_model + "\"");
    return kExitUsage;
  }
  if (flags.WasSet("methods") &&
      !ParseMethodList(f->methods, &options.methods, &error)) {
    flags.PrintUsageError("--methods: " + error);
    return kExitUsage;
  }
  if (!ParseNoiseModel(f->noise, &options.noise, &error)) {
    // A table file that cannot be read or parsed is bad input (exit 3).
    if (f->noise.rfind("table:", 0) == 0) {
      std::cerr << "odocal: " << error << "\n";
      return kExitInput;
    }
    flags.PrintUsageError("--" + error);
    return kExitUsage;
  }
  if (!f->robot_dataset.empty()) {
    const int exit_code = TakeRobotFromDataset(flags, f);
    if (exit_code != kExitOk) return exit_code;
  } else {
    f->robot_flags.ApplyWheelDiameter();
  }
  if (!options.IsValid(&error)) {
    flags.PrintUsageError(error);
    return kExitUsage;
  }
  return kExitOk;
}

// The table (or the JSON, for --json=-) on stdout and the requested files.
int WriteDesignOutputs(const DesignFlags& f, const DesignResult& result) {
  std::string error;
  const std::string json = DesignResultToJson(result, f.options) + "\n";
  if (f.json_path == "-") {
    std::cout << json;
  } else {
    std::cout << FormatDesignTable(result);
    if (!f.json_path.empty() &&
        !WriteFileAtomically(f.json_path, json, &error)) {
      std::cerr << "odocal: " << error << "\n";
      return kExitInput;
    }
  }
  if (!f.report_path.empty() &&
      !WriteFileAtomically(f.report_path, DesignReportSvg(result), &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  return kExitOk;
}

}  // namespace

int RunDesignTrack(int argc, char** argv) {
  FlagSet flags(
      "design-track [flags]",
      "Monte Carlo study of UMBmark calibration on squares of several sides:\n"
      "per side the Cramer-Rao bound of (E_b, E_d) and, per method, the RMSE "
      "and bias of\nE_b and E_d and the error left on a noise-free validation "
      "square driven with the\ncorrected parameters; recommends per method the "
      "side with the smallest one.\nSee docs/track_design.md.");
  DesignFlags f;
  AddDesignFlags(&flags, &f);
  std::vector<std::string> positionals;
  int exit_code = kExitOk;
  if (!flags.ParseOrExit(argc, argv, &positionals, &exit_code)) {
    return exit_code;
  }
  if (!positionals.empty()) {
    flags.PrintUsageError("unexpected argument '" + positionals[0] + "'");
    return kExitUsage;
  }
  exit_code = ApplyDesignFlags(flags, &f);
  if (exit_code != kExitOk) return exit_code;

  ProgressBar bar(f.show_progress);
  DesignResult result;
  std::string error;
  const bool ok =
      DesignTrack(f.options, &result, &error, [&bar](int done, int total) {
        bar.Update(done, total);
      });
  bar.Finish();
  if (!ok) {
    std::cerr << "odocal: design-track: " << error << "\n";
    return kExitEstimation;
  }
  for (const std::string& warning : DesignFailureWarnings(result)) {
    std::cerr << "odocal: " << warning << "\n";
  }
  return WriteDesignOutputs(f, result);
}

}  // namespace odocal::apps
