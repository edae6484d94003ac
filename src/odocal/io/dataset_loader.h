// Pieces of the dataset loader (LoadDataset, dataset.h) exposed for tests
// and fuzzers.
#ifndef ODOCAL_IO_DATASET_LOADER_H_
#define ODOCAL_IO_DATASET_LOADER_H_

#include <cstdint>
#include <string>
#include <vector>

#include "odocal/dataset.h"

namespace odocal::internal {

// Largest dataset.yaml read (bytes).
constexpr size_t kMaxManifestBytes = 1 << 20;
// Most samples generated for one commanded (log-less) UMBmark run, and for all
// commanded runs of a dataset together.
constexpr double kMaxCommandedSamplesPerRun = 1e7;
constexpr double kMaxCommandedSamplesTotal = 2e7;

// Parses the text of a dataset.yaml whose directory is 'dir' (CSV paths are
// relative to it). 'manifest_name' is the name used in error messages.
bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   Dataset* dataset,
                   std::string* error);

// Reads an encoder log "t_s,left_ticks,right_ticks" (cumulative counts).
// counter_bits > 0: the counters wrap at 2^counter_bits; every per-sample
// delta is unwrapped into [-2^(bits-1), 2^(bits-1)).
bool ReadEncoderLog(const std::string& path,
                    int counter_bits,
                    std::vector<EncoderSample>* log,
                    std::string* error);

// Reads a ground-truth trajectory "t_s,x_m,y_m,yaw_rad".
bool ReadTrajectoryLog(const std::string& path,
                       std::vector<TrajectorySample>* trajectory,
                       std::string* error);

// The per-sample delta of a counter of 'counter_bits' bits (2..64) that went
// from 'previous' to 'current', in [-2^(bits-1), 2^(bits-1)).
int64_t UnwrapCounterDelta(int64_t previous, int64_t current, int counter_bits);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_DATASET_LOADER_H_
