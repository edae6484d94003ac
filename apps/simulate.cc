// odocal simulate: writes a simulated UMBmark dataset (CONTRACT).
#include <iostream>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/flags.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"

namespace odocal::apps {

int RunSimulate(int argc, char** argv) {
  SimulationOptions options;
  std::string out_dir;
  std::string diameter_model = "avg";
  FlagSet flags("simulate --out=DIR [flags]",
                "Simulates bidirectional UMBmark squares (CONVENTIONS §4, §7) "
                "and writes a dataset,\nwith its truth block, that 'odocal "
                "calibrate' reads.");
  flags.AddString("out", &out_dir, "output dataset directory (required)");
  flags.AddString("name", &options.name, "dataset name");
  flags.AddDouble("side_m", &options.side_m, "square side, m");
  flags.AddInt("runs_per_direction",
               &options.runs_per_direction,
               "runs per direction (CW, then CCW)");
  flags.AddDouble("e_b", &options.errors.e_b, "true E_b = b_actual/b_nominal");
  flags.AddDouble("e_d", &options.errors.e_d, "true E_d = D_R/D_L");
  flags.AddDouble("e_s",
                  &options.errors.e_s,
                  "true mean wheel scale E_s = D_a,actual/D_a,nominal");
  flags.AddString("diameter_model",
                  &diameter_model,
                  "how E_d splits between the wheels: avg|left|right");
  RobotFlags robot_flags;
  robot_flags.robot = &options.nominal;
  robot_flags.speed_mps = &options.speed_mps;
  robot_flags.dt_s = &options.dt_s;
  AddRobotFlags(&flags, &robot_flags);
  flags.AddDouble("slip_std",
                  &options.slip_std,
                  "std of the per-sample multiplicative wheel slip");
  flags.AddDouble("endpoint_std_m",
                  &options.endpoint_std_m,
                  "std of the measured end position noise per axis, m");
  flags.AddDouble("yaw_std_rad",
                  &options.yaw_std_rad,
                  "std of the measured end yaw noise, rad; given: end yaw "
                  "is written (0 = exact)");
  flags.AddUint64("seed", &options.seed, "seed of the std::mt19937_64");
  std::vector<std::string> positionals;
  int exit_code = kExitOk;
  if (!flags.ParseOrExit(argc, argv, &positionals, &exit_code)) {
    return exit_code;
  }
  if (!positionals.empty()) {
    flags.PrintUsageError("unexpected argument '" + positionals[0] + "'");
    return kExitUsage;
  }
  if (out_dir.empty()) {
    flags.PrintUsageError("--out is required");
    return kExitUsage;
  }
  if (!ParseDiameterModel(diameter_model, &options.diameter_model)) {
    flags.PrintUsageError(
        "--diameter_model: expected avg, left or right, got \"" +
        diameter_model + "\"");
    return kExitUsage;
  }
  if (!flags.WasSet("yaw_std_rad")) options.yaw_std_rad = -1.0;
  robot_flags.ApplyWheelDiameter();

  std::string error;
  Dataset dataset;
  if (!SimulateUmbmark(options, &dataset, &error)) {
    flags.PrintUsageError(error);
    return kExitUsage;
  }
  if (!WriteDataset(dataset, out_dir, &error)) {
    std::cerr << "odocal: " << error << "\n";
    return kExitInput;
  }
  std::cerr << "odocal: wrote " << dataset.runs.size() << " runs to " << out_dir
            << "\n";
  return kExitOk;
}

}  // namespace odocal::apps
