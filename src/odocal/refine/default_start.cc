// TRANSITIONAL: DefaultRefinementStart composes closed forms and moves to the
// `methods` part (issue 11); this file goes with it. Kept here only so that
// fleet/calibration.cc and benchmarks/ link until then.
#include <string>

#include "glog/logging.h"
#include "odocal/closed_form.h"
#include "odocal/refinement.h"

namespace odocal {

bool DefaultRefinementStart(const Dataset& dataset,
                            ErrorParams* start,
                            std::string* error) {
  CHECK(start != nullptr);
  *start = ErrorParams();
  if (dataset.type == ExperimentType::kTrajectories) return true;
  ReturnErrors errors;
  if (!ComputeReturnErrors(dataset, &errors, error)) return false;
  ClosedFormEstimate estimate;
  if (!EstimateClosedForm(ClosedFormMethod::kUmbmarkXy,
                          errors,
                          dataset.side_m,
                          dataset.robot,
                          &estimate,
                          error)) {
    return false;
  }
  start->e_b = estimate.e_b;
  start->e_d = estimate.e_d;
  return true;
}

}  // namespace odocal
