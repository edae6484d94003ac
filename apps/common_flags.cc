#include "apps/common_flags.h"

#include <unistd.h>

#include <limits>
#include <string>
#include <thread>

#include "apps/command_flags.h"
#include "glog/logging.h"
#include "odocal/refinement.h"
#include "odocal/simulation.h"

namespace {

const odocal::RefinementOptions kRefinement;
const odocal::SimulationOptions kSimulation;

}  // namespace

DEFINE_int32(jobs, 1, "worker threads (0 = one per hardware thread; <= 256)");
DEFINE_string(methods,
              "",
              "comma-separated methods to run (empty: all that apply)");
DEFINE_string(loss, "none", "refined: robust loss none|huber|cauchy");
DEFINE_double(loss_scale_m,
              kRefinement.loss_scale_m,
              "refined: scale of the robust loss in metres (<= 0: automatic "
              "from the position std)");
DEFINE_int32(max_iterations,
             kRefinement.max_iterations,
             "refined: maximum Ceres iterations per solve (<= 100000)");
DEFINE_string(start,
              "global",
              "refined: start strategy global (grid over the box, then the "
              "best minima) or given (the closed-form start only)");
DEFINE_double(e_b_min, kRefinement.box.e_b_min, "refined: lower bound of E_b");
DEFINE_double(e_b_max, kRefinement.box.e_b_max, "refined: upper bound of E_b");
DEFINE_double(e_d_min, kRefinement.box.e_d_min, "refined: lower bound of E_d");
DEFINE_double(e_d_max, kRefinement.box.e_d_max, "refined: upper bound of E_d");
DEFINE_double(e_s_min,
              kRefinement.box.e_s_min,
              "refined: lower bound of E_s (trajectories)");
DEFINE_double(e_s_max,
              kRefinement.box.e_s_max,
              "refined: upper bound of E_s (trajectories)");
// 0 stands for the library default, one segment per run (rest to rest).
DEFINE_double(segment_distance_m,
              0.0,
              "refined: trajectory segments end at the first rest after this "
              "distance (0: one segment per run, rest to rest)");
DEFINE_bool(estimate_sensor_mount,
            kRefinement.estimate_sensor_mount,
            "refined: estimate the pose of the ground-truth sensor in the "
            "base frame (x_m, y_m, yaw_rad, any yaw) where the dataset does "
            "not fix it; held with a reason where the trajectories do not "
            "separate it (--noestimate_sensor_mount: the identity)");
DEFINE_double(max_clock_offset_s,
              kRefinement.max_clock_offset_s,
              "refined: estimate the ground truth's clock offset within +- "
              "this many seconds where the dataset does not fix it (0: held "
              "at 0)");
DEFINE_bool(allow_outside,
            odocal::LoadOptions().allow_outside,
            "read run files that dataset.yaml names outside the dataset "
            "directory (refused by default)");
DEFINE_double(segment_turn_rad,
              0.0,
              "refined: ... or after this absolute turn (0: no limit)");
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
  if (!ParseLossType(FLAGS_loss, &refinement.loss)) {
    *error =
        "--loss: expected none, huber or cauchy, got \"" + FLAGS_loss + "\"";
    return false;
  }
  if (!ParseStartStrategy(FLAGS_start, &refinement.start_strategy)) {
    *error = "--start: expected global or given, got \"" + FLAGS_start + "\"";
    return false;
  }
  if (!CheckCount(
          "max_iterations", FLAGS_max_iterations, kMaxIterations, error)) {
    return false;
  }
  if (FLAGS_segment_turn_rad < 0.0) {
    *error = "--segment_turn_rad: must be >= 0 (0: no limit)";
    return false;
  }
  if (FLAGS_v < 0) {
    *error = "--v: must be >= 0";
    return false;
  }
  refinement.loss_scale_m = FLAGS_loss_scale_m;
  refinement.max_iterations = FLAGS_max_iterations;
  refinement.box = {FLAGS_e_b_min,
                    FLAGS_e_b_max,
                    FLAGS_e_d_min,
                    FLAGS_e_d_max,
                    FLAGS_e_s_min,
                    FLAGS_e_s_max};
  if (FLAGS_segment_distance_m < 0.0) {
    *error = "--segment_distance_m: must be >= 0 (0: one segment per run)";
    return false;
  }
  refinement.segmentation.max_distance_m =
      FLAGS_segment_distance_m > 0.0 ? FLAGS_segment_distance_m
                                     : kRefinement.segmentation.max_distance_m;
  refinement.segmentation.max_turn_rad =
      FLAGS_segment_turn_rad > 0.0 ? FLAGS_segment_turn_rad
                                   : std::numeric_limits<double>::infinity();
  refinement.estimate_sensor_mount = FLAGS_estimate_sensor_mount;
  refinement.max_clock_offset_s = FLAGS_max_clock_offset_s;
  refinement.verbosity = FLAGS_v;
  if (FLAGS_v > 0) FLAGS_minloglevel = google::GLOG_INFO;
  std::string message;
  if (!refinement.IsValid(&message)) {
    // Name the flag: the option names match the flags.
    const std::string prefix =
        message.rfind("box: ", 0) == 0
            ? "--" + message.substr(5, 3) + "_min/max"
        : message.rfind("segmentation", 0) == 0
            ? "--segment_distance_m"
            : "--" + message.substr(0, message.find(':'));
    *error = prefix + ": " + message;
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
