// odocal simulate: writes a simulated UMBmark dataset (CONTRACT).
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
}  // namespace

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

const CommandSpec& SimulateSpec() {
  static const CommandSpec spec{
      "simulate --out=DIR [flags]",
      "Simulates bidirectional UMBmark squares (CONVENTIONS §4, §7) and "
      "writes a dataset,\nwith its truth block, that 'odocal calibrate' "
      "reads.",
      Concat({"out",
              "name",
              "side_m",
              "runs_per_direction",
              "e_b",
              "e_d",
              "e_s",
              "diameter_model"},
             Concat(RobotFlagNames(),
                    {"slip_std", "endpoint_std_m", "yaw_std_rad", "seed"})),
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

}  // namespace

int RunSimulate(int argc, char** argv) {
  const CommandSpec& spec = SimulateSpec();
  int exit_code = kExitOk;
  if (!ParseFlagsOnly(spec, argc, argv, &exit_code)) return exit_code;
  SimulationOptions options;
  if (!SimulationFromFlags(&options)) return kExitUsage;
  std::string error;
  Dataset dataset;
  if (!SimulateUmbmark(options, &dataset, &error)) {
    PrintUsageError(spec, error);
    return kExitUsage;
  }
  return WriteDatasetDirectory(dataset, FLAGS_out) ? kExitOk : kExitInput;
}

}  // namespace odocal::apps
