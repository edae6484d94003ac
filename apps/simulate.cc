// odocal simulate: writes a simulated UMBmark dataset (CONTRACT) or, with
// --type=relative_motions, a relative-motions session with its truth
// (SimulateRelativeMotions).
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/common_flags.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "gflags/gflags.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"

namespace {
const odocal::SimulationOptions kDefaults;
const odocal::MotionSimulationOptions kMotionDefaults;
}  // namespace

DEFINE_string(type,
              "umbmark",
              "what to simulate: umbmark (squares) or relative_motions "
              "(intervals of wheel rotations and sensor motions)");
DEFINE_int32(runs, kMotionDefaults.runs, "relative_motions: runs (<= 1000)");
DEFINE_int32(intervals,
             kMotionDefaults.intervals_per_run,
             "relative_motions: intervals per run (<= 1000000)");
DEFINE_double(interval_s,
              kMotionDefaults.interval_s,
              "relative_motions: duration of an interval, s");
DEFINE_string(path,
              "mixed",
              "relative_motions: mixed (arcs of random speed and turn rate), "
              "turns (on the spot) or straights");
DEFINE_double(max_speed_mps,
              kMotionDefaults.max_speed_mps,
              "relative_motions: largest commanded speed, m/s");
DEFINE_double(max_yaw_rate_rad_s,
              kMotionDefaults.max_yaw_rate_rad_s,
              "relative_motions: largest commanded yaw rate, rad/s");
DEFINE_double(mount_x_m,
              0.0,
              "relative_motions: true sensor mount, x in the base frame, m");
DEFINE_double(mount_y_m,
              0.0,
              "relative_motions: true sensor mount, y in the base frame, m");
DEFINE_double(mount_yaw_rad,
              0.0,
              "relative_motions: true sensor mount, yaw relative to the "
              "base, rad (any value)");
DEFINE_double(motion_position_std_m,
              kMotionDefaults.motion_position_std_m,
              "relative_motions: std of the measured motion per interval, "
              "each position axis, m (the scan matcher's noise)");
DEFINE_double(motion_yaw_std_rad,
              kMotionDefaults.motion_yaw_std_rad,
              "relative_motions: std of the measured yaw per interval, rad");
DEFINE_double(outlier_fraction,
              kMotionDefaults.outlier_fraction,
              "relative_motions: fraction of intervals replaced by a gross "
              "error (a failed scan match), [0, 1)");
DEFINE_bool(yaw_only,
            false,
            "relative_motions: the sensor is a gyro (yaw alone, no dx_m, "
            "dy_m, with --gyro_bias_rad_s)");
DEFINE_double(gyro_bias_rad_s,
              kMotionDefaults.gyro_bias_rad_s,
              "relative_motions with --yaw_only: the gyro's yaw-rate bias "
              "(its rate minus the robot's), rad/s");

DEFINE_string(out, "", "output dataset directory (required; parents created)");
DEFINE_string(name, kDefaults.name, "dataset name");
DEFINE_double(side_m, kDefaults.side_m, "square side, m (<= 1000)");
DEFINE_double(e_s,
              kDefaults.errors.e_s,
              "true mean wheel scale E_s = D_a,actual/D_a,nominal");
DEFINE_double(endpoint_std_m,
              kDefaults.endpoint_std_m,
              "std of the measured end position noise per axis, m");
DEFINE_double(yaw_std_rad,
              0.0,
              "std of the measured end yaw noise, rad; given: end yaw is "
              "written (0 = exact)");

namespace odocal::apps {
namespace {

// The flags of --type=relative_motions only.
std::vector<std::string> MotionFlagNames() {
  return {"runs",
          "intervals",
          "interval_s",
          "path",
          "max_speed_mps",
          "max_yaw_rate_rad_s",
          "mount_x_m",
          "mount_y_m",
          "mount_yaw_rad",
          "motion_position_std_m",
          "motion_yaw_std_rad",
          "outlier_fraction",
          "yaw_only",
          "gyro_bias_rad_s"};
}

const CommandSpec& SimulateSpec() {
  static const CommandSpec spec{
      "simulate --out=DIR [flags]",
      "Simulates bidirectional UMBmark squares (CONVENTIONS §4, §7) and "
      "writes a dataset,\nwith its truth block, that 'odocal calibrate' "
      "reads. --type=relative_motions writes a\nrelative-motions session "
      "instead (docs/datasets.md): per interval the wheel rotations\nthe "
      "nominal robot commands and the motion the true robot gives a sensor "
      "at the\nmount, with noise, gross outliers and, for --yaw_only, a gyro "
      "bias; its truth\nblock carries the mount and the bias. The flags of "
      "the other type are refused.",
      Concat(Concat({"out",
                     "name",
                     "type",
                     "side_m",
                     "runs_per_direction",
                     "e_b",
                     "e_d",
                     "e_s",
                     "diameter_model"},
                    Concat(RobotFlagNames(),
                           {"slip_std", "endpoint_std_m", "yaw_std_rad"})),
             Concat(MotionFlagNames(), {"seed"})),
      {}};
  return spec;
}

// The options from the flags; false after printing the usage error.
bool SimulationFromFlags(SimulationOptions* options) {
  const CommandSpec& spec = SimulateSpec();
  std::string error;
  if (FLAGS_out.empty()) {
    PrintUsageError(spec, "--out is required");
    return false;
  }
  if (!CheckDatasetOutput(FLAGS_out, {}, &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  if (!CheckCount("runs_per_direction",
                  FLAGS_runs_per_direction,
                  kMaxRunsPerDirection,
                  &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  if (!(FLAGS_side_m <= kMaxSideM)) {
    PrintUsageError(spec, "--side_m: at most 1000 m");
    return false;
  }
  if (!ParseDiameterModel(FLAGS_diameter_model, &options->diameter_model)) {
    PrintUsageError(spec,
                    "--diameter_model: expected avg, left or right, got \"" +
                        FLAGS_diameter_model + "\"");
    return false;
  }
  options->name = FLAGS_name;
  options->side_m = FLAGS_side_m;
  options->runs_per_direction = FLAGS_runs_per_direction;
  options->errors = {FLAGS_e_b, FLAGS_e_d, FLAGS_e_s};
  ApplyRobotFlags(&options->nominal, &options->speed_mps, &options->dt_s);
  options->slip_std = FLAGS_slip_std;
  options->endpoint_std_m = FLAGS_endpoint_std_m;
  options->yaw_std_rad = FlagWasSet("yaw_std_rad") ? FLAGS_yaw_std_rad : -1.0;
  options->seed = FLAGS_seed;
  return true;
}

// The first of 'names' given on the command line, or empty.
std::string FirstSet(const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (FlagWasSet(name)) return name;
  }
  return "";
}

// The relative-motions options from the flags; false after printing the
// usage error. The UMBmark-only flags are refused here, as the motion flags
// are for --type=umbmark (a flag parsed but not used would be a lie).
bool MotionSimulationFromFlags(MotionSimulationOptions* options) {
  const CommandSpec& spec = SimulateSpec();
  const std::string umbmark_only = FirstSet({"side_m",
                                             "runs_per_direction",
                                             "endpoint_std_m",
                                             "yaw_std_rad",
                                             "counts_per_rev",
                                             "speed_mps",
                                             "dt_s"});
  if (!umbmark_only.empty()) {
    PrintUsageError(spec,
                    "--" + umbmark_only +
                        ": not used by --type=relative_motions (see "
                        "--intervals, --interval_s, --max_speed_mps, "
                        "--motion_yaw_std_rad)");
    return false;
  }
  std::string error;
  if (!CheckCount("runs", FLAGS_runs, kMaxRunsPerDirection, &error) ||
      !CheckCount("intervals", FLAGS_intervals, 1000000, &error)) {
    PrintUsageError(spec, error);
    return false;
  }
  if (FLAGS_diameter_model != "avg") {
    PrintUsageError(spec,
                    "--diameter_model: --type=relative_motions simulates the "
                    "avg model only, got \"" +
                        FLAGS_diameter_model + "\"");
    return false;
  }
  if (FLAGS_path == "mixed") {
    options->path = MotionPath::kMixed;
  } else if (FLAGS_path == "turns") {
    options->path = MotionPath::kTurnsOnly;
  } else if (FLAGS_path == "straights") {
    options->path = MotionPath::kStraightsOnly;
  } else {
    PrintUsageError(spec,
                    "--path: expected mixed, turns or straights, got \"" +
                        FLAGS_path + "\"");
    return false;
  }
  if (FlagWasSet("gyro_bias_rad_s") && !FLAGS_yaw_only) {
    PrintUsageError(spec, "--gyro_bias_rad_s: needs --yaw_only (a gyro)");
    return false;
  }
  options->name = FLAGS_name;
  options->nominal.wheel_diameter_left_m = FLAGS_wheel_diameter_m;
  options->nominal.wheel_diameter_right_m = FLAGS_wheel_diameter_m;
  options->nominal.wheelbase_m = FLAGS_wheelbase_m;
  options->errors = {FLAGS_e_b, FLAGS_e_d, FLAGS_e_s};
  options->sensor_mount = {
      FLAGS_mount_x_m, FLAGS_mount_y_m, FLAGS_mount_yaw_rad};
  options->runs = FLAGS_runs;
  options->intervals_per_run = FLAGS_intervals;
  options->interval_s = FLAGS_interval_s;
  options->max_speed_mps = FLAGS_max_speed_mps;
  options->max_yaw_rate_rad_s = FLAGS_max_yaw_rate_rad_s;
  options->slip_std = FLAGS_slip_std;
  options->motion_position_std_m = FLAGS_motion_position_std_m;
  options->motion_yaw_std_rad = FLAGS_motion_yaw_std_rad;
  options->outlier_fraction = FLAGS_outlier_fraction;
  options->yaw_only = FLAGS_yaw_only;
  options->gyro_bias_rad_s = FLAGS_gyro_bias_rad_s;
  options->seed = FLAGS_seed;
  if (!options->IsValid(&error)) {
    PrintUsageError(spec, error);
    return false;
  }
  return true;
}

// Simulates the session of the flags into '*dataset', its truth block with
// the mount and, for a gyro, the bias. False after the usage error.
bool SimulateMotions(Dataset* dataset) {
  MotionSimulationOptions options;
  if (!MotionSimulationFromFlags(&options)) return false;
  std::string error;
  if (!SimulateRelativeMotions(options, dataset, &error)) {
    PrintUsageError(SimulateSpec(), error);
    return false;
  }
  dataset->has_truth_sensor_mount = true;
  dataset->truth_sensor_mount = options.sensor_mount;
  dataset->has_truth_gyro_bias = options.yaw_only;
  dataset->truth_gyro_bias_rad_s = options.gyro_bias_rad_s;
  return true;
}

}  // namespace

int RunSimulate(int argc, char** argv) {
  const CommandSpec& spec = SimulateSpec();
  int exit_code = kExitOk;
  if (!ParseFlagsOnly(spec, argc, argv, &exit_code)) return exit_code;
  std::string error;
  Dataset dataset;
  if (FLAGS_type == "relative_motions") {
    if (FLAGS_out.empty()) {
      PrintUsageError(spec, "--out is required");
      return kExitUsage;
    }
    if (!CheckDatasetOutput(FLAGS_out, {}, &error)) {
      PrintUsageError(spec, error);
      return kExitUsage;
    }
    if (!SimulateMotions(&dataset)) return kExitUsage;
  } else if (FLAGS_type == "umbmark") {
    const std::string motion_only = FirstSet(MotionFlagNames());
    if (!motion_only.empty()) {
      PrintUsageError(
          spec, "--" + motion_only + ": only for --type=relative_motions");
      return kExitUsage;
    }
    SimulationOptions options;
    if (!SimulationFromFlags(&options)) return kExitUsage;
    if (!SimulateUmbmark(options, &dataset, &error)) {
      PrintUsageError(spec, error);
      return kExitUsage;
    }
  } else {
    PrintUsageError(spec,
                    "--type: expected umbmark or relative_motions, got \"" +
                        FLAGS_type + "\"");
    return kExitUsage;
  }
  return WriteDatasetDirectory(dataset, FLAGS_out) ? kExitOk : kExitInput;
}

}  // namespace odocal::apps
