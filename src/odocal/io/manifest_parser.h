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

}  // namespace odocal::internal

#endif  // ODOCAL_IO_MANIFEST_PARSER_H_
