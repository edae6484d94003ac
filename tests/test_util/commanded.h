// The commanded counts of a UMBmark square for tests whose inputs are valid
// by construction (CommandedSquareCounts of odocal/odometry.h, which must
// succeed on them).
#ifndef ODOCAL_TESTS_TEST_UTIL_COMMANDED_H_
#define ODOCAL_TESTS_TEST_UTIL_COMMANDED_H_

#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/odometry.h"

namespace odocal::testing {

inline std::vector<EncoderSample> CommandedCounts(const RobotParams& controller,
                                                  double side_m,
                                                  Direction direction,
                                                  double speed_mps,
                                                  double dt_s) {
  std::vector<EncoderSample> counts;
  std::string error;
  CHECK(CommandedSquareCounts(
      controller, side_m, direction, speed_mps, dt_s, &counts, &error))
      << error;
  return counts;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_COMMANDED_H_
