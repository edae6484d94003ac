// Simulated UMBmark datasets with known errors for the fleet tests.
#ifndef ODOCAL_TESTS_FLEET_SIMULATED_DATASET_H_
#define ODOCAL_TESTS_FLEET_SIMULATED_DATASET_H_

#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "odocal/dataset.h"
#include "odocal/simulation.h"

namespace odocal::testing {

inline const std::vector<std::string>& ClosedFormMethods() {
  static const std::vector<std::string> kMethods = {"umbmark",
                                                    "umbmark_y",
                                                    "umbmark_xy",
                                                    "coupled",
                                                    "coupled_y",
                                                    "coupled_xy"};
  return kMethods;
}

// The default of a UMBmark dataset: the closed forms, then the refinement.
inline const std::vector<std::string>& DefaultMethods() {
  static const std::vector<std::string> kMethods = {"umbmark",
                                                    "umbmark_y",
                                                    "umbmark_xy",
                                                    "coupled",
                                                    "coupled_y",
                                                    "coupled_xy",
                                                    "refined"};
  return kMethods;
}

// A noise-free UMBmark dataset named "sim" of the paper's robot with true
// E_b, E_d (avg model) and 'runs' runs per direction on a square of side_m.
inline Dataset SimulateSquare(double side_m,
                              double e_b,
                              double e_d,
                              int runs = 2) {
  SimulationOptions options;
  options.nominal = PaperRobot();
  options.side_m = side_m;
  options.errors.e_b = e_b;
  options.errors.e_d = e_d;
  options.runs_per_direction = runs;
  options.name = "sim";
  Dataset dataset;
  std::string error;
  EXPECT_TRUE(SimulateUmbmark(options, &dataset, &error)) << error;
  return dataset;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_FLEET_SIMULATED_DATASET_H_
