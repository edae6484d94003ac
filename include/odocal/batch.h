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

// --resume (docs/fleet.md): every line `odocal batch` writes ends with
// "resume": {"options": F, "input": I}. F fingerprints what the line depends
// on besides its input, I the input as it was read; a line of a previous
// output is kept only when both match what this run would write and it is
// a complete line of this format. A fingerprint is 16 hex digits (FNV-1a,
// 64 bits, each field followed by a 0xff byte): an identity, not a defence
// against forgery.

// The fingerprint of the options: "odocal " + kVersion, then each of
// 'settings' ("name=value" of every option the lines depend on, in a fixed
// order, as the front end gives them).
std::string ResumeOptionsFingerprint(const std::vector<std::string>& settings);

// The fingerprint of an input: for a file its size and modification time
// (ns); for a directory the same of every regular file under it (to depth
// 3), with their relative names, in name order. "" when it is missing.
std::string ResumeInputFingerprint(const std::string& path);

// 'line' (a JSON object, BatchItem::json_line) with
// ,"resume":{"options":OPTIONS,"input":INPUT} before its closing brace.
std::string WithResumeKey(const std::string& line,
                          const std::string& options,
                          const std::string& input);

// Reads the previous output 'path' (absent: nothing kept) and keeps in
// 'kept' (must not be null) its leading lines that are complete (end with a
// newline) and that a fresh run would write for the input at their
// position in 'inputs': the "resume" fingerprints equal 'options' and
// ResumeInputFingerprint of that input, and the line is a whole result
// (format odocal-result/1 of this version, "input" the path, every
// estimate usable) or a whole error line ("input", "dataset", "error").
// Stops at the first line that is not. Returns false with 'error' (may be
// null) only when the file exists but cannot be read.
bool ReadResumableLines(const std::string& path,
                        const std::vector<std::string>& inputs,
                        const std::string& options,
                        std::vector<std::string>* kept,
                        std::string* error);

// True for an error line ({"input": ..., "dataset": ..., "error": ...}).
bool IsBatchErrorLine(const std::string& line);

}  // namespace odocal

#endif  // ODOCAL_BATCH_H_
