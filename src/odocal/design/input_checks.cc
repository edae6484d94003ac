#include "odocal/design/input_checks.h"

#include <cmath>

namespace odocal::internal {

bool IsPositiveFinite(double value) {
  return value > 0.0 && std::isfinite(value);
}

bool CheckSquareInputs(const std::string& what,
                       const RobotParams& nominal,
                       const ErrorParams& truth,
                       double side_m,
                       double speed_mps,
                       double dt_s,
                       std::string* error) {
  std::string robot_error;
  if (!nominal.IsValid(&robot_error)) {
    return Fail(error, what + ": robot: " + robot_error);
  }
  if (!IsPositiveFinite(truth.e_b) || !IsPositiveFinite(truth.e_d) ||
      !IsPositiveFinite(truth.e_s)) {
    return Fail(error, what + ": E_b, E_d and E_s must be > 0");
  }
  if (!IsPositiveFinite(side_m) || !IsPositiveFinite(speed_mps) ||
      !IsPositiveFinite(dt_s)) {
    return Fail(error, what + ": side, speed and dt must be > 0");
  }
  return true;
}

}  // namespace odocal::internal
