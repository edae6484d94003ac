// RosParamsYaml: a ros2_control diff_drive_controller parameter file.
#include <sstream>
#include <string>

#include "odocal/calibration.h"
#include "odocal/fleet/text_format.h"

namespace odocal {
namespace {

// YAML values must read as floats: "4.0", not "4".
using internal::FormatFloat;

struct Multiplier {
  const char* name;
  double value;
};

// The warning for multipliers outside [0.5, 1.5], or "".
std::string OutsideRangeWarning(const std::string& method,
                                const Multiplier (&multipliers)[3]) {
  std::string outside;
  for (const Multiplier& multiplier : multipliers) {
    if (!(multiplier.value >= 0.5 && multiplier.value <= 1.5)) {
      outside += (outside.empty() ? "" : ", ") + std::string(multiplier.name) +
                 " = " + FormatFloat(multiplier.value);
    }
  }
  if (outside.empty()) return "";
  return method + ": " + outside +
         " outside [0.5, 1.5]: check the nominal parameters and the "
         "measurements before using these values";
}

}  // namespace

std::string RosParamsYaml(const CalibrationResult& result,
                          const std::string& method,
                          std::string* warning) {
  if (warning != nullptr) warning->clear();
  const MethodEstimate* estimate = result.Find(method);
  if (estimate == nullptr) {
    if (warning != nullptr) {
      *warning = "method \"" + method + "\" is not in the result";
    }
    return "";
  }
  const double d_a_m = result.nominal.MeanDiameterM();
  const RobotParams& corrected = estimate->corrected;
  // b = E_b b_n: the separation multiplier is E_b itself.
  const Multiplier multipliers[3] = {
      {"wheel_separation_multiplier", estimate->e_b},
      {"left_wheel_radius_multiplier", corrected.wheel_diameter_left_m / d_a_m},
      {"right_wheel_radius_multiplier",
       corrected.wheel_diameter_right_m / d_a_m}};
  if (warning != nullptr) *warning = OutsideRangeWarning(method, multipliers);

  std::ostringstream yaml;
  yaml << "# ros2_control diff_drive_controller parameters written by odocal "
          "calibrate.\n"
       << "# Dataset: " << result.dataset_name << "; method: " << method
       << " (E_b = " << FormatFloat(estimate->e_b)
       << ", E_d = " << FormatFloat(estimate->e_d) << ").\n"
       << "# Corrected: wheelbase " << FormatFloat(corrected.wheelbase_m)
       << " m, left wheel " << FormatFloat(corrected.wheel_diameter_left_m)
       << " m, right wheel " << FormatFloat(corrected.wheel_diameter_right_m)
       << " m (diameters).\n"
       << "# Rename the top-level key to your controller's name.\n"
       << "diff_drive_controller:\n"
       << "  ros__parameters:\n"
       << "    wheel_separation: " << FormatFloat(result.nominal.wheelbase_m)
       << "\n"
       << "    wheel_radius: " << FormatFloat(0.5 * d_a_m) << "\n";
  for (const Multiplier& multiplier : multipliers) {
    yaml << "    " << multiplier.name << ": " << FormatFloat(multiplier.value)
         << "\n";
  }
  return yaml.str();
}

}  // namespace odocal
