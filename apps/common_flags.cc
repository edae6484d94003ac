#include "apps/common_flags.h"

#include <unistd.h>

#include <limits>
#include <string>
#include <thread>

#include "apps/command_flags.h"
#include "glog/logging.h"
#include "odocal/refinement.h"
#include "odocal/refinement_options.h"
#include "odocal/simulation.h"

namespace {

const odocal::RefinementOptions kRefinement;
const odocal::SimulationOptions kSimulation;

const char* RefinementHelp(const char* name) {
  for (const odocal::RefinementOptionInfo& info :
       odocal::RefinementOptionTable()) {
    if (std::string(name) == info.name) return info.help;
  }
  return "";
}

}  // namespace

DEFINE_int32(jobs, 1, "worker threads (0 = one per hardware thread; <= 256)");
DEFINE_string(methods,
              "",
              "comma-separated methods to run (empty: all that apply)");
// The refinement flags: names, help and parsing from the library's table
// (refinement_options.h); the defaults are the library's.
DEFINE_string(loss,
              odocal::LossTypeName(kRefinement.loss),
              RefinementHelp("loss"));
DEFINE_double(loss_scale_m,
              kRefinement.loss_scale_m,
              RefinementHelp("loss_scale_m"));
DEFINE_int32(max_iterations,
             kRefinement.max_iterations,
             RefinementHelp("max_iterations"));
DEFINE_string(start,
              odocal::StartStrategyName(kRefinement.start_strategy),
              RefinementHelp("start"));
DEFINE_double(e_b_min, kRefinement.box.e_b_min, RefinementHelp("e_b_min"));
DEFINE_double(e_b_max, kRefinement.box.e_b_max, RefinementHelp("e_b_max"));
DEFINE_double(e_d_min, kRefinement.box.e_d_min, RefinementHelp("e_d_min"));
DEFINE_double(e_d_max, kRefinement.box.e_d_max, RefinementHelp("e_d_max"));
DEFINE_double(e_s_min, kRefinement.box.e_s_min, RefinementHelp("e_s_min"));
DEFINE_double(e_s_max, kRefinement.box.e_s_max, RefinementHelp("e_s_max"));
// 0 stands for the library default, one segment per run (rest to rest).
DEFINE_double(segment_distance_m, 0.0, RefinementHelp("segment_distance_m"));
DEFINE_bool(estimate_sensor_mount,
            kRefinement.estimate_sensor_mount,
            RefinementHelp("estimate_sensor_mount"));
DEFINE_double(max_clock_offset_s,
              kRefinement.max_clock_offset_s,
              RefinementHelp("max_clock_offset_s"));
DEFINE_bool(allow_outside,
            odocal::LoadOptions().allow_outside,
            "read run files that dataset.yaml names outside the dataset "
            "directory (refused by default)");
DEFINE_double(segment_turn_rad, 0.0, RefinementHelp("segment_turn_rad"));
// The robot flags default to the seed paper's robot, by name: the library's
// RobotParams has no default robot.
const odocal::RobotParams kPaperRobot = odocal::PaperRobot();
DEFINE_double(wheel_diameter_m,
              kPaperRobot.wheel_diameter_left_m,
              "nominal wheel diameter (both wheels), m (default: the seed "
              "paper's robot)");
DEFINE_double(wheelbase_m,
              kPaperRobot.wheelbase_m,
              "nominal wheelbase, m (default: the seed paper's robot)");
DEFINE_double(counts_per_rev,
              kPaperRobot.counts_per_rev,
              "encoder counts per wheel revolution (may be fractional; "
              "default: the seed paper's robot)");
DEFINE_double(speed_mps, kSimulation.speed_mps, "wheel speed, m/s");
DEFINE_double(dt_s, kSimulation.dt_s, "sample period, s");
DEFINE_double(e_b, kSimulation.errors.e_b, "true E_b = b_actual/b_nominal");
DEFINE_double(e_d, kSimulation.errors.e_d, "true E_d = D_R/D_L");
DEFINE_string(diameter_model,
              "avg",
              "how the true E_d splits between the wheels: avg|left|right");
DEFINE_int32(runs_per_direction,
             kSimulation.runs_per_direction,
             "runs per direction (CW, then CCW; <= 1000)");
DEFINE_double(slip_std,
              kSimulation.slip_std,
              "std of the per-sample multiplicative wheel slip");
DEFINE_uint64(seed, kSimulation.seed, "seed of the std::mt19937_64");
DEFINE_string(json, "", "write the result JSON to this file (- = stdout)");
DEFINE_string(report, "", "write an SVG report to this file (- = stdout)");
DEFINE_bool(progress,
            false,
            "progress on stderr (default: only when stderr is a terminal)");

namespace odocal::apps {

odocal::LoadOptions LoadOptionsFromFlags() {
  odocal::LoadOptions options;
  options.allow_outside = FLAGS_allow_outside;
  return options;
}

std::vector<std::string> MethodFlagNames() {
  std::vector<std::string> names = {"methods"};
  const std::vector<std::string>& refinement = RefinementOptionNames();
  names.insert(names.end(), refinement.begin(), refinement.end());
  names.push_back("v");
  return names;
}

std::vector<std::string> RobotFlagNames() {
  return {
      "wheel_diameter_m", "wheelbase_m", "counts_per_rev", "speed_mps", "dt_s"};
}

std::vector<std::string> Concat(std::vector<std::string> names,
                                const std::vector<std::string>& more) {
  names.insert(names.end(), more.begin(), more.end());
  return names;
}

bool CheckCount(const std::string& flag,
                int64_t value,
                int64_t max,
                std::string* error) {
  if (value >= 1 && value <= max) return true;
  *error = "--" + flag + ": expected 1.." + std::to_string(max) + ", got " +
           std::to_string(value);
  return false;
}

bool ApplyMethodFlags(CalibrationOptions* options, std::string* error) {
  options->methods.clear();
  if (FlagWasSet("methods") &&
      !ParseMethodList(FLAGS_methods, &options->methods, error)) {
    *error = "--methods: " + *error;
    return false;
  }
  RefinementOptions& refinement = options->refinement;
  // Each flag through the library's one setter (its rules: 0 = unlimited
  // segments, NaN and infinities refused), by its current value as text.
  for (const RefinementOptionInfo& info : RefinementOptionTable()) {
    std::string value;
    gflags::GetCommandLineOption(info.name, &value);
    if (!SetRefinementOption(info.name, value, &refinement, error)) {
      *error = "--" + *error;
      return false;
    }
  }
  if (FLAGS_v < 0) {
    *error = "--v: must be >= 0";
    return false;
  }
  refinement.verbosity = FLAGS_v;
  if (FLAGS_v > 0) FLAGS_minloglevel = google::GLOG_INFO;
  // What is left is across options (the box's min < max). IsValid names
  // the field; where it is one of the table's options it is a flag.
  std::string message, field;
  if (!refinement.IsValid(&message, &field)) {
    const bool is_flag = !RefinementOptionValue(refinement, field).empty();
    *error = (is_flag ? "--" : "") + message;
    return false;
  }
  return true;
}

void ApplyRobotFlags(RobotParams* robot, double* speed_mps, double* dt_s) {
  robot->wheel_diameter_left_m = FLAGS_wheel_diameter_m;
  robot->wheel_diameter_right_m = FLAGS_wheel_diameter_m;
  robot->wheelbase_m = FLAGS_wheelbase_m;
  robot->counts_per_rev = FLAGS_counts_per_rev;
  *speed_mps = FLAGS_speed_mps;
  *dt_s = FLAGS_dt_s;
}

bool ResolveJobs(int* jobs, std::string* error) {
  if (*jobs < 0 || *jobs > kMaxJobs) {
    *error = "--jobs: expected 0.." + std::to_string(kMaxJobs) +
             " (0 = one per hardware thread), got " + std::to_string(*jobs);
    return false;
  }
  if (*jobs == 0) {
    *jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    *jobs = std::min(*jobs, kMaxJobs);
  }
  return true;
}

bool ShowProgress() {
  if (FlagWasSet("progress")) return FLAGS_progress;
  return ::isatty(STDERR_FILENO) == 1;
}

}  // namespace odocal::apps
