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

#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "gflags/gflags.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/input.h"
#include "odocal/methods.h"
#include "odocal/track_design.h"

namespace {
const odocal::DesignOptions kDesignDefaults;
}  // namespace

DEFINE_string(robot,
              "",
              "take the nominal robot (and its speed_mps, dt_s) from this "
              "dataset instead of the robot flags");
DEFINE_string(sides_m,
              "0.5,1,2,3,4",
              "comma-separated square sides to compare, m (at most 100, "
              "each <= 1000)");
DEFINE_string(noise,
              "paper",
              "final-position std per axis: paper (Table 1) | "
              "linear:STD_PER_M | table:FILE (CSV side_m,std_m)");
DEFINE_int32(trials,
             kDesignDefaults.trials,
             "Monte Carlo trials per side (<= 1000000; trials x sides <= "
             "10000000)");
DEFINE_double(validation_side_m,
              kDesignDefaults.validation_side_m,
              "side of the noise-free validation square, m (<= 1000)");

namespace odocal::apps {
namespace {

constexpr int kMaxSides = 100;
constexpr int64_t kMaxTrials = 1000000;
constexpr int64_t kMaxTotalTrials = 10000000;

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
        !std::isfinite(value) || !(value > 0.0) || value > kMaxSideM) {
      *error =
          "--sides_m: expected a comma-separated list of numbers in (0, "
          "1000], got \"" +
          item + "\" in \"" + list + "\"";
      return false;
    }
    if (sides->size() == kMaxSides) {
      *error = "--sides_m: at most " + std::to_string(kMaxSides) + " sides";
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

// A progress bar on stderr.
class ProgressBar {
 public:
  // 'delayed': drawn only once the study has run for a second.
  ProgressBar(bool enabled, bool delayed)
      : enabled_(enabled),
        delayed_(delayed),
        start_(std::chrono::steady_clock::now()) {}

  void Update(int done, int total) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (delayed_ && now - start_ < std::chrono::seconds(1)) return;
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
  const bool delayed_;
  const std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool shown_ = false;
};

const CommandSpec& DesignSpec() {
  static const CommandSpec spec{
      "design-track [flags]",
      "Monte Carlo study of UMBmark calibration on squares of several sides:\n"
      "per side the Cramer-Rao bound of (E_b, E_d) and, per method, the RMSE "
      "and bias of\nE_b and E_d and the error left on a noise-free validation "
      "square driven with the\ncorrected parameters; recommends per method "
      "the side with the smallest one.\n--json=- writes the JSON to stdout "
      "instead of the table. See docs/track_design.md.",
      Concat(Concat({"robot"}, RobotFlagNames()),
             {"sides_m",
              "runs_per_direction",
              "e_b",
              "e_d",
              "diameter_model",
              "noise",
              "slip_std",
              "trials",
              "seed",
              "methods",
              "validation_side_m",
              "jobs",
              "json",
              "report",
              "progress"}),
      {{"e_b", FormatDouble(kDesignDefaults.errors.e_b)},
       {"e_d", FormatDouble(kDesignDefaults.errors.e_d)}}};
  return spec;
}

// --robot: the nominal robot (and, unless given, speed and dt) of a dataset.
// Returns kExitOk or the exit code, after printing why.
int TakeRobotFromDataset(DesignOptions* options) {
  for (const char* robot_flag :
       {"wheel_diameter_m", "wheelbase_m", "counts_per_rev"}) {
    if (FlagWasSet(robot_flag)) {
      PrintUsageError(
          DesignSpec(),
          std::string("--robot and --") + robot_flag + " exclude each other");
      return kExitUsage;
    }
  }
  // The one detector and loader (odocal/input.h): a bag gets its reason.
  InputOptions input;
  input.config_hint =
      "import it first ('odocal import BAG --config=FILE --out=DIR')";
  Dataset dataset;
  std::string error;
  if (!LoadInput(FLAGS_robot, input, &dataset, nullptr, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  options->robot = dataset.robot;
  if (!FlagWasSet("speed_mps")) options->speed_mps = dataset.speed_mps;
  if (!FlagWasSet("dt_s")) options->dt_s = dataset.dt_s;
  return kExitOk;
}

// The count and size flags against their bounds, before any allocation.
bool CheckDesignBounds(const DesignOptions& options, std::string* error) {
  if (!CheckCount("trials", FLAGS_trials, kMaxTrials, error) ||
      !CheckCount("runs_per_direction",
                  FLAGS_runs_per_direction,
                  kMaxRunsPerDirection,
                  error)) {
    return false;
  }
  const int64_t total = static_cast<int64_t>(FLAGS_trials) *
                        static_cast<int64_t>(options.sides_m.size());
  if (total > kMaxTotalTrials) {
    *error = "--trials x --sides_m: " + std::to_string(total) +
             " trials, at most " + std::to_string(kMaxTotalTrials);
    return false;
  }
  if (!(FLAGS_validation_side_m <= kMaxSideM)) {
    *error = "--validation_side_m: at most 1000 m";
    return false;
  }
  return true;
}

// Fills 'options' from the flags and validates them. Returns kExitOk or
// the exit code, after printing why.
int DesignFromFlags(DesignOptions* options) {
  const CommandSpec& spec = DesignSpec();
  std::string error;
  const auto usage_error = [&spec](const std::string& message) {
    PrintUsageError(spec, message);
    return kExitUsage;
  };
  if (!ParseSides(FLAGS_sides_m, &options->sides_m, &error) ||
      !CheckDesignBounds(*options, &error)) {
    return usage_error(error);
  }
  options->jobs = FLAGS_jobs;
  if (!ResolveJobs(&options->jobs, &error)) return usage_error(error);
  if (!ParseDiameterModel(FLAGS_diameter_model, &options->diameter_model)) {
    return usage_error("--diameter_model: expected avg, left or right, got \"" +
                       FLAGS_diameter_model + "\"");
  }
  if (FlagWasSet("methods") &&
      !ParseMethodList(FLAGS_methods, &options->methods, &error)) {
    return usage_error("--methods: " + error);
  }
  if (!CheckOutputPaths({{"json", FLAGS_json}, {"report", FLAGS_report}},
                        FLAGS_robot.empty()
                            ? std::vector<std::string>{}
                            : std::vector<std::string>{FLAGS_robot},
                        &error)) {
    return usage_error(error);
  }
  options->runs_per_direction = FLAGS_runs_per_direction;
  options->errors.e_b = FLAGS_e_b;
  options->errors.e_d = FLAGS_e_d;
  options->slip_std = FLAGS_slip_std;
  options->trials = FLAGS_trials;
  options->seed = FLAGS_seed;
  options->validation_side_m = FLAGS_validation_side_m;
  if (!ParseNoiseModel(FLAGS_noise, &options->noise, &error)) {
    // A table file that cannot be read or parsed is bad input (exit 3).
    if (FLAGS_noise.rfind("table:", 0) == 0) {
      std::cerr << "odocal: " << PrintableText(error) << "\n";
      return kExitInput;
    }
    return usage_error("--" + error);
  }
  ApplyRobotFlags(&options->robot, &options->speed_mps, &options->dt_s);
  if (!FLAGS_robot.empty()) {
    const int exit_code = TakeRobotFromDataset(options);
    if (exit_code != kExitOk) return exit_code;
  }
  if (!options->IsValid(&error)) return usage_error(error);
  return kExitOk;
}

// The table (or the JSON, for --json=-) on stdout and the requested files,
// all or nothing.
int WriteDesignOutputs(const DesignOptions& options,
                       const DesignResult& result) {
  std::vector<FileContent> outputs;
  if (!FLAGS_json.empty()) {
    outputs.push_back({FLAGS_json, DesignResultToJson(result, options) + "\n"});
  }
  if (!FLAGS_report.empty()) {
    outputs.push_back({FLAGS_report, DesignReportSvg(result)});
  }
  std::string error;
  if (!WriteFilesAtomically(outputs, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (FLAGS_json != "-" && FLAGS_report != "-") {
    std::cout << FormatDesignTable(result);
  }
  return kExitOk;
}

}  // namespace

int RunDesignTrack(int argc, char** argv) {
  const CommandSpec& spec = DesignSpec();
  int exit_code = kExitOk;
  if (!ParseFlagsOnly(spec, argc, argv, &exit_code)) return exit_code;
  DesignOptions options;
  exit_code = DesignFromFlags(&options);
  if (exit_code != kExitOk) return exit_code;

  ProgressBar bar(ShowProgress(), /*delayed=*/!FlagWasSet("progress"));
  DesignResult result;
  std::string error;
  const bool ok =
      DesignTrack(options, &result, &error, [&bar](int done, int total) {
        bar.Update(done, total);
      });
  bar.Finish();
  if (!ok) {
    std::cerr << "odocal: design-track: " << PrintableText(error) << "\n";
    return kExitEstimation;
  }
  for (const std::string& warning : DesignFailureWarnings(result)) {
    std::cerr << "odocal: " << PrintableText(warning) << "\n";
  }
  if (result.recommended.empty()) {
    // No method succeeded in any trial of any side: nothing to recommend.
    std::cerr << "odocal: design-track: no method succeeded at any side\n";
    return kExitEstimation;
  }
  return WriteDesignOutputs(options, result);
}

}  // namespace odocal::apps
