// odocal bag-info BAG: the topics of a ROS bag, their types, message counts
// and time spans, and which of them can serve as wheels or ground truth
// (docs/ros.md).
#include <iostream>
#include <string>
#include <vector>

#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "odocal/files.h"
#include "odocal/ros_import.h"

namespace odocal::apps {

int RunBagInfo(int argc, char** argv) {
  static const CommandSpec spec{
      "bag-info BAG",
      "Lists the topics of a ROS bag (MCAP, rosbag2 directory or .db3, ROS 1 "
      ".bag): type,\nmessages, first and last log time, and what each can "
      "serve as in an import config\n(wheels, ground truth; docs/ros.md).",
      {},
      {}};
  std::string bag;
  int exit_code = kExitOk;
  if (!ParseOneArgument(spec, argc, argv, "a BAG", &bag, &exit_code)) {
    return exit_code;
  }
  BagInfo info;
  std::string error;
  if (!DescribeBag(bag, &info, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  std::cout << FormatBagInfo(info);
  return kExitOk;
}

}  // namespace odocal::apps
