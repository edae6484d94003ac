// Batch calibration of a fleet: many datasets, each loaded and calibrated
// like `odocal calibrate` does it, on several threads, the results handed
// back in input order. What `odocal batch` runs (docs/fleet.md).
//
// Units & frames: as calibration.h (SI units; E_b, E_d, E_s ratios).
#ifndef ODOCAL_BATCH_H_
#define ODOCAL_BATCH_H_

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "odocal/calibration.h"
#include "odocal/dataset.h"

namespace odocal {

struct BatchOptions {
  // How every dataset is calibrated.
  CalibrationOptions calibration;
  // Worker threads, the calling thread among them; 0: one per hardware
  // thread. With 1 everything runs on the calling thread.
  int jobs = 1;
  // At most this many finished results wait for an earlier, slower one
  // (memory stays bounded whatever the number of datasets); 0: 2 x jobs.
  size_t window = 0;
  // When not null and non-zero (e.g. set by a signal handler), no further
  // dataset is started and CalibrateMany returns false.
  const std::atomic<int>* cancel = nullptr;
  // How each dataset is loaded (LoadDataset).
  LoadOptions load;
  // When set, loads each input instead of LoadDataset (`odocal batch
  // --config` imports ROS bags with it, ros_import.h); false + 'error' is the
  // input's failure line.
  std::function<bool(
      const std::string& path, Dataset* dataset, std::string* error)>
      loader;
  // When set, called with each input path on the thread that loads it,
  // just before it is loaded; the value goes to BatchItem::before_load
  // (`odocal batch`: the input's fingerprint for --resume, taken before the
  // input is read, on the workers rather than one thread before the batch).
  std::function<std::string(const std::string& path)> before_load;

  bool IsValid(std::string* error) const;
  // The number of worker threads 'jobs' gives for 'num_datasets' datasets.
  int NumWorkers(size_t num_datasets) const;
};

// The outcome of one dataset.
struct BatchItem {
  size_t index = 0;   // Position in the input list.
  std::string input;  // The dataset path exactly as given.
  // True when the dataset loaded and every method's estimate is usable.
  bool ok = false;
  // When not ok, one line: the loader's message, "estimation failed: ..."
  // or "internal error: ..." (a dataset whose processing threw).
  std::string error;
  std::vector<std::string> warnings;  // The loader's warnings.
  // The calibration (when the dataset loaded; partial when not ok).
  CalibrationResult result;
  // The JSONL line `odocal batch` writes, without newline: ResultToJson in
  // compact form with "input": input after "odocal_version" when ok, else
  // {"dataset": input, "error": error}.
  std::string json_line;
  // BatchOptions::before_load(input) when it is set (even when the dataset
  // then fails to load), else empty.
  std::string before_load;
};

// Loads and calibrates every dataset of 'paths' with 'options.jobs' threads
// and calls 'on_result' on the calling thread once per dataset, in input
// order (index 0, 1, 2, ...). A dataset that fails, even by throwing, gives
// an item with ok = false and the others go on. 'on_result' returns false to
// stop: no further item is delivered. Returns false and fills 'error' (may
// be null) when the options are invalid or 'on_result' stopped the batch
// (or threw); true when every item was delivered (whether ok or not).
bool CalibrateMany(const std::vector<std::string>& paths,
                   const BatchOptions& options,
                   const std::function<bool(const BatchItem&)>& on_result,
                   std::string* error);

// Loads and calibrates one dataset: the item CalibrateMany delivers for it
// (index 0). Never throws.
BatchItem CalibrateOne(const std::string& path,
                       const CalibrationOptions& options,
                       const LoadOptions& load = LoadOptions());

}  // namespace odocal

#endif  // ODOCAL_BATCH_H_
