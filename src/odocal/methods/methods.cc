#include "odocal/methods.h"

#include <algorithm>
#include <memory>
#include <sstream>
#include <utility>

#include "glog/logging.h"
#include "odocal/closed/run_arcs.h"
#include "odocal/util/fail.h"

namespace odocal {
namespace {

using internal::Fail;

// The closed form of 'method', or false for the refinement.
bool AsClosedForm(Method method, ClosedFormMethod* closed_form) {
  return ParseClosedFormMethod(MethodName(method), closed_form);
}

MethodEstimate EstimateClosedFormMethod(ClosedFormMethod method,
                                        const MethodInputs& inputs,
                                        MethodEstimate estimate) {
  if (!inputs.return_errors) {
    estimate.usable = false;
    estimate.reason = inputs.no_return_errors_reason;
    return estimate;
  }
  ClosedFormEstimate closed_form;
  std::string error;
  if (!EstimateClosedForm(method,
                          *inputs.return_errors,
                          inputs.dataset->side_m,
                          inputs.dataset->robot,
                          &closed_form,
                          &error)) {
    // Return errors from ComputeReturnErrors are finite with both
    // directions, and Calibrate checked side_m and the robot: still, what
    // is refused is not estimated.
    estimate.usable = false;
    estimate.reason = error;
    return estimate;
  }
  if (!closed_form.usable) {
    estimate.usable = false;
    estimate.reason = closed_form.reason;
    return estimate;
  }
  estimate.e_b = closed_form.e_b;
  estimate.e_d = closed_form.e_d;
  estimate.corrected = closed_form.corrected;
  estimate.closed_form = closed_form;
  return estimate;
}

// The umbmark_xy start of DefaultRefinementStart from the dataset's return
// errors.
bool StartFromReturnErrors(const Dataset& dataset,
                           const ReturnErrors& errors,
                           ErrorParams* start,
                           std::string* error) {
  ClosedFormEstimate estimate;
  if (!EstimateClosedForm(ClosedFormMethod::kUmbmarkXy,
                          errors,
                          dataset.side_m,
                          dataset.robot,
                          &estimate,
                          error)) {
    return false;
  }
  if (!estimate.usable) {
    return Fail(error, "umbmark_xy: " + estimate.reason);
  }
  start->e_b = estimate.e_b;
  start->e_d = estimate.e_d;
  return true;
}

MethodEstimate EstimateRefined(const MethodInputs& inputs,
                               const RefinementOptions& options,
                               MethodEstimate estimate) {
  const Dataset& dataset = *inputs.dataset;
  RefinementRecord record;
  // DefaultRefinementStart on the return errors computed once in 'inputs';
  // the start stays the nominal robot when there are none or the closed
  // form fails.
  if (dataset.type != ExperimentType::kTrajectories && inputs.return_errors) {
    StartFromReturnErrors(
        dataset, *inputs.return_errors, &record.start, nullptr);
  }
  std::string error;
  if (!RefineCalibration(
          dataset, options, record.start, &record.result, &error)) {
    estimate.usable = false;
    estimate.reason = error;
    return estimate;
  }
  estimate.usable = record.result.usable;
  estimate.reason = record.result.reason;
  estimate.e_b = record.result.e_b;
  estimate.e_d = record.result.e_d;
  estimate.corrected = record.result.corrected;
  // Relative motions start from their own closed form (reported in the
  // result beside the refinement).
  if (record.result.closed_form_usable)
    record.start = record.result.closed_form;
  estimate.refinement = std::move(record);
  return estimate;
}

}  // namespace

std::vector<Method> AllMethods() {
  return {Method::kUmbmark,
          Method::kUmbmarkY,
          Method::kUmbmarkXy,
          Method::kCoupled,
          Method::kCoupledY,
          Method::kCoupledXy,
          Method::kRefined};
}

const char* MethodName(Method method) {
  switch (method) {
    case Method::kUmbmark:
      return ClosedFormMethodName(ClosedFormMethod::kUmbmark);
    case Method::kUmbmarkY:
      return ClosedFormMethodName(ClosedFormMethod::kUmbmarkY);
    case Method::kUmbmarkXy:
      return ClosedFormMethodName(ClosedFormMethod::kUmbmarkXy);
    case Method::kCoupled:
      return ClosedFormMethodName(ClosedFormMethod::kCoupled);
    case Method::kCoupledY:
      return ClosedFormMethodName(ClosedFormMethod::kCoupledY);
    case Method::kCoupledXy:
      return ClosedFormMethodName(ClosedFormMethod::kCoupledXy);
    case Method::kRefined:
      return "refined";
  }
  return "unknown";
}

bool ParseMethod(const std::string& name, Method* method) {
  for (Method m : AllMethods()) {
    if (name == MethodName(m)) {
      if (method != nullptr) *method = m;
      return true;
    }
  }
  return false;
}

std::vector<std::string> KnownMethodNames() {
  std::vector<std::string> names;
  for (Method method : AllMethods()) names.push_back(MethodName(method));
  return names;
}

bool IsKnownMethod(const std::string& name) {
  return ParseMethod(name, nullptr);
}

std::vector<std::string> SupportedMethods(const Dataset& dataset) {
  ReturnErrors errors;
  if (ComputeReturnErrors(dataset, &errors, nullptr)) return KnownMethodNames();
  if (dataset.type == ExperimentType::kRelativeMotions) {
    // Relative motions: the refinement from its closed-form start.
    for (const DatasetRun& run : dataset.runs) {
      if (!run.motions.empty()) return {"refined"};
    }
    return {};
  }
  if (dataset.type == ExperimentType::kTrajectories) {
    // Trajectories: the refinement is the method (ground-truth segments or
    // measured ends).
    for (const DatasetRun& run : dataset.runs) {
      if (run.ground_truth.size() >= 2 || run.has_end) return {"refined"};
    }
  }
  return {};
}

bool ParseMethodList(const std::string& list,
                     std::vector<std::string>* methods,
                     std::string* error) {
  CHECK(methods != nullptr) << "ParseMethodList: null output";
  std::vector<std::string> parsed;
  std::stringstream stream(list);
  std::string name;
  while (std::getline(stream, name, ',')) {
    // Allow spaces around names ("umbmark, coupled").
    const size_t begin = name.find_first_not_of(" \t");
    const size_t end = name.find_last_not_of(" \t");
    name =
        begin == std::string::npos ? "" : name.substr(begin, end - begin + 1);
    if (name.empty()) {
      return Fail(error, "empty method name in \"" + list + "\"");
    }
    if (!IsKnownMethod(name)) {
      std::string known;
      for (const std::string& k : KnownMethodNames()) {
        known += (known.empty() ? "" : ", ") + k;
      }
      return Fail(error,
                  "unknown method \"" + name + "\" (known: " + known + ")");
    }
    if (std::find(parsed.begin(), parsed.end(), name) != parsed.end()) {
      return Fail(error, "method \"" + name + "\" given twice");
    }
    parsed.push_back(name);
  }
  if (parsed.empty()) return Fail(error, "no method given");
  *methods = std::move(parsed);
  return true;
}

std::optional<double> MethodEstimate::EstimatedScale() const {
  if (!refinement || !refinement->result.estimated_scale) return std::nullopt;
  return refinement->result.e_s;
}

MethodInputs PrepareMethodInputs(const Dataset& dataset) {
  MethodInputs inputs;
  inputs.dataset = &dataset;
  inputs.run_arcs =
      std::make_shared<const internal::RunArcs>(internal::MakeRunArcs(dataset));
  ReturnErrors errors;
  if (internal::ComputeReturnErrors(dataset,
                                    inputs.run_arcs.get(),
                                    dataset.robot,
                                    &errors,
                                    &inputs.no_return_errors_reason)) {
    inputs.return_errors = std::move(errors);
    inputs.no_return_errors_reason.clear();
  }
  return inputs;
}

bool DefaultRefinementStart(const Dataset& dataset,
                            ErrorParams* start,
                            std::string* error) {
  CHECK(start != nullptr) << "DefaultRefinementStart: null start";
  *start = ErrorParams();
  if (dataset.type == ExperimentType::kTrajectories) return true;
  ReturnErrors errors;
  if (!ComputeReturnErrors(dataset, &errors, error)) return false;
  return StartFromReturnErrors(dataset, errors, start, error);
}

MethodEstimate Estimate(Method method,
                        const MethodInputs& inputs,
                        const RefinementOptions& refinement) {
  CHECK(inputs.dataset != nullptr) << "Estimate: MethodInputs without dataset";
  MethodEstimate estimate;
  estimate.method = MethodName(method);
  estimate.corrected = inputs.dataset->robot;
  ClosedFormMethod closed_form;
  if (AsClosedForm(method, &closed_form)) {
    return EstimateClosedFormMethod(closed_form, inputs, std::move(estimate));
  }
  return EstimateRefined(inputs, refinement, std::move(estimate));
}

}  // namespace odocal
