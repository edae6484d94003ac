// ComputeValidationError of odocal/track_design.h: the noise-free validation
// square driven with a controller's parameters on the actual robot.
#include <cmath>
#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/core/count_increments.h"
#include "odocal/core/diff_drive_kinematics.h"
#include "odocal/design/input_checks.h"
#include "odocal/odometry.h"
#include "odocal/track_design.h"

namespace odocal {

bool ComputeValidationError(const RobotParams& nominal,
                            const ErrorParams& truth,
                            DiameterModel diameter_model,
                            const RobotParams& controller,
                            double side_m,
                            double speed_mps,
                            double dt_s,
                            ValidationError* validation,
                            std::string* error) {
  CHECK(validation != nullptr);
  if (!internal::CheckSquareInputs(
          "validation", nominal, truth, side_m, speed_mps, dt_s, error)) {
    return false;
  }
  std::string controller_error;
  if (!controller.IsValid(&controller_error)) {
    return internal::Fail(error, "validation: controller: " + controller_error);
  }
  const RobotParams actual = ApplyErrors(nominal, truth, diameter_model);
  const auto scales = internal::WheelScalesOf<double>(actual);
  ValidationError out;
  for (Direction direction : {Direction::kCw, Direction::kCcw}) {
    std::vector<EncoderSample> log;
    if (!CommandedSquareCounts(
            controller, side_m, direction, speed_mps, dt_s, &log, error)) {
      return false;
    }
    const internal::Pose2T<double> end_T_o_b =
        internal::IntegrateIncrements(internal::IncrementsFromLog(log), scales);
    const double distance_m = std::hypot(end_T_o_b.x_m, end_T_o_b.y_m);
    (direction == Direction::kCw ? out.cw_m : out.ccw_m) = distance_m;
  }
  *validation = out;
  return true;
}

}  // namespace odocal
