// odocal: one binary, one subcommand per job (like git).
#include <cstring>
#include <iostream>
#include <string>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "glog/logging.h"
#include "odocal/version.h"

namespace {

struct Command {
  const char* name;
  int (*run)(int argc, char** argv);
  const char* summary;
};

constexpr Command kCommands[] = {
    {"simulate",
     odocal::apps::RunSimulate,
     "simulate UMBmark runs and write a dataset"},
    {"info",
     odocal::apps::RunInfo,
     "validate a dataset and summarise its runs"},
    {"calibrate",
     odocal::apps::RunCalibrate,
     "estimate E_b and E_d from a dataset and compare the methods"},
    {"batch",
     odocal::apps::RunBatch,
     "calibrate many datasets into one JSONL file"},
    {"design-track",
     odocal::apps::RunDesignTrack,
     "choose the UMBmark square side by Monte Carlo and Cramer-Rao bound"},
    {"validate",
     odocal::apps::RunValidate,
     "final position errors of other recordings with a calibration"},
};

void PrintHelp(std::ostream& out) {
  out << "usage: odocal <command> [flags]\n\n"
         "Calibrates the systematic odometry errors of differential-drive "
         "robots.\n\ncommands:\n";
  for (const Command& command : kCommands) {
    out << "  " << command.name
        << std::string(14 - std::strlen(command.name), ' ') << command.summary
        << "\n";
  }
  out << "  help          this list\n\n"
         "'odocal <command> --help' lists the flags of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  if (argc < 2) {
    PrintHelp(std::cerr);
    return odocal::apps::kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--version" || name == "version") {
    std::cout << "odocal " << odocal::kVersion << "\n";
    return odocal::apps::kExitOk;
  }
  if (name == "help" || name == "--help" || name == "-h") {
    PrintHelp(std::cout);
    return odocal::apps::kExitOk;
  }
  for (const Command& command : kCommands) {
    if (name == command.name) return command.run(argc - 1, argv + 1);
  }
  std::cerr << "odocal: unknown command '" << name << "'\n";
  PrintHelp(std::cerr);
  return odocal::apps::kExitUsage;
}
