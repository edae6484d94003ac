#include "odocal/types.h"

#include <cmath>
#include <string>

#include "odocal/files.h"

namespace odocal {
namespace {

// The range RobotFieldProblem accepts: counts_per_rev's, or a length's.
bool RobotFieldInRange(bool counts, double value) {
  const double low = counts ? kMinCountsPerRev : kMinRobotLength_m;
  const double high = counts ? kMaxCountsPerRev : kMaxRobotLength_m;
  return std::isfinite(value) && value >= low && value <= high;
}

}  // namespace

std::string RobotFieldProblem(const std::string& field, double value) {
  const bool counts = field == "counts_per_rev";
  const double low = counts ? kMinCountsPerRev : kMinRobotLength_m;
  const double high = counts ? kMaxCountsPerRev : kMaxRobotLength_m;
  if (RobotFieldInRange(counts, value)) return "";
  if (!std::isfinite(value) || value <= 0.0) {
    return "must be a positive finite number, got " + FormatDouble(value);
  }
  return FormatDouble(value) + " is outside [" + FormatDouble(low) + ", " +
         FormatDouble(high) + "]" + (counts ? "" : " m") +
         (counts ? "" : " (a wheel or wheelbase of a real robot)");
}

bool RobotParams::IsValid(std::string* error) const {
  if (wheel_diameter_left_m == 0.0 && wheel_diameter_right_m == 0.0 &&
      wheelbase_m == 0.0 && counts_per_rev == 0.0) {
    if (error != nullptr) {
      *error =
          "never set (wheel diameters, wheelbase_m and counts_per_rev are 0)";
    }
    return false;
  }
  const struct {
    const char* name;
    double value;
    bool counts;
  } fields[] = {{"wheel_diameter_left_m", wheel_diameter_left_m, false},
                {"wheel_diameter_right_m", wheel_diameter_right_m, false},
                {"wheelbase_m", wheelbase_m, false},
                {"counts_per_rev", counts_per_rev, true}};
  for (const auto& field : fields) {
    // A valid field needs no message (nor its name as a std::string).
    if (RobotFieldInRange(field.counts, field.value)) continue;
    const std::string problem = RobotFieldProblem(field.name, field.value);
    if (!problem.empty()) {
      if (error != nullptr) *error = std::string(field.name) + ": " + problem;
      return false;
    }
  }
  return true;
}

RobotParams PaperRobot() {
  RobotParams robot;
  robot.wheel_diameter_left_m = 0.150;
  robot.wheel_diameter_right_m = 0.150;
  robot.wheelbase_m = 0.385;
  robot.counts_per_rev = 10000.0;
  return robot;
}

bool ParseDiameterModel(const std::string& name, DiameterModel* model) {
  if (name == "avg") {
    *model = DiameterModel::kAvg;
  } else if (name == "left") {
    *model = DiameterModel::kLeft;
  } else if (name == "right") {
    *model = DiameterModel::kRight;
  } else {
    return false;
  }
  return true;
}

const char* DiameterModelName(DiameterModel model) {
  switch (model) {
    case DiameterModel::kAvg:
      return "avg";
    case DiameterModel::kLeft:
      return "left";
    case DiameterModel::kRight:
      return "right";
  }
  return "avg";
}

RobotParams ApplyErrors(const RobotParams& nominal,
                        const ErrorParams& errors,
                        DiameterModel model) {
  RobotParams actual = nominal;
  actual.wheelbase_m = errors.e_b * nominal.wheelbase_m;
  switch (model) {
    case DiameterModel::kAvg: {
      const double d_a = nominal.MeanDiameterM();
      actual.wheel_diameter_left_m = 2.0 * d_a / (errors.e_d + 1.0);
      actual.wheel_diameter_right_m = 2.0 * d_a / (1.0 / errors.e_d + 1.0);
      break;
    }
    case DiameterModel::kLeft:
      actual.wheel_diameter_left_m = nominal.wheel_diameter_left_m;
      actual.wheel_diameter_right_m =
          errors.e_d * nominal.wheel_diameter_left_m;
      break;
    case DiameterModel::kRight:
      actual.wheel_diameter_right_m = nominal.wheel_diameter_right_m;
      actual.wheel_diameter_left_m =
          nominal.wheel_diameter_right_m / errors.e_d;
      break;
  }
  actual.wheel_diameter_left_m *= errors.e_s;
  actual.wheel_diameter_right_m *= errors.e_s;
  return actual;
}

const char* DirectionName(Direction direction) {
  switch (direction) {
    case Direction::kCw:
      return "cw";
    case Direction::kCcw:
      return "ccw";
    case Direction::kNone:
      return "none";
  }
  return "none";
}

}  // namespace odocal
