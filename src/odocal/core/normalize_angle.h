// Wraps an angle into [-pi, pi), for double and ceres::Jet alike.
#ifndef ODOCAL_CORE_NORMALIZE_ANGLE_H_
#define ODOCAL_CORE_NORMALIZE_ANGLE_H_

#include <cmath>

#include "ceres/jet.h"

namespace odocal::internal {

template <typename T>
T NormalizeAngle(const T& angle_rad) {
  using std::floor;
  const T two_pi(2.0 * M_PI);
  return angle_rad - two_pi * floor((angle_rad + T(M_PI)) / two_pi);
}

}  // namespace odocal::internal

#endif  // ODOCAL_CORE_NORMALIZE_ANGLE_H_
