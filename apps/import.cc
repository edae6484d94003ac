// odocal import BAG --config=FILE --out=DIR: a ROS bag to an odocal dataset
// (docs/ros.md). --dry_run prints the runs found and writes nothing.
#include <iostream>
#include <string>
#include <vector>

#include "apps/bag_input.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "apps/stop_signals.h"
#include "gflags/gflags.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/refinement.h"
#include "odocal/ros_import.h"

DECLARE_string(out);
DEFINE_bool(dry_run,
            false,
            "print the runs found in the bag (the segmentation) on stdout and "
            "write nothing");

namespace odocal::apps {
namespace {

const CommandSpec& ImportSpec() {
  static const CommandSpec spec{
      "import [BAG] --config=FILE (--out=DIR | --dry_run)",
      "Reads a ROS bag (MCAP, rosbag2 directory or .db3, ROS 1 .bag) with the "
      "import config\n(wheels, ground truth, robot, run rules; docs/ros.md), "
      "cuts it into runs at rests and\nwrites an odocal dataset that "
      "'odocal calibrate' reads. The runs are printed on stderr\n(on stdout "
      "with --dry_run). Without BAG, the bags the config lists (bags: [...]) "
      "are read.",
      {"config", "out", "dry_run"},
      {}};
  return spec;
}

// Parses the command line into 'bag'; false with 'exit_code' set.
bool ParseImport(int argc, char** argv, std::string* bag, int* exit_code) {
  const CommandSpec& spec = ImportSpec();
  std::vector<std::string> positionals;
  if (!ParseCommandLine(spec, argc, argv, &positionals, exit_code)) {
    return false;
  }
  *exit_code = kExitUsage;
  std::string error;
  if (FLAGS_config.empty()) {
    PrintUsageError(spec, "--config=FILE is required (docs/ros.md)");
    return false;
  }
  if (positionals.size() > 1) {
    PrintUsageError(spec, "unexpected argument '" + positionals[1] + "'");
    return false;
  }
  // Without BAG, the config's bags (InputLoader::ConfigInput).
  *bag = positionals.empty() ? FLAGS_config : positionals[0];
  if (FLAGS_dry_run == !FLAGS_out.empty()) {
    PrintUsageError(spec, "give --out=DIR or --dry_run (one of them)");
    return false;
  }
  if (!FLAGS_out.empty() &&
      (!CheckOutputPaths({{"out", FLAGS_out}}, {*bag, FLAGS_config}, &error) ||
       !CheckDatasetOutput(FLAGS_out, {*bag, FLAGS_config}, &error))) {
    PrintUsageError(spec, error);
    return false;
  }
  *exit_code = kExitOk;
  return true;
}

}  // namespace

int RunImport(int argc, char** argv) {
  std::string bag;
  int exit_code = kExitOk;
  if (!ParseImport(argc, argv, &bag, &exit_code)) return exit_code;
  // A stop signal removes the temporaries (a half-written dataset, a bag's
  // decompressed copy) and leaves --out as it was.
  RemoveTemporariesOnStopSignals();
  InputLoader inputs;
  if (!inputs.Init(LoadOptions())) return kExitInput;
  // The ends file as the import resolves it: --out must not hold it.
  const std::string ends_file = ImportEndsFilePath(inputs.config());
  std::string out_error;
  if (!FLAGS_out.empty() &&
      !CheckDatasetOutput(FLAGS_out, {ends_file}, &out_error)) {
    PrintUsageError(ImportSpec(), out_error);
    return kExitUsage;
  }
  Dataset dataset;
  ImportReport report;
  std::string error;
  // The config's bags are inputs too: --out must not be one of them.
  if (bag == inputs.ConfigInput() && !FLAGS_out.empty() &&
      !CheckOutputPaths({{"out", FLAGS_out}}, inputs.config().bags, &error)) {
    PrintUsageError(ImportSpec(), error);
    return kExitUsage;
  }
  if (bag != inputs.ConfigInput() && !IsBagPath(bag)) {
    std::cerr << "odocal: " << bag
              << ": not a ROS bag (.mcap, rosbag2 directory with "
                 "metadata.yaml, .db3, ROS 1 .bag)\n";
    return kExitInput;
  }
  if (!inputs.Load(bag, &dataset, &report, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  for (const std::string& warning : dataset.warnings) {
    std::cerr << "odocal: warning: " << PrintableText(warning) << "\n";
  }
  (FLAGS_dry_run ? std::cout : std::cerr) << FormatImportReport(report);
  if (FLAGS_dry_run) return kExitOk;
  // dataset.yaml carries robot.skid_steer: calibrate widens the E_b bound
  // for it as for the config.
  if (!WriteDatasetDirectory(dataset, FLAGS_out)) return kExitInput;
  return kExitOk;
}

}  // namespace odocal::apps
