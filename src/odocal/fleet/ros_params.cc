// RosParamsYaml: a ros2_control diff_drive_controller parameter file,
// written with YAML::Emitter (names are quoted by the emitter, the comment
// goes through PrintableText: no byte of a dataset name can add a key).
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "glog/logging.h"
#include "odocal/calibration.h"
#include "odocal/fleet/text_format.h"
#include "odocal/util/fail.h"
#include "odocal/util/utf8.h"
#include "yaml-cpp/yaml.h"

namespace odocal {
namespace {

using internal::Fail;
using internal::FormatFloat;

// The controller's type as controller_manager names it.
constexpr char kControllerType[] = "diff_drive_controller/DiffDriveController";

// Significant digits of the multipliers: without a std 9; with one, enough
// that the last digit is at most a tenth of the std, from 6 to 9.
constexpr int kMinMultiplierDigits = 6;
constexpr int kMaxMultiplierDigits = 9;

struct Multiplier {
  const char* name;
  double value;
  std::string text;  // As written, with the chosen digits.
};

// The std of the refinement (smallest of E_b, E_d, E_s), or 0 when the
// method has none (a closed form).
double SmallestStd(const MethodEstimate& estimate) {
  if (!estimate.refinement || !estimate.refinement->result.usable) return 0.0;
  const RefinementResult& r = estimate.refinement->result;
  double smallest = 0.0;
  for (double s : {r.e_b_std, r.e_d_std, r.estimated_scale ? r.e_s_std : 0.0}) {
    if (std::isfinite(s) && s > 0.0 && (smallest == 0.0 || s < smallest)) {
      smallest = s;
    }
  }
  return smallest;
}

int MultiplierDigits(double value, double std) {
  if (!(std > 0.0) || !(value != 0.0) || !std::isfinite(value)) {
    return kMaxMultiplierDigits;
  }
  const int digits = static_cast<int>(std::floor(std::log10(std::abs(value))) -
                                      std::floor(std::log10(std))) +
                     2;
  return std::clamp(digits, kMinMultiplierDigits, kMaxMultiplierDigits);
}

// The warning for multipliers outside [0.5, 1.5], or "".
std::string OutsideRangeWarning(const std::string& method,
                                const std::vector<Multiplier>& multipliers) {
  std::string outside;
  for (const Multiplier& multiplier : multipliers) {
    if (!(multiplier.value >= 0.5 && multiplier.value <= 1.5)) {
      outside += (outside.empty() ? "" : ", ") + std::string(multiplier.name) +
                 " = " + multiplier.text;
    }
  }
  if (outside.empty()) return "";
  return method + ": " + outside +
         " outside [0.5, 1.5]: check the nominal parameters and the "
         "measurements before using these values";
}

// Significant digits of E_b, E_d, E_s in the comment: the value rounded at
// the place of the std's second significant digit (the std is shown with
// two), so that both end at the same decimal: 1.0104783150734304 +-
// 0.00051 reads "1.01048 +- 0.00051". At least 1 digit; at most
// kMaxMultiplierDigits, the floor for a std near 0 (noise-free runs: 6e-16)
// that no solver reaches: the refinement finds its optimum to ~1e-9
// (refine/problem.cc), and without a std (closed forms) the value has the
// multipliers' 9 digits as well.
int CommentDigits(double value, double std) {
  if (!(std > 0.0) || !std::isfinite(std) || !std::isfinite(value) ||
      value == 0.0) {
    return kMaxMultiplierDigits;
  }
  // The place of the std's leading digit as two significant digits round
  // it (9.96e-4 is 1.0e-03), read from the text: exact at powers of ten.
  char text[32];
  const std::to_chars_result end = std::to_chars(
      text, std::end(text), std, std::chars_format::scientific, 1);
  int std_exponent = 0;
  const char* e = std::find(text, end.ptr, 'e');
  std::from_chars(e + (e[1] == '+' ? 2 : 1), end.ptr, std_exponent);
  const int digits = static_cast<int>(std::floor(std::log10(std::abs(value)))) -
                     std_exponent + 2;
  return std::clamp(digits, 1, kMaxMultiplierDigits);
}

// "E_b = 0.99000 +- 0.00012" (std with two digits, the value to the same
// decimal: CommentDigits), or "E_b = 0.990000000" without a std.
std::string ValueWithStd(const char* name, double value, double std) {
  const bool has_std = std > 0.0 && std::isfinite(std);
  std::string text =
      std::string(name) + " = " +
      FormatFloat(value, CommentDigits(value, has_std ? std : 0.0));
  if (has_std) text += " +- " + internal::FormatSignificant(std, 2);
  return text;
}

// The file's comment: what wrote it, from which data, with what precision.
std::string HeaderComment(const CalibrationResult& result,
                          const MethodEstimate& estimate,
                          const RosParamsOptions& options) {
  std::string stds;
  if (estimate.refinement && estimate.refinement->result.usable) {
    const RefinementResult& r = estimate.refinement->result;
    stds = ValueWithStd("E_b", estimate.e_b, r.e_b_std) + ", " +
           ValueWithStd("E_d", estimate.e_d, r.e_d_std);
    if (r.estimated_scale) stds += ", " + ValueWithStd("E_s", r.e_s, r.e_s_std);
    stds += " (std: 1 sigma from the refinement's covariance)";
  } else {
    stds = ValueWithStd("E_b", estimate.e_b, 0.0) + ", " +
           ValueWithStd("E_d", estimate.e_d, 0.0) +
           " (closed form: no std; see E_max,syst after in the result)";
  }
  const RobotParams& corrected = estimate.corrected;
  std::string comment =
      "ros2_control diff_drive_controller parameters written by odocal "
      "calibrate (docs/methods.md).\n"
      "dataset: " +
      PrintableText(result.dataset_name) + "\nmethod: " + estimate.method +
      "; " + stds + "\ncorrected: wheelbase " +
      FormatFloat(corrected.wheelbase_m) + " m, wheel diameters left " +
      FormatFloat(corrected.wheel_diameter_left_m) + " m, right " +
      FormatFloat(corrected.wheel_diameter_right_m) + " m";
  if (options.left_wheel_names.empty()) {
    comment +=
        "\nleft_wheel_names and right_wheel_names are not written (neither "
        "the dataset nor an option names the wheel joints): the controller "
        "needs them from another parameter file.";
  }
  return comment;
}

// controller_manager: {ros__parameters: {NAME: {type: ...}}}.
void EmitControllerManager(const std::string& controller_name,
                           YAML::Emitter* out) {
  *out << YAML::Key << "controller_manager" << YAML::Value << YAML::BeginMap
       << YAML::Key << "ros__parameters" << YAML::Value << YAML::BeginMap
       << YAML::Key << controller_name << YAML::Value << YAML::BeginMap
       << YAML::Key << "type" << YAML::Value << kControllerType << YAML::EndMap
       << YAML::EndMap << YAML::EndMap;
}

void EmitNames(const char* key,
               const std::vector<std::string>& names,
               YAML::Emitter* out) {
  *out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& name : names) *out << name;
  *out << YAML::EndSeq;
}

// Joint and controller names: the rules ros2 applies, checked here so
// that a typo fails at calibration time, not at the robot.
bool IsRosName(const std::string& name) {
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) {
    return false;
  }
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

bool IsJointName(const std::string& name) {
  size_t pos = 0;
  while (pos < name.size()) {
    char32_t c = 0;
    if (!internal::DecodeUtf8(name, &pos, &c) || c < 0x20 || c == 0x7F ||
        (c >= 0x80 && c <= 0x9F)) {
      return false;
    }
  }
  return !name.empty();
}

}  // namespace

bool RosParamsOptions::IsValid(std::string* error) const {
  if (!IsRosName(controller_name)) {
    return Fail(error,
                "controller name \"" + PrintableText(controller_name) +
                    "\": a ROS 2 name is letters, digits and '_', not "
                    "starting with a digit");
  }
  if (left_wheel_names.size() != right_wheel_names.size()) {
    return Fail(error,
                "wheel joints: " + std::to_string(left_wheel_names.size()) +
                    " left but " + std::to_string(right_wheel_names.size()) +
                    " right (diff_drive_controller needs as many per side)");
  }
  for (const auto* names : {&left_wheel_names, &right_wheel_names}) {
    for (const std::string& name : *names) {
      if (!IsJointName(name)) {
        return Fail(error,
                    "wheel joint \"" + PrintableText(name) +
                        "\": empty, invalid UTF-8 or a control character");
      }
    }
  }
  return true;
}

bool RosParamsYaml(const CalibrationResult& result,
                   const std::string& method,
                   const RosParamsOptions& options,
                   std::string* yaml,
                   std::string* warning,
                   std::string* error) {
  if (warning != nullptr) warning->clear();
  CHECK(yaml != nullptr) << "RosParamsYaml: null yaml";
  if (!options.IsValid(error)) return false;
  const MethodEstimate* estimate = result.Find(method);
  if (estimate == nullptr) {
    return Fail(
        error, "method \"" + PrintableText(method) + "\" is not in the result");
  }
  if (!estimate->usable) {
    return Fail(error,
                "method " + method +
                    " is not usable: " + PrintableText(estimate->reason));
  }
  const double b_n_m = result.nominal.wheelbase_m;
  const double d_a_m = result.nominal.MeanDiameterM();
  if (!(std::isfinite(b_n_m) && b_n_m > 0.0 && std::isfinite(d_a_m) &&
        d_a_m > 0.0)) {
    return Fail(error, "RosParamsYaml: the nominal robot is not set");
  }
  const RobotParams& corrected = estimate->corrected;
  // b = E_b b_n: the separation multiplier is E_b itself.
  std::vector<Multiplier> multipliers = {
      {"wheel_separation_multiplier", estimate->e_b, ""},
      {"left_wheel_radius_multiplier",
       corrected.wheel_diameter_left_m / d_a_m,
       ""},
      {"right_wheel_radius_multiplier",
       corrected.wheel_diameter_right_m / d_a_m,
       ""}};
  const double std = SmallestStd(*estimate);
  for (Multiplier& multiplier : multipliers) {
    multiplier.text =
        FormatFloat(multiplier.value, MultiplierDigits(multiplier.value, std));
  }

  YAML::Emitter out;
  out << YAML::Comment(HeaderComment(result, *estimate, options));
  out << YAML::BeginMap;
  EmitControllerManager(options.controller_name, &out);
  out << YAML::Key << options.controller_name << YAML::Value << YAML::BeginMap
      << YAML::Key << "ros__parameters" << YAML::Value << YAML::BeginMap;
  if (!options.left_wheel_names.empty()) {
    EmitNames("left_wheel_names", options.left_wheel_names, &out);
    EmitNames("right_wheel_names", options.right_wheel_names, &out);
  }
  out << YAML::Key << "wheel_separation" << YAML::Value << FormatFloat(b_n_m)
      << YAML::Key << "wheel_radius" << YAML::Value << FormatFloat(0.5 * d_a_m);
  for (const Multiplier& multiplier : multipliers) {
    out << YAML::Key << multiplier.name << YAML::Value << multiplier.text;
  }
  out << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  if (!out.good()) {
    return Fail(error, "RosParamsYaml: " + out.GetLastError());
  }
  if (warning != nullptr) *warning = OutsideRangeWarning(method, multipliers);
  *yaml = std::string(out.c_str()) + "\n";
  return true;
}

bool RosParamsYaml(const CalibrationResult& result,
                   const std::string& method,
                   std::string* yaml,
                   std::string* warning,
                   std::string* error) {
  return RosParamsYaml(
      result, method, RosParamsOptions(), yaml, warning, error);
}

}  // namespace odocal
