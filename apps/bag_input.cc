#include "apps/bag_input.h"

#include <iostream>

#include "apps/command_flags.h"
#include "odocal/files.h"
#include "odocal/refinement.h"

DEFINE_string(config,
              "",
              "import config (YAML, docs/ros.md) for inputs that are ROS bags "
              "(.mcap, rosbag2 directory or .db3, ROS 1 .bag)");

namespace odocal::apps {

bool InputLoader::Init(const LoadOptions& load) {
  load_ = load;
  has_config_ = !FLAGS_config.empty();
  if (!has_config_) return true;
  std::string error;
  if (!LoadImportConfig(FLAGS_config, &config_, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return false;
  }
  return true;
}

bool InputLoader::Load(const std::string& path,
                       Dataset* dataset,
                       ImportReport* report,
                       std::string* error) const {
  if (has_config_ && path == config_.path) {
    if (config_.bags.empty()) {
      *error = config_.path +
               ": bags: missing: give a BAG argument or list the recordings "
               "in the config (bags: [PATH, ...], docs/ros.md)";
      return false;
    }
    return ImportBags(config_.bags, config_, dataset, report, error);
  }
  if (!IsBagPath(path)) {
    if (has_config_) {
      *error = path +
               ": not a ROS bag (.mcap, rosbag2 directory or .db3, "
               "ROS 1 .bag), and --config applies to bags only";
      return false;
    }
    return LoadDataset(path, load_, dataset, error);
  }
  if (!has_config_) {
    *error = path +
             ": a ROS bag; give --config=FILE to say which topics are the "
             "wheels and the ground truth (docs/ros.md; 'odocal bag-info " +
             path + "' lists them)";
    return false;
  }
  return ImportBag(path, config_, dataset, report, error);
}

void InputLoader::ApplySkidSteer(CalibrationOptions* options) const {
  // ImportBag carries skid_steer into Dataset::skid_steer; Calibrate widens
  // the bound for such a dataset unless the user chose it.
  options->keep_e_b_max = FlagWasSet("e_b_max");
}

}  // namespace odocal::apps
