// The inputs of calibrate, batch and validate: --config (defined here,
// once, for every command that reads bags) read once, and each input
// loaded by the library's LoadInput (odocal/input.h), which detects a
// dataset, an OptiOdom recording or a ROS bag (docs/ros.md).
#ifndef ODOCAL_APPS_BAG_INPUT_H_
#define ODOCAL_APPS_BAG_INPUT_H_

#include <string>

#include "gflags/gflags.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/ros_import.h"

DECLARE_string(config);

namespace odocal::apps {

// The inputs of one command: the config of --config (read once), and how a
// dataset loads.
class InputLoader {
 public:
  // Reads --config when given. False (with the one-line message printed,
  // exit 3) when the config does not load.
  bool Init(const LoadOptions& load);

  // Loads 'path': a bag through ImportBag (needs --config; its
  // segmentation into 'report', which may be null), the config's own bags
  // (bags: [...]) when 'path' is the config file itself (ConfigInput()), or
  // a dataset. False with 'error' set (one line) when it does not load.
  // Thread-safe.
  bool Load(const std::string& path,
            Dataset* dataset,
            ImportReport* report,
            std::string* error) const;

  // A skid-steer dataset (skid_steer: true in the config or in
  // dataset.yaml) widens the refinement's E_b bound to
  // kSkidSteerMaxWheelbaseRatio, unless --e_b_max was given.
  void ApplySkidSteer(CalibrationOptions* options) const;

  // The input that stands for the config's bags (the config file's path,
  // so that messages and batch lines name it); "" without --config.
  // Commands take it when no DATASET or BAG is given.
  std::string ConfigInput() const { return has_config_ ? config_.path : ""; }
  // Whether the config lists bags (bags: [...]).
  bool has_bags() const { return has_config_ && !config_.bags.empty(); }

  bool has_config() const { return has_config_; }
  const ImportConfig& config() const { return config_; }

 private:
  LoadOptions load_;
  bool has_config_ = false;
  ImportConfig config_;
};

}  // namespace odocal::apps

#endif  // ODOCAL_APPS_BAG_INPUT_H_
