// Calibrates the dataset directory given as the argument with the installed
// odocal library and prints the result JSON (CONTRACT, odocal-result/1) on
// stdout: the same object `odocal calibrate DATASET --json=FILE` writes.
//
// Usage: odocal_consumer DATASET_DIR
// Exit status: 0 success, 2 usage, 3 unreadable dataset, 4 estimation failed.
#include <iostream>
#include <string>

#include "odocal/odocal.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: odocal_consumer DATASET_DIR\n";
    return 2;
  }
  std::string error;
  odocal::Dataset dataset;
  if (!odocal::LoadDataset(argv[1], &dataset, &error)) {
    std::cerr << "odocal_consumer: " << error << "\n";
    return 3;
  }
  odocal::CalibrationOptions options;  // Every method the dataset supports.
  odocal::CalibrationResult result;
  if (!odocal::Calibrate(dataset, options, &result, &error) ||
      !result.IsUsable(&error)) {
    std::cerr << "odocal_consumer: estimation failed: " << error << "\n";
    return 4;
  }
  std::cout << odocal::ResultToJson(result) << "\n";
  if (const odocal::MethodEstimate* estimate = result.Find(result.ros_method)) {
    std::cerr << "odocal_consumer: " << dataset.name << ": " << estimate->method
              << " E_b = " << estimate->e_b << ", E_d = " << estimate->e_d
              << "\n";
  }
  return 0;
}
