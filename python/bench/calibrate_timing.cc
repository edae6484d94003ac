// The C++ side of the Python overhead measurement (docs/python.md): the
// median wall time of odocal::Calibrate on one loaded dataset, to compare
// with python/bench/overhead.py, which times odocal.calibrate on the same.
// Usage: odocal_calibrate_timing DATASET METHODS REPEATS
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/methods.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DATASET METHODS REPEATS\n", argv[0]);
    return 2;
  }
  odocal::Dataset dataset;
  odocal::CalibrationOptions options;
  std::string error;
  const int repeats = std::atoi(argv[3]);
  if (!odocal::LoadDataset(argv[1], &dataset, &error) ||
      !odocal::ParseMethodList(argv[2], &options.methods, &error) ||
      repeats < 1) {
    std::fprintf(stderr, "odocal_calibrate_timing: %s\n", error.c_str());
    return 2;
  }
  std::vector<double> times_us;
  for (int i = 0; i < repeats; ++i) {
    odocal::CalibrationResult result;
    const auto start = std::chrono::steady_clock::now();
    const bool ok = odocal::Calibrate(dataset, options, &result, &error);
    const auto stop = std::chrono::steady_clock::now();
    if (!ok) {
      std::fprintf(stderr, "odocal_calibrate_timing: %s\n", error.c_str());
      return 4;
    }
    times_us.push_back(
        std::chrono::duration<double, std::micro>(stop - start).count());
  }
  std::nth_element(
      times_us.begin(), times_us.begin() + repeats / 2, times_us.end());
  std::printf("%.1f\n", times_us[repeats / 2]);
  return 0;
}
