// The calibration layer: runs the requested methods on a dataset and
// collects what `odocal calibrate` prints and writes (CONTRACT): per-run
// return errors, one estimate record per method, Borenstein's E_max,syst
// before and predicted after correction, and the dataset's truth. A library
// entry point for fleet tooling; the CLI is a thin wrapper around it.
//
// Units & frames: SI units (m, rad). Return errors are eps = p_measured -
// p_odometry in each run's frame (x forward, y left, start heading +x;
// CONVENTIONS §4). E_b = b_actual / b_n, E_d = D_R / D_L, E_s = D_a,actual /
// D_a,n (types.h).
#ifndef ODOCAL_CALIBRATION_H_
#define ODOCAL_CALIBRATION_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/methods.h"
#include "odocal/refinement.h"
#include "odocal/types.h"
#include "odocal/validation.h"

namespace odocal {

struct CalibrationOptions {
  // Methods to run, in this order; empty: SupportedMethods(dataset).
  std::vector<std::string> methods;
  // The method whose parameters go to the ros2_control file; empty: the
  // default ("refined" when estimated, else "umbmark"). When set and
  // 'methods' is not empty it must be one of them.
  std::string ros_method;
  // Options of the "refined" method (docs/refinement.md).
  RefinementOptions refinement;
  // A skid-steer dataset (Dataset::skid_steer) raises refinement.box.e_b_max
  // to kSkidSteerMaxWheelbaseRatio, unless the bound was chosen by the user
  // (--e_b_max, e_b_max=): then it is kept as given.
  bool keep_e_b_max = false;

  // False with 'error' (may be null; one line) for an unknown method or ros
  // method, a ros method not among 'methods', or refinement options that
  // are not RefinementOptions::IsValid (the error then starts with the
  // option's name, as RefinementOptions::IsValid gives it). 'field' (may be
  // null; cleared when valid) names what is wrong: "methods", "ros_method",
  // or the refinement's field (RefinementOptions::IsValid).
  bool IsValid(std::string* error, std::string* field = nullptr) const;
};

struct CalibrationResult {
  std::string dataset_name;
  std::string dataset_format;
  RobotParams nominal;
  ExperimentType type = ExperimentType::kUmbmark;
  double side_m = 0.0;
  int num_cw = 0;
  int num_ccw = 0;
  int num_trajectories = 0;  // Runs without a square direction.

  // Return errors; set when the dataset has CW and CCW runs with ends.
  std::optional<ReturnErrors> return_errors;
  // Borenstein's measure of the return errors before correction.
  std::optional<SystematicErrorMeasure> before;

  // One record per requested method, in the requested order.
  std::vector<MethodEstimate> estimates;
  // By method: the per-run return errors with the estimate's corrected
  // robot, the runs whose centres are the estimate's 'after' (set exactly
  // where 'after' is; same runs and order as 'return_errors').
  std::map<std::string, ReturnErrors> return_errors_after;

  // The method for ros2_control output (the option or its default); empty
  // when none of the defaults was estimated.
  std::string ros_method;

  bool has_truth = false;
  ErrorParams truth;
  DiameterModel truth_model = DiameterModel::kAvg;

  // Plausibility findings where the data may still be right (a step far
  // beyond the log's median speed, a side_m or turn outside the plausible
  // box, ground truth partly without counts; docs/methods.md "Plausibility
  // checks"), one line "run <id>: <what>: <fix>" each. A finding that shows
  // the data are wrong is no warning: every estimate is then not usable and
  // its reason gives the finding.
  std::vector<std::string> warnings;

  // The record of 'method', or null.
  const MethodEstimate* Find(const std::string& method) const;
  // return_errors_after of 'method', or null.
  const ReturnErrors* ReturnErrorsAfter(const std::string& method) const;

  // True when every estimate is usable; otherwise false, and 'reason' (may
  // be null) is "<method>: <why>" of the first that is not.
  bool IsUsable(std::string* reason = nullptr) const;
};

// The method of the ros2_control file when CalibrationOptions::ros_method
// is empty, among the methods run ('methods'; empty: every method the
// dataset supports): "refined", else "umbmark", else "" (none of them).
std::string DefaultRosMethod(const std::vector<std::string>& methods);

// Runs the methods of 'options' on 'dataset'. Returns false and fills
// 'error' (may be null; one line) when the options (options.IsValid) or the
// nominal robot are invalid, or no method can calibrate the dataset. A
// method that cannot estimate from this data (a requested method the
// dataset does not support, a degenerate estimate) is not an error: its
// record has usable = false and the reason, and result->IsUsable() says
// whether every method succeeded (what `odocal calibrate` exits 4 on).
// Before any method runs the dataset is checked for plausibility
// (docs/methods.md): when the data are wrong (a counter wrap, a run turning
// against its label, a side_m the logs contradict, a frozen or truncated
// log, ground truth on another clock) no method runs and every record is
// usable = false with the reason "implausible input: <finding>; <fix>";
// findings where the data may still be right go to result->warnings.
bool Calibrate(const Dataset& dataset,
               const CalibrationOptions& options,
               CalibrationResult* result,
               std::string* error);

// The result as one JSON object (CONTRACT, format "odocal-result/1") plus
// the per-run return errors and Borenstein's E_max,syst before and predicted
// after correction. No trailing newline. 'indent' as nlohmann::json::dump:
// 2 (the default) pretty-prints, -1 gives one line (what batch writes).
std::string ResultToJson(const CalibrationResult& result, int indent = 2);

// The most bytes a result file may have (a result is a few kB).
constexpr uint64_t kMaxResultJsonBytes = uint64_t{16} << 20;

// One estimate of a result file (ResultToJson's format, "odocal-result/1"),
// as `odocal validate` applies it to other recordings.
struct ResultEstimate {
  // The estimate read: the one asked for, else the file's ros_method, else
  // "refined".
  std::string method;
  // E_b, E_d, E_s (E_s absent or null: 1); the sensor mount S = T_b_s
  // (sensor_mount {x_m, y_m, yaw_rad}; absent or null: the identity); a
  // yaw-only sensor's gyro_bias_rad_s (absent or null: 0).
  MotionCalibration calibration;
  // The truth's clock offset, seconds (clock_offset_s; absent: 0).
  double clock_offset_s = 0.0;
};

// Reads the estimate 'method' (empty: the file's ros_method, else
// "refined") of the result file 'path' (at most kMaxResultJsonBytes) into
// 'estimate' (must not be null). False with 'error' (may be null; one line
// "<path>: <key>: <what is wrong>") for a file that does not open or is no
// JSON object, a format other than "odocal-result/1", a missing estimate,
// an E_b, E_d or E_s that is no number in [kMinCalibrationRatio,
// kMaxCalibrationRatio] (validation.h), or a mount, bias or clock offset
// that is not a finite number.
bool ReadResultEstimate(const std::string& path,
                        const std::string& method,
                        ResultEstimate* estimate,
                        std::string* error);

// What the ros2_control parameter file names besides the numbers.
struct RosParamsOptions {
  // The controller: the top-level key of its parameters and its entry (with
  // its type) under controller_manager. A ROS 2 name: letters, digits and
  // '_', not starting with a digit.
  std::string controller_name = "diff_drive_controller";
  // The wheel joints, as left_wheel_names / right_wheel_names; as many on
  // each side. Both empty: not written (the file then says so), since the
  // dataset does not name them.
  std::vector<std::string> left_wheel_names;
  std::vector<std::string> right_wheel_names;

  // False (and 'error', may be null) for a controller name that is not a
  // ROS 2 name, unequal joint counts, or an empty joint name or one with a
  // control character or invalid UTF-8.
  bool IsValid(std::string* error) const;
};

// A ros2_control parameter file that can be loaded on its own
// (docs/methods.md: `ros2 param load`, a launch file), in 'yaml':
//   controller_manager: ros__parameters: NAME: type:
//     diff_drive_controller/DiffDriveController
//   NAME: ros__parameters:
//     left_wheel_names, right_wheel_names   (when 'options' gives them)
//     wheel_separation = b_n, wheel_radius = D_a,n / 2   (nominal, m)
//     wheel_separation_multiplier = E_b,
//     left_wheel_radius_multiplier = D_L / D_a,n,
//     right_wheel_radius_multiplier = D_R / D_a,n
// with D_L, D_R the corrected diameters of 'method'. The multipliers have 9
// significant digits, or, for a method with a std (refined), enough that the
// last digit is at most a tenth of the smallest std, but 6 to 9. A leading
// comment gives the dataset, the method, its E_b, E_d (E_s) and their std.
// Written with YAML::Emitter; dataset names pass through a comment with
// every control character and line break made visible, so no name can add a
// key. Sets 'warning' (may be null; cleared otherwise) when a multiplier
// lies outside [0.5, 1.5]. Returns false and fills 'error' (may be null)
// when 'options' are invalid, 'method' is not in 'result' or not usable, or
// the nominal robot has no positive wheelbase and diameters. 'yaml' must not
// be null.
bool RosParamsYaml(const CalibrationResult& result,
                   const std::string& method,
                   const RosParamsOptions& options,
                   std::string* yaml,
                   std::string* warning,
                   std::string* error);

// The same with default options (RosParamsOptions()).
bool RosParamsYaml(const CalibrationResult& result,
                   const std::string& method,
                   std::string* yaml,
                   std::string* warning,
                   std::string* error);

// A human-readable comparison table of the methods (and their estimation
// errors when the dataset has a truth block), for stdout.
std::string FormatResultTable(const CalibrationResult& result);

}  // namespace odocal

#endif  // ODOCAL_CALIBRATION_H_
