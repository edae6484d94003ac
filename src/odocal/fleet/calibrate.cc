// Calibrate: runs the requested methods on a dataset and collects one
// estimate record per method, with Borenstein's measure before and after.
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "glog/logging.h"
#include "odocal/calibration.h"
#include "odocal/closed/run_arcs.h"
#include "odocal/methods/plausibility.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

// The dataset's description: name, nominal robot, run counts and truth.
CalibrationResult DescribeDataset(const Dataset& dataset) {
  CalibrationResult out;
  out.dataset_name = dataset.name;
  out.dataset_format = dataset.format;
  out.nominal = dataset.robot;
  out.type = dataset.type;
  out.side_m = dataset.side_m;
  for (const DatasetRun& run : dataset.runs) {
    if (run.direction == Direction::kCw) {
      ++out.num_cw;
    } else if (run.direction == Direction::kCcw) {
      ++out.num_ccw;
    } else {
      ++out.num_trajectories;
    }
  }
  out.has_truth = dataset.has_truth;
  out.truth = dataset.truth;
  out.truth_model = dataset.truth_model;
  return out;
}

// The estimate of 'method' with, when usable and the dataset has return
// errors, Borenstein's measure of the residual end errors: measured end
// minus the end the corrected robot integrates from each run's counts.
// Those per-run errors go to '*errors_after' (the report draws them).
MethodEstimate EstimateWithResidualErrors(Method method,
                                          const Dataset& dataset,
                                          const MethodInputs& inputs,
                                          const RefinementOptions& options,
                                          CalibrationResult* result) {
  MethodEstimate estimate = Estimate(method, inputs, options);
  if (estimate.usable && inputs.return_errors) {
    ReturnErrors after;
    if (internal::ComputeReturnErrors(dataset,
                                      inputs.run_arcs.get(),
                                      estimate.corrected,
                                      &after,
                                      nullptr)) {
      estimate.after = MeasureFromReturnErrors(after);
      result->return_errors_after[estimate.method] = std::move(after);
    }
  }
  return estimate;
}

// The reason every method gives when the data are implausible: the first
// few fatal findings.
std::string ImplausibleReason(const std::vector<std::string>& fatal) {
  constexpr size_t kMaxListed = 3;
  std::string reason = "implausible input: ";
  for (size_t i = 0; i < fatal.size() && i < kMaxListed; ++i) {
    reason += (i > 0 ? "; " : "") + fatal[i];
  }
  if (fatal.size() > kMaxListed) {
    reason += " (and " + std::to_string(fatal.size() - kMaxListed) +
              " more findings)";
  }
  return reason;
}

// The option, else the default among the methods estimated.
std::string ChooseRosMethod(const CalibrationResult& result,
                            const std::string& requested) {
  if (!requested.empty()) return requested;
  std::vector<std::string> estimated;
  for (const MethodEstimate& estimate : result.estimates) {
    estimated.push_back(estimate.method);
  }
  return estimated.empty() ? "" : DefaultRosMethod(estimated);
}

}  // namespace

std::string DefaultRosMethod(const std::vector<std::string>& methods) {
  for (const char* method : {"refined", "umbmark"}) {
    if (methods.empty() ||
        std::find(methods.begin(), methods.end(), method) != methods.end()) {
      return method;
    }
  }
  return "";
}

bool CalibrationOptions::IsValid(std::string* error, std::string* field) const {
  if (field != nullptr) field->clear();
  const auto fail = [error, field](const char* name, const std::string& what) {
    if (field != nullptr) *field = name;
    return Fail(error, what);
  };
  for (const std::string& method : methods) {
    if (!IsKnownMethod(method)) {
      return fail("methods", "unknown method \"" + method + "\"");
    }
  }
  if (!ros_method.empty()) {
    if (!IsKnownMethod(ros_method)) {
      return fail("ros_method", "unknown ros method \"" + ros_method + "\"");
    }
    if (!methods.empty() &&
        std::find(methods.begin(), methods.end(), ros_method) ==
            methods.end()) {
      return fail("ros_method",
                  "ros method \"" + ros_method + "\" is not among the methods");
    }
  }
  // Refused here rather than by the refinement, where an invalid option
  // would read as "cannot estimate" (usable = false) on valid data.
  return refinement.IsValid(error, field);
}

const MethodEstimate* CalibrationResult::Find(const std::string& method) const {
  for (const MethodEstimate& estimate : estimates) {
    if (estimate.method == method) return &estimate;
  }
  return nullptr;
}

const ReturnErrors* CalibrationResult::ReturnErrorsAfter(
    const std::string& method) const {
  const auto it = return_errors_after.find(method);
  return it == return_errors_after.end() ? nullptr : &it->second;
}

bool CalibrationResult::IsUsable(std::string* reason) const {
  for (const MethodEstimate& estimate : estimates) {
    if (!estimate.usable) {
      return Fail(reason, estimate.method + ": " + estimate.reason);
    }
  }
  return true;
}

bool Calibrate(const Dataset& dataset,
               const CalibrationOptions& options,
               CalibrationResult* result,
               std::string* error) {
  CHECK(result != nullptr) << "Calibrate: null result";
  if (!options.IsValid(error)) return false;
  std::string robot_error;
  if (!dataset.robot.IsValid(&robot_error)) {
    return Fail(error, "robot: " + robot_error);
  }

  CalibrationResult out = DescribeDataset(dataset);
  const MethodInputs inputs = PrepareMethodInputs(dataset);
  if (inputs.return_errors) {
    out.before = MeasureFromReturnErrors(*inputs.return_errors);
    out.return_errors = inputs.return_errors;
  }

  // SupportedMethods(dataset), without computing the return errors again:
  // every method when the dataset has them.
  const std::vector<std::string> methods =
      !options.methods.empty() ? options.methods
      : inputs.return_errors   ? KnownMethodNames()
                               : SupportedMethods(dataset);
  if (methods.empty()) {
    *result = std::move(out);
    return Fail(error,
                "no method can calibrate this dataset: " +
                    (inputs.no_return_errors_reason.empty()
                         ? std::string("it has no UMBmark runs")
                         : inputs.no_return_errors_reason));
  }
  RefinementOptions refinement = options.refinement;
  if (dataset.skid_steer && !options.keep_e_b_max) {
    refinement.box.e_b_max =
        std::max(refinement.box.e_b_max, kSkidSteerMaxWheelbaseRatio);
  }
  internal::PlausibilityFindings findings =
      internal::CheckPlausibility(dataset);
  out.warnings = std::move(findings.warnings);
  for (const std::string& name : methods) {
    Method method;
    if (!ParseMethod(name, &method)) {  // IsValid() admits known names only.
      *result = std::move(out);
      return Fail(error, "unknown method \"" + name + "\"");
    }
    if (!findings.fatal.empty()) {
      MethodEstimate refused;
      refused.method = name;
      refused.usable = false;
      refused.reason = ImplausibleReason(findings.fatal);
      refused.corrected = dataset.robot;
      out.estimates.push_back(std::move(refused));
      continue;
    }
    out.estimates.push_back(
        EstimateWithResidualErrors(method, dataset, inputs, refinement, &out));
  }
  out.ros_method = ChooseRosMethod(out, options.ros_method);
  *result = std::move(out);
  return true;
}

}  // namespace odocal
