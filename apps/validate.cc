// odocal validate CALIBRATION.json DATASET...: how well a calibration
// predicts recordings it was not fitted to (docs/refinement.md,
// "Validation").
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/bag_input.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "gflags/gflags.h"
#include "nlohmann/json.hpp"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/validation.h"

DEFINE_string(method,
              "",
              "the estimate of CALIBRATION.json to validate (default: its "
              "ros_method, else refined)");

namespace odocal::apps {
namespace {

// The most bytes a calibration JSON may have (a result is a few kB).
constexpr uint64_t kMaxCalibrationBytes = uint64_t{16} << 20;

const CommandSpec kSpec = {
    "validate CALIBRATION.json DATASET... [flags]",
    "Integrates the encoder logs of each DATASET with the nominal robot and "
    "with the calibration (E_b, E_d, E_s of one estimate of a calibrate "
    "--json result, applied to each dataset's nominal robot) and prints, per "
    "dataset, the mean and max final position error over its runs before "
    "(nominal) and after. The estimate's sensor_mount and clock_offset_s "
    "align the ground truth where a DATASET does not fix its own. On a "
    "relative-motions DATASET it prints the RMS of predicted minus measured "
    "sensor motion per interval (position per axis, yaw; the estimate's "
    "sensor_mount and, for a yaw-only sensor, gyro_bias_rad_s), over all "
    "intervals and without the gross outliers (an error beyond 5 robust "
    "stds of its median; docs/refinement.md, \"Validation\"). A DATASET "
    "may be a ROS bag read with --config (docs/ros.md); without a DATASET, "
    "the bags the --config lists are read.",
    {"method", "config"},
    {}};

bool Fail(const std::string& message, std::string* error) {
  *error = message;
  return false;
}

// A number in [kMinCalibrationRatio, kMaxCalibrationRatio] at json[key], or
// false with the key named.
bool ReadRatio(const nlohmann::json& estimate,
               const std::string& prefix,
               const char* key,
               bool null_is_one,
               double* value,
               std::string* error) {
  const auto it = estimate.find(key);
  if (null_is_one && (it == estimate.end() || it->is_null())) {
    *value = 1.0;
    return true;
  }
  const std::string range = "[" + FormatDouble(kMinCalibrationRatio) + ", " +
                            FormatDouble(kMaxCalibrationRatio) + "]";
  if (it == estimate.end() || !it->is_number()) {
    return Fail(prefix + key + ": expected a number in " + range, error);
  }
  const double number = it->get<double>();
  if (!(number >= kMinCalibrationRatio && number <= kMaxCalibrationRatio)) {
    return Fail(prefix + key + ": " + FormatDouble(number) + " is outside " +
                    range +
                    " (a ratio of actual to nominal; no real robot is that "
                    "far off)",
                error);
  }
  *value = number;
  return true;
}

// The estimate's ground-truth alignment: its sensor_mount {x_m, y_m,
// yaw_rad} (absent or null: the identity), clock_offset_s (absent: 0) and
// a yaw-only sensor's gyro_bias_rad_s (absent or null: 0).
bool ReadAlignment(const nlohmann::json& estimate,
                   const std::string& prefix,
                   GroundTruthSensor* alignment,
                   double* gyro_bias_rad_s,
                   std::string* error) {
  const auto finite = [](const nlohmann::json& value) {
    return value.is_number() && std::isfinite(value.get<double>());
  };
  const auto mount = estimate.find("sensor_mount");
  if (mount != estimate.end() && !mount->is_null()) {
    double* fields[3] = {&alignment->mount.x_m,
                         &alignment->mount.y_m,
                         &alignment->mount.yaw_rad};
    const char* names[3] = {"x_m", "y_m", "yaw_rad"};
    for (int i = 0; i < 3; ++i) {
      const auto it = mount->is_object() ? mount->find(names[i]) : mount->end();
      if (it == mount->end() || !finite(*it)) {
        return Fail(
            prefix + "sensor_mount." + names[i] + ": expected a finite number",
            error);
      }
      *fields[i] = it->get<double>();
    }
  }
  const auto bias = estimate.find("gyro_bias_rad_s");
  if (bias != estimate.end() && !bias->is_null()) {
    if (!finite(*bias)) {
      return Fail(prefix + "gyro_bias_rad_s: expected a finite number", error);
    }
    *gyro_bias_rad_s = bias->get<double>();
  }
  const auto clock = estimate.find("clock_offset_s");
  if (clock != estimate.end()) {
    if (!finite(*clock)) {
      return Fail(prefix + "clock_offset_s: expected a finite number", error);
    }
    alignment->clock_offset_s = clock->get<double>();
  }
  return true;
}

// Reads the chosen estimate of an odocal-result/1 file.
bool ReadCalibration(const std::string& path,
                     std::string* method,
                     ErrorParams* errors,
                     GroundTruthSensor* alignment,
                     double* gyro_bias_rad_s,
                     std::string* error) {
  // The one open of user files (odocal/files.h): a FIFO or /dev/zero is
  // refused before a byte is read, a file over 16 MiB from its size.
  std::string text;
  std::string read_error;
  if (!ReadInputFile(path, kMaxCalibrationBytes, &text, &read_error)) {
    return Fail(read_error, error);
  }
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  if (json.is_discarded() || !json.is_object()) {
    return Fail(path + ": not a JSON object", error);
  }
  if (json.value("format", "") != "odocal-result/1") {
    return Fail(path +
                    ": format: expected \"odocal-result/1\" (the output "
                    "of calibrate --json)",
                error);
  }
  const auto estimates = json.find("estimates");
  if (estimates == json.end() || !estimates->is_object()) {
    return Fail(path + ": estimates: missing", error);
  }
  if (method->empty()) {
    const auto ros = json.find("ros_method");
    *method = ros != json.end() && ros->is_string() ? ros->get<std::string>()
                                                    : "refined";
  }
  const auto estimate = estimates->find(*method);
  if (estimate == estimates->end() || !estimate->is_object()) {
    return Fail(path + ": estimates." + *method + ": missing", error);
  }
  const std::string prefix = path + ": estimates." + *method + ".";
  return ReadRatio(*estimate, prefix, "E_b", false, &errors->e_b, error) &&
         ReadRatio(*estimate, prefix, "E_d", false, &errors->e_d, error) &&
         ReadRatio(*estimate, prefix, "E_s", true, &errors->e_s, error) &&
         ReadAlignment(*estimate, prefix, alignment, gyro_bias_rad_s, error);
}

std::string Millimetres(double metres) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", 1e3 * metres);
  return buffer;
}

// The relative-motions table: per dataset the RMS errors over all intervals
// and over the inliers, position per axis in mm ("-" for yaw only), yaw in
// mrad.
void PrintMotionTable(const std::vector<MotionValidation>& validations,
                      std::ostream& out) {
  out << "relative motions, RMS of predicted minus measured motion per "
         "interval (position per axis mm, yaw mrad;\ninliers: without the "
         "gross outliers of the calibration):\n"
      << "dataset\tintervals\toutliers\tnominal_position\tnominal_yaw\t"
         "calibrated_position\tcalibrated_yaw\tinliers_nominal_position\t"
         "inliers_nominal_yaw\tinliers_calibrated_position\t"
         "inliers_calibrated_yaw\n";
  for (const MotionValidation& v : validations) {
    const auto cells = [&](const MotionErrorRms& rms) {
      return (v.yaw_only ? std::string("-") : Millimetres(rms.position_m)) +
             "\t" + Millimetres(rms.yaw_rad);
    };
    out << v.dataset << "\t" << v.intervals << "\t" << v.outliers << "\t"
        << cells(v.nominal) << "\t" << cells(v.calibrated) << "\t"
        << cells(v.nominal_inliers) << "\t" << cells(v.calibrated_inliers)
        << "\n";
  }
}

// Loads and validates every DATASET (positionals[1..]): relative motions
// with ValidateMotions, the other kinds with ValidateCalibration. False
// after printing the error.
bool ValidateDatasets(const std::vector<std::string>& positionals,
                      const MotionCalibration& calibration,
                      const GroundTruthSensor& alignment,
                      std::vector<DatasetValidation>* validations,
                      std::vector<MotionValidation>* motion_validations) {
  InputLoader inputs;
  if (!inputs.Init(LoadOptions())) return false;
  std::string error;
  for (size_t i = 1; i < positionals.size(); ++i) {
    Dataset dataset;
    bool validated = inputs.Load(positionals[i], &dataset, nullptr, &error);
    if (validated && dataset.type == ExperimentType::kRelativeMotions) {
      MotionValidation validation;
      validated = ValidateMotions(dataset, calibration, &validation, &error);
      motion_validations->push_back(std::move(validation));
    } else if (validated) {
      DatasetValidation validation;
      validated = ValidateCalibration(
          dataset, calibration.errors, alignment, &validation, &error);
      validations->push_back(std::move(validation));
    }
    if (!validated) {
      std::cerr << "odocal: " << PrintableText(error) << "\n";
      return false;
    }
  }
  return true;
}

}  // namespace

int RunValidate(int argc, char** argv) {
  std::vector<std::string> positionals;
  int exit_code = kExitOk;
  if (!ParseCommandLine(kSpec, argc, argv, &positionals, &exit_code)) {
    return exit_code;
  }
  if (positionals.size() == 1 && !FLAGS_config.empty()) {
    positionals.push_back(FLAGS_config);  // The config's bags.
  }
  if (positionals.size() < 2) {
    PrintUsageError(kSpec,
                    "expected CALIBRATION.json and at least one DATASET");
    return kExitUsage;
  }
  std::string method = FLAGS_method, error;
  MotionCalibration calibration;
  ErrorParams& errors = calibration.errors;
  GroundTruthSensor alignment;
  if (!ReadCalibration(positionals[0],
                       &method,
                       &errors,
                       &alignment,
                       &calibration.gyro_bias_rad_s,
                       &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  calibration.sensor_mount = alignment.mount;
  std::vector<DatasetValidation> validations;
  std::vector<MotionValidation> motion_validations;
  if (!ValidateDatasets(positionals,
                        calibration,
                        alignment,
                        &validations,
                        &motion_validations)) {
    return kExitInput;
  }
  std::ostringstream out;
  out.precision(10);
  out << "calibration " << positionals[0] << " (" << method << "): E_b "
      << errors.e_b << ", E_d " << errors.e_d << ", E_s " << errors.e_s;
  if (!motion_validations.empty()) {
    const Pose2& mount = calibration.sensor_mount;
    out << ", sensor mount (" << mount.x_m << " m, " << mount.y_m << " m, "
        << mount.yaw_rad << " rad), gyro bias " << calibration.gyro_bias_rad_s
        << " rad/s\n";
    PrintMotionTable(motion_validations, out);
  } else {
    out << "\n";
  }
  if (validations.empty()) {
    std::cout << out.str() << std::flush;
    return std::cout.good() ? kExitOk : kExitInput;
  }
  out << "final position error, mm:\n"
      << "dataset\truns\tnominal_mean\tnominal_max\tcalibrated_mean\t"
         "calibrated_max\n";
  for (const DatasetValidation& v : validations) {
    out << v.dataset << "\t" << v.runs.size() << "\t"
        << Millimetres(v.nominal_mean_m) << "\t" << Millimetres(v.nominal_max_m)
        << "\t" << Millimetres(v.calibrated_mean_m) << "\t"
        << Millimetres(v.calibrated_max_m) << "\n";
  }
  std::cout << out.str() << std::flush;
  return std::cout.good() ? kExitOk : kExitInput;
}

}  // namespace odocal::apps
