// Shared test matchers.
#ifndef ODOCAL_TESTS_TEST_UTIL_MATCHERS_H_
#define ODOCAL_TESTS_TEST_UTIL_MATCHERS_H_

#include <cmath>

#include "gmock/gmock.h"
#include "odocal/types.h"

namespace odocal::testing {

// Matches a Pose2 within tol_m per axis and tol_rad in yaw (no wrapping).
MATCHER_P3(IsNearPose2, expected, tol_m, tol_rad, "") {
  const bool near = std::abs(arg.x_m - expected.x_m) <= tol_m &&
                    std::abs(arg.y_m - expected.y_m) <= tol_m &&
                    std::abs(arg.yaw_rad - expected.yaw_rad) <= tol_rad;
  if (!near) {
    *result_listener << "pose (" << arg.x_m << ", " << arg.y_m << ", "
                     << arg.yaw_rad << ") vs expected (" << expected.x_m << ", "
                     << expected.y_m << ", " << expected.yaw_rad << ")";
  }
  return near;
}

}  // namespace odocal::testing

#endif  // ODOCAL_TESTS_TEST_UTIL_MATCHERS_H_
