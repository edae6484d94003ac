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

#include <optional>
#include <string>
#include <vector>

#include "odocal/closed_form.h"
#include "odocal/dataset.h"
#include "odocal/refinement.h"
#include "odocal/types.h"

namespace odocal {

// Every method name `calibrate` knows, in report order.
std::vector<std::string> KnownMethodNames();
bool IsKnownMethod(const std::string& name);

// The methods 'dataset' can be calibrated with, in report order: the six
// closed forms need CW and CCW UMBmark runs with measured ends.
std::vector<std::string> SupportedMethods(const Dataset& dataset);

// Parses a comma-separated method list ("umbmark,coupled"). Rejects unknown
// and repeated names and an empty list; fills 'error' with what is wrong.
bool ParseMethodList(const std::string& list,
                     std::vector<std::string>* methods,
                     std::string* error);

struct CalibrationOptions {
  // Methods to run, in this order; empty: SupportedMethods(dataset).
  std::vector<std::string> methods;
  // The method whose parameters go to the ros2_control file; empty: the
  // default ("refined" when estimated, else "umbmark"). When set and
  // 'methods' is not empty it must be one of them.
  std::string ros_method;
  // Options of the "refined" method (docs/refinement.md).
  RefinementOptions refinement;

  bool IsValid(std::string* error) const;
};

// Centre of gravity of one direction's return errors (or of the residual
// errors after correction).
struct CentreOfGravity {
  double x_m = 0.0;
  double y_m = 0.0;
  // r = sqrt(x^2 + y^2).
  double RadiusM() const;
};

// Borenstein's measure of systematic odometry error: the larger of the two
// directions' centre-of-gravity distances, E_max,syst = max(r_cw, r_ccw).
struct SystematicErrorMeasure {
  CentreOfGravity cw;
  CentreOfGravity ccw;
  double e_max_syst_m = 0.0;
};

// One method's estimate. Every record carries E_b, E_d and the corrected
// robot; the other fields are filled only by the methods they belong to.
struct MethodEstimate {
  std::string method;  // "umbmark", "coupled_y", ...
  // False when the method failed; 'reason' says why. Calibrate() returns
  // false when any requested method is not usable.
  bool usable = true;
  std::string reason;

  double e_b = 1.0;
  double e_d = 1.0;
  std::optional<double> e_s;  // Only methods that can observe the scale.
  RobotParams corrected;      // b = E_b b_n; diameters from E_d (avg), E_s.

  // Closed forms: alpha, beta and R of CONVENTIONS §5.
  std::optional<ClosedFormEstimate> closed_form;

  // Iterative estimators (e.g. a nonlinear refinement): uncertainty and
  // solver summary.
  std::optional<double> e_b_std;
  std::optional<double> e_d_std;
  std::optional<double> e_s_std;
  // Row-major covariance of (E_b, E_d[, E_s]); empty when not computed.
  std::vector<std::vector<double>> covariance;
  std::optional<double> final_cost;
  std::optional<int> iterations;
  // True when the data cannot tell the parameters apart (e.g. a singular
  // problem); 'reason' explains.
  std::optional<bool> ambiguous;
  // Refinement: the lowest other minimum found (set when one was found).
  std::optional<RefinementMinimum> runner_up;
  // Refinement: where the solve started, and the solver's verdict.
  std::optional<ErrorParams> start;
  std::string solver_message;

  // Borenstein's measure predicted after correction: each UMBmark run's
  // encoder log re-integrated with 'corrected', compared with its measured
  // end. Unset when the dataset has no CW and CCW runs.
  std::optional<SystematicErrorMeasure> after;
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

  // The method for ros2_control output (the option or its default); empty
  // when none of the defaults was estimated.
  std::string ros_method;

  bool has_truth = false;
  ErrorParams truth;
  DiameterModel truth_model = DiameterModel::kAvg;

  // The record of 'method', or null.
  const MethodEstimate* Find(const std::string& method) const;
};

// The "refined" method: RefineCalibration with 'options' from the default
// start (DefaultRefinementStart: umbmark_xy, or the nominal robot when that
// fails or for trajectories). Fills the refinement fields of 'estimate'
// (not 'method' or 'after'); a failed solve leaves usable = false and the
// reason in 'reason'.
void RefineInto(const Dataset& dataset,
                const RefinementOptions& options,
                MethodEstimate* estimate);

// Runs the methods of 'options' on 'dataset'. Returns false and fills
// 'error' (one line naming the method and the reason) when the options are
// invalid, a requested method is not supported by the dataset, or an
// estimate is degenerate; 'result' then holds what was computed so far.
bool Calibrate(const Dataset& dataset,
               const CalibrationOptions& options,
               CalibrationResult* result,
               std::string* error);

// The result as one JSON object (CONTRACT, format "odocal-result/1") plus
// the per-run return errors and Borenstein's E_max,syst before and predicted
// after correction. No trailing newline. 'indent' as nlohmann::json::dump:
// 2 (the default) pretty-prints, -1 gives one line (what batch writes).
std::string ResultToJson(const CalibrationResult& result, int indent = 2);

// A ros2_control diff_drive_controller parameter file with the corrected
// parameters of 'method':
//   wheel_separation = b_n, wheel_radius = D_a,n / 2,
//   wheel_separation_multiplier = E_b,
//   left_wheel_radius_multiplier = D_L / D_a,n,
//   right_wheel_radius_multiplier = D_R / D_a,n.
// Sets 'warning' (may be null; cleared otherwise) when a multiplier lies
// outside [0.5, 1.5]. Returns "" when 'method' is not in 'result' (then
// 'warning' says so).
std::string RosParamsYaml(const CalibrationResult& result,
                          const std::string& method,
                          std::string* warning);

// A human-readable comparison table of the methods (and their estimation
// errors when the dataset has a truth block), for stdout.
std::string FormatResultTable(const CalibrationResult& result);

}  // namespace odocal

#endif  // ODOCAL_CALIBRATION_H_
