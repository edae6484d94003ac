// odocal bag-info BAG [--json=FILE]: the topics of a ROS bag, their types,
// message counts, log-time spans and header-stamp spans, and which of them
// can serve as wheels or ground truth (docs/ros.md).
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "apps/output_paths.h"
#include "gflags/gflags.h"
#include "odocal/files.h"
#include "odocal/ros_import.h"

DECLARE_string(json);

namespace odocal::apps {

int RunBagInfo(int argc, char** argv) {
  static const CommandSpec spec{
      "bag-info BAG [--json=FILE]",
      "Lists the topics of a ROS bag (MCAP, rosbag2 directory or .db3, ROS 1 "
      ".bag): type,\nmessages, first and last log time, first and last "
      "header stamp (messages with a\nstd_msgs/Header), and what each can "
      "serve as in an import config (wheels, ground\ntruth; docs/ros.md). "
      "--json writes the same as JSON (times in int64 ns).",
      {"json"},
      {}};
  std::string bag;
  int exit_code = kExitOk;
  if (!ParseOneArgument(spec, argc, argv, "a BAG", &bag, &exit_code)) {
    return exit_code;
  }
  std::string error;
  if (FlagWasSet("json") && FLAGS_json.empty()) {
    PrintUsageError(spec, "--json: empty file name");
    return kExitUsage;
  }
  if (!CheckOutputPaths({{"json", FLAGS_json}}, {bag}, &error)) {
    PrintUsageError(spec, error);
    return kExitUsage;
  }
  BagInfo info;
  if (!DescribeBag(bag, &info, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  if (!FLAGS_json.empty()) {
    if (!WriteFilesAtomically({{FLAGS_json, BagInfoToJson(info) + "\n"}},
                              &error)) {
      std::cerr << "odocal: " << error << "\n";
      return kExitInput;
    }
    if (FLAGS_json == "-") return kExitOk;
  }
  std::cout << FormatBagInfo(info);
  return std::cout.good() ? kExitOk : kExitInput;
}

}  // namespace odocal::apps
