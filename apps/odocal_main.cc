// odocal: one binary, one subcommand per job (like git).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "glog/logging.h"
#include "odocal/files.h"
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
     "simulate UMBmark runs or relative motions, write a dataset"},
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
     "a calibration on other recordings (final positions, motions)"},
    {"bag-info",
     odocal::apps::RunBagInfo,
     "the topics of a ROS bag and what they can serve as"},
    {"import",
     odocal::apps::RunImport,
     "a ROS bag to a dataset, cut into runs (docs/ros.md)"},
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
  out << "  help          this list; 'help COMMAND': the flags of COMMAND\n\n"
         "'odocal <command> --help' lists the flags of a command; "
         "'odocal --version' the version.\n";
}

// Runs 'command', turning what escapes it into an exit status with one line
// on stderr (never a signal), and a failed write to stdout (a full disk,
// >/dev/full) into a non-zero status.
int RunGuarded(const Command& command, int argc, char** argv) {
  int exit_code = odocal::apps::kExitOk;
  try {
    exit_code = command.run(argc, argv);
  } catch (const std::bad_alloc&) {
    std::cerr << "odocal " << command.name
              << ": out of memory (the input or a size flag is too large)\n";
    return odocal::apps::kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "odocal " << command.name
              << ": internal error: " << odocal::PrintableText(e.what())
              << "\n";
    return odocal::apps::kExitEstimation;
  } catch (...) {
    std::cerr << "odocal " << command.name
              << ": internal error: unknown exception\n";
    return odocal::apps::kExitEstimation;
  }
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "odocal " << command.name
              << ": cannot write to stdout: " << std::strerror(errno) << "\n";
    return exit_code == odocal::apps::kExitOk ? odocal::apps::kExitInput
                                              : exit_code;
  }
  return exit_code;
}

}  // namespace

int main(int argc, char** argv) {
  google::InitGoogleLogging(argv[0]);
  FLAGS_logtostderr = true;
  // Ceres' and glog's own (multi-line) messages stay off stderr; --v >= 1
  // brings them back (apps/common_flags.cc). CHECK failures still print.
  FLAGS_minloglevel = google::GLOG_FATAL;
  if (argc < 2) {
    PrintHelp(std::cerr);
    return odocal::apps::kExitUsage;
  }
  const std::string name = argv[1];
  if (name == "--version" || name == "version") {
    std::cout << "odocal " << odocal::kVersion << "\n";
    return odocal::apps::kExitOk;
  }
  if ((name == "help" || name == "--help" || name == "-h") && argc > 2) {
    // "odocal help CMD": the flags of CMD, as "odocal CMD --help".
    for (const Command& command : kCommands) {
      if (command.name != std::string(argv[2])) continue;
      char help_flag[] = "--help";
      char* help_argv[] = {argv[2], help_flag, nullptr};
      return RunGuarded(command, 2, help_argv);
    }
    std::cerr << "odocal: unknown command '" << argv[2] << "'\n";
    PrintHelp(std::cerr);
    return odocal::apps::kExitUsage;
  }
  if (name == "help" || name == "--help" || name == "-h") {
    PrintHelp(std::cout);
    return odocal::apps::kExitOk;
  }
  for (const Command& command : kCommands) {
    if (name == command.name) return RunGuarded(command, argc - 1, argv + 1);
  }
  std::cerr << "odocal: unknown command '" << name << "'\n";
  PrintHelp(std::cerr);
  return odocal::apps::kExitUsage;
}
