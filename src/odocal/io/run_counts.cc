// RunCounts: a log-less UMBmark run drove the commanded square (an io rule,
// CONVENTIONS §6/§7).
#include <cmath>
#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/dataset.h"
#include "odocal/odometry.h"

namespace odocal {

const std::vector<EncoderSample>* RunCounts(const Dataset& dataset,
                                            const DatasetRun& run,
                                            std::vector<EncoderSample>* storage,
                                            std::string* error) {
  CHECK(storage != nullptr);
  if (!run.encoders.empty()) return &run.encoders;
  if (run.direction != Direction::kCw && run.direction != Direction::kCcw) {
    if (error != nullptr) *error = "run " + run.id + ": no encoder log";
    return nullptr;
  }
  if (!(dataset.side_m > 0.0) || !(dataset.speed_mps > 0.0) ||
      !(dataset.dt_s > 0.0) || !std::isfinite(dataset.side_m) ||
      !std::isfinite(dataset.speed_mps) || !std::isfinite(dataset.dt_s)) {
    if (error != nullptr) {
      *error = "run " + run.id +
               ": no encoder log, and side_m, speed_mps and dt_s are needed "
               "to generate the commanded counts";
    }
    return nullptr;
  }
  std::string message;
  if (!CommandedSquareCounts(dataset.robot,
                             dataset.side_m,
                             run.direction,
                             dataset.speed_mps,
                             dataset.dt_s,
                             storage,
                             &message)) {
    if (error != nullptr) *error = "run " + run.id + ": " + message;
    return nullptr;
  }
  return storage;
}

}  // namespace odocal
