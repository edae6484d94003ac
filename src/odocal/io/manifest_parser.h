// The dataset.yaml parser behind LoadDataset (CONTRACT): walks the parsed
// YAML, validates every field and loads the runs' CSV logs. Exposed for
// tests and the manifest fuzzer.
#ifndef ODOCAL_IO_MANIFEST_PARSER_H_
#define ODOCAL_IO_MANIFEST_PARSER_H_

#include <cstddef>
#include <string>

#include "odocal/dataset.h"

namespace odocal::internal {

// Largest dataset.yaml read (bytes).
constexpr size_t kMaxManifestBytes = 1 << 20;
// Most samples generated for one commanded (log-less) UMBmark run, and for all
// commanded runs of a dataset together.
constexpr double kMaxCommandedSamplesPerRun = 1e7;
constexpr double kMaxCommandedSamplesTotal = 2e7;

// Parses the text of a dataset.yaml whose directory is 'dir' (CSV paths are
// relative to it and, unless options.allow_outside, must resolve inside it).
// 'manifest_name' is the name used in error messages. 'error' must not be
// null. No yaml-cpp exception leaves this function.
bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   const LoadOptions& options,
                   Dataset* dataset,
                   std::string* error);
// The same with the default LoadOptions.
bool ParseManifest(const std::string& yaml_text,
                   const std::string& dir,
                   const std::string& manifest_name,
                   Dataset* dataset,
                   std::string* error);

// LoadDataset for 'path', which the caller has found to be a directory
// (trailing slashes are dropped): its dataset.yaml, or when it has none an
// OptiOdom recording, or the error naming the missing dataset.yaml. The
// one stat of the path that LoadDataset makes first is the caller's
// (LoadInput's detection has made it). 'error' must not be null.
bool LoadDatasetDirectory(const std::string& path,
                          const LoadOptions& options,
                          Dataset* dataset,
                          std::string* error);
// The first step of LoadDatasetDirectory: when the dataset.yaml of 'path'
// (trailing slashes dropped) opens (OpenInputFile: a regular file within
// the limit), reads and parses it and returns true, '*loaded' saying
// whether it loaded ('error' why not). Returns false, with OpenInputFile's
// line in '*open_error' and nothing else done, when it does not open (for
// 'path' no directory as well: the open says so), so that a caller that
// has not yet looked at 'path' (LoadInput) tries the dataset first, with
// no stat of the path or of dataset.yaml.
bool LoadManifestIfItOpens(const std::string& path,
                           const LoadOptions& options,
                           Dataset* dataset,
                           bool* loaded,
                           std::string* error,
                           std::string* open_error);

}  // namespace odocal::internal

#endif  // ODOCAL_IO_MANIFEST_PARSER_H_
