// odocal validate CALIBRATION.json DATASET...: how well a calibration
// predicts recordings it was not fitted to (docs/refinement.md,
// "Validation").
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "apps/bag_input.h"
#include "apps/command_flags.h"
#include "apps/commands.h"
#include "apps/exit_codes.h"
#include "gflags/gflags.h"
#include "odocal/calibration.h"
#include "odocal/dataset.h"
#include "odocal/files.h"
#include "odocal/validation.h"

DEFINE_string(method,
              "",
              "the estimate of CALIBRATION.json to validate (default: its "
              "ros_method, else refined)");

namespace odocal::apps {
namespace {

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
  // The reader beside the writer (odocal/calibration.h).
  ResultEstimate estimate;
  std::string error;
  if (!ReadResultEstimate(positionals[0], FLAGS_method, &estimate, &error)) {
    std::cerr << "odocal: " << PrintableText(error) << "\n";
    return kExitInput;
  }
  const std::string& method = estimate.method;
  const MotionCalibration& calibration = estimate.calibration;
  const ErrorParams& errors = calibration.errors;
  GroundTruthSensor alignment;
  alignment.mount = calibration.sensor_mount;
  alignment.clock_offset_s = estimate.clock_offset_s;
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
