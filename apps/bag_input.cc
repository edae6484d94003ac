#include "apps/bag_input.h"

#include <iostream>

#include "apps/command_flags.h"
#include "odocal/files.h"
#include "odocal/input.h"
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
  // The library's one detector and loader (odocal/input.h).
  InputOptions options;
  options.load = load_;
  options.config = has_config_ ? &config_ : nullptr;
  return LoadInput(path, options, dataset, report, error);
}

void InputLoader::ApplySkidSteer(CalibrationOptions* options) const {
  // ImportBag carries skid_steer into Dataset::skid_steer; Calibrate widens
  // the bound for such a dataset unless the user chose it.
  options->keep_e_b_max = FlagWasSet("e_b_max");
}

}  // namespace odocal::apps
