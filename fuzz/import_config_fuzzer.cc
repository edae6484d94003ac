// libFuzzer target: the import config loader (LoadImportConfig,
// src/odocal/ros/config.cc, docs/ros.md) on arbitrary text written to a
// file, then ImportConfig::IsValid. Seeds: fuzz/corpus/import_config_fuzzer,
// the import configs of docs/ros.md and tests/ros. Must never crash, hang,
// leak or let an exception escape.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bag_fuzzer.h"
#include "odocal/ros_import.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = odocal::fuzz::WriteInput("import.yaml", data, size);
  odocal::ImportConfig config;
  std::string error;
  if (odocal::LoadImportConfig(path, &config, &error)) config.IsValid(&error);
  return 0;
}
